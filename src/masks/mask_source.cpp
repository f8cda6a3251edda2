#include "src/masks/mask_source.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/atomic_file.hpp"
#include "src/masks/png_masks.hpp"

namespace sot::masks {

MaskSource MaskSource::parse(const std::string& text, const std::string& option) {
  MaskSource s;
  const auto starts = [&](std::string_view prefix) { return text.compare(0, prefix.size(), prefix) == 0; };
  if (text == "files") {
    s.kind = Kind::files;
  } else if (starts("files@")) {
    s.kind = Kind::files;
    try {
      parse_resolution(text.substr(6), s.set_width, s.set_height, option);
    } catch (const InputError&) {
      throw InputError("", option, "expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got " + quote_for_error(text));
    }
  } else if (text == "oracle") {
    s.kind = Kind::oracle;
  } else if (starts("coco:") || starts("png:")) {
    s.kind = starts("coco:") ? Kind::coco : Kind::png;
    s.path = text.substr(text.find(':') + 1);
    if (s.path.empty()) throw InputError("", option, "expected a file or folder after " + quote_for_error(text));
    if (s.kind == Kind::coco) {
      s.coco = read_coco_masks(s.path);
    } else {
      std::error_code ec;
      if (!std::filesystem::is_directory(s.path, ec)) throw InputError(s.path, option, "png: needs a folder of PNG instance images (not found or not a folder)");
    }
  } else {
    throw InputError("", option, "expected files, files@WxH, oracle, coco:FILE or png:DIR, got " + quote_for_error(text));
  }
  return s;
}

std::string MaskSource::name() const {
  switch (kind) {
    case Kind::files: return has_set() ? "files@" + set_name() : "files";
    case Kind::oracle: return "oracle";
    case Kind::coco: return "coco:" + path;
    case Kind::png: return "png:" + path;
  }
  return "";
}

std::string MaskSource::set_name() const {
  return has_set() ? std::to_string(set_width) + "x" + std::to_string(set_height) : "";
}

void MaskSource::set_resolution(const std::string& text, const std::string& option) {
  int w = 0, h = 0;
  parse_resolution(text, w, h, option);
  if (has_set() && (w > set_width || h > set_height))
    throw InputError("", option,
                     "resolution " + text + " is larger than the mask set " + name() + " (masks are resized down from the set's size, never up)");
  width = w;
  height = h;
}

std::string MaskSource::resolution_name() const {
  if (width > 0) return std::to_string(width) + "x" + std::to_string(height);
  return has_set() ? set_name() : "native";
}

namespace {

// The mask sets beside `masks/` in `root` ("" = the working folder), as files@WxH, sorted.
std::string sets_present(const std::string& root) {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(root.empty() ? "." : root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code dir_ec;
    if (name.rfind("masks@", 0) == 0 && it->is_directory(dir_ec)) names.push_back("files@" + name.substr(6));
  }
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "no mask set besides masks/" : "the mask sets " + out + " besides masks/";
}

}  // namespace

std::string mask_file_path(const contracts::CameraView& camera, const MaskSource& source) {
  if (!source.has_set()) return camera.mask_path;
  // <root>/masks/<CHANNEL>/<stem>.json -> <root>/masks@WxH/<CHANNEL>/<stem>.json
  const std::string& p = camera.mask_path;
  const std::size_t file_slash = p.rfind('/');
  const std::size_t channel_slash = file_slash == std::string::npos || file_slash == 0 ? std::string::npos : p.rfind('/', file_slash - 1);
  std::size_t folder_begin = 0;
  if (channel_slash != std::string::npos && channel_slash > 0)
    if (const std::size_t s = p.rfind('/', channel_slash - 1); s != std::string::npos) folder_begin = s + 1;
  if (channel_slash == std::string::npos || p.compare(folder_begin, channel_slash - folder_begin, "masks") != 0)
    throw InputError(p, "sample_data " + camera.sample_data_token.str(),
                     "the mask set " + source.name() + " lies beside masks/, but this mask path does not have the layout <root>/masks/<CHANNEL>/<stem>.json");
  const std::string root = p.substr(0, folder_begin);
  const std::string folder = root + mask_set_folder(source.set_width, source.set_height);
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError(folder, source.name(),
                     "no such mask set folder (the dataset has " + sets_present(root) +
                         "); `sotbench generate` writes a set per size of its preset's output.segmentor_sizes");
  return folder + p.substr(channel_slash);
}

// No std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized under the sanitizer build.
void parse_resolution(const std::string& text, int& width, int& height, const std::string& option) {
  const auto number = [](std::string_view part, int& out) {
    // Digits only: from_chars would take a sign ("-800x450" is no size).
    if (part.empty() || part.size() > 4 || part[0] == '0' ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && end == part.data() + part.size();
  };
  const std::size_t x = text.find('x');
  const std::string_view all(text);
  if (x == std::string::npos || !number(all.substr(0, x), width) || !number(all.substr(x + 1), height))
    throw InputError("", option, "expected WIDTHxHEIGHT, e.g. 800x450, got " + quote_for_error(text));
}

std::vector<MaskFile> load_masks(const contracts::Frame& frame, const MaskSource& source,
                                        const std::vector<OracleBox>& boxes) {
  // Masks are scaled down to a resolution, never up (an upscaled mask adds no pixel of evidence).
  for (const auto& cam : frame.cameras)
    if (source.width > cam.width || source.height > cam.height)
      throw InputError(cam.image_path, "sample_data " + cam.sample_data_token.str(),
                       "resolution " + std::to_string(source.width) + "x" + std::to_string(source.height) +
                           " is larger than the camera image, " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                           " (masks are scaled down, never up)");
  for (const auto& cam : frame.cameras)
    if (source.set_width > cam.width || source.set_height > cam.height)
      throw InputError(cam.image_path, "sample_data " + cam.sample_data_token.str(),
                       "the mask set " + source.name() + " is larger than the camera image, " + std::to_string(cam.width) + "x" +
                           std::to_string(cam.height) + " (a set is the segmentor run on a smaller image)");
  if (source.has_set() && (source.width > source.set_width || source.height > source.set_height))
    throw InputError("", source.name(),
                     "resolution " + std::to_string(source.width) + "x" + std::to_string(source.height) + " is larger than the mask set " +
                         source.name() + " (masks are resized down from the set's size, never up)");
  if (source.kind == MaskSource::Kind::oracle) return oracle_masks(frame, boxes, source.width, source.height);
  std::vector<MaskFile> files;
  files.reserve(frame.cameras.size());
  for (const auto& cam : frame.cameras) {
    if (source.kind != MaskSource::Kind::files) {
      if (source.kind == MaskSource::Kind::coco && !source.coco) throw std::invalid_argument("MaskSource coco without its parsed file");
      MaskFile file = source.kind == MaskSource::Kind::coco ? source.coco->masks_of(cam) : read_png_masks(source.path, cam);
      files.push_back(source.width > 0 ? resize_masks(file, source.width, source.height) : std::move(file));
      continue;
    }
    const std::string path = mask_file_path(cam, source);
    MaskFile file = read_mask_file(path);
    const std::string where = "sample_data " + cam.sample_data_token.str();
    if (file.sample_data_token != cam.sample_data_token.str())
      throw InputError(path, where, "the mask file is for sample_data " + quote_for_error(file.sample_data_token));
    if (source.has_set() && (file.width != source.set_width || file.height != source.set_height))
      throw InputError(path, where,
                       "masks are " + std::to_string(file.width) + "x" + std::to_string(file.height) + ", not the size of the mask set " +
                           source.name());
    if (!source.has_set() && (file.width != cam.width || file.height != cam.height))
      throw InputError(path, where,
                       "masks are " + std::to_string(file.width) + "x" + std::to_string(file.height) + ", image is " +
                           std::to_string(cam.width) + "x" + std::to_string(cam.height));
    files.push_back(source.width > 0 ? resize_masks(file, source.width, source.height) : std::move(file));
  }
  return files;
}

Hash128 mask_fingerprint(const contracts::Frame& frame, const MaskSource& source, const std::vector<OracleBox>& boxes) {
  ContentHash h;
  h.add_u64(static_cast<std::uint64_t>(source.kind)).add_u64(static_cast<std::uint64_t>(source.width)).add_u64(static_cast<std::uint64_t>(source.height));
  h.add_u64(static_cast<std::uint64_t>(source.set_width)).add_u64(static_cast<std::uint64_t>(source.set_height));
  switch (source.kind) {
    case MaskSource::Kind::files:
      for (const auto& cam : frame.cameras) h.add_string(cam.sample_data_token.str()).add_string(read_file(mask_file_path(cam, source)));
      break;
    case MaskSource::Kind::coco:
      if (!source.coco) throw std::invalid_argument("MaskSource coco without its parsed file");
      h.add_hash(source.coco->content);
      for (const auto& cam : frame.cameras) h.add_string(cam.sample_data_token.str()).add_string(base_name(cam.image_path));
      break;
    case MaskSource::Kind::png:
      for (const auto& cam : frame.cameras) h.add_string(cam.sample_data_token.str()).add_hash(png_masks_fingerprint(source.path, cam));
      break;
    case MaskSource::Kind::oracle:
      h.add_u64(boxes.size());
      for (const OracleBox& b : boxes)
        h.add_matrix(b.box.center).add_matrix(b.box.wlh).add_matrix(b.box.orientation.coeffs()).add_string(b.label);
      break;
  }
  return h.digest();
}

}  // namespace sot::masks
