// The learned trackers live in a module loaded when first used (src/core/modules.hpp): a command
// that makes no learned tracker never maps libtorch, and the program identity of the caches counts
// the module whether or not it was used. Each test needs a process that has not loaded the module
// yet, as ctest gives it (one process per test).
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "src/core/modules.hpp"
#include "src/core/program_identity.hpp"
#include "src/trackers/learned/learned.hpp"
#include "src/trackers/learned/module_api.hpp"
#include "src/trackers/registry.hpp"

namespace sot::trackers::learned {
namespace {

bool mapped(const std::string& part) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find(part) != std::string::npos) return true;
  }
  return false;
}

#define SKIP_IF_ALREADY_LOADED()                                                        \
  if (mapped("libsotbench_learned.so")) GTEST_SKIP() << "the module is already loaded in this process (run alone, as ctest does)"

TEST(LearnedModule, LibtorchIsLoadedOnlyWhenALearnedTrackerIsMade) {
  SKIP_IF_ALREADY_LOADED();
  EXPECT_FALSE(mapped("libtorch"));
  register_builtin_trackers();
  const TrackerSpec& spec = registry().at("p2p-lite");
  const nlohmann::json params = spec.normalise(nlohmann::json::object(), "p.json");
  (void)spec.describe();
  EXPECT_FALSE(mapped("libsotbench_learned.so"));
  EXPECT_FALSE(mapped("libtorch"));
  const auto tracker = spec.make(params, "p.json");
  ASSERT_NE(tracker, nullptr);
  EXPECT_TRUE(mapped("libsotbench_learned.so"));
  EXPECT_TRUE(mapped("libtorch_cpu"));
}

TEST(LearnedModule, TheProgramIdentityCountsTheModuleEvenUnused) {
  SKIP_IF_ALREADY_LOADED();
  const Hash128 before_use = compute_program_identity();
  EXPECT_TRUE(mapped("libsotbench_learned.so"));
  EXPECT_TRUE(mapped("libtorch_cpu"));
  (void)make_learned_tracker(ModelKind::m2track_lite, LearnedParams{});
  EXPECT_EQ(compute_program_identity(), before_use);
}

TEST(LearnedModule, TheBuildListsIt) {
  ASSERT_EQ(modules::built().size(), 1u);
  EXPECT_EQ(modules::built()[0], kModuleName);
  EXPECT_NE(modules::file(kModuleName), "");
  EXPECT_EQ(module_api().version, ModuleApi::kVersion);
}

}  // namespace
}  // namespace sot::trackers::learned
