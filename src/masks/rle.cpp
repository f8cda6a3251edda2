// COCO run-length encoding (the pycocotools definition): pixels in column-major order, runs
// alternate starting with a run of zeros (possibly empty); the compressed string codes each count
// (delta-coded against the count two places back from the fourth on) in 5-bit groups, low group
// first, bit 0x20 = another group follows, bit 0x10 of the last group = sign, plus 48.
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "src/masks/mask_file.hpp"

namespace sot::masks {

namespace {

/// Appends pixel runs in column-major order; positions must be visited in increasing order, and a
/// position not visited is a zero.
class RunBuilder {
 public:
  explicit RunBuilder(std::vector<std::uint32_t>& counts) : counts_(counts) {}
  /// Pixel at column-major index `index` becomes `value` (only changes need to be reported).
  void set(std::int64_t index, bool value) {
    if (value == state_) return;
    counts_.push_back(static_cast<std::uint32_t>(index - start_));
    start_ = index;
    state_ = value;
  }
  bool state() const { return state_; }
  void finish(std::int64_t total) { counts_.push_back(static_cast<std::uint32_t>(total - start_)); }

 private:
  std::vector<std::uint32_t>& counts_;
  std::int64_t start_ = 0;
  bool state_ = false;
};

void check_size(int height, int width) {
  if (height < 0 || width < 0) throw std::invalid_argument("negative mask size");
  if (static_cast<std::int64_t>(height) * width > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("mask too large for 32-bit run lengths");
}

}  // namespace

Rle encode(const cv::Mat1b& mask) { return encode_roi(mask, 0, 0, mask.rows, mask.cols); }

Rle encode_roi(const cv::Mat1b& roi, int x0, int y0, int height, int width) {
  check_size(height, width);
  if (x0 < 0 || y0 < 0 || x0 + roi.cols > width || y0 + roi.rows > height)
    throw std::invalid_argument("mask region lies outside the image");
  Rle rle;
  rle.height = height;
  rle.width = width;
  rle.counts.reserve(16);
  RunBuilder runs(rle.counts);
  // Column-major scan: transpose so each image column is a contiguous row.
  cv::Mat1b columns;
  if (!roi.empty()) cv::transpose(roi, columns);
  const std::int64_t h = height;
  const int y_end = y0 + roi.rows;
  for (int c = 0; c < columns.rows; ++c) {
    const std::int64_t col_base = static_cast<std::int64_t>(x0 + c) * h;
    // Pixels above the region in this column are zeros.
    if (runs.state() && y0 > 0) runs.set(col_base, false);
    const std::uint8_t* p = columns.ptr<std::uint8_t>(c);
    for (int r = 0; r < columns.cols; ++r) {
      const bool v = p[r] != 0;
      if (v != runs.state()) runs.set(col_base + y0 + r, v);
    }
    if (runs.state() && y_end < height) runs.set(col_base + y_end, false);
  }
  if (runs.state() && x0 + roi.cols < width) runs.set(static_cast<std::int64_t>(x0 + roi.cols) * h, false);
  runs.finish(h * width);
  return rle;
}

cv::Mat1b decode(const Rle& rle) {
  check_size(rle.height, rle.width);
  const std::int64_t total = static_cast<std::int64_t>(rle.height) * rle.width;
  std::int64_t sum = 0;
  for (std::uint32_t c : rle.counts) sum += c;
  if (sum != total)
    throw std::invalid_argument("runs add up to " + std::to_string(sum) + " pixels, not " + std::to_string(rle.height) +
                                "x" + std::to_string(rle.width) + " = " + std::to_string(total));
  // Fill the transposed (column-per-row) image, then transpose back.
  cv::Mat1b columns(rle.width, rle.height, std::uint8_t{0});
  std::uint8_t* data = columns.ptr<std::uint8_t>(0);  // continuous
  std::int64_t pos = 0;
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    if (i % 2 == 1) std::fill(data + pos, data + pos + rle.counts[i], std::uint8_t{1});
    pos += rle.counts[i];
  }
  cv::Mat1b mask(rle.height, rle.width, std::uint8_t{0});
  if (total > 0) cv::transpose(columns, mask);
  return mask;
}

std::string to_coco_string(const Rle& rle) {
  std::string s;
  s.reserve(rle.counts.size() * 2);
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    long long x = rle.counts[i];
    if (i > 2) x -= rle.counts[i - 2];
    bool more = true;
    while (more) {
      char c = static_cast<char>(x & 0x1f);
      x >>= 5;  // arithmetic shift: negative deltas keep their sign
      more = (c & 0x10) ? x != -1 : x != 0;
      if (more) c |= 0x20;
      s.push_back(static_cast<char>(c + 48));
    }
  }
  return s;
}

Rle from_coco_string(const std::string& counts, int height, int width) {
  check_size(height, width);
  Rle rle;
  rle.height = height;
  rle.width = width;
  std::size_t p = 0;
  while (p < counts.size()) {
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= counts.size())
        throw std::invalid_argument("string ends inside a count (character " + std::to_string(p) + ")");
      const int c = static_cast<unsigned char>(counts[p]) - 48;
      if (c < 0 || c > 63)
        throw std::invalid_argument("character " + std::to_string(p) + " ('" + std::string(1, counts[p]) +
                                    "') is outside the code range '0'..'o'");
      if (k >= 7) throw std::invalid_argument("count at character " + std::to_string(p) + " is too long");
      x |= static_cast<long long>(c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10)) x |= -1LL << (5 * k);  // sign-extend
    }
    const std::size_t m = rle.counts.size();
    if (m > 2) x += rle.counts[m - 2];
    if (x < 0 || x > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("count " + std::to_string(m) + " decodes to " + std::to_string(x));
    rle.counts.push_back(static_cast<std::uint32_t>(x));
  }
  return rle;
}

std::int64_t area(const Rle& rle) {
  std::int64_t a = 0;
  for (std::size_t i = 1; i < rle.counts.size(); i += 2) a += rle.counts[i];
  return a;
}

std::array<float, 4> box_of(const Rle& rle) {
  if (rle.height <= 0) return {0.f, 0.f, 0.f, 0.f};
  const std::int64_t h = rle.height;
  std::int64_t pos = 0, x_min = -1, x_max = -1, y_min = h, y_max = -1;
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    const std::int64_t n = rle.counts[i];
    if (i % 2 == 1 && n > 0) {
      const std::int64_t first = pos, last = pos + n - 1;
      const std::int64_t x_first = first / h, x_last = last / h;
      if (x_min < 0) x_min = x_first;
      x_max = x_last;
      if (x_first == x_last) {
        y_min = std::min(y_min, first % h);
        y_max = std::max(y_max, last % h);
      } else {  // the run crosses a column end: it holds row h-1 of one column and row 0 of the next
        y_min = 0;
        y_max = h - 1;
      }
    }
    pos += n;
  }
  if (x_min < 0) return {0.f, 0.f, 0.f, 0.f};
  return {static_cast<float>(x_min), static_cast<float>(y_min), static_cast<float>(x_max + 1), static_cast<float>(y_max + 1)};
}

}  // namespace sot::masks
