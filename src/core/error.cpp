#include "src/core/error.hpp"

namespace sot {
namespace {
std::string compose(const std::string& file, const std::string& where, const std::string& problem) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!where.empty()) msg += where + ": ";
  return msg + problem;
}
}  // namespace

InputError::InputError(std::string file, std::string where, std::string problem)
    : std::runtime_error(compose(file, where, problem)),
      file_(std::move(file)),
      where_(std::move(where)),
      problem_(std::move(problem)) {}

}  // namespace sot
