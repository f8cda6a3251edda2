// Mask sets (files@WxH): the generator's segmentor run at a smaller image size, read beside masks/.
// The tiny fixture's set files@800x450 loads at its own size for every camera; its cues are lifted
// with the set's intrinsics (the same objects, as well inside their boxes as the full-size cues);
// the spelling round-trips; a misspelt source, a missing set folder, a file of the wrong size or
// for another sample_data and a resolution larger than the set are each one InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <set>
#include <string>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/cues/association_quality.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_file.hpp"
#include "src/masks/mask_source.hpp"
#include "tests/support/input_error.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

// A named namespace: the unity build puts this file beside mask_sources_test.cpp.
namespace mask_sets_test {

using namespace sot;
namespace fs = std::filesystem;

template <class F>
std::string error_of(F&& f) {
  return sot::testing::input_error_of(std::forward<F>(f));
}

TEST(MaskSets, SpellingRoundTripsAndMisspellingsAreOneError) {
  const masks::MaskSource s = masks::MaskSource::parse("files@800x450");
  EXPECT_EQ(s.kind, masks::MaskSource::Kind::files);
  EXPECT_EQ(s.set_width, 800);
  EXPECT_EQ(s.set_height, 450);
  EXPECT_EQ(s.width, 0);
  EXPECT_EQ(s.name(), "files@800x450");
  EXPECT_EQ(s.set_name(), "800x450");
  EXPECT_EQ(s.resolution_name(), "800x450");
  EXPECT_EQ(masks::MaskSource::parse(s.name()).name(), s.name());
  EXPECT_EQ(masks::MaskSource::parse("files").name(), "files");
  EXPECT_EQ(masks::MaskSource::parse("files").resolution_name(), "native");
  for (const char* bad : {"files@", "files@abc", "files@0x0", "files@800x", "files@800x450x2", "files@-800x450", "files@0800x450"})
    EXPECT_EQ(error_of([&] { masks::MaskSource::parse(bad, "masks"); }),
              std::string("masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"") + bad + "\"")
        << bad;
  EXPECT_EQ(error_of([] { masks::MaskSource::parse("file@800x450"); }),
            "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"file@800x450\"");
}

TEST(MaskSets, AResolutionIsResizedDownFromTheSetNeverUp) {
  masks::MaskSource s = masks::MaskSource::parse("files@800x450");
  EXPECT_EQ(error_of([&] { s.set_resolution("1600x900", "variants[0].resolution"); }),
            "variants[0].resolution: resolution 1600x900 is larger than the mask set files@800x450 (masks are resized down from the "
            "set's size, never up)");
  EXPECT_EQ(error_of([&] { s.set_resolution("801x450"); }),
            "--resolution: resolution 801x450 is larger than the mask set files@800x450 (masks are resized down from the set's size, never up)");
  EXPECT_EQ(s.width, 0);  // a refused resolution leaves the source as it was
  s.set_resolution("400x225");
  EXPECT_EQ(s.resolution_name(), "400x225");
  EXPECT_EQ(s.name(), "files@800x450");
  const auto& tiny = sot::testing::tiny_keyframes();
  const auto loaded = masks::load_masks(tiny.frames.front(), s);
  ASSERT_EQ(loaded.size(), 6u);
  for (const auto& f : loaded) {
    EXPECT_EQ(f.width, 400);
    EXPECT_EQ(f.height, 225);
  }
  // A source made by hand with a larger resolution is refused by load_masks too.
  masks::MaskSource by_hand = masks::MaskSource::parse("files@800x450");
  by_hand.width = 1600, by_hand.height = 900;
  EXPECT_EQ(error_of([&] { masks::load_masks(tiny.frames.front(), by_hand); }),
            "files@800x450: resolution 1600x900 is larger than the mask set files@800x450 (masks are resized down from the set's size, "
            "never up)");
}

TEST(MaskSets, TheTinySetLoadsAtItsOwnSizeForEveryCamera) {
  const auto& tiny = sot::testing::tiny_keyframes();
  const masks::MaskSource set = masks::MaskSource::parse("files@800x450");
  std::size_t files = 0, full = 0, small = 0;
  for (std::size_t i = 0; i < tiny.frames.size(); ++i) {
    const contracts::Frame& f = tiny.frames[i];
    const auto loaded = masks::load_masks(f, set);
    ASSERT_EQ(loaded.size(), f.cameras.size());
    for (std::size_t c = 0; c < loaded.size(); ++c) {
      const std::string path = masks::mask_file_path(f.cameras[c], set);
      EXPECT_EQ(path, std::string(SOTBENCH_TINY_ROOT) + "/" +
                          masks::mask_path_for(f.cameras[c].image_path.substr(std::string(SOTBENCH_TINY_ROOT).size() + 1), 800, 450));
      EXPECT_NE(path.find("/masks@800x450/" + f.cameras[c].channel + "/"), std::string::npos) << path;
      EXPECT_EQ(loaded[c].sample_data_token, f.cameras[c].sample_data_token.str());
      EXPECT_EQ(loaded[c].width, 800);
      EXPECT_EQ(loaded[c].height, 450);
      for (const auto& inst : loaded[c].instances) {
        EXPECT_EQ(inst.rle.width, 800);
        EXPECT_EQ(inst.rle.height, 450);
      }
      ++files;
      full += tiny.mask_files[i][c].instances.size();
      small += loaded[c].instances.size();
    }
  }
  EXPECT_EQ(files, 120u);
  EXPECT_GT(small, 50u);
  EXPECT_LT(small, full);  // the smaller run finds fewer objects (the statistics: tests/synth)
  // The fingerprint covers the set: another source, other bytes.
  const contracts::Frame& f = tiny.frames.front();
  EXPECT_NE(masks::mask_fingerprint(f, set), masks::mask_fingerprint(f, masks::MaskSource::parse("files")));
  masks::MaskSource resized = masks::MaskSource::parse("files");
  resized.width = 800, resized.height = 450;
  EXPECT_NE(masks::mask_fingerprint(f, set), masks::mask_fingerprint(f, resized));
}

// Cues from the set are lifted with the set's own intrinsics (the cue generator builds the camera
// model from each mask file's size): they show the same objects as the full-size masks' cues and
// lie inside their own objects' boxes about as often.
TEST(MaskSets, CuesFromTheSetLandOnTheirObjectsAsTheFullSizeCuesDo) {
  const auto& tiny = sot::testing::tiny_keyframes();
  cues::CueConfig config;
  std::set<std::string> objects_full, objects_small;
  cues::AssociationQuality full, small;
  for (std::size_t i = 0; i < tiny.frames.size(); ++i) {
    const contracts::Frame& f = tiny.frames[i];
    for (const char* name : {"files", "files@800x450"}) {
      const masks::MaskSource source = masks::MaskSource::parse(name);
      const cues::CueSet set = cues::generate_cues(f, masks::load_masks(f, source), config);
      (std::string(name) == "files" ? full : small).add(cues::fit_cues(f, tiny.keyframes[i], set));
      for (const auto& mask : set.masks)
        if (mask.cues > 0 && !mask.annotation.empty()) (std::string(name) == "files" ? objects_full : objects_small).insert(mask.annotation);
    }
  }
  ASSERT_GT(full.with_own_box(), 1000u);
  ASSERT_GT(small.with_own_box(), 1000u);
  const auto inside = [](const cues::AssociationQuality& q) {
    return static_cast<double>(q.count(cues::CueFit::inside)) / static_cast<double>(q.with_own_box());
  };
  std::cout << "cues inside their own object's 1.2x box: files " << inside(full) << " of " << full.with_own_box() << ", files@800x450 "
            << inside(small) << " of " << small.with_own_box() << "; objects with cues " << objects_full.size() << ", "
            << objects_small.size() << "\n";
  EXPECT_GT(inside(small), 0.7);  // measured 0.89 (full size: 0.88)
  EXPECT_NEAR(inside(small), inside(full), 0.05);
  // The same objects: nearly every object with cues at 800x450 has cues at 1600x900 too.
  std::size_t shared = 0;
  for (const auto& a : objects_small) shared += objects_full.count(a);
  EXPECT_GE(static_cast<double>(shared), 0.95 * static_cast<double>(objects_small.size()));
  EXPECT_LT(objects_small.size(), objects_full.size());
}

// A frame of one camera whose mask file lies in a scratch dataroot, for the bad inputs.
struct ScratchCamera {
  sot::testing::ScratchDir dir{"mask-sets"};
  contracts::Frame frame;
  std::string set_file;
  ScratchCamera() {
    const auto& tiny = sot::testing::tiny_keyframes();
    frame = tiny.frames.front();
    frame.cameras.resize(1);
    contracts::CameraView& cam = frame.cameras.front();
    const std::string stem = fs::path(cam.mask_path).filename().string();
    cam.mask_path = dir.str() + "/masks/" + cam.channel + "/" + stem;
    set_file = dir.str() + "/masks@800x450/" + cam.channel + "/" + stem;
  }
  void write(const masks::MaskFile& file) const { masks::write_mask_file(set_file, file); }
};

TEST(MaskSets, EachBadInputIsOneErrorNamingTheFileAndTheImage) {
  ScratchCamera s;
  const masks::MaskSource set = masks::MaskSource::parse("files@800x450");
  const contracts::CameraView& cam = s.frame.cameras.front();
  const std::string token = cam.sample_data_token.str();
  // No set folder: the error names the folder and the sets there are.
  EXPECT_EQ(error_of([&] { masks::load_masks(s.frame, set); }),
            s.dir.str() + "/masks@800x450: files@800x450: no such mask set folder (the dataset has no mask set besides masks/); "
            "`sotbench generate` writes a set per size of its preset's output.segmentor_sizes");
  fs::create_directories(s.dir.str() + "/masks@640x360");
  fs::create_directories(s.dir.str() + "/masks@320x180");
  EXPECT_EQ(error_of([&] { masks::load_masks(s.frame, set); }),
            s.dir.str() + "/masks@800x450: files@800x450: no such mask set folder (the dataset has the mask sets files@320x180, "
            "files@640x360 besides masks/); `sotbench generate` writes a set per size of its preset's output.segmentor_sizes");
  EXPECT_EQ(error_of([&] { masks::mask_fingerprint(s.frame, set); }), error_of([&] { masks::load_masks(s.frame, set); }));
  // The folder without the camera's file: the reader's error naming the file.
  fs::create_directories(s.dir.str() + "/masks@800x450");
  EXPECT_NE(error_of([&] { masks::load_masks(s.frame, set); }).find(s.set_file + ": "), std::string::npos);
  // A file of the full size, and one for another sample_data.
  masks::MaskFile file;
  file.sample_data_token = token;
  file.width = 1600, file.height = 900;
  s.write(file);
  EXPECT_EQ(error_of([&] { masks::load_masks(s.frame, set); }),
            s.set_file + ": sample_data " + token + ": masks are 1600x900, not the size of the mask set files@800x450");
  file.width = 800, file.height = 450;
  file.sample_data_token = "0123456789abcdef0123456789abcdef";
  s.write(file);
  EXPECT_EQ(error_of([&] { masks::load_masks(s.frame, set); }),
            s.set_file + ": sample_data " + token + ": the mask file is for sample_data \"0123456789abcdef0123456789abcdef\"");
  file.sample_data_token = token;
  s.write(file);
  EXPECT_EQ(masks::load_masks(s.frame, set).front().width, 800);
  // A set larger than the camera image.
  EXPECT_EQ(error_of([&] { masks::load_masks(s.frame, masks::MaskSource::parse("files@3200x1800")); }),
            cam.image_path + ": sample_data " + token +
                ": the mask set files@3200x1800 is larger than the camera image, 1600x900 (a set is the segmentor run on a smaller image)");
  // A mask path without the masks/<CHANNEL>/<stem>.json layout.
  contracts::Frame odd = s.frame;
  odd.cameras.front().mask_path = s.dir.str() + "/labels/" + cam.channel + "/x.json";
  EXPECT_EQ(error_of([&] { masks::load_masks(odd, set); }),
            odd.cameras.front().mask_path + ": sample_data " + token +
                ": the mask set files@800x450 lies beside masks/, but this mask path does not have the layout "
                "<root>/masks/<CHANNEL>/<stem>.json");
}

}  // namespace mask_sets_test
