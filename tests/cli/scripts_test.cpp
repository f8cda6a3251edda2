// scripts/reproduce.sh and scripts/bench.sh: --help, and every bad flag is one error line and exit
// code 2 before anything is built or run; the scripts are shellcheck-clean when shellcheck is
// installed (scripts/setup.sh installs it).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::testing::run_command;

// The checkout: tests/data's grandparent.
const fs::path kSource = fs::path(SOTBENCH_TEST_DATA).parent_path().parent_path();

std::string script(const std::string& name) { return "bash " + (kSource / "scripts" / name).string(); }

struct BadFlag {
  std::string name, args, message;
};

void PrintTo(const BadFlag& c, std::ostream* os) { *os << c.name; }

/// A scratch folder: `configs/` with one experiment config a.json (never run: every case fails
/// first), `empty/`, a dataroot `root/` with a version folder and no masks, and a file `f`.
struct Scratch {
  sot::testing::ScratchDir dir{"scripts"};
  Scratch() {
    const fs::path root(dir.str());
    fs::create_directories(root / "configs");
    fs::create_directories(root / "empty");
    fs::create_directories(root / "root" / "v1.0-x");
    std::ofstream(root / "configs" / "a.json") << "{}";
    std::ofstream(root / "f") << "x";
  }
  std::string substitute(std::string text) const {
    for (std::size_t at; (at = text.find("{dir}")) != std::string::npos;) text.replace(at, 5, dir.str());
    return text;
  }
};

class ReproduceBadFlag : public ::testing::TestWithParam<BadFlag> {};

TEST_P(ReproduceBadFlag, IsOneErrorLineAndExitCode2) {
  const Scratch s;
  const auto r = run_command("PAPER_CONFIGS=" + s.dir.str() + "/configs " + script("reproduce.sh") + " " + s.substitute(GetParam().args));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("reproduce.sh: error: " + s.substitute(GetParam().message)), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ReproduceBadFlag,
    ::testing::Values(BadFlag{"UnknownOption", "--bogus", "unknown option '--bogus' (see --help)"},
                      BadFlag{"UnknownPreset", "--preset huge", "--preset 'huge': expected mini or val"},
                      BadFlag{"PresetWithoutValue", "--preset", "--preset needs a value"},
                      BadFlag{"EmptyOut", "--out ''", "--out needs a value"},
                      BadFlag{"MissingDataroot", "--dataroot {dir}/nosuch --version v1.0-trainval", "--dataroot '{dir}/nosuch': no such folder"},
                      BadFlag{"DatarootWithoutVersion", "--dataroot {dir}/root", "--dataroot needs --version"},
                      BadFlag{"VersionWithoutDataroot", "--version v1.0-x", "--version needs --dataroot"},
                      BadFlag{"MissingVersionFolder", "--dataroot {dir}/root --version v1.0-trainval",
                              "--version 'v1.0-trainval': no folder {dir}/root/v1.0-trainval"},
                      BadFlag{"RealDataWithoutMasks", "--dataroot {dir}/root --version v1.0-x", "{dir}/root has no mask files (masks/): give --masks"},
                      BadFlag{"PresetAndDataroot", "--preset mini --dataroot {dir}/root --version v1.0-x", "--preset and --dataroot exclude"},
                      BadFlag{"NegativeThreads", "--threads -1", "--threads '-1': expected 0..1024"},
                      BadFlag{"HugeThreads", "--threads 99999999999999999999", "--threads '99999999999999999999': expected 0..1024"},
                      BadFlag{"ThreadsNotANumber", "--threads two", "--threads 'two': expected 0..1024"},
                      BadFlag{"OnlyWithoutNames", "--only --threads 1", "--only needs at least one experiment name"},
                      BadFlag{"OnlyUnknownExperiment", "--only a nosuch", "--only nosuch: no {dir}/configs/nosuch.json (have: a )"},
                      BadFlag{"UnknownMasks", "--masks weird", "--masks 'weird': expected coco:FILE, png:DIR, files, files@WxH or oracle"},
                      BadFlag{"MasksCocoMissing", "--masks coco:{dir}/nosuch.json", "--masks coco:{dir}/nosuch.json: no such file"},
                      BadFlag{"MasksPngNotAFolder", "--masks png:{dir}/f", "--masks png:{dir}/f: no such folder"},
                      BadFlag{"OutIsAFile", "--out {dir}/f", "--out '{dir}/f': not a folder"},
                      BadFlag{"SlurmZeroShards", "--slurm 0", "--slurm '0': expected a shard count 1..100000"},
                      BadFlag{"SlurmNotANumber", "--slurm many", "--slurm 'many': expected a shard count 1..100000"},
                      BadFlag{"SlurmWithoutValue", "--slurm", "--slurm needs a value"},
                      BadFlag{"SlurmAndResume", "--slurm 2 --resume", "--slurm and --resume exclude each other"}),
    [](const ::testing::TestParamInfo<BadFlag>& p) { return p.param.name; });

TEST(Reproduce, NoExperimentConfigsIsAnError) {
  const Scratch s;
  const auto r = run_command("PAPER_CONFIGS=" + s.dir.str() + "/empty " + script("reproduce.sh"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no experiment configs in " + s.dir.str() + "/empty/"), std::string::npos) << r.output;
}

TEST(Reproduce, ABadConfigStopsItBeforeAnyStepNamingTheKey) {
  // The configs are read by `sotbench plan`, the runner's own reader (the script's inline Python
  // before it counted such a config as 0 frames of work and went on).
  sot::testing::ScratchDir dir("reproduce-bad");
  const fs::path root(dir.str());
  fs::create_directories(root / "configs");
  std::ofstream(root / "configs" / "table1.json") << R"({"dataset": {"version": "v1.0-synth-tiny"}, "trackers": [{"name": "kalman"}], "catgories": []})";
  const fs::path build = fs::path(SOTBENCH_BINARY).parent_path().parent_path().parent_path();
  const auto r = run_command("BUILD_DIR=" + build.string() + " RUNS_DIR=" + dir.str() + "/runs PAPER_CONFIGS=" + dir.str() +
                             "/configs " + script("reproduce.sh") + " --dataroot " + SOTBENCH_TINY_DATASET +
                             " --version v1.0-synth-tiny --threads 2 --out " + dir.str() + "/results 2>&1");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("table1.json: catgories: unknown key 'catgories' (did you mean 'categories'?)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("step 1/"), std::string::npos) << r.output;
}

TEST(Reproduce, HelpNamesEveryFlag) {
  const auto r = run_command(script("reproduce.sh") + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* flag : {"--preset mini|val", "--dataroot D", "--version V", "--masks SRC", "--threads N", "--only NAME", "--out DIR", "--slurm N"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
}

TEST(Bench, HelpAndBadFlags) {
  const Scratch s;
  auto r = run_command(script("bench.sh") + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--skip-slow"), std::string::npos) << r.output;
  const std::pair<std::string, std::string> cases[] = {
      {"--bogus", "unknown option '--bogus' (see --help)"},
      {"--preset huge", "--preset 'huge': expected val or mini"},
      {"--preset", "--preset needs a value"},
      {"--out " + s.dir.str(), "--out '" + s.dir.str() + "': is a folder"},
      {"--dataroot " + s.dir.str() + "/f", "--dataroot '" + s.dir.str() + "/f': not a folder"},
      {"--dataroot", "--dataroot needs a value"},
  };
  for (const auto& [args, message] : cases) {
    r = run_command(script("bench.sh") + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find("bench.sh: error: " + message), std::string::npos) << args << ": " << r.output;
  }
}

TEST(Reproduce, RunsEveryExperimentOnTheTinyDatasetAndPrintsTheTables) {
  // The whole command on the tiny dataset (it has mask files) with one kalman experiment and
  // --masks oracle: the build step (nothing to do), the steps with their counters, the reports,
  // Fig. 1, Fig. 3 and the main table on stdout.
  sot::testing::ScratchDir dir("reproduce");
  const fs::path root(dir.str());
  fs::create_directories(root / "configs");
  // Named table1 so that the Fig. 3 step runs too: it draws the runs p2p-lite/cues-off and
  // p2p-lite-cues/cues-on, here two kalman runs under those labels.
  std::ofstream(root / "configs" / "table1.json") << R"({"dataset": {"version": "v1.0-synth-tiny"}, "split": "val",
    "categories": ["Car", "Pedestrian"], "trackers": [{"name": "kalman", "label": "p2p-lite", "runs_with": ["cues-off"]},
      {"name": "kalman", "label": "p2p-lite-cues", "runs_with": ["cues-on"]}],
    "variants": [{"cues": false}, {"cues": true, "masks": "files"}]})";
  const fs::path build = fs::path(SOTBENCH_BINARY).parent_path().parent_path().parent_path();
  const std::string out = dir / "results";
  const auto r = run_command("BUILD_DIR=" + build.string() + " RUNS_DIR=" + dir.str() + "/runs PAPER_CONFIGS=" + dir.str() +
                             "/configs " + script("reproduce.sh") + " --dataroot " + SOTBENCH_TINY_DATASET +
                             " --version v1.0-synth-tiny --masks oracle --threads 2 --out " + out + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"build: ", "step 1/5: dataset", "step 2/5: fingerprint", "step 3/5: table1 (elapsed", "step 4/5: Fig. 1",
                           "step 5/5: Fig. 3", "### table1 (", "| p2p-lite-cues [cues-on] |", "reproduce: done in"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  for (const char* file : {"table1/report.md", "table1/tables.tex", "table1/results.csv", "table1/results.json", "table1/tracklets.csv.gz",
                           "table1/success_Car.png",
                           "fig1.png", "fig1.json", "fig1.md", "table1-tracklets.png", "fingerprint.json", "claims.md"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / file)) << file;
  EXPECT_FALSE(fs::exists(fs::path(out) / "table1" / "predictions.jsonl"));
  // The claims: Fig. 1 is checked; Table I's claim needs p2p-style rows this config lacks.
  const std::string claims = sot::read_file(fs::path(out) / "claims.md");
  EXPECT_NE(claims.find("| Fig. 1: cues move cars out of the < 50 points bin | **yes** | cars with < 50 points"), std::string::npos) << claims;
  EXPECT_NE(claims.find("(Table I) | **not run** | no row 'p2p-style [cues-off]'"), std::string::npos) << claims;
  EXPECT_NE(r.output.find("== the paper's claims on this data"), std::string::npos) << r.output;
  // --masks reached the run: its records name the oracle masks.
  std::ifstream predictions(dir / "runs/nuscenes/table1/predictions.jsonl");
  const std::string text{std::istreambuf_iterator<char>(predictions), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find(R"("masks":"oracle")"), std::string::npos);
}

TEST(Scripts, ShellcheckClean) {
  if (run_command("command -v shellcheck").exit_code != 0) GTEST_SKIP() << "shellcheck not installed";
  const auto r = run_command("cd " + kSource.string() + " && shellcheck scripts/reproduce.sh scripts/bench.sh scripts/main.sh");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
