// Catalogue cases: `sotbench slurm`. The config is checked as `sotbench run` checks it and the
// submission's own options (shards, time, memory, CPUs, partition, job name, --out, the sbatch
// program) are checked before anything is written or submitted: one error line, exit 2. Most
// rows use --dry-run, which needs no Slurm; the submission itself is tested against a real
// cluster by tests/slurm/slurm_test.sh.
#include <string>

#include "tests/cli/catalogue.hpp"

namespace sot::catalogue {
namespace {

const std::string kSlurm = "slurm --config {dir}/e.json --shards 2 --out {dir}/s --dry-run";

// An executable script in the case's folder, standing in for sbatch where a row checks what
// `sotbench slurm` does with a submitting program that fails or prints no job id.
std::function<void(const Workspace&)> with_program(const std::string& name, const std::string& body) {
  return [name, body](const Workspace& w) {
    kalman_experiment("{}")(w);
    w.write(w.dir / name, "#!/bin/sh\n" + body + "\n");
    fs::permissions(w.dir / name, fs::perms::owner_all);
  };
}

const AddCases kSlurmCases({
    {"SlurmMergedInsideOut", "tiny", kalman_experiment("{}"), kSlurm + " --merged {dir}/s/all", 2,
     "--merged: \"{dir}/s/all\" is inside --out \"{dir}/s\""},
    {"SlurmMergedNotEmpty", "tiny", [](const Workspace& w) { kalman_experiment("{}")(w); w.write(w.dir / "m" / "x", "x"); },
     kSlurm + " --merged {dir}/m", 2, "{dir}/m"},
    {"SlurmMergedIsAFile", "tiny", [](const Workspace& w) { kalman_experiment("{}")(w); w.write(w.dir / "m", "x"); },
     kSlurm + " --merged {dir}/m", 2, "{dir}/m"},
    // the run's own checks, before anything is submitted
    {"SlurmConfigMissing", "", {}, kSlurm, 2, "e.json: cannot open file"},
    {"SlurmConfigUnknownTracker", "tiny", kalman_experiment(R"({"trackers": [{"name": "kalmann"}]})"), kSlurm, 2,
     "e.json: trackers[0].name: unknown tracker \"kalmann\" (did you mean 'kalman'?)"},
    {"SlurmConfigUnknownKey", "tiny", kalman_experiment(R"({"trakers": []})"), kSlurm, 2, "unknown key 'trakers' (did you mean 'trackers'?)"},
    {"SlurmDatarootNotADataset", "tiny", [](const Workspace& w) { kalman_experiment("{}")(w); w.write(w.dir / "empty" / "notes.txt", "x"); },
     kSlurm + " --dataroot {dir}/empty", 2, "table folder not found"},
    {"SlurmSelectsNoTracklet", "tiny", kalman_experiment(R"({"split": "mini_train"})"), kSlurm, 2,
     "e.json: split: the selection (split \"mini_train\", categories all) has no tracklet in {root}"},
    {"SlurmMasksUnknown", "tiny", kalman_experiment(R"({"variants": [{"cues": true}]})"), kSlurm + " --masks nosuch", 2,
     "--masks: expected files, files@WxH, oracle, coco:FILE or png:DIR, got \"nosuch\""},
    {"SlurmThreadsAbsurd", "tiny", kalman_experiment("{}"), kSlurm + " --threads 5000", 2, "--threads: Value 5000 not in range 0 to 1024"},
    // its own options
    {"SlurmShardsZero", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 0 --out {dir}/s --dry-run", 2,
     "--shards: 0 is not in 1..100000"},
    {"SlurmShardsNegative", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards -2 --out {dir}/s --dry-run", 2, "--shards"},
    {"SlurmShardsLetters", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards two --out {dir}/s --dry-run", 2, "--shards"},
    {"SlurmShardsMissing", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --out {dir}/s --dry-run", 2, "--shards is required"},
    {"SlurmShardsMoreThanTracklets", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 100000 --out {dir}/s --dry-run", 2,
     "e.json: --shards: 100000 shards for {...} tracklets: a shard would be empty"},
    {"SlurmTimeLetters", "tiny", kalman_experiment("{}"), kSlurm + " --time abc", 2, "--time: \"abc\" is not a Slurm time limit above zero"},
    {"SlurmTimeZero", "tiny", kalman_experiment("{}"), kSlurm + " --time 00:00:00", 2, "--time: \"00:00:00\" is not a Slurm time limit"},
    {"SlurmTimeTooManyParts", "tiny", kalman_experiment("{}"), kSlurm + " --time 1:2:3:4", 2, "--time: \"1:2:3:4\" is not a Slurm time limit"},
    {"SlurmCpusPerTaskZero", "tiny", kalman_experiment("{}"), kSlurm + " --cpus-per-task 0", 2, "--cpus-per-task: Value 0 not in range 1 to 1024"},
    {"SlurmCpusPerTaskHuge", "tiny", kalman_experiment("{}"), kSlurm + " --cpus-per-task 99999", 2, "--cpus-per-task"},
    {"SlurmMemNotASize", "tiny", kalman_experiment("{}"), kSlurm + " --mem 8GB", 2, "--mem: \"8GB\" is not a Slurm memory size above zero"},
    {"SlurmMemZero", "tiny", kalman_experiment("{}"), kSlurm + " --mem 0", 2, "--mem: \"0\" is not a Slurm memory size"},
    {"SlurmMemNegative", "tiny", kalman_experiment("{}"), kSlurm + " --mem=-8G", 2, "--mem: \"-8G\" is not a Slurm memory size"},
    {"SlurmPartitionWithSpace", "tiny", kalman_experiment("{}"), kSlurm + " --partition 'debug gpu'", 2,
     "--partition: \"debug gpu\" is not a partition name"},
    {"SlurmJobNameWithSemicolon", "tiny", kalman_experiment("{}"), kSlurm + " --job-name 'a;rm -rf x'", 2,
     "--job-name: \"a;rm -rf x\" is not a job name"},
    {"SlurmEmptyTime", "tiny", kalman_experiment("{}"), kSlurm + " --time ''", 2, "--time: empty value"},
    // the folder of the submission
    {"SlurmOutIsAFile", "tiny", [](const Workspace& w) { kalman_experiment("{}")(w); w.write(w.dir / "f", "x"); },
     "slurm --config {dir}/e.json --shards 2 --out {dir}/f --dry-run", 2, "is not a folder"},
    {"SlurmOutNotEmpty", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 2 --out {dir} --dry-run", 2,
     "folder is not empty (it holds \"e.json\"); slurm writes into a new or empty --out"},
    {"SlurmOutWithPercent", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 2 --out {dir}/a%j --dry-run", 2,
     "--out: \"{dir}/a%j\": Slurm log paths cannot hold a double quote, backslash, % or control byte"},
    {"SlurmOutInsideTheDataset", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 2 --out {root}/runs --dry-run", 2,
     "is inside the dataset \"{root}\": sotbench never writes into what it reads"},
    {"SlurmOutMissing", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 2 --dry-run", 2, "--out is required"},
    // the submitting program
    {"SlurmSbatchNotFound", "tiny", kalman_experiment("{}"), "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/nosuch", 2,
     "--sbatch: cannot run \"{dir}/nosuch\": no such program in PATH"},
    {"SlurmSbatchNotFoundLeavesNoFolder", "tiny", kalman_experiment("{}"),
     "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/nosuch 2>/dev/null; test -e {dir}/s || echo NOTHING-LEFT", 0,
     "NOTHING-LEFT"},
    {"SlurmSbatchFails", "tiny", with_program("sb", "echo 'sbatch: error: invalid partition specified: gpu' >&2; exit 1"),
     "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/sb", 2,
     "{dir}/s/slurm/array.sh: --sbatch: {dir}/sb did not submit the array job (exit code 1): \"sbatch: error: invalid partition specified: gpu\""},
    // a failed first submission takes its scripts back: the folder can be used again
    {"SlurmSbatchFailsLeavesNoFolder", "tiny", with_program("sb", "exit 1"),
     "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/sb 2>/dev/null; test -e {dir}/s || echo NOTHING-LEFT", 0,
     "NOTHING-LEFT"},
    {"SlurmSbatchPrintsNoJobId", "tiny", with_program("sb", "echo 'Submitted batch job 7'"),
     "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/sb", 2, "did not submit the array job (exit code 0): \"Submitted batch job 7\""},
    // the merge job cannot be submitted after the array was: the error names the array's id
    {"SlurmMergeNotSubmitted", "tiny", with_program("sb", "for a; do case $a in --dependency=*) echo 'no dependency' >&2; exit 1;; esac; done; echo 41"),
     "slurm --config {dir}/e.json --shards 2 --out {dir}/s --sbatch {dir}/sb", 2,
     "did not submit the merge job (exit code 1): \"no dependency\" (array job 41 was submitted: cancel it with scancel 41"},
    // --dry-run: the two scripts, nothing written
    {"SlurmDryRunPrintsTheScripts", "tiny", kalman_experiment("{}"), kSlurm + " --threads 3 --time 1:00:00 --mem 2G --partition debug", 0,
     "# {dir}/s/slurm/array.sh\n#!/bin/bash{...}#SBATCH --array=0-1\n#SBATCH --requeue\n{...}#SBATCH --output=\"{dir}/s/slurm/run-%A_%a.out\"\n"
     "#SBATCH --cpus-per-task=3\n#SBATCH --partition=debug\n#SBATCH --time=1:00:00\n#SBATCH --mem=2G\n{...}run --config '{dir}/e.json' "
     "--threads 3 --shard \"$i/2\" --out '{dir}/s/shard-'\"$i\" --resume\n{...}# {dir}/s/slurm/merge.sh{...}"
     "merge '{dir}/s/shard-0' '{dir}/s/shard-1' --out '{dir}/s/merged' --threads 3\n{...}nothing written, nothing submitted",
     false},
    {"SlurmDryRunWritesNothing", "tiny", kalman_experiment("{}"), kSlurm + " >/dev/null && test ! -e {dir}/s && echo NOTHING-WRITTEN", 0,
     "NOTHING-WRITTEN"},
    // a quote in a path is quoted for the shell
    {"SlurmDryRunQuotesPaths", "tiny",
     [](const Workspace& w) {
       kalman_experiment("{}")(w);
       fs::create_directories(w.dir / "it's");
       fs::copy_file(w.dir / "e.json", w.dir / "it's" / "e.json");
     },
     "slurm --config \"{dir}/it's/e.json\" --shards 2 --out \"{dir}/it's/s\" --dry-run", 0,
     "run --config '{dir}/it'\\''s/e.json'{...}--out '{dir}/it'\\''s/s/shard-'\"$i\" --resume", false},
});

}  // namespace
}  // namespace sot::catalogue
