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

CLI::Option* add_threads_option(CLI::App& sub, int& threads, const std::string& help) {
  return sub.add_option("--threads", threads, help + " (0 = all cores, at most " + std::to_string(kMaxThreads) + ")")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
}

CLI::Option* add_seed_option(CLI::App& sub, std::uint64_t& seed, const std::string& help) {
  auto* option = sub.add_option_function<std::string>(
      "--seed",
      [&seed](const std::string& text) {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end) {
          throw CLI::ValidationError("--seed", quote_for_error(text) + " is not an integer from 0 to 18446744073709551615");
        }
        seed = value;
      },
      help + " (0 to 2^64-1)");
  option->default_str(std::to_string(seed));
  return option;
}

CLI::Option* check_finite_range(CLI::Option* option, double lo, double hi) {
  return option->check(CLI::Range(lo, hi))->check(CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        return end != text.c_str() && *end == 0 && std::isfinite(x) ? std::string() : std::string("not a finite number");
      },
      "FINITE"));
}

void reject_empty_values(CLI::App& sub) {
  const CLI::Validator non_empty(
      [](std::string& text) { return text.empty() ? std::string("empty value (leave the option out for its default)") : std::string(); },
      "NON-EMPTY");
  for (CLI::Option* option : sub.get_options())
    if (option->get_type_size_max() > 0) option->check(non_empty);
}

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
