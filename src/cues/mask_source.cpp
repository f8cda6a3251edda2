#include "src/cues/mask_source.hpp"

#include <charconv>
#include <string_view>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/cues/mask_runs.hpp"

namespace sot::cues {

MaskSource MaskSource::parse(const std::string& text, const std::string& option) {
  MaskSource s;
  if (text == "files") s.kind = Kind::files;
  else if (text == "oracle") s.kind = Kind::oracle;
  else throw InputError("", option, "expected files or oracle, got " + quote_for_error(text));
  return s;
}

std::string MaskSource::name() const { return kind == Kind::files ? "files" : "oracle"; }

// No std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized under the sanitizer build.
void parse_resolution(const std::string& text, int& width, int& height, const std::string& option) {
  const auto number = [](std::string_view part, int& out) {
    if (part.empty() || part.size() > 4 || part[0] == '0') return false;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && end == part.data() + part.size();
  };
  const std::size_t x = text.find('x');
  const std::string_view all(text);
  if (x == std::string::npos || !number(all.substr(0, x), width) || !number(all.substr(x + 1), height))
    throw InputError("", option, "expected WIDTHxHEIGHT, e.g. 800x450, got " + quote_for_error(text));
}

std::vector<masks::MaskFile> load_masks(const contracts::Frame& frame, const MaskSource& source,
                                        const std::vector<OracleBox>& boxes) {
  if (source.kind == MaskSource::Kind::oracle) return oracle_masks(frame, boxes, source.width, source.height);
  std::vector<masks::MaskFile> files;
  files.reserve(frame.cameras.size());
  for (const auto& cam : frame.cameras) {
    masks::MaskFile file = masks::read_mask_file(cam.mask_path);
    const std::string where = "sample_data " + cam.sample_data_token.str();
    if (file.sample_data_token != cam.sample_data_token.str())
      throw InputError(cam.mask_path, where, "the mask file is for sample_data " + quote_for_error(file.sample_data_token));
    if (file.width != cam.width || file.height != cam.height)
      throw InputError(cam.mask_path, where,
                       "masks are " + std::to_string(file.width) + "x" + std::to_string(file.height) + ", image is " +
                           std::to_string(cam.width) + "x" + std::to_string(cam.height));
    files.push_back(source.width > 0 ? resize_masks(file, source.width, source.height) : std::move(file));
  }
  return files;
}

}  // namespace sot::cues
