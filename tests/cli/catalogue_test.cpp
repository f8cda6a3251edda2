// Runs every case of the bad-input catalogue (catalogue.hpp) against the `sotbench` binary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>

#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/transform.hpp"
#include "tests/cli/catalogue.hpp"
#include "tests/support/run_command.hpp"

namespace sot::catalogue {

std::vector<Case>& cases() {
  static std::vector<Case> list;
  return list;
}

AddCases::AddCases(std::vector<Case> list) {
  for (auto& c : list) cases().push_back(std::move(c));
}

nlohmann::json Workspace::table(const std::string& name) const { return nlohmann::json::parse(read_file(table_path(name))); }

void Workspace::set_table(const std::string& name, const nlohmann::json& records) const {
  write(table_path(name), records.dump(0) + "\n");
}

void Workspace::set_field(const std::string& name, std::size_t index, const std::string& field,
                          const nlohmann::json& value) const {
  nlohmann::json t = table(name);
  ASSERT_LT(index, t.size()) << name;
  t[index][field] = value;
  set_table(name, t);
}

void Workspace::replace_text(const fs::path& file, const std::string& from, const std::string& to) const {
  std::string text = read_file(file.string());
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  write(file, text);
}

void Workspace::write(const fs::path& file, const std::string& bytes) const { write_file_atomically(file.string(), bytes); }

std::string Workspace::gt_predictions(const std::string& name) const {
  const auto dataset = nuscenes::Dataset::open(root.string(), version);
  const auto set = nuscenes::build_tracklets(dataset, {"all", {}});
  std::string text;
  for (const auto& t : set.tracklets) {
    for (const auto& f : t.frames) {
      const auto q = to_wxyz(f.gt_box.orientation);
      nlohmann::json j = {{"tracker", "GT"},
                          {"tracklet_token", t.instance_token.str()},
                          {"sample_token", f.sample_token.str()},
                          {"translation", {f.gt_box.center.x(), f.gt_box.center.y(), f.gt_box.center.z()}},
                          {"size", {f.gt_box.wlh.x(), f.gt_box.wlh.y(), f.gt_box.wlh.z()}},
                          {"rotation", {q[0], q[1], q[2], q[3]}}};
      text += j.dump() + "\n";
    }
  }
  const std::string path = (dir / name).string();
  write_file_atomically(path, text);
  return path;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

namespace {

using sot::testing::kBin;

std::string substitute(std::string text, const Workspace& w) {
  const std::pair<std::string, std::string> keys[] = {{"{root}", w.root.string()}, {"{dir}", w.dir.string()}, {"{version}", w.version}};
  for (const auto& [key, value] : keys) {
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) text.replace(at, key.size(), value);
  }
  return text;
}

/// Whether `output` holds the parts of `expected` between its "{...}" markers, in this order.
bool holds_in_order(const std::string& output, const std::string& expected) {
  static const std::string kAny = "{...}";
  std::size_t from = 0, part = 0;
  while (true) {
    const std::size_t end = expected.find(kAny, part);
    const std::string piece = expected.substr(part, end == std::string::npos ? std::string::npos : end - part);
    const std::size_t at = output.find(piece, from);
    if (at == std::string::npos) return false;
    if (end == std::string::npos) return true;
    from = at + piece.size();
    part = end + kAny.size();
  }
}

TEST(CatalogueMessage, PartsMustAppearInOrder) {
  EXPECT_TRUE(holds_in_order("a.json: token 12: field x", "a.json: token {...}: field x"));
  EXPECT_TRUE(holds_in_order("a.json: token 12: field x", "token"));
  EXPECT_FALSE(holds_in_order("a.json: token 12: field x", "field x{...}a.json"));
  EXPECT_FALSE(holds_in_order("a.json: token 12", "a.json: token {...}: field x"));
}

struct Catalogue : ::testing::TestWithParam<Case> {
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("sotbench_catalogue_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "scratch");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec)) fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir, ec);
  }
};

TEST_P(Catalogue, ExitCodeAndMessage) {
  const Case& c = GetParam();
  Workspace w;
  w.dir = dir / "scratch";
  if (!c.dataset.empty()) {
    const fs::path source = c.dataset == "tiny" ? fs::path(SOTBENCH_TINY_DATASET) : fs::path(SOTBENCH_TEST_DATA) / c.dataset;
    ASSERT_TRUE(fs::is_directory(source)) << source << " (the tiny dataset is made by the ctest fixture cli_tiny_dataset)";
    w.root = dir / "data";
    fs::copy(source, w.root, fs::copy_options::recursive | fs::copy_options::create_hard_links);
    w.version = c.dataset == "tiny" ? "v1.0-synth-tiny" : "v1.0-" + c.dataset;
  }
  if (c.prepare) c.prepare(w);
  if (HasFatalFailure()) return;
  std::string command = kBin + " " + substitute(c.args, w);
  if (c.unprivileged && ::geteuid() == 0) command = "setpriv --reuid=65534 --regid=65534 --clear-groups " + command;
  if (!c.pipe_in.empty()) command = "cat " + substitute(c.pipe_in, w) + " | " + command;
  const auto r = sot::testing::run_command(command);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
  const std::string message = substitute(c.message, w);
  EXPECT_TRUE(holds_in_order(r.output, message)) << "expected: " << message << "\ngot: " << r.output;
  if (c.one_line) {
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  if (c.exit_code != 0) {
    EXPECT_LE(r.output.size(), c.max_output) << r.output.substr(0, 2000);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Catalogue, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace sot::catalogue
