// The mask file of one camera image: JSON with the image size and the instances, each with its
// COCO compressed RLE. Reading validates everything and names the file and instance on error.
#include "src/masks/mask_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot::masks {

namespace {

constexpr const char* kFormat = "sotbench-masks-1";

const nlohmann::json& field(const nlohmann::json& obj, const char* key, const std::string& file, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, where, std::string("missing field \"") + key + "\"");
  return *it;
}

double number(const nlohmann::json& obj, const char* key, const std::string& file, const std::string& where) {
  const auto& v = field(obj, key, file, where);
  if (!v.is_number()) throw InputError(file, where, std::string("field \"") + key + "\" is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(file, where, std::string("field \"") + key + "\" is not finite");
  return d;
}

int dimension(const nlohmann::json& v, const char* what, const std::string& file, const std::string& where) {
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1'000'000)
    throw InputError(file, where, std::string(what) + " is not a non-negative integer");
  return v.get<int>();
}

std::string text(const nlohmann::json& obj, const char* key, const std::string& file, const std::string& where) {
  const auto& v = field(obj, key, file, where);
  if (!v.is_string()) throw InputError(file, where, std::string("field \"") + key + "\" is not a string");
  return v.get<std::string>();
}

MaskInstance parse_instance(const nlohmann::json& j, const MaskFile& mf, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw InputError(file, where, "instance is not a JSON object");
  MaskInstance inst;
  inst.label = text(j, "label", file, where);
  if (inst.label.empty()) throw InputError(file, where, "empty label");
  const double score = number(j, "score", file, where);
  if (score < 0.0 || score > 1.0) throw InputError(file, where, "score " + std::to_string(score) + " is outside 0..1");
  inst.score = static_cast<float>(score);
  const auto& box = field(j, "box_xyxy", file, where);
  if (!box.is_array() || box.size() != 4) throw InputError(file, where, "field \"box_xyxy\" is not an array of 4 numbers");
  for (std::size_t k = 0; k < 4; ++k) {
    if (!box[k].is_number() || !std::isfinite(box[k].get<double>()))
      throw InputError(file, where, "field \"box_xyxy\" is not an array of 4 numbers");
    inst.box_xyxy[k] = box[k].get<float>();
  }
  const auto& rle = field(j, "rle", file, where);
  if (!rle.is_object()) throw InputError(file, where, "field \"rle\" is not a JSON object");
  const auto& size = field(rle, "size", file, where + ".rle");
  if (!size.is_array() || size.size() != 2) throw InputError(file, where, "rle size is not [height, width]");
  const int h = dimension(size[0], "rle height", file, where);
  const int w = dimension(size[1], "rle width", file, where);
  if (h != mf.height || w != mf.width)
    throw InputError(file, where,
                     "rle size " + std::to_string(h) + "x" + std::to_string(w) + " (height x width) differs from the image size " +
                         std::to_string(mf.height) + "x" + std::to_string(mf.width));
  const std::string counts = text(rle, "counts", file, where + ".rle");
  try {
    inst.rle = from_coco_string(counts, h, w);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, where, std::string("rle counts do not decode: ") + e.what());
  }
  std::int64_t sum = 0;
  for (std::uint32_t c : inst.rle.counts) sum += c;
  if (sum != static_cast<std::int64_t>(h) * w)
    throw InputError(file, where,
                     "rle counts do not decode: runs add up to " + std::to_string(sum) + " pixels, not " + std::to_string(h) + "x" +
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
  }
  write_file_atomically(path, j.dump() + "\n");
}

MaskFile read_mask_file(const std::string& path) {
  const std::string bytes = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, "", "top level is not a JSON object");
  const std::string format = text(j, "format", path, "");
  if (format != kFormat) throw InputError(path, "format", "unknown format \"" + format + "\" (expected \"" + kFormat + "\")");
  MaskFile mf;
  mf.sample_data_token = text(j, "sample_data_token", path, "");
  mf.width = dimension(field(j, "width", path, ""), "width", path, "");
  mf.height = dimension(field(j, "height", path, ""), "height", path, "");
  const auto& list = field(j, "instances", path, "");
  if (!list.is_array()) throw InputError(path, "", "field \"instances\" is not an array");
  mf.instances.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i)
    mf.instances.push_back(parse_instance(list[i], mf, path, "instances[" + std::to_string(i) + "]"));
  // The cue generator lets the highest-scoring mask win a pixel: keep decreasing score order.
  std::stable_sort(mf.instances.begin(), mf.instances.end(),
                   [](const MaskInstance& a, const MaskInstance& b) { return a.score > b.score; });
  return mf;
}

}  // namespace sot::masks
