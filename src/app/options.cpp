#include "src/app/options.hpp"

#include <charconv>
#include <filesystem>
#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::app {

OutputKind OutputKind::image_of(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return {ext == ".jpg" || ext == ".jpeg" ? jpeg : png, ""};
}

namespace {

/// Whether the existing file's bytes are an output of `kind`.
bool holds(const std::string& bytes, const OutputKind& kind) {
  if (bytes.empty()) return true;
  switch (kind.format) {
    case OutputKind::png: return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
    case OutputKind::jpeg: return bytes.rfind("\xff\xd8\xff", 0) == 0;
    case OutputKind::json: {
      const nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
      return j.is_object() && j.contains(kind.json_key);
    }
    case OutputKind::any: break;  // anything (check_output_file does not read the file then)
  }
  return true;
}

}  // namespace

void check_output_file(const std::string& option, const std::string& path, const std::vector<ReadInput>& inputs, const OutputKind& kind) {
  check_output_path(option, path, inputs);
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, option, "cannot write the output file: is a directory");
  if (kind.format == OutputKind::any || !fs::exists(path, ec)) return;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > (std::uintmax_t{256} << 20) || !holds(read_file(path), kind)) {
    const char* what = kind.format == OutputKind::png ? "a PNG" : kind.format == OutputKind::jpeg ? "a JPEG" : "this command's JSON summary";
    throw InputError(path, option, std::string("exists and is not ") + what + " written earlier: sotbench writes over its own outputs only "
                                   "(remove the file or choose another name)");
  }
}

bool is_inside(const std::string& path, const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec), f = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  const fs::path rel = p.lexically_relative(f);  // "" when unrelated, starting with ".." when outside
  return !rel.empty() && *rel.begin() != "..";
}

void check_output_path(const std::string& option, const std::string& path, const std::vector<ReadInput>& inputs) {
  if (path.empty()) throw InputError("", option, "empty path (give a folder or file name)");
  for (const ReadInput& input : inputs) {
    if (input.path.empty() || !is_inside(path, input.path)) continue;
    throw InputError("", option,
                     quote_for_error(path) + (is_inside(input.path, path) ? " is " : " is inside ") + input.what + " " +
                         quote_for_error(input.path) + ": sotbench never writes into what it reads");
  }
}

}  // namespace sot::app
