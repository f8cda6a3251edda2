// Catalogue cases: output locations: `generate` refuses a non-empty folder unless --replace,
// checks before any work, and `eval` replaces only a report folder; the one output guard
// (src/app/options.hpp) keeps every command's outputs out of its dataset and the files it reads.
#include <gtest/gtest.h>

#include "tests/cli/catalogue.hpp"
#include "tests/support/run_command.hpp"

namespace sot::catalogue {
namespace {

const AddCases kOutputs({
    {"GenerateIntoNonEmptyFolder", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "notes.txt", "mine\n"); },
     "generate --preset tiny --no-images --out {dir}/g", 2,
     "{dir}/g: folder is not empty (it holds \"notes.txt\"); pass --replace to replace it whole"},
    {"GenerateVersionFolderIsAFile", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "v1.0-synth-tiny", "x"); },
     "generate --preset tiny --no-images --out {dir}/g", 2, "folder is not empty"},
    {"GenerateOutIsAFile", "", [](const Workspace& w) { w.write(w.dir / "g", "x"); },
     "generate --preset tiny --no-images --out {dir}/g", 2, "{dir}/g: exists and is not a folder"},
    {"GenerateReplaceReplacesWhole", "",
     [](const Workspace& w) { w.write(w.dir / "g" / "v1.0-synth-tiny", "x"); },
     "generate --preset tiny --no-images --replace --out {dir}/g >/dev/null && test -d {dir}/g/v1.0-synth-tiny && echo REPLACED && "
     "test -z \"$(ls {dir} | grep partial)\" && echo NO-STAGING-LEFT",
     0, "REPLACED\nNO-STAGING-LEFT", false},
    {"EvalOutHoldsOtherFiles", "tiny",
     [](const Workspace& w) {
       w.gt_predictions("gt.jsonl");
       w.write(w.dir / "out" / "thesis.tex", "mine\n");
     },
     "eval --dataroot {root} --version {version} --split all --categories all --predictions {dir}/gt.jsonl --out {dir}/out", 2,
     "{dir}/out: folder is not empty (it holds \"thesis.tex\"); only a folder of earlier report files is replaced"},
    // The one output guard: no command writes into its dataset or over a file it reads.
    {"RunOutInsideTheDataset", "tiny", kalman_experiment("{}"), "run --config {dir}/e.json --out {root}/runs/a", 2,
     "--out: \"{root}/runs/a\" is inside the dataset \"{root}\": sotbench never writes into what it reads"},
    {"RunOutIsTheConfig", "tiny", kalman_experiment("{}"), "run --config {dir}/e.json --out {dir}/e.json", 2,
     "--out: \"{dir}/e.json\" is --config \"{dir}/e.json\""},
    {"RunTrackCacheInsideTheDataset", "tiny", kalman_experiment("{}"),
     "run --config {dir}/e.json --out {dir}/out --track-cache {root}/tc", 2, "--track-cache: \"{root}/tc\" is inside the dataset"},
    {"RunOutIsTheReplayedPredictions", "tiny",
     [](const Workspace& w) {
       w.gt_predictions("gt.jsonl");
       kalman_experiment(R"({"trackers": [{"name": "replay", "params": {"predictions": ")" + (w.dir / "gt.jsonl").string() + R"("}}]})")(w);
     },
     "run --config {dir}/e.json --out {dir}/gt.jsonl", 2, "--out: \"{dir}/gt.jsonl\" is trackers[0].params.predictions"},
    {"RunExternalStderrLogOverADatasetTable", "tiny",
     [](const Workspace& w) {
       kalman_experiment(R"({"trackers": [{"name": "external", "params": {"command": ["sh"], "stderr_log": ")" +
                         w.table_path("scene").string() + R"("}}]})")(w);
     },
     "run --config {dir}/e.json --out {dir}/out", 2, "trackers[0].params.stderr_log: \"{root}/v1.0-synth-tiny/scene.json\" is inside the dataset"},
    // an existing file is written over only when it is an earlier output of the same kind
    {"StatsJsonOverAConfig", "tiny", [](const Workspace& w) { w.write(w.dir / "e.json", R"({"trackers": [{"name": "kalman"}]})"); },
     "stats --dataroot {root} --version {version} --split all --json {dir}/e.json", 2,
     "{dir}/e.json: --json: exists and is not this command's JSON summary written earlier: sotbench writes over its own outputs only"},
    {"StatsPngOverAUsersFile", "tiny", [](const Workspace& w) { w.write(w.dir / "notes.png", "my notes"); },
     "stats --dataroot {root} --version {version} --split all --png {dir}/notes.png", 2, "{dir}/notes.png: --png: exists and is not a PNG"},
    {"StatsJsonAndPngOverTheirEarlierOutputs", "tiny",
     [](const Workspace& w) {
       const auto r = sot::testing::run_command(sot::testing::kBin + " stats --dataroot " + w.root.string() + " --version " + w.version +
                                                " --split all --json " + (w.dir / "s.json").string() + " --png " + (w.dir / "s.png").string());
       ASSERT_EQ(r.exit_code, 0) << r.output;
     },
     "stats --dataroot {root} --version {version} --split all --json {dir}/s.json --png {dir}/s.png", 0, "wrote {dir}/s.json", false},
    {"TrackletsJsonOverAnotherCommandsSummary", "tiny",
     [](const Workspace& w) { w.write(w.dir / "q.json", R"({"definitions": "cue-quality's", "rows": []})"); },
     "tracklets --dataroot {root} --version {version} --split all --json {dir}/q.json", 2, "exists and is not this command's JSON summary"},
    {"EvalOutInsideTheDataset", "tiny", [](const Workspace& w) { w.gt_predictions("gt.jsonl"); },
     "eval --dataroot {root} --version {version} --split all --predictions {dir}/gt.jsonl --out {root}/{version}", 2,
     "--out: \"{root}/{version}\" is inside the dataset"},
    {"StatsJsonOverADatasetTable", "tiny", {}, "stats --dataroot {root} --version {version} --split all --json {root}/{version}/sample.json",
     2, "--json: \"{root}/{version}/sample.json\" is inside the dataset \"{root}\""},
    {"TrackletsJsonOverADatasetTable", "tiny", {},
     "tracklets --dataroot {root} --version {version} --split all --json {root}/{version}/scene.json", 2, "is inside the dataset"},
    {"CuesJsonInsideTheDataset", "tiny", {}, "cues --dataroot {root} --version {version} --split all --json {root}/cues.json", 2,
     "--json: \"{root}/cues.json\" is inside the dataset"},
    {"CuesCacheInsideTheDataset", "tiny", {}, "cues --dataroot {root} --version {version} --split all --cache {root}/cache", 2,
     "--cache: \"{root}/cache\" is inside the dataset"},
    {"CueQualityJsonInsideTheDataset", "tiny", {},
     "cue-quality --dataroot {root} --version {version} --split all --masks oracle --json {root}/q.json", 2, "--json: \"{root}/q.json\" is inside the dataset"},
    {"RenderCuesImageInsideTheDataset", "tiny", {},
     "render-cues --dataroot {root} --version {version} --scene scene-0003 --image {root}/a.png", 2, "--image: \"{root}/a.png\" is inside the dataset"},
    {"MergeOutInsideAShard", "",
     [](const Workspace& w) {
       const nlohmann::json header = {{"sotbench_run", 1},
                                      {"config", {{"dataset", {{"dataroot", "d"}, {"version", "v"}}}, {"trackers", {{{"name", "kalman"}}}}}},
                                      {"fingerprint", nlohmann::json::array()}, {"tracklets", 0}, {"shard", "0/1"}};
       w.write(w.dir / "a" / "run.json", header.dump());
     },
     "merge {dir}/a --out {dir}/a/merged", 2, "--out: \"{dir}/a/merged\" is inside the shard folder \"{dir}/a\""},
});

}  // namespace
}  // namespace sot::catalogue
