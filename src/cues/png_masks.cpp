// PNG instance-id images with a JSON sidecar as a mask source.
#include "src/cues/png_masks.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/cues/coco_masks.hpp"

namespace sot::cues {
namespace {

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) c = table[(c ^ static_cast<unsigned char>(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint32_t big_endian(std::string_view b) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[0])) << 24 | static_cast<std::uint32_t>(static_cast<unsigned char>(b[1])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[2])) << 8 | static_cast<std::uint32_t>(static_cast<unsigned char>(b[3]));
}

/// The PNG's chunk structure (lengths, CRCs, IEND last) before libpng sees it, so a truncated or
/// damaged file is one error of ours rather than libpng's messages on stderr. "" when intact.
std::string png_structure_problem(std::string_view png) {
  std::size_t at = kPngSignature.size();
  while (at + 12 <= png.size()) {
    const std::uint32_t length = big_endian(png.substr(at, 4));
    if (length > png.size() - at - 12) return "truncated (a chunk runs past the end of the file)";
    const std::string_view typed = png.substr(at + 4, 4 + length);
    if (crc32(typed) != big_endian(png.substr(at + 8 + length, 4))) return "damaged (chunk " + std::to_string(at) + ": CRC mismatch)";
    at += 12 + length;
    if (typed.substr(0, 4) == "IEND") return at == png.size() ? "" : "data after the IEND chunk";
  }
  return "truncated (no IEND chunk)";
}

struct SidecarInstance {
  int id = 0;
  std::string label;
  float score = 0;
};

std::vector<SidecarInstance> parse_sidecar(std::string_view text, const std::string& path) {
  const nlohmann::json j = params::parse(text, path);
  const params::Value root(j, path);
  root.expect_object();
  root.allow_only({"instances"});
  const params::Value list = root.at("instances");
  list.expect_array();
  std::vector<SidecarInstance> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const params::Value v = list.at(i);
    v.allow_only({"id", "label", "score"});
    SidecarInstance s;
    s.id = v.get<int>("id", params::Range::between(1, 65535));
    params::Check label = params::Check::non_empty();
    label.max_size = 256;
    s.label = v.get<std::string>("label", label);
    s.score = v.get<float>("score", params::Range::between(0, 1));
    for (const SidecarInstance& other : out)
      if (other.id == s.id) v.fail_at("id", "instance id " + std::to_string(s.id) + " is given twice");
    out.push_back(std::move(s));
  }
  return out;
}

template <class Pixel>
masks::MaskFile build_masks(const cv::Mat& image, const std::vector<SidecarInstance>& sidecar, const PngMaskPaths& paths,
                            const std::string& where) {
  std::vector<int> slot(65536, -1);
  for (std::size_t i = 0; i < sidecar.size(); ++i) slot[static_cast<std::size_t>(sidecar[i].id)] = static_cast<int>(i);
  struct Extent {
    int x0 = INT32_MAX, y0 = INT32_MAX, x1 = -1, y1 = -1;
  };
  std::vector<Extent> extent(sidecar.size());
  for (int y = 0; y < image.rows; ++y) {
    const Pixel* row = image.ptr<Pixel>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (row[x] == 0) continue;
      const int s = slot[row[x]];
      if (s < 0)
        throw InputError(paths.png, where,
                         "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") has instance id " + std::to_string(row[x]) +
                             ", which the sidecar " + paths.sidecar + " does not list");
      Extent& e = extent[static_cast<std::size_t>(s)];
      e.x0 = std::min(e.x0, x);
      e.y0 = std::min(e.y0, y);
      e.x1 = std::max(e.x1, x);
      e.y1 = std::max(e.y1, y);
    }
  }
  std::vector<std::size_t> order(sidecar.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sidecar[a].score > sidecar[b].score; });
  masks::MaskFile file;
  file.width = image.cols;
  file.height = image.rows;
  for (const std::size_t i : order) {
    masks::MaskInstance inst;
    inst.label = sidecar[i].label;
    inst.score = sidecar[i].score;
    const Extent& e = extent[i];
    if (e.x1 < 0) {
      inst.rle.height = image.rows;  // listed in the sidecar, no pixel: an empty mask
      inst.rle.width = image.cols;
      inst.rle.counts = {static_cast<std::uint32_t>(image.rows) * static_cast<std::uint32_t>(image.cols)};
    } else {
      const cv::Rect box(e.x0, e.y0, e.x1 - e.x0 + 1, e.y1 - e.y0 + 1);
      cv::Mat roi;
      cv::compare(image(box), cv::Scalar(sidecar[i].id), roi, cv::CMP_EQ);
      inst.rle = masks::encode_roi(cv::Mat1b(roi), e.x0, e.y0, image.rows, image.cols);
    }
    inst.box_xyxy = masks::box_of(inst.rle);
    file.instances.push_back(std::move(inst));
  }
  return file;
}

}  // namespace

PngMaskPaths png_mask_paths(const std::string& dir, const contracts::CameraView& camera) {
  std::string stem = base_name(camera.image_path);
  if (const std::size_t dot = stem.find_last_of('.'); dot != std::string::npos) stem.resize(dot);
  const std::filesystem::path base = std::filesystem::path(dir) / camera.channel / stem;
  return {base.string() + ".png", base.string() + ".json"};
}

masks::MaskFile parse_png_masks(std::string_view png, std::string_view sidecar, const PngMaskPaths& paths,
                                const contracts::CameraView& camera) {
  const std::string where = "sample_data " + camera.sample_data_token.str();
  if (png.substr(0, kPngSignature.size()) != kPngSignature) throw InputError(paths.png, where, "not a PNG file (no PNG signature)");
  if (const std::string problem = png_structure_problem(png); !problem.empty())
    throw InputError(paths.png, where, "unreadable PNG: " + problem);
  const std::vector<std::uint8_t> buffer(png.begin(), png.end());
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw InputError(paths.png, where, "unreadable PNG (the decoder rejected it)");
  if (image.channels() != 1 || (image.depth() != CV_8U && image.depth() != CV_16U))
    throw InputError(paths.png, where,
                     "expected a single-channel 8- or 16-bit instance-id PNG, got " + std::to_string(image.channels()) + " channel(s) of " +
                         std::to_string(image.elemSize1() * 8) + " bits");
  if (image.cols != camera.width || image.rows != camera.height)
    throw InputError(paths.png, where,
                     "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", the camera image is " +
                         std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const std::vector<SidecarInstance> instances = parse_sidecar(sidecar, paths.sidecar);
  masks::MaskFile file = image.depth() == CV_8U ? build_masks<std::uint8_t>(image, instances, paths, where)
                                                : build_masks<std::uint16_t>(image, instances, paths, where);
  file.sample_data_token = camera.sample_data_token.str();
  return file;
}

masks::MaskFile read_png_masks(const std::string& dir, const contracts::CameraView& camera) {
  const PngMaskPaths paths = png_mask_paths(dir, camera);
  const std::string png = read_file(paths.png);  // the PNG's errors first
  return parse_png_masks(png, read_file(paths.sidecar), paths, camera);
}

Hash128 png_masks_fingerprint(const std::string& dir, const contracts::CameraView& camera) {
  const PngMaskPaths paths = png_mask_paths(dir, camera);
  return ContentHash().add_string(read_file(paths.png)).add_string(read_file(paths.sidecar)).digest();
}

void write_png_masks(const std::string& dir, const contracts::CameraView& camera, const masks::MaskFile& file) {
  if (file.instances.size() > 65535) throw std::invalid_argument("more than 65,535 instances do not fit a 16-bit PNG");
  const bool wide = file.instances.size() > 255;
  cv::Mat image(file.height, file.width, wide ? CV_16UC1 : CV_8UC1, cv::Scalar(0));
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = file.instances.size(); i-- > 0;) {  // lowest score first: earlier masks overwrite
    const cv::Mat1b mask = masks::decode(file.instances[i].rle);
    image.setTo(cv::Scalar(static_cast<double>(i + 1)), mask);
  }
  for (std::size_t i = 0; i < file.instances.size(); ++i)
    list.push_back({{"id", i + 1}, {"label", file.instances[i].label}, {"score", file.instances[i].score}});
  std::vector<std::uint8_t> png;
  cv::imencode(".png", image, png);
  const PngMaskPaths paths = png_mask_paths(dir, camera);
  write_file_atomically(paths.png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  write_file_atomically(paths.sidecar, nlohmann::json{{"instances", list}}.dump() + "\n");
}

}  // namespace sot::cues
