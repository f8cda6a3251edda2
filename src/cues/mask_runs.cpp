#include "src/cues/mask_runs.hpp"

#include <algorithm>
#include <stdexcept>


namespace sot::cues {

MaskRuns::MaskRuns(const masks::Rle& rle) : width_(rle.width), height_(rle.height) {
  std::uint64_t pos = 0;
  const std::uint64_t total = static_cast<std::uint64_t>(rle.width) * static_cast<std::uint64_t>(rle.height);
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    const std::uint64_t n = rle.counts[i];
    if (i % 2 == 1 && n > 0) {
      start_.push_back(pos);
      end_.push_back(pos + n);
      before_.push_back(area_);
      area_ += static_cast<std::int64_t>(n);
    }
    pos += n;
  }
  if (pos != total) throw std::invalid_argument("RLE runs add up to " + std::to_string(pos) + " pixels, not " + std::to_string(total));
  if (area_ == 0) return;
  const auto h = static_cast<std::uint64_t>(height_);
  x0_ = static_cast<int>(start_.front() / h);
  x1_ = static_cast<int>((end_.back() - 1) / h);
  y0_ = height_;
  y1_ = -1;
  for (std::size_t r = 0; r < start_.size(); ++r) {
    const std::uint64_t a = start_[r], b = end_[r] - 1;
    if (a / h != b / h) {  // the run spans a column boundary: it covers the whole column height
      y0_ = 0;
      y1_ = height_ - 1;
      break;
    }
    y0_ = std::min(y0_, static_cast<int>(a % h));
    y1_ = std::max(y1_, static_cast<int>(b % h));
  }
}

bool MaskRuns::contains(int px, int py) const {
  if (px < x0_ || px > x1_ || py < y0_ || py > y1_) return false;
  const std::uint64_t lin = static_cast<std::uint64_t>(px) * static_cast<std::uint64_t>(height_) + static_cast<std::uint64_t>(py);
  const auto it = std::upper_bound(start_.begin(), start_.end(), lin);
  if (it == start_.begin()) return false;
  return lin < end_[static_cast<std::size_t>(it - start_.begin()) - 1];
}

void MaskRuns::pixel(std::int64_t k, int& px, int& py) const {
  const auto it = std::upper_bound(before_.begin(), before_.end(), k);
  const std::size_t r = static_cast<std::size_t>(it - before_.begin()) - 1;
  const std::uint64_t lin = start_[r] + static_cast<std::uint64_t>(k - before_[r]);
  px = static_cast<int>(lin / static_cast<std::uint64_t>(height_));
  py = static_cast<int>(lin % static_cast<std::uint64_t>(height_));
}

}  // namespace sot::cues
