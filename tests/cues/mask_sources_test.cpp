// The COCO results file and PNG instance-image mask sources: the tiny dataset's mask files written
// out in both forms give the same masks and bit-identical cues as the files themselves (PNG: as
// flattened, a PNG holds one instance per pixel); polygons rasterise as documented; every bad
// input is one InputError naming the file and the image.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/zip_checksums.hpp"
#include "src/masks/coco_masks.hpp"
#include "src/masks/mask_source.hpp"
#include "src/masks/png_masks.hpp"
#include "tests/cues/mask_export.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot;
namespace fs = std::filesystem;

struct Tiny {
  const std::vector<contracts::Frame>& frames;
  std::vector<std::vector<masks::MaskFile>> files;
};

const Tiny& tiny_sources() {
  static const Tiny t = [] {
    const auto& k = sot::testing::tiny_keyframes();
    Tiny out{k.frames, k.mask_files};
    // COCO results and PNG instance images carry no sample_annotation token (a real segmentor
    // knows none): compare with the mask files without theirs.
    for (auto& per_camera : out.files)
      for (auto& file : per_camera)
        for (auto& instance : file.instances) instance.annotation.clear();
    return out;
  }();
  return t;
}

void expect_same_masks(const masks::MaskFile& a, const masks::MaskFile& b) {
  EXPECT_EQ(a.sample_data_token, b.sample_data_token);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    EXPECT_EQ(a.instances[i].label, b.instances[i].label) << i;
    EXPECT_EQ(a.instances[i].score, b.instances[i].score) << i;
    EXPECT_EQ(a.instances[i].rle.counts, b.instances[i].rle.counts) << i;
  }
}

template <class F>
std::string error_of(F&& f) {
  return sot::testing::input_error_of(std::forward<F>(f));
}

TEST(CocoMasks, TinyMaskFilesAsCocoGiveTheSameMasksAndCues) {
  sot::testing::ScratchDir dir("coco-masks");
  const std::string path = dir.str() + "/results.json";
  write_file_atomically(path, sot::testing::coco_dict_of(tiny_sources().frames, tiny_sources().files).dump());
  const masks::MaskSource coco = masks::MaskSource::parse("coco:" + path);
  EXPECT_EQ(coco.name(), "coco:" + path);
  std::size_t masks = 0, cue_count = 0;
  for (std::size_t i = 0; i < tiny_sources().frames.size(); ++i) {
    const auto loaded = masks::load_masks(tiny_sources().frames[i], coco);
    ASSERT_EQ(loaded.size(), tiny_sources().files[i].size());
    for (std::size_t c = 0; c < loaded.size(); ++c) expect_same_masks(loaded[c], tiny_sources().files[i][c]);
    const cues::CueConfig config;
    const cues::CueSet from_coco = cues::generate_cues(tiny_sources().frames[i], loaded, config);
    sot::testing::expect_identical(from_coco, cues::generate_cues(tiny_sources().frames[i], tiny_sources().files[i], config));
    for (const auto& f : loaded) masks += f.instances.size();
    cue_count += from_coco.cues.size();
  }
  EXPECT_GT(masks, 50u);
  EXPECT_GT(cue_count, 1000u);
}

TEST(CocoMasks, PolygonsAreRasterisedInPixelEdgeCoordinates) {
  // OpenCV's fillPoly includes every pixel the outline touches (src/cues/README.md): the rectangle
  // with corners (2, 1) and (6, 4), area 12, covers columns 2-6 of rows 1-4; a small triangle.
  const std::string text = R"({"images": [{"id": 1, "file_name": "x.jpg", "width": 10, "height": 8}],
    "categories": [{"id": 3, "name": "car"}],
    "annotations": [{"image_id": 1, "category_id": 3, "score": 0.5, "segmentation": [[2, 1, 6, 1, 6, 4, 2, 4]]},
                    {"image_id": 1, "category_id": 3, "score": 0.9, "segmentation": [[0, 0, 2, 0, 0, 2]]}]})";
  const masks::CocoMasks coco = masks::parse_coco_masks(text, "p.json");
  contracts::CameraView cam;
  cam.width = 10;
  cam.height = 8;
  cam.image_path = "/data/samples/CAM_FRONT/x.jpg";
  const masks::MaskFile file = coco.masks_of(cam);
  ASSERT_EQ(file.instances.size(), 2u);
  EXPECT_FLOAT_EQ(file.instances[0].score, 0.9f);  // decreasing score
  const cv::Mat1b square = masks::decode(file.instances[1].rle);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(square(y, x) != 0, x >= 2 && x <= 6 && y >= 1 && y <= 4) << x << "," << y;
  EXPECT_EQ(masks::box_of(file.instances[1].rle), (std::array<float, 4>{2, 1, 7, 5}));
  // The triangle (0,0)-(2,0)-(0,2): rows 0, 1, 2 cover columns 0-2, 0-1, 0.
  const cv::Mat1b tri = masks::decode(file.instances[0].rle);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(tri(y, x) != 0, y <= 2 && x <= 2 - y) << x << "," << y;
}

TEST(CocoMasks, EachBadInputIsOneErrorNamingTheFileAndTheImage) {
  const std::string head = R"({"images": [{"id": 7, "file_name": "samples/CAM_FRONT/a.jpg", "width": 6, "height": 4}],
    "categories": [{"id": 1, "name": "car"}], "annotations": [)";
  const auto ann = [&](const std::string& a) { return head + a + "]}"; };
  const auto parse = [](const std::string& text) { return error_of([&] { masks::parse_coco_masks(text, "r.json"); }); };
  // "5220;" is a 2 x 2 square of the 4 x 6 image (src/masks/README.md).
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": "5220;"}})")), sot::testing::kNoError);
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": [5, 2, 2, 2, 13]}})")), sot::testing::kNoError);
  EXPECT_EQ(parse(ann(R"({"image_id": 8, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": "5220;"}})")),
            "r.json: annotations[0].image_id: unknown image id 8 (not in \"images\")");
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 2, "score": 0.5, "segmentation": {"size": [4, 6], "counts": "5220;"}})")),
            "r.json: annotations[0].category_id: unknown category id 2 of image 7 (\"samples/CAM_FRONT/a.jpg\") (not in \"categories\")");
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 5], "counts": "5220;"}})")),
            "r.json: annotations[0].segmentation.size: segmentation size 4x5 (height x width) differs from image 7 "
            "(\"samples/CAM_FRONT/a.jpg\")'s size 4x6");
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": "522"}})")),
            "r.json: annotations[0].segmentation.counts: rle counts of image 7 (\"samples/CAM_FRONT/a.jpg\") add up to 9 pixels, not 4x6 = 24");
  EXPECT_NE(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": "52 0;"}})"))
                .find("r.json: annotations[0].segmentation.counts: rle counts of image 7 (\"samples/CAM_FRONT/a.jpg\") do not decode: character"),
            std::string::npos);
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": [5, 2, 2]}})")),
            "r.json: annotations[0].segmentation.counts: rle counts of image 7 (\"samples/CAM_FRONT/a.jpg\") add up to 9 pixels, not 4x6 = 24");
  EXPECT_NE(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": {"size": [4, 6], "counts": [5, -2]}})"))
                .find("r.json: annotations[0].segmentation.counts[1]"),
            std::string::npos);
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": [[1, 1, 2, 2]]})")),
            "r.json: annotations[0].segmentation[0]: a polygon of image 7 (\"samples/CAM_FRONT/a.jpg\") needs an even number of at least 6 "
            "coordinates, got 4");
  EXPECT_EQ(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 0.5, "segmentation": 3})")),
            "r.json: annotations[0].segmentation: expected an RLE object or a list of polygons for image 7 (\"samples/CAM_FRONT/a.jpg\"), got number");
  EXPECT_NE(parse(ann(R"({"image_id": 7, "category_id": 1, "score": "high", "segmentation": [[0, 0, 1, 0, 0, 1]]})")).find("r.json: annotations[0].score"),
            std::string::npos);
  EXPECT_NE(parse(ann(R"({"image_id": 7, "category_id": 1, "score": 1.5, "segmentation": [[0, 0, 1, 0, 0, 1]]})")).find("out of range"),
            std::string::npos);
  EXPECT_NE(parse(ann(R"({"image_id": 7, "category_id": 1, "scor": 0.5})")).find("unknown key 'scor' (did you mean 'score'?)"), std::string::npos);
  EXPECT_NE(parse(head).find("r.json: line"), std::string::npos);  // malformed JSON
  EXPECT_NE(parse("[]").find("a bare results list"), std::string::npos);
  EXPECT_NE(parse(R"({"images": [{"id": 1, "file_name": "a/x.jpg", "width": 6, "height": 4}, {"id": 2, "file_name": "b/x.jpg", "width": 6, "height": 4}],
                      "categories": [], "annotations": []})")
                .find("images[1].file_name: \"x.jpg\" also names image 1"),
            std::string::npos);
  EXPECT_EQ(parse(R"({"images": [{"id": 1, "file_name": "samples/CAM_FRONT/", "width": 6, "height": 4}], "categories": [], "annotations": []})"),
            "r.json: images[0].file_name: \"samples/CAM_FRONT/\" ends in '/': it names a folder, not an image file");
  EXPECT_NE(parse(R"({"images": [{"id": 1, "file_name": "x.jpg", "width": 0, "height": 4}], "categories": [], "annotations": []})")
                .find("images[0].width: 0 is out of range"),
            std::string::npos);

  // Matching camera images: by file name (or token); a missing entry and a wrong size name the image.
  const masks::CocoMasks ok = masks::parse_coco_masks(ann(""), "r.json");
  contracts::CameraView cam;
  cam.sample_data_token = *Token::parse("0123456789abcdef0123456789abcdef");
  cam.width = 6;
  cam.height = 4;
  cam.image_path = "/d/samples/CAM_FRONT/a.jpg";
  EXPECT_EQ(ok.masks_of(cam).instances.size(), 0u);
  cam.width = 8;
  EXPECT_EQ(error_of([&] { ok.masks_of(cam); }),
            "r.json: image \"samples/CAM_FRONT/a.jpg\": image size 6x4 differs from the camera image's 8x4");
  cam.image_path = "/d/samples/CAM_FRONT/b.jpg";
  EXPECT_EQ(error_of([&] { ok.masks_of(cam); }),
            "r.json: sample_data 0123456789abcdef0123456789abcdef: no image entry for it (file_name \"b.jpg\" or the token)");

  // A view without a token (null) is matched by its base name alone; "" is never a name (the
  // libFuzzer find: an image "c/" had the base name "", which a token-less view then matched).
  const masks::CocoMasks two = masks::parse_coco_masks(
      R"({"images": [{"id": 1, "file_name": "b.jpg", "width": 8, "height": 4}, {"id": 2, "file_name": "c.jpg", "width": 3, "height": 3}],
          "categories": [], "annotations": []})",
      "r.json");
  cam.sample_data_token = Token::null();
  cam.width = 8;
  EXPECT_EQ(two.masks_of(cam).width, 8);
  cam.image_path = "/d/samples/CAM_FRONT/";
  EXPECT_EQ(error_of([&] { two.masks_of(cam); }),
            "r.json: camera image \"/d/samples/CAM_FRONT/\": no image entry for it (file_name \"\" or the token)");
}

TEST(PngMasks, TinyMaskFilesAsPngGiveTheFlattenedMasksAndTheirCues) {
  sot::testing::ScratchDir dir("png-masks");
  const std::size_t frames = 6;  // of 20: PNG writing is the slow part
  for (std::size_t i = 0; i < frames; ++i)
    for (std::size_t c = 0; c < tiny_sources().frames[i].cameras.size(); ++c)
      masks::write_png_masks(dir.str(), tiny_sources().frames[i].cameras[c], tiny_sources().files[i][c]);
  const masks::MaskSource png = masks::MaskSource::parse("png:" + dir.str());
  std::size_t masks = 0, overlapping = 0;
  for (std::size_t i = 0; i < frames; ++i) {
    const auto loaded = masks::load_masks(tiny_sources().frames[i], png);
    std::vector<masks::MaskFile> flat;
    for (std::size_t c = 0; c < loaded.size(); ++c) {
      flat.push_back(sot::testing::flattened(tiny_sources().files[i][c]));
      expect_same_masks(loaded[c], flat.back());
      masks += loaded[c].instances.size();
      for (std::size_t m = 0; m < flat.back().instances.size(); ++m)
        overlapping += flat.back().instances[m].rle.counts != tiny_sources().files[i][c].instances[m].rle.counts;
    }
    const cues::CueConfig config;
    sot::testing::expect_identical(cues::generate_cues(tiny_sources().frames[i], loaded, config), cues::generate_cues(tiny_sources().frames[i], flat, config));
    if (overlapping == 0)  // without overlaps the PNGs hold exactly the files' masks
      sot::testing::expect_identical(cues::generate_cues(tiny_sources().frames[i], loaded, config),
                                cues::generate_cues(tiny_sources().frames[i], tiny_sources().files[i], config));
  }
  EXPECT_GT(masks, 30u);
  EXPECT_GT(overlapping, 0u);  // the flattening is exercised
  std::cout << "tiny, first 6 keyframes: " << masks << " masks, " << overlapping << " of them lose pixels to an overlapping higher-scoring mask in a PNG\n";
}

TEST(PngMasks, SixteenBitImagesHoldMoreThan255Instances) {
  sot::testing::ScratchDir dir("png-16");
  contracts::CameraView cam;
  cam.channel = "CAM_BACK";
  cam.width = 40;
  cam.height = 30;
  cam.image_path = "/d/samples/CAM_BACK/z.jpg";
  masks::MaskFile file;
  file.width = 40;
  file.height = 30;
  for (int i = 0; i < 300; ++i) {
    cv::Mat1b m(30, 40, std::uint8_t{0});
    m(i / 40, i % 40) = 1;
    masks::MaskInstance inst;
    inst.label = i % 2 ? "car" : "pedestrian";
    inst.score = 1.0f - static_cast<float>(i) / 1000.0f;
    inst.rle = masks::encode(m);
    file.instances.push_back(inst);
  }
  masks::write_png_masks(dir.str(), cam, file);
  EXPECT_EQ(cv::imread(dir.str() + "/CAM_BACK/z.png", cv::IMREAD_UNCHANGED).depth(), CV_16U);
  expect_same_masks(masks::read_png_masks(dir.str(), cam), file);
}

TEST(PngMasks, EachBadInputIsOneErrorNamingTheFileAndTheImage) {
  sot::testing::ScratchDir dir("png-bad");
  contracts::CameraView cam;
  cam.channel = "CAM_FRONT";
  cam.sample_data_token = *Token::parse("0123456789abcdef0123456789abcdef");
  cam.width = 6;
  cam.height = 4;
  cam.image_path = "/d/samples/CAM_FRONT/a.jpg";
  const masks::PngMaskPaths paths = masks::png_mask_paths(dir.str(), cam);
  EXPECT_EQ(paths.png, dir.str() + "/CAM_FRONT/a.png");
  EXPECT_EQ(paths.sidecar, dir.str() + "/CAM_FRONT/a.json");
  const auto read = [&] { return error_of([&] { masks::read_png_masks(dir.str(), cam); }); };
  EXPECT_NE(read().find(paths.png + ": cannot open file"), std::string::npos) << read();
  const auto write_png = [&](const cv::Mat& image) {
    std::vector<std::uint8_t> bytes;
    cv::imencode(".png", image, bytes);
    write_file_atomically(paths.png, std::string(bytes.begin(), bytes.end()));
  };
  cv::Mat1b ids(4, 6, std::uint8_t{0});
  ids(1, 1) = 1;
  ids(2, 3) = 2;
  write_png(ids);
  write_file_atomically(paths.sidecar, R"({"instances": [{"id": 1, "label": "car", "score": 0.4}, {"id": 2, "label": "truck", "score": 0.8}]})");
  const masks::MaskFile file = masks::read_png_masks(dir.str(), cam);
  ASSERT_EQ(file.instances.size(), 2u);
  EXPECT_EQ(file.instances[0].label, "truck");  // decreasing score
  EXPECT_EQ(masks::area(file.instances[1].rle), 1);
  const std::string where = ": sample_data 0123456789abcdef0123456789abcdef: ";
  write_file_atomically(paths.sidecar, R"({"instances": [{"id": 1, "label": "car", "score": 0.4}]})");
  EXPECT_EQ(read(), paths.png + where + "pixel (3, 2) has instance id 2, which the sidecar " + paths.sidecar + " does not list");
  write_file_atomically(paths.sidecar, R"({"instances": [{"id": 1, "label": "car", "score": 0.4}, {"id": 1, "label": "car", "score": 0.3}]})");
  EXPECT_EQ(read(), paths.sidecar + ": instances[1].id: instance id 1 is given twice");
  write_file_atomically(paths.sidecar, R"({"instances": [{"id": 1, "lable": "car", "score": 0.4}]})");
  EXPECT_NE(read().find(paths.sidecar + ": instances[0].lable: unknown key 'lable'"), std::string::npos) << read();
  write_png(cv::Mat1b(5, 6, std::uint8_t{0}));
  EXPECT_EQ(read(), paths.png + where + "image is 6x5, the camera image is 6x4");
  write_png(cv::Mat3b(4, 6, cv::Vec3b(0, 0, 0)));
  EXPECT_EQ(read(), paths.png + where + "expected a single-channel 8- or 16-bit instance-id PNG, got 3 channel(s) of 8 bits");
  write_file_atomically(paths.png, std::string("\x89PNG\r\n\x1a\n\0\0\x10\0IHDRtruncated", 25));
  EXPECT_EQ(read(), paths.png + where + "unreadable PNG: truncated (a chunk runs past the end of the file)");
  {
    std::vector<std::uint8_t> bytes;
    cv::imencode(".png", ids, bytes);
    std::string png(bytes.begin(), bytes.end());
    write_file_atomically(paths.png, png.substr(0, png.size() - 12));  // without IEND
    EXPECT_EQ(read(), paths.png + where + "unreadable PNG: truncated (no IEND chunk)");
    png[40] = static_cast<char>(png[40] ^ 0x10);
    write_file_atomically(paths.png, png);
    EXPECT_NE(read().find("unreadable PNG: damaged (chunk"), std::string::npos) << read();
  }
  write_file_atomically(paths.png, "GIF89a");
  EXPECT_EQ(read(), paths.png + where + "not a PNG file (no PNG signature)");
  {  // Chunks whose CRCs are right but whose contents libpng would reject: found before it, silently.
    std::vector<std::uint8_t> bytes;
    cv::imencode(".png", ids, bytes);
    const std::string png(bytes.begin(), bytes.end());
    // Rewrites chunk `type`'s data with `edit` and gives it a matching CRC.
    const auto with_chunk = [&](const std::string& type, const std::function<void(std::string&)>& edit) {
      std::string out = png;
      const std::size_t at = out.find(type) - 4;
      const auto be = [&](std::size_t i) {
        return static_cast<std::uint32_t>(static_cast<unsigned char>(out[i])) << 24 | static_cast<std::uint32_t>(static_cast<unsigned char>(out[i + 1])) << 16 |
               static_cast<std::uint32_t>(static_cast<unsigned char>(out[i + 2])) << 8 | static_cast<unsigned char>(out[i + 3]);
      };
      const std::uint32_t length = be(at);
      std::string data = out.substr(at + 8, length);
      edit(data);
      EXPECT_EQ(data.size(), length);
      out.replace(at + 8, length, data);
      const std::uint32_t crc = sot::crc32(std::string_view(out).substr(at + 4, 4 + length));
      for (int k = 0; k < 4; ++k) out[at + 8 + length + static_cast<std::size_t>(k)] = static_cast<char>(crc >> (24 - 8 * k));
      return out;
    };
    const auto stderr_of = [&](const std::string& bytes_on_disk, std::string& error) {
      write_file_atomically(paths.png, bytes_on_disk);
      const std::string capture = dir / "stderr.txt";
      std::fflush(stderr);
      const int saved = ::dup(2), sink = ::open(capture.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(sink, 2);
      error = read();
      std::fflush(stderr);
      ::dup2(saved, 2);
      ::close(saved), ::close(sink);
      return read_file(capture);
    };
    std::string error;
    const std::string huge = with_chunk("IHDR", [](std::string& d) { d.replace(0, 8, std::string("\0\x01\x86\xa0\0\x01\x86\xa0", 8)); });
    EXPECT_EQ(stderr_of(huge, error), "");
    EXPECT_EQ(error, paths.png + where + "image is 100000x100000, the camera image is 6x4");
    const std::string bad_data = with_chunk("IDAT", [](std::string& d) { d[d.size() / 2] = static_cast<char>(d[d.size() / 2] ^ 0x5a); });
    EXPECT_EQ(stderr_of(bad_data, error), "");
    EXPECT_NE(error.find(paths.png + where + "unreadable PNG: "), std::string::npos) << error;
    EXPECT_NE(error.find("image data"), std::string::npos) << error;
    const std::string bad_filter = with_chunk("IDAT", [](std::string& d) {
      // The same rows with filter byte 9 on the first: valid zlib data of a bad image.
      std::string rows(static_cast<std::size_t>(4 * (1 + 6)), '\0');
      rows[0] = 9;
      uLongf n = compressBound(static_cast<uLong>(rows.size()));
      std::string z(n, '\0');
      compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(rows.data()), static_cast<uLong>(rows.size()));
      z.resize(n);
      EXPECT_LE(z.size(), d.size());
      z.resize(d.size(), '\0');  // padding after the zlib stream's end: also caught, after the filter
      d = z;
    });
    EXPECT_EQ(stderr_of(bad_filter, error), "");
    EXPECT_EQ(error, paths.png + where + "unreadable PNG: damaged (row filter 9)");
    write_file_atomically(paths.sidecar, R"({"instances": [{"id": 1, "label": "car", "score": 0.4}, {"id": 2, "label": "truck", "score": 0.8}]})");
    EXPECT_EQ(stderr_of(png, error), "");
    EXPECT_EQ(error, sot::testing::kNoError) << "the unedited file reads";
  }
  EXPECT_NE(error_of([&] { masks::MaskSource::parse("png:" + dir.str() + "/nosuch"); }).find("not found or not a folder"), std::string::npos);
}

}  // namespace
