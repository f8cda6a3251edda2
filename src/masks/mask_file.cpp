// The mask file of one camera image: JSON with the image size and the instances, each with its
// COCO compressed RLE. Reading validates everything and names the file and instance on error.
#include "src/masks/mask_file.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/core/token.hpp"

namespace sot::masks {

namespace {

constexpr const char* kFormat = "sotbench-masks-1";

using params::Range;
using params::Value;

// Image and mask sizes: 0..1,000,000 pixels a side.
constexpr Range kDimension = Range::between(0, 1'000'000);

MaskInstance parse_instance(const Value& v, const MaskFile& mf) {
  v.allow_only({"label", "score", "box_xyxy", "rle", "annotation"});
  MaskInstance inst;
  inst.label = v.get<std::string>("label", [] {
    params::Check c = params::Check::non_empty();
    c.max_size = 256;
    return c;
  }());
  inst.score = v.get<float>("score", Range::between(0, 1));
  inst.box_xyxy = v.get<std::array<float, 4>>("box_xyxy");
  if (v.has("annotation")) {  // optional (a real segmentor does not know it): a sample_annotation token
    inst.annotation = v.get<std::string>("annotation");
    const auto token = Token::parse(inst.annotation);
    if (!token || token->is_null())
      v.fail_at("annotation", "not a sample_annotation token (32 hex digits): " + quote_for_error(inst.annotation));
  }
  const Value rle = v.at("rle");
  rle.allow_only({"size", "counts"});
  const auto size = rle.get<std::array<int, 2>>("size", kDimension);
  const int h = size[0], w = size[1];
  if (h != mf.height || w != mf.width)
    rle.fail_at("size", "rle size " + std::to_string(h) + "x" + std::to_string(w) + " (height x width) differs from the image size " +
                            std::to_string(mf.height) + "x" + std::to_string(mf.width));
  const std::string counts = rle.get<std::string>("counts");
  try {
    inst.rle = from_coco_string(counts, h, w);
  } catch (const std::invalid_argument& e) {
    rle.fail_at("counts", std::string("rle counts do not decode: ") + e.what());
  }
  std::int64_t sum = 0;
  for (std::uint32_t c : inst.rle.counts) sum += c;
  if (sum != static_cast<std::int64_t>(h) * w)
    rle.fail_at("counts", "rle counts do not decode: runs add up to " + std::to_string(sum) + " pixels, not " + std::to_string(h) + "x" +
                              std::to_string(w) + " = " + std::to_string(static_cast<std::int64_t>(h) * w));
  return inst;
}

}  // namespace

std::string mask_path_for(const std::string& image_filename) {
  std::string rest = image_filename;
  for (const char* prefix : {"samples/", "sweeps/"}) {
    const std::string p(prefix);
    if (rest.compare(0, p.size(), p) == 0) {
      rest = rest.substr(p.size());
      break;
    }
  }
  const std::size_t slash = rest.find_last_of('/');
  const std::size_t dot = rest.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) rest.resize(dot);
  return "masks/" + rest + ".json";
}

std::string mask_set_folder(int width, int height) { return "masks@" + std::to_string(width) + "x" + std::to_string(height); }

std::string mask_path_for(const std::string& image_filename, int set_width, int set_height) {
  // "masks/<CHANNEL>/<stem>.json" with its first folder replaced.
  return mask_set_folder(set_width, set_height) + mask_path_for(image_filename).substr(std::string("masks").size());
}

void write_mask_file(const std::string& path, const MaskFile& masks) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["sample_data_token"] = masks.sample_data_token;
  j["width"] = masks.width;
  j["height"] = masks.height;
  auto& list = j["instances"] = nlohmann::json::array();
  for (std::size_t i = 0; i < masks.instances.size(); ++i) {
    const MaskInstance& inst = masks.instances[i];
    if (inst.rle.height != masks.height || inst.rle.width != masks.width)
      throw std::invalid_argument("write_mask_file: instance " + std::to_string(i) + " has a mask of another size than the image");
    // Scores and boxes are rounded to 1e-4 / 1e-2 px so files are small and stable.
    list.push_back({{"label", inst.label},
                    {"score", std::round(static_cast<double>(inst.score) * 1e4) / 1e4},
                    {"box_xyxy",
                     {std::round(inst.box_xyxy[0] * 100.0) / 100.0, std::round(inst.box_xyxy[1] * 100.0) / 100.0,
                      std::round(inst.box_xyxy[2] * 100.0) / 100.0, std::round(inst.box_xyxy[3] * 100.0) / 100.0}},
                    {"rle", {{"size", {inst.rle.height, inst.rle.width}}, {"counts", to_coco_string(inst.rle)}}}});
    if (!inst.annotation.empty()) list.back()["annotation"] = inst.annotation;
  }
  write_file_atomically(path, j.dump() + "\n");
}

MaskFile read_mask_file(const std::string& path) {
  const nlohmann::json j = params::load(path);
  const Value root(j, path);
  root.allow_only({"format", "sample_data_token", "width", "height", "instances"});
  const std::string format = root.get<std::string>("format");
  if (format != kFormat) root.fail_at("format", "unknown format \"" + format + "\" (expected \"" + kFormat + "\")");
  MaskFile mf;
  mf.sample_data_token = root.get<std::string>("sample_data_token");
  mf.width = root.get<int>("width", kDimension);
  mf.height = root.get<int>("height", kDimension);
  const Value list = root.at("instances");
  mf.instances.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) mf.instances.push_back(parse_instance(list.at(i), mf));
  // The cue generator lets the highest-scoring mask win a pixel: keep decreasing score order.
  std::stable_sort(mf.instances.begin(), mf.instances.end(),
                   [](const MaskInstance& a, const MaskInstance& b) { return a.score > b.score; });
  return mf;
}

MaskFile resize_masks(const MaskFile& file, int width, int height) {
  if (file.width == width && file.height == height) return file;
  MaskFile out = file;
  out.width = width;
  out.height = height;
  const float sx = static_cast<float>(width) / static_cast<float>(file.width);
  const float sy = static_cast<float>(height) / static_cast<float>(file.height);
  for (auto& inst : out.instances) {
    cv::Mat1b small;
    cv::resize(decode(inst.rle), small, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
    inst.rle = encode(small);
    inst.box_xyxy = {inst.box_xyxy[0] * sx, inst.box_xyxy[1] * sy, inst.box_xyxy[2] * sx, inst.box_xyxy[3] * sy};
  }
  return out;
}

}  // namespace sot::masks
