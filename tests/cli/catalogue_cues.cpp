// Catalogue cases: the virtual-cue commands (`cues`, `render-cues`) and `config-defaults`: absurd
// option values and unusable paths are one error line with exit code 2 (the rule for every
// command).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <sys/stat.h>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kCues = "cues --dataroot {root} --version {version} --split all --masks files";
const std::string kCuesWith = "cues --dataroot {root} --version {version} --split all";  // + --masks
const std::string kRenderCues = "render-cues --dataroot {root} --version {version} --scene scene-0003 --masks oracle";


// A file under each scan's name in {dir}/vp, with these bytes (the virtual-point files of a source mvp:{dir}/vp).
std::function<void(const Workspace&)> virtual_point_files(const std::string& bytes) {
  return [bytes](const Workspace& w) {
    fs::create_directories(w.dir / "vp");
    for (const auto& e : fs::directory_iterator(w.root / "samples" / "LIDAR_TOP"))
      w.write(w.dir / "vp" / (e.path().filename().string() + ".pkl.npy"), bytes);
  };
}

// The first CAM_FRONT file of the 800x450 mask set replaced by the full-size file of the same
// image (other_image false) or by the set's file of the next image.
std::function<void(const Workspace&)> replace_set_file(bool other_image) {
  return [other_image](const Workspace& w) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(w.root / "masks@800x450" / "CAM_FRONT")) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    const fs::path from = other_image ? files.at(1) : w.root / "masks" / "CAM_FRONT" / files.at(0).filename();
    std::ifstream in(from, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    w.write(files.at(0), bytes.str());
  };
}

// An np.save'd 0-d object array whose pickle calls posix.system: refused, never run.
std::string hostile_npy(const fs::path& marker) {
  const std::string command = "touch " + marker.string();
  std::string pickle = "\x80\x03" "cposix\nsystem\nX";  // split: "\x03c" would be one hex escape
  const auto n = static_cast<std::uint32_t>(command.size());
  for (int i = 0; i < 4; ++i) pickle.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  pickle += command + "\x85R.";
  std::string header = "{'descr': '|O', 'fortran_order': False, 'shape': (), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header + pickle;
}

const AddCases kCueCases({
    // Virtual points read from files (src/cues/README.md, "Virtual points from files").
    {"CuesVirtualPointsUnknown", "tiny", {}, kCuesWith + " --virtual-points MVP", 2, "--virtual-points: expected generated, mvp or mvp:DIR, got \"MVP\""},
    {"CuesVirtualPointsEmptyFolder", "tiny", {}, kCuesWith + " --virtual-points mvp:", 2, "--virtual-points: expected a folder after \"mvp:\""},
    {"CuesVirtualPointsNoFolder", "tiny", {}, kCuesWith + " --virtual-points mvp:{dir}/nosuch", 2,
     "{dir}/nosuch: --virtual-points: mvp: needs the folder of the .pkl.npy virtual-point files (not found or not a folder)"},
    {"CuesVirtualPointsFolderIsAFile", "tiny", [](const Workspace& w) { w.write(w.dir / "vp", "x"); }, kCuesWith + " --virtual-points mvp:{dir}/vp", 2,
     "not found or not a folder"},
    {"CuesVirtualPointsWithLambda", "tiny", virtual_point_files(""), kCuesWith + " --virtual-points mvp:{dir}/vp --lambda 5", 2,
     "--lambda: does not apply to virtual points read from files (--virtual-points mvp:{dir}/vp)"},
    {"CuesVirtualPointsWithMasks", "tiny", virtual_point_files(""), kCues + " --virtual-points mvp:{dir}/vp", 2,
     "--masks: does not apply to virtual points read from files"},
    {"CuesVirtualPointsMissingFile", "tiny", [](const Workspace& w) { fs::create_directories(w.dir / "vp"); },
     kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "no virtual-point file for this scan"},
    {"CuesVirtualPointsEmptyFile", "tiny", virtual_point_files(""), kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "{dir}/vp/"},
    {"CuesVirtualPointsGarbage", "tiny", virtual_point_files(std::string(300, 'x')), kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "{dir}/vp/"},
    {"CuesVirtualPointsHostilePickle", "tiny",
     [](const Workspace& w) { virtual_point_files(hostile_npy(w.dir / "ran"))(w); },
     kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "global \"posix.system\" is not allowed"},
    {"CuesVirtualPointsAFolderForAFile", "tiny",
     [](const Workspace& w) {
       for (const auto& e : fs::directory_iterator(w.root / "samples" / "LIDAR_TOP"))
         fs::create_directories(w.dir / "vp" / (e.path().filename().string() + ".pkl.npy"));
     },
     kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "is a directory"},
    {"CuesVirtualPointsAFifoForAFile", "tiny",
     [](const Workspace& w) {
       fs::create_directories(w.dir / "vp");
       for (const auto& e : fs::directory_iterator(w.root / "samples" / "LIDAR_TOP"))
         ::mkfifo((w.dir / "vp" / (e.path().filename().string() + ".pkl.npy")).c_str(), 0644);
     },
     kCuesWith + " --virtual-points mvp:{dir}/vp", 2, "not a regular file (a pipe or a device?)"},
    {"CuesVirtualPointsMissingWithoutFiles", "tiny", {}, kCuesWith + " --virtual-points-missing none", 2,
     "--virtual-points-missing: applies to virtual points read from files only"},
    {"CuesVirtualPointsMissingUnknown", "tiny", {}, kCuesWith + " --virtual-points mvp --virtual-points-missing skip", 2, "--virtual-points-missing"},
    {"CuesVirtualPointsMinScoreNaN", "tiny", {}, kCuesWith + " --virtual-points mvp --virtual-points-min-score nan", 2, "--virtual-points-min-score"},
    {"CuesVirtualPointsMinScoreAboveOne", "tiny", {}, kCuesWith + " --virtual-points mvp --virtual-points-min-score 2", 2, "--virtual-points-min-score"},
    {"CuesVirtualPointsExportOverTheInput", "tiny", {}, kCuesWith + " --virtual-points mvp --export mvp", 2,
     "--export: mvp would overwrite the files --virtual-points mvp reads"},
    {"CueQualityVirtualPointsMissingFile", "tiny", [](const Workspace& w) { fs::create_directories(w.dir / "vp"); },
     "cue-quality --dataroot {root} --version {version} --split all --virtual-points mvp:{dir}/vp", 2, "no virtual-point file for this scan"},
    {"StatsVirtualPointsWithCues", "tiny", virtual_point_files(""),
     "stats --dataroot {root} --version {version} --split all --cues default --virtual-points mvp:{dir}/vp", 2, "--cues: does not apply"},
    {"RenderCuesVirtualPointsWithMasks", "tiny", virtual_point_files(""), kRenderCues + " --virtual-points mvp:{dir}/vp --image {dir}/a.png", 2,
     "--masks: does not apply"},

    {"CuesUnknownMaskSource", "tiny", {}, "cues --dataroot {root} --version {version} --split all --masks nosuch", 2,
     "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    // Mask sets (files@WxH): the generator's segmentor run at a smaller image size, masks@WxH/ beside masks/.
    {"CuesMaskSetEmptySize", "tiny", {}, kCuesWith + " --masks files@", 2,
     "--masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"files@\""},
    {"CuesMaskSetLetters", "tiny", {}, kCuesWith + " --masks files@abc", 2,
     "--masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"files@abc\""},
    {"CuesMaskSetZeroSize", "tiny", {}, kCuesWith + " --masks files@0x0", 2,
     "--masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"files@0x0\""},
    {"CuesMaskSetMissing", "tiny", {}, kCuesWith + " --masks files@640x360", 2,
     "{root}/masks@640x360: files@640x360: no such mask set folder (the dataset has the mask sets files@800x450 besides masks/); "
     "`sotbench generate` writes a set per size of its preset's output.segmentor_sizes"},
    {"CuesMaskSetLargerThanTheImages", "tiny", [](const Workspace& w) { fs::create_directories(w.root / "masks@3200x1800"); },
     kCuesWith + " --masks files@3200x1800", 2,
     "the mask set files@3200x1800 is larger than the camera image, 1600x900 (a set is the segmentor run on a smaller image)"},
    {"CuesMaskSetResolutionLarger", "tiny", {}, kCuesWith + " --masks files@800x450 --resolution 1600x900", 2,
     "--resolution: resolution 1600x900 is larger than the mask set files@800x450 (masks are resized down from the set's size, never up)"},
    {"CuesMaskSetFileOfTheFullSize", "tiny", replace_set_file(false), kCuesWith + " --masks files@800x450", 2,
     "{root}/masks@800x450/CAM_FRONT/{...}: masks are 1600x900, not the size of the mask set files@800x450"},
    {"CuesMaskSetFileOfAnotherImage", "tiny", replace_set_file(true), kCuesWith + " --masks files@800x450", 2,
     "{root}/masks@800x450/CAM_FRONT/{...}: the mask file is for sample_data"},
    // measured against an own box that COCO results and PNG masks never name: 0.0% without a word
    {"CueQualityCocoMasks", "tiny", [](const Workspace& w) { w.write(w.dir / "r.json", R"({"images": [], "annotations": [], "categories": []})"); },
     "cue-quality --dataroot {root} --version {version} --split all --masks files --masks coco:{dir}/r.json", 2,
     "--masks: coco:{dir}/r.json masks name no annotation, so no cue has an own box to be measured against (use files or oracle masks)"},
    {"RenderCuesAssociationColourOfPngMasks", "tiny", [](const Workspace& w) { w.write(w.dir / "png" / "x", ""); },
     "render-cues --dataroot {root} --version {version} --scene scene-0003 --masks png:{dir}/png --colour association --image {dir}/a.png", 2,
     "--colour association: png:{dir}/png masks name no annotation"},
    {"CuesCocoEmptyName", "tiny", {}, kCuesWith + " --masks coco:", 2, "--masks: expected a file or folder after \"coco:\""},
    {"CuesCocoMissingFile", "tiny", {}, kCuesWith + " --masks coco:{dir}/nosuch.json", 2, "{dir}/nosuch.json: cannot open file"},
    {"CuesCocoIsADirectory", "tiny", {}, kCuesWith + " --masks coco:{dir}", 2, "is a directory"},
    {"CuesCocoEmptyFile", "tiny", [](const Workspace& w) { w.write(w.dir / "r.json", ""); }, kCuesWith + " --masks coco:{dir}/r.json", 2,
     "{dir}/r.json: line 1, column 0: malformed JSON"},
    {"CuesCocoMalformed", "tiny", [](const Workspace& w) { w.write(w.dir / "r.json", "{\"images\": ["); },
     kCuesWith + " --masks coco:{dir}/r.json", 2, "malformed JSON"},
    {"CuesCocoWrongType", "tiny", [](const Workspace& w) { w.write(w.dir / "r.json", "{\"images\": 3, \"categories\": [], \"annotations\": []}"); },
     kCuesWith + " --masks coco:{dir}/r.json", 2, "{dir}/r.json: images"},
    {"CuesCocoHugeRunList", "tiny",
     [](const Workspace& w) {
       std::string runs = "[1";
       for (int i = 0; i < 200000; ++i) runs += ",1";
       w.write(w.dir / "r.json", "{\"images\": [{\"id\": 1, \"file_name\": \"a.jpg\", \"width\": 3, \"height\": 2}], \"categories\": "
                                 "[{\"id\": 1, \"name\": \"car\"}], \"annotations\": [{\"image_id\": 1, \"category_id\": 1, \"score\": 1, "
                                 "\"segmentation\": {\"size\": [2, 3], \"counts\": " + runs + "]}}]}");
     },
     kCuesWith + " --masks coco:{dir}/r.json", 2, "annotations[0].segmentation.counts: more runs than pixels in image 1 (\"a.jpg\")"},
    {"CuesCocoNoEntryForACamera", "tiny",
     [](const Workspace& w) { w.write(w.dir / "r.json", "{\"images\": [], \"categories\": [], \"annotations\": []}"); },
     kCuesWith + " --masks coco:{dir}/r.json", 2, "{dir}/r.json: sample_data "},
    {"CuesPngMissingFolder", "tiny", {}, kCuesWith + " --masks png:{dir}/nosuch", 2, "png: needs a folder of PNG instance images"},
    {"CuesPngFolderIsAFile", "tiny", [](const Workspace& w) { w.write(w.dir / "f", "x"); }, kCuesWith + " --masks png:{dir}/f", 2,
     "png: needs a folder"},
    {"CuesPngMissingImage", "tiny", {}, kCuesWith + " --masks png:{dir}", 2, "cannot open file"},
    {"CuesCacheIsAFile", "tiny", [](const Workspace& w) { w.write(w.dir / "f", "x"); }, kCues + " --cache {dir}/f", 2,
     "{dir}/f: the cue cache must be a folder"},
    {"CuesCacheEmptyName", "tiny", {}, kCues + " --cache ''", 2, "--cache: empty value"},
    {"CuesLambdaZero", "tiny", {}, kCues + " --lambda 0", 2, "lambda: 0 is out of range (must be 1..100000)"},
    {"CuesLambdaHuge", "tiny", {}, kCues + " --lambda 1000000000", 2, "lambda: 1000000000 is out of range"},
    {"CuesLambdaNan", "tiny", {}, kCues + " --lambda nan", 2, "--lambda"},
    // -1 was the "not given" marker of --lambda and --strategy: given, it is a value like any other
    {"CuesLambdaMinusOne", "tiny", {}, kCues + " --lambda -1", 2, "lambda: -1 is out of range (must be 1..100000)"},
    {"CuesStrategyMinusOne", "tiny", {}, kCues + " --strategy -1", 2, "strategy: -1 is out of range (must be 1..3)"},
    {"CuesAssociationEmpty", "tiny", {}, kCues + " --association ''", 2, "--association: empty value"},
    {"CuesConfigEmptyName", "tiny", {}, kCues + " --config ''", 2, "--config: empty value"},
    {"CuesConfigDevZero", "tiny", {}, kCues + " --config /dev/zero", 2, "/dev/zero: not a regular file, and it streams more than 64 MiB"},
    {"CuesStrategyFour", "tiny", {}, kCues + " --strategy 4", 2, "strategy: 4 is out of range (must be 1..3)"},
    {"CuesUnknownAssociation", "tiny", {}, kCues + " --association nope", 2,
     "association: \"nope\" is not one of: nearest, median, front, robust"},
    {"CuesResolutionZero", "tiny", {}, kCues + " --resolution 0x0", 2, "--resolution: expected WIDTHxHEIGHT"},
    {"CuesResolutionText", "tiny", {}, kCues + " --resolution abc", 2, "--resolution: expected WIDTHxHEIGHT"},
    // a sign is no size: "-800x450" ran at the native resolution, "800x-450" ended in an OpenCV assertion
    {"CuesResolutionNegativeWidth", "tiny", {}, kCues + " --resolution=-800x450", 2, "--resolution: expected WIDTHxHEIGHT, e.g. 800x450, got \"-800x450\""},
    {"CuesResolutionNegativeHeight", "tiny", {}, kCues + " --resolution 800x-450", 2, "--resolution: expected WIDTHxHEIGHT, e.g. 800x450, got \"800x-450\""},
    {"CuesResolutionPlusSign", "tiny", {}, kCues + " --resolution +800x450", 2, "--resolution: expected WIDTHxHEIGHT"},
    {"CuesResolutionEmpty", "tiny", {}, kCues + " --resolution ''", 2, "--resolution: empty value"},
    {"CuesResolutionLargerThanTheImages", "tiny", {}, kCues + " --resolution 4000x3000", 2, "resolution 4000x3000 is larger than the camera image"},
    {"CuesResolutionHuge", "tiny", {}, kCues + " --resolution 99999x99999", 2, "--resolution: expected WIDTHxHEIGHT, e.g. 800x450, got \"99999x99999\""},
    {"CuesThreadsTooLarge", "tiny", {}, kCues + " --threads 5000", 2, "--threads: Value 5000 not in range 0 to 1024"},
    {"CuesConfigIsADirectory", "tiny", {}, kCues + " --config {dir}", 2, "is a directory"},
    {"CuesConfigMalformed", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambda\": 12,"); },
     kCues + " --config {dir}/c.json", 2, "malformed JSON"},
    {"CuesConfigUnknownKey", "tiny", [](const Workspace& w) { w.write(w.dir / "c.json", "{\"lambdaa\": 12}"); },
     kCues + " --config {dir}/c.json", 2, "unknown key 'lambdaa'"},
    {"CuesMaskFileTruncated", "tiny",
     [](const Workspace& w) {
       for (const auto& e : fs::directory_iterator(w.root / "masks" / "CAM_FRONT")) {
         w.write(e.path(), "{\"width\": 1600, \"height\": 9");
         break;
       }
     },
     kCues, 2, "masks/CAM_FRONT/"},
    {"RenderCuesUnknownScene", "tiny", {}, "render-cues --dataroot {root} --version {version} --scene nosuch --masks oracle --bev {dir}/b.png",
     2, "--scene: no keyframes for scene 'nosuch'"},
    {"RenderCuesUnknownMaskSource", "tiny", {},
     "render-cues --dataroot {root} --version {version} --scene scene-0003 --masks nosuch --bev {dir}/b.png", 2,
     "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"RenderCuesSampleOutOfRange", "tiny", {}, kRenderCues + " --sample 999 --bev {dir}/b.png", 2, "--sample: scene has 10 keyframes"},
    {"RenderCuesBoxOutOfRange", "tiny", {}, kRenderCues + " --box 99999 --bev {dir}/b.png", 2, "--box: 99999 is not an index of the keyframe's"},
    // -1 was the "not given" marker: any negative index picked the box with most cues
    {"RenderCuesBoxNegative", "tiny", {}, kRenderCues + " --box -1 --bev {dir}/b.png", 2, "--box: -1 is not an index of the keyframe's"},
    {"RenderCuesBevHalfWidthZero", "tiny", {}, kRenderCues + " --bev {dir}/b.png --bev-half-m 0", 2, "--bev-half-m"},
    {"RenderCuesBevHalfWidthNan", "tiny", {}, kRenderCues + " --bev {dir}/b.png --bev-half-m nan", 2, "--bev-half-m"},
    {"RenderCuesOutputIsADirectory", "tiny", {}, kRenderCues + " --bev {dir}", 2, "is a directory"},
    {"ConfigDefaultsUnknownComponent", "", {}, "config-defaults nosuch", 2, "unknown component 'nosuch' (known: generator)"},
});

}  // namespace
}  // namespace sot::catalogue
