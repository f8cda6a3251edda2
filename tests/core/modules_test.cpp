// The module loader (src/core/modules.hpp): a missing or broken module is one InputError naming
// the file, never a crash.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "src/core/modules.hpp"

namespace sot::modules {
namespace {

namespace fs = std::filesystem;

TEST(Modules, AMissingModuleNamesWhereItWasLookedFor) {
  EXPECT_EQ(file("sotbench_no_such_module"), "");
  try {
    (void)symbol("sotbench_no_such_module", "entry");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const fs::path beside_us = fs::read_symlink("/proc/self/exe").parent_path() / "libsotbench_no_such_module.so";
    EXPECT_NE(e.file().find(beside_us.string()), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("not found"), std::string::npos) << e.what();
  }
}

TEST(Modules, AFileThatIsNoSharedObjectIsOneError) {
  const std::string name = "sotbench_test_garbage_" + std::to_string(::getpid());
  const fs::path path = fs::read_symlink("/proc/self/exe").parent_path() / ("lib" + name + ".so");
  std::ofstream(path) << "not an ELF file\n";
  EXPECT_EQ(file(name), path.string());
  try {
    (void)symbol(name, "entry");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.problem().find("cannot load the module"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(Modules, ADirectoryIsNoModule) {
  const std::string name = "sotbench_test_dir_" + std::to_string(::getpid());
  const fs::path path = fs::read_symlink("/proc/self/exe").parent_path() / ("lib" + name + ".so");
  fs::create_directories(path);
  EXPECT_EQ(file(name), "");
  EXPECT_THROW((void)symbol(name, "entry"), InputError);
  fs::remove(path);
}

TEST(Modules, LoadAllIgnoresWhatCannotBeLoaded) { EXPECT_NO_THROW(load_all()); }

}  // namespace
}  // namespace sot::modules
