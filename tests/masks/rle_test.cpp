// COCO RLE codec against strings worked out by hand from the pycocotools definition, plus round
// trips of random masks against a plain per-pixel oracle.
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "src/masks/mask_file.hpp"

namespace sot::masks {
namespace {

cv::Mat1b from_rows(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat1b m(rows, cols);
  auto it = values.begin();
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) m(y, x) = static_cast<std::uint8_t>(*it++);
  return m;
}

std::vector<std::uint32_t> counts_of(std::initializer_list<std::uint32_t> c) { return c; }

TEST(Rle, TwoByTwoColumnMajor) {
  // rows [0 1; 1 1]: column-major 0,1,1,1 -> one zero, three ones.
  const Rle r = encode(from_rows(2, 2, {0, 1, 1, 1}));
  EXPECT_EQ(r.counts, counts_of({1, 3}));
  EXPECT_EQ(to_coco_string(r), "13");
}

TEST(Rle, ThreeByFour) {
  // col0 = 0,0,1  col1 = 1,1,1  col2 = 1,0,0  col3 = 0,0,0 -> runs 2 zeros, 5 ones, 5 zeros.
  const Rle r = encode(from_rows(3, 4, {0, 1, 1, 0,  //
                                         0, 1, 0, 0,  //
                                         1, 1, 0, 0}));
  EXPECT_EQ(r.counts, counts_of({2, 5, 5}));
  EXPECT_EQ(to_coco_string(r), "255");  // no delta coding for the first three counts
}

TEST(Rle, FourByFourStartsWithOnesAndUsesNegativeDelta) {
  // col0 = 1,1,0,0 col1 = 0,0,0,0 col2 = 0,1,1,0 col3 = 1,1,0,0 -> counts 0,2,7,2,1,2,2.
  const Rle r = encode(from_rows(4, 4, {1, 0, 0, 1,  //
                                         1, 0, 1, 1,  //
                                         0, 0, 1, 0,  //
                                         0, 0, 0, 0}));
  EXPECT_EQ(r.counts, counts_of({0, 2, 7, 2, 1, 2, 2}));
  // Deltas from the fourth count on: 2-2=0 '0', 1-7=-6 -> 5-bit 26 with sign bit -> 'J', 2-2=0, 2-1=1.
  EXPECT_EQ(to_coco_string(r), "0270J01");
  EXPECT_EQ(area(r), 6);
}

TEST(Rle, MultiGroupCounts) {
  Rle r{10, 10, {5, 40, 3, 52}};
  // 40 = 8 + 1*32: group 8 with continuation (8+32+48='X'), then '1'; 52-40=12 -> '<'.
  EXPECT_EQ(to_coco_string(r), "5X13<");
  Rle s{10, 10, {2, 30, 1, 10, 57}};
  // 30 has bit 0x10 set so needs a second (zero) group: 'n' '0'; 10-30=-20 -> 12|0x20 '\\', 31 'O';
  // 57-1=56 -> 24|0x20 'h', then '1'.
  EXPECT_EQ(to_coco_string(s), "2n01\\Oh1");
  Rle full{900, 1600, {1440000}};  // 1440000 = 0 + 8*32 + 30*32^2 + 11*32^3 + 1*32^4
  EXPECT_EQ(to_coco_string(full), "PXn[1");
  for (const Rle* x : {&r, &s, &full}) {
    const Rle back = from_coco_string(to_coco_string(*x), x->height, x->width);
    EXPECT_EQ(back.counts, x->counts);
  }
}

TEST(Rle, AllZerosAllOnesAndEmpty) {
  EXPECT_EQ(encode(cv::Mat1b(3, 3, std::uint8_t{0})).counts, counts_of({9}));
  EXPECT_EQ(to_coco_string(encode(cv::Mat1b(3, 3, std::uint8_t{0}))), "9");
  EXPECT_EQ(encode(cv::Mat1b(3, 3, std::uint8_t{255})).counts, counts_of({0, 9}));
  EXPECT_EQ(to_coco_string(encode(cv::Mat1b(3, 3, std::uint8_t{1}))), "09");
  EXPECT_EQ(encode(cv::Mat1b()).counts, counts_of({0}));
}

TEST(Rle, DecodeRejectsWrongTotal) {
  Rle r{2, 2, {1, 2}};
  EXPECT_THROW(decode(r), std::invalid_argument);
  r.counts = {1, 3};
  const cv::Mat1b m = decode(r);
  EXPECT_EQ(m(0, 0), 0);
  EXPECT_EQ(m(1, 0), 1);
  EXPECT_EQ(m(0, 1), 1);
  EXPECT_EQ(m(1, 1), 1);
}

TEST(Rle, BadStrings) {
  EXPECT_THROW(from_coco_string("X", 10, 10), std::invalid_argument);    // continuation bit on the last char
  EXPECT_THROW(from_coco_string("1 2", 10, 10), std::invalid_argument);  // ' ' is below '0'
  EXPECT_THROW(from_coco_string("p", 10, 10), std::invalid_argument);    // 'p' = 64 is above the code range
  EXPECT_THROW(from_coco_string("J", 10, 10), std::invalid_argument);    // a first count of -6
  EXPECT_THROW(from_coco_string("PPPPPPPP1", 10, 10), std::invalid_argument);  // too many groups
}

TEST(Rle, BoxOf) {
  const cv::Mat1b m = from_rows(4, 4, {1, 0, 0, 1,  //
                                       1, 0, 1, 1,  //
                                       0, 0, 1, 0,  //
                                       0, 0, 0, 0});
  EXPECT_EQ(box_of(encode(m)), (std::array<float, 4>{0, 0, 4, 3}));
  cv::Mat1b single(5, 7, std::uint8_t{0});
  single(3, 2) = 1;
  EXPECT_EQ(box_of(encode(single)), (std::array<float, 4>{2, 3, 3, 4}));
  EXPECT_EQ(box_of(encode(cv::Mat1b(5, 7, std::uint8_t{0}))), (std::array<float, 4>{0, 0, 0, 0}));
}

// Oracle: counts by walking the pixels in Fortran order one at a time.
std::vector<std::uint32_t> oracle_counts(const cv::Mat1b& m) {
  std::vector<std::uint32_t> c;
  std::uint32_t run = 0;
  bool state = false;
  for (int x = 0; x < m.cols; ++x)
    for (int y = 0; y < m.rows; ++y) {
      const bool v = m(y, x) != 0;
      if (v != state) {
        c.push_back(run);
        run = 0;
        state = v;
      }
      ++run;
    }
  c.push_back(run);
  return c;
}

TEST(Rle, RandomRoundTrips) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int h = 1 + static_cast<int>(rng() % 40), w = 1 + static_cast<int>(rng() % 40);
    cv::Mat1b m(h, w, std::uint8_t{0});
    const int mode = trial % 3;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (mode == 0) m(y, x) = rng() % 2;                            // salt and pepper
        if (mode == 1) m(y, x) = (x - w / 2) * (x - w / 2) + (y - h / 3) * (y - h / 3) < w * h / 5;  // blob
        if (mode == 2) m(y, x) = rng() % 97 == 0;                      // sparse: long runs, large deltas
      }
    const Rle r = encode(m);
    ASSERT_EQ(r.counts, oracle_counts(m));
    const Rle back = from_coco_string(to_coco_string(r), h, w);
    ASSERT_EQ(back.counts, r.counts);
    const cv::Mat1b d = decode(back);
    ASSERT_EQ(cv::countNonZero(d != (m != 0) / 255), 0);
    ASSERT_EQ(area(r), cv::countNonZero(m));
    // The roi encoder agrees with the full encoder for any region holding all set pixels.
    cv::Rect bb = cv::boundingRect(m);
    const int x0 = std::max(0, bb.x - static_cast<int>(rng() % 3)), y0 = std::max(0, bb.y - static_cast<int>(rng() % 3));
    const int x1 = std::min(w, bb.x + bb.width + static_cast<int>(rng() % 3));
    const int y1 = std::min(h, bb.y + bb.height + static_cast<int>(rng() % 3));
    const Rle roi = encode_roi(m(cv::Rect(x0, y0, x1 - x0, y1 - y0)).clone(), x0, y0, h, w);
    ASSERT_EQ(roi.counts, r.counts) << "trial " << trial;
    if (area(r) > 0) {
      ASSERT_EQ(box_of(r), (std::array<float, 4>{float(bb.x), float(bb.y), float(bb.x + bb.width), float(bb.y + bb.height)}));
    }
  }
}

TEST(Rle, RoiOutsideImageThrows) {
  EXPECT_THROW(encode_roi(cv::Mat1b(3, 3, std::uint8_t{1}), 8, 0, 10, 10), std::invalid_argument);
}

}  // namespace
}  // namespace sot::masks
