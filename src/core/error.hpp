#pragma once
// The one exception type for expected bad input (TrackEval's habit): it names the file, the
// record token (or line) and what was wrong. The CLI turns it into one line and a non-zero exit.
#include <stdexcept>
#include <string>

namespace sot {

class InputError : public std::runtime_error {
 public:
  /// file: path of the offending file ("" if none); where: record token, line or field path
  /// ("" if none); problem: what is wrong, in words.
  InputError(std::string file, std::string where, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, where_, problem_;
};

}  // namespace sot
