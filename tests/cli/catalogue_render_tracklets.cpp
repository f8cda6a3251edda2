// Catalogue cases: `sotbench render-tracklets`: a missing, garbled or unfinished run folder,
// predictions of another dataset or garbled, an unknown run label or token, absurd --frames and
// --pick, an output path that is a directory or not a .png: one error line naming the file, the
// token or the option, exit code 2. Each case first makes a run folder of the case's copy of the
// tiny dataset written as `sotbench run` writes one (kalman, cues off; or off and on with mask files).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "src/core/atomic_file.hpp"
#include "tests/cli/catalogue.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/nuscenes/tracklets.hpp"

namespace sot::catalogue {
namespace {

const std::string kRenderTracklets = "render-tracklets --run {dir}/run";

/// Writes a finished run folder {dir}/run over the case's dataset as `sotbench run` would for a
/// kalman run that is exactly the ground truth (cues off; `cues`: the config also has a cues-on
/// variant with the mask files), without running anything (the cases stay fast), then applies
/// `edit` to the workspace.
std::function<void(const Workspace&)> run_folder(std::function<void(const Workspace&)> edit = {}, bool cues = false) {
  return [edit, cues](const Workspace& w) {
    nlohmann::json config = {{"dataset", {{"dataroot", w.root.string()}, {"version", w.version}}},
                             {"split", "all"},
                             {"categories", {"all"}},
                             {"trackers", nlohmann::json::array({{{"name", "kalman"}}})}};
    if (cues) config["variants"] = nlohmann::json::parse(R"([{"cues": false}, {"cues": true, "masks": "files"}])");
    const auto dataset = nuscenes::Dataset::open(w.root.string(), w.version);
    const auto set = nuscenes::build_tracklets(dataset, {"all", {}}, nuscenes::taxonomy().tracking_categories);
    nlohmann::json fingerprint = nlohmann::json::array();
    std::istringstream lines(set.fingerprint.to_text());
    for (std::string line; std::getline(lines, line);) fingerprint.push_back(line);
    const nlohmann::json header = {{"sotbench_run", 1}, {"config", config}, {"fingerprint", fingerprint},
                                   {"tracklets", set.tracklets.size()}, {"shard", "0/1"}};
    w.write(w.dir / "run" / "run.json", header.dump(2) + "\n");
    std::string records = read_file(w.gt_predictions("gt.jsonl"));
    const std::string from = "\"tracker\":\"GT\"", to = "\"tracker\":\"kalman\",\"variant\":\"cues-off\"";
    for (auto at = records.find(from); at != std::string::npos; at = records.find(from, at + to.size())) records.replace(at, from.size(), to);
    w.write(w.dir / "run" / "predictions.jsonl", records);
    w.write(w.dir / "run" / "failures.json", R"({"failed": 0, "failures": []})");
    if (edit) edit(w);
  };
}

/// A run folder with only a run.json that reads (no data behind it): for the cases that fail
/// before any data is loaded.
std::function<void(const Workspace&)> run_header(const std::string& shard = "0/1") {
  return [shard](const Workspace& w) {
    const nlohmann::json config = {{"dataset", {{"dataroot", "d"}, {"version", "v"}}}, {"trackers", {{{"name", "kalman"}}}}};
    const nlohmann::json header = {{"sotbench_run", 1}, {"config", config}, {"fingerprint", nlohmann::json::array()},
                                   {"tracklets", 0}, {"shard", shard}};
    w.write(w.dir / "run" / "run.json", header.dump());
  };
}

/// Replaces the n-th line (0-based) of the run's predictions.
std::function<void(const Workspace&)> predictions_line(std::size_t n, std::string line) {
  return [n, line](const Workspace& w) {
    const std::string path = (w.dir / "run" / "predictions.jsonl").string();
    std::string text = read_file(path);
    std::size_t begin = 0;
    for (std::size_t i = 0; i < n; ++i) begin = text.find('\n', begin) + 1;
    text.replace(begin, text.find('\n', begin) - begin, line);
    w.write(path, text);
  };
}

const AddCases kRenderTrackletsCases({
    // The run folder the error cases edit renders as it is (so each error below has its own cause).
    {"RenderTrackletsValidRunRenders", "tiny", run_folder(), kRenderTracklets + " --pick 1 --frames 2 --out {dir}/t.png", 0, "wrote {dir}/t.png", false},
    {"RenderTrackletsRunMissing", "", {}, kRenderTracklets, 2, "{dir}/run: no such run folder"},
    {"RenderTrackletsRunIsAFile", "", [](const Workspace& w) { w.write(w.dir / "run", "x"); }, kRenderTracklets, 2,
     "{dir}/run: is not a folder (expected a run folder)"},
    {"RenderTrackletsRunWithoutRunJson", "", [](const Workspace& w) { w.write(w.dir / "run" / "predictions.jsonl", "x"); }, kRenderTracklets, 2,
     "{dir}/run/run.json: missing: not a run folder"},
    {"RenderTrackletsRunJsonEmpty", "", [](const Workspace& w) { w.write(w.dir / "run" / "run.json", ""); }, kRenderTracklets, 2,
     "{dir}/run/run.json: line 1, column 0: malformed JSON"},
    {"RenderTrackletsRunJsonGarbled", "", [](const Workspace& w) {
       run_header()(w);
       w.replace_text(w.dir / "run" / "run.json", "\"config\"", "\"confg\"");
     },
     kRenderTracklets, 2, "{dir}/run/run.json: confg: unknown key 'confg' (did you mean 'config'?)"},
    {"RenderTrackletsRunJsonHuge", "",
     [](const Workspace& w) { w.write(w.dir / "run" / "run.json", "{\"about\": \"" + std::string(8 << 20, 'a') + "\"}"); },
     kRenderTracklets, 2, "{dir}/run/run.json"},
    {"RenderTrackletsShard", "", run_header("0/2"), kRenderTracklets, 2, "{dir}/run/run.json: shard: is shard 0/2 of a run: merge the shards first"},
    {"RenderTrackletsPredictionsMissing", "", run_header(),
     kRenderTracklets, 2, "{dir}/run/predictions.jsonl: missing: the run is not finished"},
    {"RenderTrackletsPredictionsIsADirectory", "tiny",
     run_folder([](const Workspace& w) {
       std::filesystem::remove(w.dir / "run" / "predictions.jsonl");
       std::filesystem::create_directory(w.dir / "run" / "predictions.jsonl");
     }),
     kRenderTracklets, 2, "{dir}/run/predictions.jsonl: is a directory"},
    {"RenderTrackletsPredictionsEmpty", "tiny", run_folder([](const Workspace& w) { w.write(w.dir / "run" / "predictions.jsonl", ""); }),
     kRenderTracklets, 2, "{dir}/run/predictions.jsonl: no records"},
    {"RenderTrackletsPredictionsGarbled", "tiny", run_folder(predictions_line(2, "{\"tracker\": \"kalman\", ")), kRenderTracklets, 2,
     "{dir}/run/predictions.jsonl: line 3: malformed JSON"},
    {"RenderTrackletsFailuresGarbled", "tiny", run_folder([](const Workspace& w) { w.write(w.dir / "run" / "failures.json", "{\"failed\": \"x\"}"); }),
     kRenderTracklets, 2, "{dir}/run/failures.json: failed: wrong type"},
    {"RenderTrackletsPredictionsOfAnotherDataset", "tiny",
     run_folder(predictions_line(0, R"({"tracker":"kalman","variant":"cues-off","tracklet_token":"0123456789abcdef0123456789abcdef",)"
                                    R"("sample_token":"0123456789abcdef0123456789abcdef","translation":[0,0,0],"size":[1,1,1],"rotation":[1,0,0,0]})")),
     kRenderTracklets, 2, "{dir}/run/predictions.jsonl: line 1: unknown tracklet token 0123456789abcdef0123456789abcdef"},
    {"RenderTrackletsRunOfAnotherDataset", "tiny", run_folder(), kRenderTracklets + " --dataroot {root}-other", 2, "{root}-other"},
    {"RenderTrackletsFingerprintDiffers", "tiny",
     run_folder([](const Workspace& w) {
       nlohmann::json j = nlohmann::json::parse(read_file((w.dir / "run" / "run.json").string()));
       j["fingerprint"][0] = "Dataset: nuScenes v1.0-trainval, split val";
       w.write(w.dir / "run" / "run.json", j.dump(2));
     }),
     kRenderTracklets, 2, "{dir}/run/run.json: fingerprint: differs from the data at {root} (another dataset or version)"},
    {"RenderTrackletsUnknownRun", "tiny", run_folder(), kRenderTracklets + " --runs kalmann/cues-off", 2,
     "{dir}/run/run.json: --runs: unknown run \"kalmann/cues-off\" (runs: kalman/cues-off)"},
    {"RenderTrackletsRunNotLabelSlashVariant", "tiny", run_folder(), kRenderTracklets + " --runs kalman", 2, "--runs: \"kalman\" is not LABEL/VARIANT"},
    {"RenderTrackletsRunTwice", "tiny", run_folder(), kRenderTracklets + " --runs kalman/cues-off kalman/cues-off", 2, "given twice"},
    {"RenderTrackletsUnknownToken", "tiny", run_folder(), kRenderTracklets + " --tracklet 0123456789abcdef0123456789abcdef", 2,
     "{dir}/run/run.json: --tracklet 0123456789abcdef0123456789abcdef: not a tracklet of this run"},
    {"RenderTrackletsTokenNotHex", "tiny", run_folder(), kRenderTracklets + " --tracklet xyz", 2, "--tracklet: \"xyz\" is not a token (1 to 32 hex digits)"},
    {"RenderTrackletsTokenTooLong", "tiny", run_folder(), kRenderTracklets + " --tracklet " + std::string(5000, 'a'), 2, "is not a token"},
    {"RenderTrackletsTokenEmpty", "tiny", run_folder(), kRenderTracklets + " --tracklet ''", 2, "--tracklet: empty value"},
    {"RenderTrackletsFramesHuge", "", {}, kRenderTracklets + " --frames 1000000000000", 2, "--frames"},
    {"RenderTrackletsFramesNotANumber", "", {}, kRenderTracklets + " --frames many", 2, "--frames"},
    {"RenderTrackletsPickNegative", "", {}, kRenderTracklets + " --pick -3", 2, "--pick"},
    {"RenderTrackletsPickHuge", "", {}, kRenderTracklets + " --pick 51", 2, "--pick: Value 51 not in range 1 to 50"},
    {"RenderTrackletsPickAndTracklet", "", run_header(), kRenderTracklets + " --pick 2 --tracklet 01", 2,
     "--pick: give either --tracklet or --pick, not both"},
    {"RenderTrackletsOutIsADirectory", "", run_header(), kRenderTracklets + " --out {dir}", 2, "{dir}: --out: cannot write the output file: is a directory"},
    {"RenderTrackletsOutNotPng", "", run_header(), kRenderTracklets + " --out {dir}/t.jpg", 2, "{dir}/t.jpg: --out: the picture must be a .png file"},
    {"RenderTrackletsOutEmpty", "", run_header(), kRenderTracklets + " --out ''", 2, "--out: empty value"},
    {"RenderTrackletsOutFolderMissing", "", run_header(), kRenderTracklets + " --out {dir}/nosuch/t.png", 2, "cannot write the picture: no folder"},
    {"RenderTrackletsMaskFilesRemoved", "tiny",
     run_folder([](const Workspace& w) { std::filesystem::remove_all(w.root / "masks"); }, true), kRenderTracklets, 2, "{root}/masks/"},
});

}  // namespace
}  // namespace sot::catalogue
