// Experiment configs (src/runner/experiment_config.hpp): defaults, the config as run reads back
// unchanged, and every bad value is an InputError naming the key path.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_folder.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/input_error.hpp"

namespace {

using sot::runner::read_experiment_config;

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({"dataset": {"dataroot": "d", "version": "v1.0-synth-tiny"}, "trackers": [{"name": "kalman"}]})");
}

/// The error message of reading `j` ("" when it reads).
std::string error_of(const nlohmann::json& j) {
  return sot::testing::input_error_of([&] { (void)read_experiment_config(j, "e.json"); });
}

struct ExperimentConfig : ::testing::Test {
  void SetUp() override { sot::trackers::register_builtin_trackers(); }
};

TEST_F(ExperimentConfig, DefaultsAreTheProtocol) {
  const auto c = read_experiment_config(minimal(), "e.json");
  EXPECT_EQ(c.reference, sot::runner::ReferenceMode::previous_result);
  ASSERT_EQ(c.variants.size(), 1u);
  EXPECT_FALSE(c.variants[0].cues);
  EXPECT_EQ(c.variants[0].label, "cues-off");
  ASSERT_EQ(c.trackers.size(), 1u);
  EXPECT_EQ(c.trackers[0].label, "kalman");
  EXPECT_EQ(c.trackers[0].params["prior_speed_mps"].get<double>(), 0.0);  // normalised: every default spelled out
  EXPECT_EQ(c.on_error, sot::runner::OnError::skip);
  EXPECT_FALSE(c.any_points());
}

TEST_F(ExperimentConfig, ConfigAsRunReadsBackUnchanged) {
  nlohmann::json j = minimal();
  j["trackers"].push_back({{"name", "kalman"}, {"label", "kalman-moving"}, {"params", {{"prior_speed_mps", 2.5}}}});
  j["variants"] = nlohmann::json::parse(R"([{"cues": false}, {"label": "oracle-800", "cues": true, "masks": "oracle",
      "resolution": "800x450", "config": {"lambda": 50, "association": "median"}}])");
  j["seed"] = 7u;  // an unsigned JSON number, as parsed from text (the reader rejects signed ones for uint64)
  const auto c = read_experiment_config(j, "e.json");
  EXPECT_EQ(c.variants[1].masks.width, 800);
  EXPECT_EQ(c.variants[1].masks.height, 450);
  EXPECT_EQ(c.variants[1].config.seed, 7u);  // the experiment's seed, as the block gives none
  EXPECT_EQ(c.variants[1].config.lambda, 50);
  const nlohmann::json as_run = sot::runner::to_json(c);
  EXPECT_EQ(sot::runner::to_json(read_experiment_config(as_run, "run.json")), as_run);
}

// The records' `resolution` variable is the masks': a resolution, else a mask set's size, else native.
TEST_F(ExperimentConfig, MaskSetsAreReadAndNamedInTheVars) {
  nlohmann::json j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"label": "set", "cues": true, "masks": "files@800x450"},
      {"label": "set-resized", "cues": true, "masks": "files@800x450", "resolution": "400x225"},
      {"label": "resized", "cues": true, "masks": "files", "resolution": "800x450"},
      {"label": "native", "cues": true, "masks": "files"}, {"label": "off", "cues": false}])");
  const auto c = read_experiment_config(j, "e.json");
  EXPECT_EQ(c.variants[0].masks.set_width, 800);
  EXPECT_EQ(c.variants[0].masks.width, 0);
  EXPECT_EQ(c.variants[1].masks.width, 400);
  const auto var = [&](std::size_t v, const std::string& name) {
    for (const auto& [n, value] : sot::runner::run_vars(c.trackers[0], c.variants[v], c.reference))
      if (n == name) return value;
    return std::string("(none)");
  };
  EXPECT_EQ(var(0, "masks"), "files@800x450");
  EXPECT_EQ(var(0, "resolution"), "800x450");
  EXPECT_EQ(var(1, "masks"), "files@800x450");
  EXPECT_EQ(var(1, "resolution"), "400x225");
  EXPECT_EQ(var(2, "masks"), "files");
  EXPECT_EQ(var(2, "resolution"), "800x450");
  EXPECT_EQ(var(3, "resolution"), "native");
  EXPECT_EQ(var(4, "resolution"), "-");
  const nlohmann::json as_run = sot::runner::to_json(c);
  EXPECT_EQ(as_run["variants"][0]["masks"], "files@800x450");
  EXPECT_EQ(sot::runner::to_json(read_experiment_config(as_run, "run.json")), as_run);
  // A resolution above the set's is refused by key.
  j["variants"] = nlohmann::json::parse(R"([{"cues": true, "masks": "files@800x450", "resolution": "1600x900"}])");
  EXPECT_EQ(error_of(j), "e.json: variants[0].resolution: resolution 1600x900 is larger than the mask set files@800x450 (masks are "
                         "resized down from the set's size, never up)");
}

TEST_F(ExperimentConfig, ErrorsNameTheKeyPath) {
  const auto expect = [](nlohmann::json j, const std::string& part) {
    const std::string message = error_of(j);
    EXPECT_NE(message.find(part), std::string::npos) << "expected '" << part << "' in: " << message << "\n" << j.dump();
  };
  nlohmann::json j = minimal();
  j["trakers"] = 1;
  expect(j, "unknown key 'trakers' (did you mean 'trackers'?)");
  j = minimal();
  j["trackers"][0]["params"] = {{"prior_speed", 1}};
  expect(j, "trackers[0].params");
  expect(j, "unknown key 'prior_speed'");
  j = minimal();
  j["trackers"][0]["params"] = {{"prior_speed_mps", "fast"}};
  expect(j, "trackers[0].params.prior_speed_mps");
  j = minimal();
  j["trackers"][0]["params"] = {{"prior_speed_mps", 1e9}};
  expect(j, "out of range");
  j = minimal();
  j["trackers"][0]["name"] = "kalmann";
  expect(j, "trackers[0].name: unknown tracker \"kalmann\" (did you mean 'kalman'?)");
  j = minimal();
  j["trackers"] = nlohmann::json::array();
  expect(j, "trackers: needs at least one tracker");
  j = minimal();
  j["trackers"].push_back({{"name", "kalman"}});
  expect(j, "tracker label 'kalman' used twice");
  j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"cues": true, "config": {"lambdaa": 3}}])");
  expect(j, "variants[0].config.lambdaa: unknown key 'lambdaa' (did you mean 'lambda'?)");
  j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"cues": true, "masks": "paint"}])");
  expect(j, "variants[0].masks");
  j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"cues": true, "resolution": "0x0"}])");
  expect(j, "variants[0].resolution");
  j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"cues": false, "config": {}}])");
  expect(j, "takes no config");
  j = minimal();
  j["variants"] = nlohmann::json::parse(R"([{"cues": true}, {"cues": true}])");
  expect(j, "variant label 'cues-on' used twice");
  j = minimal();
  j["reference"] = "current_gt";
  expect(j, "reference");
  j = minimal();
  j["on_error"] = "ignore";
  expect(j, "on_error");
  j = minimal();
  j["seed"] = -1;
  expect(j, "seed");
  j = minimal();
  j["breakdowns"] = {{"range_edges", {30, 10}}};
  expect(j, "breakdowns.range_edges[1]: edges must increase strictly");
  j = minimal();
  j["trackers"][0]["label"] = std::string(100, 'x');
  expect(j, "trackers[0].label: is 100 bytes long, the limit is 64");
  j = minimal();
  j["trackers"][0]["label"] = "a/b";  // the one label rule of the records (contracts::label_problem)
  expect(j, "trackers[0].label: may not hold quotes, backslashes, '/', '[' or ']'");
  j = minimal();
  j["trackers"][0]["label"] = "a ";
  expect(j, "trackers[0].label: may not start or end with a space");
  expect(nlohmann::json::array(), "expected an object");
}

TEST(Shard, ParsesIOfNAndRejectsTheRest) {
  const auto s = sot::runner::Shard::parse("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.owns(4));
  EXPECT_FALSE(s.owns(3));
  for (const char* bad : {"3/2", "2/2", "0/0", "-1/2", "a/b", "1", "", "1/", "/2", "0/1000000", "1/2/3", " 0/2", "0x1/2"})
    EXPECT_THROW((void)sot::runner::Shard::parse(bad), sot::InputError) << bad;
}

}  // namespace
