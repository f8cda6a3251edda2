// Catalogue cases: files that are not what they should be: a directory where a file is expected,
// a pipe instead of a file, an output folder that cannot be written.
#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kEvalTiny = "eval --dataroot {root} --version {version} --split all --categories all --out {dir}/out";

void make_dir(const Workspace& w, const std::string& name) { fs::create_directories(w.dir / name); }

const std::string kGeneratePreset = "generate --preset-file {dir}/p.json --out {dir}/g";

// {dir}/p.json: a one-scene preset with these output.segmentor_sizes (JSON text).
std::function<void(const Workspace&)> preset_file(const std::string& sizes) {
  return [sizes](const Workspace& w) {
    w.write(w.dir / "p.json", R"({"preset": "p", "output": {"scenes": 1, "keyframes_per_scene": 1, "segmentor_sizes": )" + sizes + "}}");
  };
}

const AddCases kFiles({
    {"PredictionsIsADirectory", "tiny", [](const Workspace& w) { make_dir(w, "preds.jsonl"); },
     kEvalTiny + " --predictions {dir}/preds.jsonl", 2, "{dir}/preds.jsonl: is a directory"},
    {"PresetFileIsADirectory", "", [](const Workspace& w) { make_dir(w, "preset.json"); },
     "generate --preset-file {dir}/preset.json --out {dir}/g", 2, "{dir}/preset.json: is a directory"},
    // output.segmentor_sizes of a preset: WxH within the camera images, none twice, the cameras' own among them.
    {"GenerateSegmentorSizeMisspelt", "", preset_file(R"(["1600x900", "800by450"])"), kGeneratePreset, 2,
     "{dir}/p.json: output.segmentor_sizes[1]: expected WIDTHxHEIGHT, e.g. 800x450, got \"800by450\""},
    {"GenerateSegmentorSizeTooLarge", "", preset_file(R"(["1600x900", "3200x1800"])"), kGeneratePreset, 2,
     "{dir}/p.json: output.segmentor_sizes[1]: 3200x1800 is larger than the camera images, 1600x900"},
    {"GenerateSegmentorSizeTwice", "", preset_file(R"(["1600x900", "800x450", "800x450"])"), kGeneratePreset, 2,
     "{dir}/p.json: output.segmentor_sizes[2]: \"800x450\" is given twice"},
    {"GenerateSegmentorSizesWithoutTheCameras", "", preset_file(R"(["800x450"])"), kGeneratePreset, 2,
     "{dir}/p.json: output.segmentor_sizes: must include the cameras' own size 1600x900"},
    {"GenerateSegmentorSizesEmpty", "", preset_file("[]"), kGeneratePreset, 2,
     "{dir}/p.json: output.segmentor_sizes: has 0 elements, expected at least 1"},
    {"PredictionsMissing", "tiny", {}, kEvalTiny + " --predictions {dir}/none.jsonl", 2,
     "{dir}/none.jsonl: cannot open file: No such file or directory"},
    // A pipe is read to its end (a tracker can stream into eval).
    {"PredictionsFromAPipe", "tiny", [](const Workspace& w) { w.gt_predictions("gt.jsonl"); },
     kEvalTiny + " --predictions /dev/stdin --tracker GT", 0, "GT: Car 100.00 / 100.00", false, "{dir}/gt.jsonl"},
    // The output folder's parent cannot be written: the system's reason, before any work.
    {"EvalOutInReadOnlyFolder", "",
     [](const Workspace& w) {
       make_dir(w, "ro");
       fs::permissions(w.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                         fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
     },
     "eval --dataroot {dir}/none --predictions {dir}/p.jsonl --out {dir}/ro/out", 2, "Permission denied", true, "", true},
    {"GenerateOutInReadOnlyFolder", "",
     [](const Workspace& w) {
       make_dir(w, "ro");
       fs::permissions(w.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read |
                                         fs::perms::others_exec);
     },
     "generate --preset tiny --out {dir}/ro/g", 2, "{dir}/ro/g: cannot create the output folder in {dir}/ro: Permission denied",
     true, "", true},
    {"TrackletsJsonInReadOnlyFolder", "handmade",
     [](const Workspace& w) {
       make_dir(w, "ro");
       fs::permissions(w.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read |
                                         fs::perms::others_exec);
       fs::permissions(w.dir, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
       fs::permissions(w.dir.parent_path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
     },
     "tracklets --dataroot {root} --version {version} --json {dir}/ro/fp.json", 2, "{dir}/ro/fp.json: cannot create the output file: Permission denied",
     false, "", true},
});

}  // namespace
}  // namespace sot::catalogue
