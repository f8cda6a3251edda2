// The COCO-style results file as a mask source: parsed and checked once, masks kept as validated
// compressed RLE strings (a few bytes per mask) and decoded per camera image on demand.
#include "src/masks/coco_masks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"

namespace sot::masks {
namespace {

using params::Range;
using params::Value;

// Image sides 1..10,000 px: polygons are rasterised on an image of that size.
constexpr Range kSide = Range::between(1, 10'000);

std::string image_text(std::int64_t id, const CocoImage& im) {
  return "image " + std::to_string(id) + " (" + quote_for_error(im.file_name) + ")";
}

/// Runs that must cover exactly height x width pixels.
void check_sum(const Value& v, const Rle& rle, const std::string& image) {
  std::uint64_t sum = 0;
  for (const std::uint32_t c : rle.counts) sum += c;
  const auto pixels = static_cast<std::uint64_t>(rle.height) * static_cast<std::uint64_t>(rle.width);
  if (sum != pixels)
    v.fail("rle counts of " + image + " add up to " + std::to_string(sum) + " pixels, not " + std::to_string(rle.height) + "x" +
           std::to_string(rle.width) + " = " + std::to_string(pixels));
}

Rle rle_segmentation(const Value& seg, const CocoImage& im, const std::string& image) {
  seg.allow_only({"size", "counts"});
  const auto size = seg.get<std::array<int, 2>>("size", Range::between(0, 1'000'000));
  if (size[0] != im.height || size[1] != im.width)
    seg.fail_at("size", "segmentation size " + std::to_string(size[0]) + "x" + std::to_string(size[1]) + " (height x width) differs from " +
                            image + "'s size " + std::to_string(im.height) + "x" + std::to_string(im.width));
  const Value counts = seg.at("counts");
  Rle rle;
  rle.height = im.height;
  rle.width = im.width;
  if (counts.json().is_string()) {
    try {
      rle = from_coco_string(counts.as<std::string>(), im.height, im.width);
    } catch (const std::invalid_argument& e) {
      counts.fail("rle counts of " + image + " do not decode: " + e.what());
    }
  } else if (counts.json().is_array()) {
    if (counts.size() > static_cast<std::size_t>(im.height) * static_cast<std::size_t>(im.width) + 1)
      counts.fail("more runs than pixels in " + image);
    rle.counts = counts.as<std::vector<std::uint32_t>>();
  } else {
    counts.fail("expected a compressed RLE string or a list of run lengths, got " + std::string(counts.json().type_name()));
  }
  check_sum(counts, rle, image);
  return rle;
}

// COCO polygons are in pixel-edge coordinates (pixel x covers [x, x + 1)); OpenCV's fillPoly puts
// integer coordinates at pixel centres: shift by half a pixel, with 8 fractional bits.
Rle polygon_segmentation(const Value& seg, const CocoImage& im, const std::string& image) {
  constexpr int kShift = 8;
  std::vector<std::vector<cv::Point>> polygons;
  for (std::size_t p = 0; p < seg.size(); ++p) {
    const Value poly = seg.at(p);
    const auto xy = poly.as<std::vector<double>>(Range::between(-1e5, 1e5));
    if (xy.size() < 6 || xy.size() % 2 != 0)
      poly.fail("a polygon of " + image + " needs an even number of at least 6 coordinates, got " + std::to_string(xy.size()));
    std::vector<cv::Point>& pts = polygons.emplace_back();
    for (std::size_t i = 0; i < xy.size(); i += 2)
      pts.emplace_back(static_cast<int>(std::lround((xy[i] - 0.5) * (1 << kShift))), static_cast<int>(std::lround((xy[i + 1] - 0.5) * (1 << kShift))));
  }
  if (polygons.empty()) seg.fail("empty polygon list for " + image);
  cv::Mat1b raster(im.height, im.width, std::uint8_t{0});
  cv::fillPoly(raster, polygons, cv::Scalar(1), cv::LINE_8, kShift);
  return encode(raster);
}

}  // namespace

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

CocoMasks parse_coco_masks(std::string_view text, const std::string& path) {
  const nlohmann::json j = params::parse(text, path);
  const Value root(j, path);
  if (j.is_array())
    root.fail("a bare results list: give the full COCO dict, the results as \"annotations\" with the dataset's \"images\" and \"categories\"");
  root.expect_object();
  root.allow_only({"images", "annotations", "categories", "info", "licenses"});
  CocoMasks out;
  out.path = path;
  out.content = ContentHash().add_bytes(text).digest();

  std::unordered_map<std::int64_t, std::size_t> image_of_id;
  std::vector<std::int64_t> image_ids;
  const Value images = root.at("images");
  images.expect_array();
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Value v = images.at(i);
    v.allow_only({"id", "file_name", "width", "height", "license", "coco_url", "flickr_url", "date_captured"});
    CocoImage im;
    const auto id = v.get<std::int64_t>("id");
    im.file_name = v.get<std::string>("file_name", params::Check::non_empty());
    const std::string base = base_name(im.file_name);
    if (base.empty()) v.fail_at("file_name", quote_for_error(im.file_name) + " ends in '/': it names a folder, not an image file");
    im.width = v.get<int>("width", kSide);
    im.height = v.get<int>("height", kSide);
    if (!image_of_id.emplace(id, i).second) v.fail_at("id", "image id " + std::to_string(id) + " is given twice");
    for (const std::string& name : {im.file_name, base}) {
      const auto [it, added] = out.by_name.emplace(name, i);
      if (!added && it->second != i)
        v.fail_at("file_name", quote_for_error(name) + " also names image " + std::to_string(image_ids[it->second]) + ": image names must be unique");
    }
    out.images.push_back(std::move(im));
    image_ids.push_back(id);
  }

  std::unordered_map<std::int64_t, std::string> label_of;
  const Value categories = root.at("categories");
  categories.expect_array();
  for (std::size_t i = 0; i < categories.size(); ++i) {
    const Value v = categories.at(i);
    v.allow_only({"id", "name", "supercategory"});
    const auto id = v.get<std::int64_t>("id");
    params::Check name = params::Check::non_empty();
    name.max_size = 256;
    if (!label_of.emplace(id, v.get<std::string>("name", name)).second) v.fail_at("id", "category id " + std::to_string(id) + " is given twice");
  }

  const Value annotations = root.at("annotations");
  annotations.expect_array();
  for (std::size_t i = 0; i < annotations.size(); ++i) {
    const Value v = annotations.at(i);
    v.allow_only({"id", "image_id", "category_id", "score", "segmentation", "bbox", "area", "iscrowd"});
    const auto image_id = v.get<std::int64_t>("image_id");
    const auto image = image_of_id.find(image_id);
    if (image == image_of_id.end()) v.fail_at("image_id", "unknown image id " + std::to_string(image_id) + " (not in \"images\")");
    CocoImage& im = out.images[image->second];
    const std::string where = image_text(image_id, im);
    const auto category_id = v.get<std::int64_t>("category_id");
    const auto label = label_of.find(category_id);
    if (label == label_of.end())
      v.fail_at("category_id", "unknown category id " + std::to_string(category_id) + " of " + where + " (not in \"categories\")");
    CocoMask mask;
    mask.label = label->second;
    mask.score = v.get<float>("score", Range::between(0, 1));
    const Value seg = v.at("segmentation");
    Rle rle;
    if (seg.json().is_object()) rle = rle_segmentation(seg, im, where);
    else if (seg.json().is_array()) rle = polygon_segmentation(seg, im, where);
    else seg.fail("expected an RLE object or a list of polygons for " + where + ", got " + std::string(seg.json().type_name()));
    mask.counts = to_coco_string(rle);
    im.masks.push_back(std::move(mask));
  }
  for (CocoImage& im : out.images)
    std::stable_sort(im.masks.begin(), im.masks.end(), [](const CocoMask& a, const CocoMask& b) { return a.score > b.score; });
  return out;
}

std::shared_ptr<const CocoMasks> read_coco_masks(const std::string& path) {
  return std::make_shared<const CocoMasks>(parse_coco_masks(read_file(path), path));
}

MaskFile CocoMasks::masks_of(const contracts::CameraView& camera) const {
  const std::string token = camera.sample_data_token.str();
  // No image is named "" (parse rejects a file_name ending in '/'), so a view without a token
  // (null: "") is matched by its image's base name only.
  auto it = by_name.find(token);
  if (it == by_name.end()) it = by_name.find(base_name(camera.image_path));
  if (it == by_name.end())
    throw InputError(path, token.empty() ? "camera image " + quote_for_error(camera.image_path) : "sample_data " + token,
                     "no image entry for it (file_name " + quote_for_error(base_name(camera.image_path)) + " or the token)");
  const CocoImage& im = images[it->second];
  if (im.width != camera.width || im.height != camera.height)
    throw InputError(path, "image " + quote_for_error(im.file_name),
                     "image size " + std::to_string(im.width) + "x" + std::to_string(im.height) + " differs from the camera image's " +
                         std::to_string(camera.width) + "x" + std::to_string(camera.height));
  MaskFile file;
  file.sample_data_token = token;
  file.width = im.width;
  file.height = im.height;
  file.instances.reserve(im.masks.size());
  for (const CocoMask& m : im.masks) {
    MaskInstance inst;
    inst.label = m.label;
    inst.score = m.score;
    inst.rle = from_coco_string(m.counts, im.height, im.width);
    inst.box_xyxy = box_of(inst.rle);
    file.instances.push_back(std::move(inst));
  }
  return file;
}

}  // namespace sot::masks
