#include "src/core/modules.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

#include "src/core/error.hpp"

#ifndef SOTBENCH_MODULE_DIR
#define SOTBENCH_MODULE_DIR ""
#endif
#ifndef SOTBENCH_MODULES
#define SOTBENCH_MODULES ""
#endif

namespace sot::modules {
namespace {

namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// The folder of the shared object holding this code, when it is not the executable (the Python
// extension module, src/python: its interpreter lives elsewhere).
std::string library_dir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&library_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path lib = fs::canonical(info.dli_fname, ec);
  return ec ? std::string() : lib.parent_path().string();
}

std::vector<std::string> candidates(std::string_view name) {
  const std::string leaf = "lib" + std::string(name) + ".so";
  std::vector<std::string> out;
  const auto add = [&](const std::string& dir) {
    if (dir.empty()) return;
    const std::string p = (fs::path(dir) / leaf).string();
    for (const std::string& c : out)
      if (c == p) return;
    out.push_back(p);
  };
  add(executable_dir());
  add(library_dir());
  add(SOTBENCH_MODULE_DIR);
  return out;
}

struct Loaded {
  std::mutex mutex;
  std::map<std::string, void*, std::less<>> handles;
};
Loaded& loaded() {
  static Loaded l;
  return l;
}

void* handle(std::string_view name) {
  Loaded& l = loaded();
  const std::lock_guard lock(l.mutex);
  if (const auto it = l.handles.find(name); it != l.handles.end()) return it->second;
  const std::string path = file(name);
  if (path.empty()) {
    std::string places;
    for (const std::string& c : candidates(name)) places += (places.empty() ? "" : ", ") + c;
    throw InputError(places, "", "module " + std::string(name) + " not found (it is built with the program: rebuild, or copy it beside the executable)");
  }
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (h == nullptr) {
    const char* why = ::dlerror();
    throw InputError(path, "", std::string("cannot load the module: ") + (why != nullptr ? why : "unknown dlopen error"));
  }
  l.handles.emplace(std::string(name), h);
  return h;
}

}  // namespace

const std::vector<std::string>& built() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    const std::string list = SOTBENCH_MODULES;
    std::size_t begin = 0;
    while (begin < list.size()) {
      std::size_t end = list.find(',', begin);
      if (end == std::string::npos) end = list.size();
      if (end > begin) v.push_back(list.substr(begin, end - begin));
      begin = end + 1;
    }
    return v;
  }();
  return names;
}

std::string file(std::string_view name) {
  for (const std::string& c : candidates(name)) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  return "";
}

void* symbol(std::string_view name, const char* symbol_name) {
  void* h = handle(name);
  ::dlerror();
  void* s = ::dlsym(h, symbol_name);
  if (s == nullptr) {
    throw InputError(file(name), symbol_name, "the module has no such symbol (a module of another sotbench build?)");
  }
  return s;
}

void load_all() {
  for (const std::string& name : built()) {
    try {
      (void)handle(name);
    } catch (const InputError&) {
      // A missing or broken module fails when it is used, with its own error.
    }
  }
}

}  // namespace sot::modules
