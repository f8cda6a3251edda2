// Catalogue cases: `sotbench train` and `sotbench plan --train` (src/training): a bad config file,
// bad keys and absurd values, unusable data or output folders are one error line with exit code 2.
#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kTrain = "train --config {dir}/t.json";

/// A config of the tiny dataset with `extra` members added (or replacing the defaults).
std::function<void(const Workspace&)> config(const std::string& extra) {
  return [extra](const Workspace& w) {
    nlohmann::json j = {{"model", "p2p-lite"},
                        {"out", (w.dir / "run").string()},
                        {"data", {{"dataroot", w.root.string()}, {"version", w.version}, {"split", "val"}, {"max_pairs", 4}}},
                        {"points", 16},
                        {"batch", 2},
                        {"max_steps", 1}};
    if (!extra.empty()) j.merge_patch(nlohmann::json::parse(extra));
    w.write(w.dir / "t.json", j.dump());
  };
}

#if SOTBENCH_HAVE_TORCH
const AddCases kTrainCases({
    {"TrainConfigMissing", "", {}, kTrain, 2, "{dir}/t.json: cannot open file: No such file or directory"},
    {"TrainConfigIsADirectory", "", {}, "train --config {dir}", 2, "is a directory"},
    {"TrainConfigEmpty", "", [](const Workspace& w) { w.write(w.dir / "t.json", ""); }, kTrain, 2, "malformed JSON"},
    {"TrainConfigHuge", "", [](const Workspace& w) { w.write(w.dir / "t.json", std::string(20'000'000, ' ') + "{\"model\": 1"); },
     kTrain, 2, "malformed JSON"},
    {"TrainConfigNotAnObject", "", [](const Workspace& w) { w.write(w.dir / "t.json", "[1, 2]"); }, kTrain, 2, "object"},
    {"TrainUnknownKey", "tiny", config(R"({"modle": "p2p-lite"})"), kTrain, 2, "unknown key 'modle' (did you mean 'model'?)"},
    {"TrainUnknownModel", "tiny", config(R"({"model": "p3p-lite"})"), kTrain, 2, "model: \"p3p-lite\" is not one of: p2p-lite, m2track-lite"},
    {"TrainMissingOut", "tiny", config(R"({"out": null})"), kTrain, 2, "missing field \"out\""},
    // a folder the program did not fill (shipped weights, a user's files) is never trained over
    {"TrainOutNotEmpty", "tiny", [](const Workspace& w) { config("")(w); w.write(w.dir / "run" / "weights.pt", "shipped"); }, kTrain, 2,
     "/run\" is not empty (a new training needs a new or empty folder; choose another out)"},
    {"TrainOutInsideTheDataset", "tiny",
     [](const Workspace& w) {
       config("")(w);
       w.replace_text(w.dir / "t.json", (w.dir / "run").string(), (w.root / "weights").string());
     },
     kTrain, 2, "t.json: out: \"{root}/weights\" is inside the dataset \"{root}\""},
    {"TrainMissingDataroot", "tiny", config(R"({"data": {"dataroot": null}})"), kTrain, 2, "missing field \"dataroot\""},
    {"TrainBatchZero", "tiny", config(R"({"batch": 0})"), kTrain, 2, "batch: 0 is out of range (must be 1..65536)"},
    {"TrainPointsHuge", "tiny", config(R"({"points": 1000000000})"), kTrain, 2, "points: 1000000000 is out of range"},
    {"TrainPointsText", "tiny", config(R"({"points": "many"})"), kTrain, 2, "points: wrong type"},
    {"TrainLrBeyondDouble", "tiny", [](const Workspace& w) {
       config("")(w);
       w.replace_text(w.dir / "t.json", "\"batch\":2", "\"batch\":2,\"lr\":1e999");
     },
     kTrain, 2, "1e999"},
    {"TrainLrTooLarge", "tiny", config(R"({"lr": 5})"), kTrain, 2, "lr: 5 is out of range"},
    {"TrainJitterNegative", "tiny", config(R"({"jitter_xy_m": -1})"), kTrain, 2, "jitter_xy_m: -1 is out of range"},
    {"TrainExactFractionAboveOne", "tiny", config(R"({"exact_fraction": 1.5})"), kTrain, 2, "exact_fraction: 1.5 is out of range"},
    {"TrainBeta1One", "tiny", config(R"({"beta1": 1})"), kTrain, 2, "beta1: 1 is out of range"},
    {"TrainFlipText", "tiny", config(R"({"flip": "yes"})"), kTrain, 2, "flip: wrong type"},
    {"TrainLrFinalNegative", "tiny", config(R"({"lr_final": -1e-3})"), kTrain, 2, "lr_final: -0.001 is out of range"},
    {"TrainThreadsHuge", "tiny", config(R"({"threads": 100000})"), kTrain, 2, "threads: 100000 is out of range"},
    {"TrainUnknownCategory", "tiny", config(R"({"data": {"categories": ["Cat"]}})"), kTrain, 2, "is not one of"},
    {"TrainCueConfigUnknownKey", "tiny", config(R"({"cues": {"config": {"lambdaa": 3}}})"), kTrain, 2,
     "cues.config.lambdaa: unknown key 'lambdaa' (did you mean 'lambda'?)"},
    {"TrainUnknownMaskSource", "tiny", config(R"({"cues": {"masks": "magic"}})"), kTrain, 2,
     "t.json: cues.masks: expected files, files@WxH or oracle, got \"magic\""},
    {"TrainMaskSetMisspelt", "tiny", config(R"({"cues": {"masks": "files@0x0"}})"), kTrain, 2,
     "t.json: cues.masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"files@0x0\""},
    {"TrainMaskSetCocoFile", "tiny", config(R"({"cues": {"masks": "coco:r.json"}})"), kTrain, 2,
     "t.json: cues.masks: expected files, files@WxH or oracle, got \"coco:r.json\""},
    {"TrainDatarootMissing", "tiny", config(R"({"data": {"dataroot": "/nonexistent-sotbench"}})"), kTrain, 2, "/nonexistent-sotbench"},
    {"TrainSplitWithoutPairs", "tiny", config(R"({"data": {"split": "mini_train"}})"), kTrain, 2, "no training pairs"},
    {"TrainUnknownSplit", "tiny", config(R"({"data": {"split": "nosuch"}})"), kTrain, 2, "t.json: data.split: unknown split \"nosuch\""},
    {"TrainOutIsAFile", "tiny", [](const Workspace& w) {
       config("")(w);
       w.write(w.dir / "run", "x");
     },
     kTrain, 2, "exists and is not a folder"},
    {"TrainResumeWithoutCheckpoint", "tiny", [](const Workspace& w) { config("")(w); w.write(w.dir / "run" / "notes.txt", "mine"); },
     kTrain + " --resume", 2, "holds no checkpoint.pt but is not empty (not a training's folder)"},
    // killed before its first checkpoint: --resume starts the training (its dead temporary file goes)
    {"TrainResumeOfATrainingKilledBeforeItsFirstCheckpoint", "tiny",
     [](const Workspace& w) { config("")(w); w.write(w.dir / "run" / "checkpoint.pt.tmp.999999999", "half"); },
     kTrain + " --resume >/dev/null 2>&1 && test -f {dir}/run/weights.pt && test ! -e {dir}/run/checkpoint.pt.tmp.999999999 && echo STARTED", 0,
     "STARTED"},
    {"TrainCorruptCheckpoint", "tiny", [](const Workspace& w) {
       config("")(w);
       w.write(w.dir / "run" / "checkpoint.pt", "garbage");
     },
     kTrain + " --resume", 2, "run/checkpoint.pt: not a torch checkpoint"},
    {"TrainExistingTrainingWithoutResume", "tiny", [](const Workspace& w) {
       config("")(w);
       w.write(w.dir / "run" / "checkpoint.pt", "garbage");
     },
     kTrain, 2, "already holds a training (checkpoint.pt): pass --resume"},
    {"TrainOneStepOnTiny", "tiny", config(""), kTrain, 0, "wrote {dir}/run/weights.pt", false},
    // `sotbench plan --train`: the training's own reader, so the same errors, and what scripts read
    {"PlanTrainConfigMissing", "", {}, "plan --train {dir}/t.json", 2, "{dir}/t.json: cannot open file: No such file or directory"},
    {"PlanTrainConfigIsADirectory", "", {}, "plan --train {dir}", 2, "is a directory"},
    {"PlanTrainUnknownKey", "tiny", config(R"({"modle": "p2p-lite"})"), "plan --train {dir}/t.json", 2,
     "unknown key 'modle' (did you mean 'model'?)"},
    {"PlanTrainLinesWork", "tiny", config(""), "plan --train {dir}/t.json --lines work", 2,
     "--lines: work is a key of experiment configs, and no --config is given"},
    {"PlanTrainLinesOut", "tiny", config(""), "plan --train {dir}/t.json --lines out", 0, "{dir}/run"},
    {"PlanTrainLinesDataroot", "tiny", config(""), "plan --train {dir}/t.json --lines dataroot", 0, "{root}"},
});
#else
const AddCases kTrainCases({
    {"TrainWithoutTorch", "tiny", config(""), kTrain, 2, "train: p2p-lite and m2track-lite are not available: built with"},
    {"PlanTrainWithoutTorch", "tiny", config(""), "plan --train {dir}/t.json", 2, "--train: p2p-lite and m2track-lite are not available"},
});
#endif

}  // namespace
}  // namespace sot::catalogue
