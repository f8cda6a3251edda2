// Catalogue cases: `sotbench run`, `sotbench merge` and `sotbench trackers`: bad experiment
// configs (empty, a directory, malformed JSON, unknown keys, wrong types, unknown trackers, huge
// values), absurd options (--threads, --shard) and unusable folders are one error line, exit 2.
#include <string>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kRun = "run --config {dir}/e.json --out {dir}/out";

/// A run folder's run.json (a shard of a run of nothing), for merge cases.
std::function<void(const Workspace&)> shard_folder(const std::string& name, const std::string& shard) {
  return [name, shard](const Workspace& w) {
    const nlohmann::json config = {{"dataset", {{"dataroot", "d"}, {"version", "v"}}}, {"trackers", {{{"name", "kalman"}}}}};
    const nlohmann::json header = {{"sotbench_run", 1}, {"config", config}, {"fingerprint", nlohmann::json::array()},
                                   {"tracklets", 0}, {"shard", shard}};
    w.write(w.dir / name / "run.json", header.dump());
  };
}

const AddCases kRunnerCases({
    {"RunConfigVirtualPointsWithMasks", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "mvp", "masks": "oracle"}]})"), kRun, 2,
     "variants[0].masks: virtual points read from files take no masks"},
    {"RunConfigVirtualPointsWithConfig", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "mvp", "config": {"lambda": 5}}]})"), kRun, 2,
     "variants[0].config: virtual points read from files take no config"},
    {"RunConfigVirtualPointsCuesOff", "tiny", kalman_experiment(R"({"variants": [{"cues": false, "virtual_points": "mvp"}]})"), kRun, 2,
     "a variant with cues off takes no config, masks, resolution or virtual_points"},
    {"RunConfigVirtualPointsUnknown", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "pkl"}]})"), kRun, 2,
     "variants[0].virtual_points: expected generated, mvp or mvp:DIR"},
    {"RunConfigVirtualPointsNoFolder", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "mvp:/no/such"}]})"), kRun, 2,
     "/no/such: variants[0].virtual_points: mvp: needs the folder"},
    {"RunConfigVirtualPointsMissingUnknown", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "mvp", "virtual_points_missing": "skip"}]})"), kRun, 2,
     "virtual_points_missing"},
    {"RunConfigVirtualPointsMinScoreWrongType", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "virtual_points": "mvp", "virtual_points_min_score": "high"}]})"), kRun, 2,
     "virtual_points_min_score"},
    {"RunConfigVirtualPointsMissingWithoutFiles", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "virtual_points_missing": "none"}]})"), kRun, 2,
     "variants[0].virtual_points_missing: applies to virtual points read from files only"},

    {"RunConfigMissing", "", {}, kRun, 2, "e.json: cannot open file"},
    {"RunConfigEmpty", "", [](const Workspace& w) { w.write(w.dir / "e.json", ""); }, kRun, 2, "e.json"},
    {"RunConfigIsADirectory", "", {}, "run --config {dir} --out {dir}/out", 2, "is a directory"},
    {"RunConfigMalformed", "", [](const Workspace& w) { w.write(w.dir / "e.json", "{\"trackers\": [{\"name\": \"kalman\"},"); },
     kRun, 2, "malformed JSON"},
    {"RunConfigNotAnObject", "", [](const Workspace& w) { w.write(w.dir / "e.json", "[1, 2]"); }, kRun, 2, "e.json"},
    {"RunConfigUnknownKey", "tiny", kalman_experiment(R"({"trakers": []})"), kRun, 2, "unknown key 'trakers' (did you mean 'trackers'?)"},
    {"RunConfigUnknownTrackerParameter", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "params": {"prior_sped_mps": 1}}]})"),
     kRun, 2, "trackers[0].params.prior_sped_mps: unknown key 'prior_sped_mps' (did you mean 'prior_speed_mps'?)"},
    {"RunConfigTrackerParameterWrongType", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "params": {"prior_speed_mps": "fast"}}]})"),
     kRun, 2, "trackers[0].params.prior_speed_mps"},
    {"RunConfigTrackerParameterAbsurd", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalman", "params": {"prior_speed_mps": 1e300}}]})"),
     kRun, 2, "out of range"},
    {"RunConfigUnknownTracker", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalmann"}]})"), kRun, 2,
     "trackers[0].name: unknown tracker \"kalmann\" (did you mean 'kalman'?)"},
    {"RunConfigNoTracker", "tiny", kalman_experiment(R"({"trackers": []})"), kRun, 2, "trackers: needs at least one tracker"},
    {"RunConfigTrackersNotAList", "tiny", kalman_experiment(R"({"trackers": "kalman"})"), kRun, 2, "trackers"},
    {"RunConfigSeedWrongType", "tiny", kalman_experiment(R"({"seed": "zero"})"), kRun, 2, "seed"},
    {"RunConfigSeedNegative", "tiny", kalman_experiment(R"({"seed": -1})"), kRun, 2, "seed"},
    {"RunConfigUnknownReference", "tiny", kalman_experiment(R"({"reference": "current_gt"})"), kRun, 2, "reference"},
    {"RunConfigUnknownCueKey", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "config": {"lambdaa": 5}}]})"), kRun, 2,
     "variants[0].config.lambdaa: unknown key 'lambdaa' (did you mean 'lambda'?)"},
    {"RunConfigBadResolution", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "resolution": "99999x99999"}]})"), kRun, 2,
     "variants[0].resolution"},
    {"RunConfigNegativeResolution", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "resolution": "-800x450"}]})"), kRun, 2,
     "variants[0].resolution: expected WIDTHxHEIGHT, e.g. 800x450, got \"-800x450\""},
    {"RunConfigResolutionLargerThanTheImages", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "resolution": "4000x3000"}]})"), kRun, 2,
     "variants[0].resolution: 4000x3000 is larger than the dataset's smallest camera image"},
    // the selection's errors name the config and its key (they named neither, or blamed scene.json)
    {"RunConfigUnknownCategory", "tiny", kalman_experiment(R"({"categories": ["Car", "Carr"]})"), kRun, 2,
     "e.json: categories[1]: unknown tracking category \"Carr\" (Car, Pedestrian"},
    {"RunConfigUnknownSplit", "tiny", kalman_experiment(R"({"split": "vall"})"), kRun, 2, "e.json: split: unknown split \"vall\" (known: all, custom"},
    {"RunConfigUnknownScene", "tiny", kalman_experiment(R"({"scenes": ["scene-0003", "scene-9999"]})"), kRun, 2,
     "e.json: scenes[1]: scene \"scene-9999\" is not in the dataset \"{root}/{version}/scene.json\""},
    // a selection without tracklets said "every tracklet failed" (failed: 0) and left a run folder
    {"RunSelectsNoTracklet", "tiny", kalman_experiment(R"({"split": "mini_train"})"), kRun, 2,
     "e.json: split: the selection (split \"mini_train\", categories all) has no tracklet in {root}"},
    // `sotbench plan`: the same reader, so the same errors, and its own options.
    {"PlanConfigMissing", "", {}, "plan --config {dir}/e.json", 2, "e.json: cannot open file"},
    {"PlanConfigIsADirectory", "", {}, "plan --config {dir}", 2, "is a directory"},
    {"PlanConfigUnknownKey", "tiny", kalman_experiment(R"({"trakers": []})"), "plan --config {dir}/e.json", 2,
     "unknown key 'trakers' (did you mean 'trackers'?)"},
    {"PlanConfigUnknownTracker", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalmann"}]})"), "plan --config {dir}/e.json", 2,
     "trackers[0].name: unknown tracker \"kalmann\""},
    {"PlanLinesUnknown", "tiny", kalman_experiment("{}"), "plan --config {dir}/e.json --lines everything", 2,
     "--lines: unknown key \"everything\""},
    {"PlanLinesWorkNeedsFrames", "tiny", kalman_experiment("{}"), "plan --config {dir}/e.json --lines work", 2,
     "--lines: work needs --frames"},
    {"PlanFramesWithoutDataroot", "", [](const Workspace& w) { w.write(w.dir / "e.json", R"({"trackers": [{"name": "kalman"}]})"); },
     "plan --config {dir}/e.json --frames", 2, "e.json: dataset.dataroot: not given"},
    {"PlanFramesDatarootNotADataset", "tiny", kalman_experiment("{}"), "plan --config {dir}/e.json --frames --dataroot {dir}", 2,
     "table folder not found"},
    {"PlanFramesUnknownSplit", "tiny", kalman_experiment(R"({"split": "vall"})"), "plan --config {dir}/e.json --frames", 2,
     "e.json: split: unknown split \"vall\""},
    // `sotbench cache`: a cache folder's entries of other programs, counted and pruned.
    {"CacheFolderMissing", "", {}, "cache {dir}/nosuch", 2, "{dir}/nosuch: no such cache folder"},
    {"CacheFolderIsAFile", "", [](const Workspace& w) { w.write(w.dir / "f", "x"); }, "cache --prune {dir}/f", 2,
     "{dir}/f: not a folder (a cache is a folder)"},
    {"CacheWithoutFolder", "", {}, "cache --prune", 2, "folders is required"},
    // a subfolder the user cannot read stops the count with an error (it ended the walk silently)
    {"CacheSubfolderUnreadable", "",
     [](const Workspace& w) {
       fs::create_directories(w.dir / "c" / "locked");
       fs::permissions(w.dir / "c", fs::perms::owner_all | fs::perms::others_read | fs::perms::others_exec);
       fs::permissions(w.dir / "c" / "locked", fs::perms::owner_all);
       fs::permissions(w.dir, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
       fs::permissions(w.dir.parent_path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
     },
     "cache {dir}/c", 2, "{dir}/c: cannot read the cache folder: Permission denied", true, "", true},
    {"CachePruneRemovesOtherProgramsEntries", "",
     [](const Workspace& w) { w.write(w.dir / "c" / std::string(32, '0') / "x.cues", "old"); },
     "cache --prune {dir}/c && test ! -e {dir}/c/00000000000000000000000000000000 && echo GONE", 0,
     "{dir}/c: removed 1 entry of other programs (3 bytes); kept this build's 0 entries (0 bytes)\nGONE", false},
    {"RunNotesOtherProgramsEntriesInItsCueCache", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       w.write(w.dir / "cc" / std::string(32, '0') / "x.cues", "old");
     },
     kRun + " --cue-cache {dir}/cc", 0,
     "sotbench: note: the cue cache {dir}/cc holds 1 entry (3 bytes) of other programs (another build, the Python module), "
     "which this one cannot read; `sotbench cache --prune {dir}/cc` removes them", false},
    {"PlanNothingToPlan", "", {}, "plan", 2, "plan: nothing to plan: give --config (experiment configs) or --train"},
    {"PlanTrainLinesOfAnExperimentConfig", "tiny", kalman_experiment("{}"), "plan --config {dir}/e.json --lines out", 2,
     "--lines: out is a key of training configs: give --train without --config"},
    {"PlanWorkOfAConfig", "tiny", kalman_experiment(R"({"variants": [{"cues": false}, {"cues": true}]})"),
     "plan --config {dir}/e.json --frames --lines run_count", 0, "2"},
    {"RunSelectsNoTrackletLeavesNoFolder", "tiny", kalman_experiment(R"({"split": "mini_train"})"),
     kRun + " 2>/dev/null; test -e {dir}/out || echo NOTHING-LEFT", 0, "NOTHING-LEFT"},
    {"TrackletsUnknownCategory", "tiny", {}, "tracklets --dataroot {root} --version {version} --categories Carr", 2,
     "--categories: unknown tracking category \"Carr\""},
    {"TrackletsUnknownScene", "tiny", {}, "tracklets --dataroot {root} --version {version} --scenes scene-9999", 2,
     "--scenes: scene \"scene-9999\" is not in the dataset"},
    {"RunConfigDevZero", "", {}, "run --config /dev/zero --out {dir}/out", 2, "/dev/zero: not a regular file, and it streams more than 64 MiB"},
    // a cache inside the run folder made the run refuse its own --out as not empty
    {"RunTrackCacheInsideOut", "tiny", kalman_experiment("{}"), kRun + " --track-cache {dir}/out/tc", 2,
     "--track-cache: \"{dir}/out/tc\" is inside --out \"{dir}/out\": a cache outlives the run"},
    {"RunCueCacheInsideOut", "tiny", kalman_experiment("{}"), kRun + " --cue-cache {dir}/out", 2, "--cue-cache: \"{dir}/out\" is inside --out"},
    // probed before any work: a cue cache that cannot be made was 36 scored tracker failures
    {"RunCueCacheUnderAFile", "tiny", [](const Workspace& w) { kalman_experiment(R"({"variants": [{"cues": true}]})")(w); w.write(w.dir / "f", "x"); },
     kRun + " --cue-cache {dir}/f/cues", 2, "{dir}/f/cues: cannot create the cue cache folder"},
    // a problem of every tracklet is one error before tracking, not a failure per tracklet with exit 0 under on_error skip
    {"RunExternalStderrLogFolderMissing", "tiny",
     kalman_experiment(R"({"on_error": "skip", "trackers": [{"name": "external", "params": {"command": ["sh"], "stderr_log": "/no/such/folder/log.txt"}}]})"),
     kRun, 2, "trackers[0].params.stderr_log: its folder \"/no/such/folder\" does not exist"},
    // --out '' wrote into the config's output folder
    {"RunOutEmpty", "tiny", kalman_experiment("{}"), "run --config {dir}/e.json --out ''", 2, "--out: empty value"},
    {"RunConfigHugeLabel", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       const std::string label(1 << 20, 'x');
       nlohmann::json j = nlohmann::json::parse(R"({"trackers": [{"name": "kalman"}]})");
       j["trackers"][0]["label"] = label;
       j["dataset"] = {{"dataroot", w.root.string()}, {"version", w.version}};
       w.write(w.dir / "e.json", j.dump());
     },
     kRun, 2, "trackers[0].label: is 1048576 bytes long, the limit is 64"},
    {"RunConfigHugeFile", "",
     [](const Workspace& w) { w.write(w.dir / "e.json", "{\"about\": \"" + std::string(8 << 20, 'a') + "\", \"trackers\": 3}"); }, kRun, 2,
     "trackers"},
    {"RunNoDataroot", "", [](const Workspace& w) { w.write(w.dir / "e.json", R"({"trackers": [{"name": "kalman"}]})"); }, kRun, 2,
     "dataset.dataroot: not given (set it or pass --dataroot)"},
    {"RunCueCacheIsAFile", "tiny",
     [](const Workspace& w) {
       kalman_experiment(R"({"variants": [{"cues": true, "masks": "files"}]})")(w);
       w.write(w.dir / "f", "x");
     },
     kRun + " --cue-cache {dir}/f", 2, "the cue cache must be a folder"},
    {"RunTrackCacheIsAFile", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       w.write(w.dir / "f", "x");
     },
     kRun + " --track-cache {dir}/f", 2, "{dir}/f: the track cache must be a folder"},
    {"RunTrackCacheUnderAFile", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       w.write(w.dir / "f", "x");
     },
     kRun + " --track-cache {dir}/f/cache", 2, "{dir}/f/cache: cannot create the track cache folder: Not a directory"},
    {"RunTrackCacheEmpty", "tiny", kalman_experiment("{}"), kRun + " --track-cache ''", 2, "--track-cache: empty value"},
    {"RunTrackCacheHugeName", "tiny", kalman_experiment("{}"), kRun + " --track-cache {dir}/" + std::string(5000, 'c'), 2,
     "--track-cache: track cache folder name longer than 4095 bytes: \""},
    {"RunTrackCacheComponentTooLong", "tiny", kalman_experiment("{}"), kRun + " --track-cache {dir}/" + std::string(300, 'c'), 2,
     "cannot create the track cache folder: File name too long"},
    // A folder the user cannot write: the system's reason before any work (as an unprivileged user).
    {"RunTrackCacheUnwritable", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       fs::create_directories(w.dir / "ro");
       fs::permissions(w.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read | fs::perms::others_exec);
       fs::permissions(w.dir, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
       fs::permissions(w.dir.parent_path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
     },
     kRun + " --track-cache {dir}/ro", 2, "{dir}/ro: the track cache folder cannot be written ({dir}/ro/.probe-", true, "", true},
    // a cue cache that cannot be written was one scored failure per tracklet and no cues-on row (exit 0)
    {"RunCueCacheUnwritable", "tiny",
     [](const Workspace& w) {
       kalman_experiment(R"({"variants": [{"cues": true}]})")(w);
       fs::create_directories(w.dir / "ro");
       fs::permissions(w.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read | fs::perms::others_exec);
       fs::permissions(w.dir, fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
       fs::permissions(w.dir.parent_path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
     },
     kRun + " --cue-cache {dir}/ro", 2, "{dir}/ro: the cue cache folder cannot be written ({dir}/ro/.probe-", true, "", true},
    {"RunTrackCacheWorks", "tiny", kalman_experiment("{}"), kRun + " --track-cache {dir}/cache", 0, " tracklet x run(s) read from the cache, ",
     false},
    {"RunThreadsAbsurd", "tiny", kalman_experiment("{}"), kRun + " --threads 5000", 2, "--threads: Value 5000 not in range 0 to 1024"},
    {"RunThreadsNegative", "tiny", kalman_experiment("{}"), kRun + " --threads -3", 2, "--threads"},
    {"RunShardIndexTooLarge", "tiny", kalman_experiment("{}"), kRun + " --shard 3/2", 2, "--shard: expected i/N with 0 <= i < N"},
    {"RunShardZeroOfZero", "tiny", kalman_experiment("{}"), kRun + " --shard 0/0", 2, "--shard: expected i/N"},
    {"RunShardNegative", "tiny", kalman_experiment("{}"), kRun + " --shard -1/2", 2, "--shard"},
    {"RunShardLetters", "tiny", kalman_experiment("{}"), kRun + " --shard a/b", 2, "--shard: expected i/N"},
    {"RunShardHuge", "tiny", kalman_experiment("{}"), kRun + " --shard 0/99999999999", 2, "--shard: expected i/N"},
    {"RunOutIsAFile", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       w.write(w.dir / "file", "x");
     },
     "run --config {dir}/e.json --out {dir}/file", 2, "is not a folder"},
    {"RunOutNotEmpty", "tiny", kalman_experiment("{}"), "run --config {dir}/e.json --out {dir}", 2, "is not empty (pass --resume"},
    {"RunConfigEmptyOutput", "tiny", kalman_experiment(R"({"output": ""})"), "run --config {dir}/e.json", 2, "output"},
    {"RunResumeNotARunFolder", "tiny", kalman_experiment("{}"), "run --config {dir}/e.json --out {dir} --resume", 2, "run.json: missing"},
    {"RunPaperFlagGivenAValue", "tiny", kalman_experiment("{}"), kRun + " --paper=papers", 2, "--paper"},
    // --masks SRC replaces the mask files of the cue variants; a config's masks take the same spellings.
    {"RunConfigUnknownMasks", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "masks": "nosuch"}]})"), kRun, 2,
     "e.json: variants[0].masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"RunConfigMasksCocoMissing", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "masks": "coco:nosuch.json"}]})"), kRun, 2,
     "nosuch.json: cannot open file"},
    {"RunConfigMasksWrongType", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "masks": 3}]})"), kRun, 2, "variants[0].masks"},
    {"RunConfigMaskSetMisspelt", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "masks": "files@abc"}]})"), kRun, 2,
     "e.json: variants[0].masks: expected files@WIDTHxHEIGHT, a mask set the generator wrote (e.g. files@800x450), got \"files@abc\""},
    {"RunConfigMaskSetResolutionLarger", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "masks": "files@800x450", "resolution": "1600x900"}]})"), kRun, 2,
     "e.json: variants[0].resolution: resolution 1600x900 is larger than the mask set files@800x450 (masks are resized down from the "
     "set's size, never up)"},
    {"RunConfigMaskSetMissing", "tiny", kalman_experiment(R"({"variants": [{"cues": true, "masks": "files@640x360"}]})"), kRun, 2,
     "{root}/masks@640x360: variants[0].masks: no such mask set folder (the dataset has the mask sets files@800x450 besides masks/)"},
    {"RunMasksMaskSetBelowAVariantsResolution", "tiny",
     kalman_experiment(R"({"variants": [{"cues": true, "masks": "files", "resolution": "1600x900"}]})"), kRun + " --masks files@800x450", 2,
     "{dir}/e.json: --masks: variant cues-on's resolution 1600x900 is larger than the mask set files@800x450 (masks are resized down, "
     "never up)"},
    {"RunMasksUnknown", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks nosuch", 2,
     "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"RunMasksEmpty", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks ''", 2,
     "--masks: empty value"},
    {"RunMasksCocoEmptyName", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks coco:", 2,
     "--masks: expected a file or folder after \"coco:\""},
    {"RunMasksCocoMissingFile", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks coco:{dir}/nosuch.json", 2,
     "{dir}/nosuch.json: cannot open file"},
    {"RunMasksCocoIsADirectory", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks coco:{dir}", 2, "is a directory"},
    {"RunMasksCocoEmptyFile", "tiny",
     [](const Workspace& w) {
       kalman_experiment(R"({"variants": [{"cues": true}]})")(w);
       w.write(w.dir / "r.json", "");
     },
     kRun + " --masks coco:{dir}/r.json", 2, "{dir}/r.json"},
    {"RunMasksCocoHugeGarbage", "tiny",
     [](const Workspace& w) {
       kalman_experiment(R"({"variants": [{"cues": true}]})")(w);
       w.write(w.dir / "r.json", std::string(3 << 20, '{'));
     },
     kRun + " --masks coco:{dir}/r.json", 2, "{dir}/r.json"},
    {"RunMasksPngNotAFolder", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kRun + " --masks png:{dir}/e.json", 2,
     "{dir}/e.json: --masks: png: needs a folder of PNG instance images"},
    {"RunMasksNoVariantReadsMaskFiles", "tiny", kalman_experiment(R"({"variants": [{"cues": false}, {"cues": true, "masks": "oracle"}]})"),
     kRun + " --masks oracle", 2, "e.json: --masks: no cue variant of the config reads the mask files"},
    {"TrackersUnknownOption", "", {}, "trackers --jsn", 2, "--jsn"},
    {"TrackersLists", "", {}, "trackers", 0, "kalman: constant-velocity Kalman filter", false},
    {"TrackersListNestedParameters", "", {}, "trackers", 0, "  search_region.Car.cell_m = 0.1 [m]", false},
    {"MergeNotARunFolder", "", [](const Workspace& w) { w.write(w.dir / "s" / "notes.txt", "x"); }, "merge {dir}/s --out {dir}/m", 2,
     "{dir}/s/run.json: missing: not a run folder"},
    {"MergeNoSuchFolder", "", {}, "merge {dir}/nosuch --out {dir}/m", 2, "no such run folder"},
    {"MergeFolderIsAFile", "", [](const Workspace& w) { w.write(w.dir / "f", "x"); }, "merge {dir}/f --out {dir}/m", 2,
     "is not a folder"},
    {"MergeRunJsonMalformed", "", [](const Workspace& w) { w.write(w.dir / "a" / "run.json", "{"); }, "merge {dir}/a --out {dir}/m", 2,
     "malformed JSON"},
    {"MergeRunJsonBadConfig", "",
     [](const Workspace& w) {
       w.write(w.dir / "a" / "run.json",
               R"({"sotbench_run": 1, "config": {"trackers": [{"name": "nosuch"}]}, "fingerprint": [], "tracklets": 0, "shard": "0/1"})");
     },
     "merge {dir}/a --out {dir}/m", 2, "run.json (config): trackers[0].name: unknown tracker"},
    {"MergeRunJsonUnknownKey", "", [](const Workspace& w) { w.write(w.dir / "a" / "run.json", R"({"sotbench_run": 1, "extra": 2})"); },
     "merge {dir}/a --out {dir}/m", 2, "unknown key 'extra'"},
    // merge has no --resume: its message said to pass one
    {"MergeOutNotEmpty", "", [](const Workspace& w) { shard_folder("a", "0/1")(w); w.write(w.dir / "m" / "x", "x"); },
     "merge {dir}/a --out {dir}/m", 2, "{dir}/m: folder is not empty (it holds \"x\"); merge writes into a new or empty --out"},
    {"MergeMissingShard", "", shard_folder("a", "0/2"), "merge {dir}/a --out {dir}/m", 2, "shards missing: 1/2"},
    {"MergeShardTwice", "",
     [](const Workspace& w) {
       shard_folder("a", "0/2")(w);
       shard_folder("b", "0/2")(w);
     },
     "merge {dir}/a {dir}/b --out {dir}/m", 2, "shard 0/2 given twice"},
    {"MergeShardCountsDiffer", "",
     [](const Workspace& w) {
       shard_folder("a", "0/2")(w);
       shard_folder("b", "1/3")(w);
     },
     "merge {dir}/a {dir}/b --out {dir}/m", 2, "has 2 shards"},
    {"MergeBadShardInRunJson", "", shard_folder("a", "2/1"), "merge {dir}/a --out {dir}/m", 2, "expected i/N"},
    {"MergeNoOut", "", shard_folder("a", "0/1"), "merge {dir}/a", 2, "--out is required"},
});

}  // namespace
}  // namespace sot::catalogue
