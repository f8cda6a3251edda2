// PNG instance-id images with a JSON sidecar as a mask source.
#include "src/masks/png_masks.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <zlib.h>
#include <opencv2/imgcodecs.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/core/zip_checksums.hpp"
#include "src/masks/coco_masks.hpp"

namespace sot::masks {
namespace {

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

std::uint32_t big_endian(std::string_view b) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[0])) << 24 | static_cast<std::uint32_t>(static_cast<unsigned char>(b[1])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[2])) << 8 | static_cast<std::uint32_t>(static_cast<unsigned char>(b[3]));
}

/// The image rows a PNG's IDAT data must inflate to: each row a filter byte (0..4) and its
/// packed samples, for every Adam7 pass when interlaced.
struct RowLayout {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> passes;  ///< (rows, bytes per row with the filter byte)
};

RowLayout row_layout(std::uint64_t width, std::uint64_t height, std::uint64_t bits_per_pixel, bool interlaced) {
  RowLayout l;
  const auto add = [&](std::uint64_t w, std::uint64_t h) {
    if (w > 0 && h > 0) l.passes.push_back({h, 1 + (w * bits_per_pixel + 7) / 8});
  };
  if (!interlaced) {
    add(width, height);
    return l;
  }
  // Adam7: (x0, y0, dx, dy) of the seven passes.
  constexpr int kPass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4}, {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  for (const auto& p : kPass) {
    const auto count = [](std::uint64_t n, int first, int step) { return n > static_cast<std::uint64_t>(first) ? (n - static_cast<std::uint64_t>(first) + static_cast<std::uint64_t>(step) - 1) / static_cast<std::uint64_t>(step) : 0; };
    add(count(width, p[0], p[2]), count(height, p[1], p[3]));
  }
  return l;
}

/// Whether the zlib stream `idat` inflates to exactly the layout's rows with valid filter bytes.
std::string idat_problem(const std::string& idat, const RowLayout& layout) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return "damaged (cannot start inflating its image data)";
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(idat.data()));
  z.avail_in = static_cast<uInt>(idat.size());
  std::string problem;
  std::string row;
  int rc = Z_OK;
  for (const auto& [rows, bytes] : layout.passes) {
    row.resize(bytes);
    for (std::uint64_t r = 0; r < rows && problem.empty(); ++r) {
      z.next_out = reinterpret_cast<Bytef*>(row.data());
      z.avail_out = static_cast<uInt>(row.size());
      while (z.avail_out > 0 && rc == Z_OK) rc = inflate(&z, Z_NO_FLUSH);
      if (z.avail_out > 0) problem = rc == Z_STREAM_END || rc == Z_BUF_ERROR ? "truncated (its image data ends before the last row)"
                                                                            : "damaged (its image data does not inflate)";
      else if (static_cast<unsigned char>(row[0]) > 4) problem = "damaged (row filter " + std::to_string(static_cast<unsigned char>(row[0])) + ")";
    }
    if (!problem.empty()) break;
  }
  if (problem.empty()) {
    char extra = 0;
    z.next_out = reinterpret_cast<Bytef*>(&extra);
    z.avail_out = 1;
    if (rc == Z_OK) rc = inflate(&z, Z_FINISH);
    if (z.avail_out == 0) problem = "damaged (its image data holds more than the image's rows)";
    else if (rc != Z_STREAM_END) problem = "damaged (its image data does not inflate)";
  }
  inflateEnd(&z);
  return problem;
}

/// Everything libpng would complain about, found before it sees the file, so a damaged file is one
/// error of ours instead of libpng's lines on stderr: the chunk structure (lengths, CRCs, IHDR
/// first, IEND last), the size against the camera's image and the format of an instance-id
/// image (grey, 1-16 bits; a camera's size first, as that is the likelier mistake), and IDAT data
/// that inflates to exactly the image's rows. "" when sound.
std::string png_problem(std::string_view png, int camera_width, int camera_height) {
  std::size_t at = kPngSignature.size();
  std::string idat;
  bool header = false;
  std::uint64_t width = 0, height = 0, depth = 0, colour = 0;
  bool interlaced = false;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = big_endian(png.substr(at, 4));
    if (length > png.size() - at - 12) return "unreadable PNG: truncated (a chunk runs past the end of the file)";
    const std::string_view typed = png.substr(at + 4, 4 + length);
    if (sot::crc32(typed) != big_endian(png.substr(at + 8 + length, 4)))
      return "unreadable PNG: damaged (chunk " + std::to_string(at) + ": CRC mismatch)";
    const std::string_view type = typed.substr(0, 4), data = typed.substr(4);
    if (!header) {
      if (type != "IHDR" || length != 13) return "unreadable PNG: damaged (the first chunk is not a 13-byte IHDR)";
      header = true;
      width = big_endian(data.substr(0, 4));
      height = big_endian(data.substr(4, 4));
      depth = static_cast<unsigned char>(data[8]);
      colour = static_cast<unsigned char>(data[9]);
      interlaced = data[12] != 0;
      if (width != static_cast<std::uint64_t>(camera_width) || height != static_cast<std::uint64_t>(camera_height))
        return "image is " + std::to_string(width) + "x" + std::to_string(height) + ", the camera image is " + std::to_string(camera_width) +
               "x" + std::to_string(camera_height);
      if (colour != 0) {
        const int channels = colour == 2 || colour == 3 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
        return "expected a single-channel 8- or 16-bit instance-id PNG, got " + std::to_string(channels) + " channel(s) of " +
               std::to_string(colour == 3 ? 8 : depth) + " bits";
      }
      if (depth != 1 && depth != 2 && depth != 4 && depth != 8 && depth != 16)
        return "unreadable PNG: damaged (grey bit depth " + std::to_string(depth) + ")";
      if (data[10] != 0 || data[11] != 0 || static_cast<unsigned char>(data[12]) > 1)
        return "unreadable PNG: damaged (unknown compression, filter or interlace method)";
    }
    if (type == "IDAT") idat.append(data);
    at += 12 + length;
    if (type == "IEND") {
      if (at != png.size()) return "unreadable PNG: data after the IEND chunk";
      if (const std::string problem = idat_problem(idat, row_layout(width, height, depth, interlaced)); !problem.empty())
        return "unreadable PNG: " + problem;
      return "";
    }
  }
  return "unreadable PNG: truncated (no IEND chunk)";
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
MaskFile build_masks(const cv::Mat& image, const std::vector<SidecarInstance>& sidecar, const PngMaskPaths& paths,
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
  MaskFile file;
  file.width = image.cols;
  file.height = image.rows;
  for (const std::size_t i : order) {
    MaskInstance inst;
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
      inst.rle = encode_roi(cv::Mat1b(roi), e.x0, e.y0, image.rows, image.cols);
    }
    inst.box_xyxy = box_of(inst.rle);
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

MaskFile parse_png_masks(std::string_view png, std::string_view sidecar, const PngMaskPaths& paths,
                                const contracts::CameraView& camera) {
  const std::string where = "sample_data " + camera.sample_data_token.str();
  if (png.substr(0, kPngSignature.size()) != kPngSignature) throw InputError(paths.png, where, "not a PNG file (no PNG signature)");
  if (const std::string problem = png_problem(png, camera.width, camera.height); !problem.empty())
    throw InputError(paths.png, where, problem);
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
  MaskFile file = image.depth() == CV_8U ? build_masks<std::uint8_t>(image, instances, paths, where)
                                                : build_masks<std::uint16_t>(image, instances, paths, where);
  file.sample_data_token = camera.sample_data_token.str();
  return file;
}

MaskFile read_png_masks(const std::string& dir, const contracts::CameraView& camera) {
  const PngMaskPaths paths = png_mask_paths(dir, camera);
  const std::string png = read_file(paths.png);  // the PNG's errors first
  return parse_png_masks(png, read_file(paths.sidecar), paths, camera);
}

Hash128 png_masks_fingerprint(const std::string& dir, const contracts::CameraView& camera) {
  const PngMaskPaths paths = png_mask_paths(dir, camera);
  return ContentHash().add_string(read_file(paths.png)).add_string(read_file(paths.sidecar)).digest();
}

void write_png_masks(const std::string& dir, const contracts::CameraView& camera, const MaskFile& file) {
  if (file.instances.size() > 65535) throw std::invalid_argument("more than 65,535 instances do not fit a 16-bit PNG");
  const bool wide = file.instances.size() > 255;
  cv::Mat image(file.height, file.width, wide ? CV_16UC1 : CV_8UC1, cv::Scalar(0));
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = file.instances.size(); i-- > 0;) {  // lowest score first: earlier masks overwrite
    const cv::Mat1b mask = decode(file.instances[i].rle);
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

}  // namespace sot::masks
