// Core readers and writers on bad input: directories, pipes, empty scans, long values in
// messages, staged output folders.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/point_cloud.hpp"
#include "src/core/staged_folder.hpp"
#include "tests/support/input_error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

struct BadInput : ::testing::Test {
  const sot::testing::ScratchDir scratch{"core-bad-input"};  // a fresh folder per test, removed after it
  const fs::path dir = scratch.path();
};

std::string message_of(const std::function<void()>& f) { return sot::testing::input_error_of(f); }

TEST(QuoteForError, EscapesControlBytesAndCutsLongValues) {
  EXPECT_EQ(sot::quote_for_error("abc"), "\"abc\"");
  EXPECT_EQ(sot::quote_for_error("a\nb\t\x01\"\\"), "\"a\\nb\\t\\x01\\\"\\\\\"");
  const std::string big(10'000'000, 'x');
  const std::string q = sot::quote_for_error(big);
  EXPECT_EQ(q, "\"" + std::string(80, 'x') + "...\" (10000000 bytes)");
  // A cut never splits a UTF-8 sequence: 79 ASCII bytes then a 2-byte character.
  const std::string utf8 = std::string(79, 'a') + "\xc3\xbc" + "tail";
  EXPECT_EQ(sot::quote_for_error(utf8), "\"" + std::string(79, 'a') + "...\" (85 bytes)");
}

TEST(QuoteForError, KeepsWellFormedUtf8AndEscapesOtherBytes) {
  EXPECT_EQ(sot::quote_for_error("Stra\xc3\x9f" "e \xe2\x82\xac \xf0\x9f\x9a\x97"), "\"Stra\xc3\x9f" "e \xe2\x82\xac \xf0\x9f\x9a\x97\"");
  // A binary header: lone continuation bytes, invalid lead bytes, a truncated sequence, an overlong
  // form and an encoded surrogate are escaped byte by byte.
  EXPECT_EQ(sot::quote_for_error(std::string("\x01\x02\x7f\xfe\xff\x80", 6)), "\"\\x01\\x02\\x7f\\xfe\\xff\\x80\"");
  EXPECT_EQ(sot::quote_for_error("\xc3"), "\"\\xc3\"");
  EXPECT_EQ(sot::quote_for_error("\xc0\xaf"), "\"\\xc0\\xaf\"");
  EXPECT_EQ(sot::quote_for_error("\xed\xa0\x80"), "\"\\xed\\xa0\\x80\"");
  // A long run of continuation bytes is cut where the limit says, not walked back to nothing.
  const std::string q = sot::quote_for_error(std::string(200, '\x80'));
  EXPECT_EQ(q.substr(0, 9), "\"\\x80\\x80");
  EXPECT_EQ(q.size(), 1 + 80 * 4 + 4 + std::string(" (200 bytes)").size());
}

TEST_F(BadInput, ReadFileNamesADirectory) {
  EXPECT_EQ(message_of([&] { sot::read_file(dir.string()); }), dir.string() + ": is a directory (expected a file)");
  EXPECT_EQ(message_of([&] { sot::read_file((dir / "none").string()); }),
            (dir / "none").string() + ": cannot open file: No such file or directory");
}

TEST_F(BadInput, ReadFileStreamsAPipe) {
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string payload(300'000, 'p');  // more than one pipe buffer and one read block
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << payload; });
  const std::string got = sot::read_file(fifo);
  writer.join();
  EXPECT_EQ(got, payload);
}

TEST_F(BadInput, ReadFileStopsAStreamAtItsLimit) {
  EXPECT_EQ(message_of([&] { sot::read_file("/dev/zero", 1 << 20); }),
            "/dev/zero: not a regular file, and it streams more than 1 MiB (a device such as /dev/zero?)");
  // a regular file is read whole whatever the limit (its size is known)
  const std::string big = (dir / "big").string();
  sot::write_file_atomically(big, std::string(3 << 20, 'b'));
  EXPECT_EQ(sot::read_file(big, 1 << 20).size(), std::size_t{3} << 20);
}

TEST_F(BadInput, OnlyDeadWritersTemporariesAreRemoved) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);  // reaped: its pid names no process now
  const std::string dead = std::to_string(child), live = std::to_string(::getpid()), parent = std::to_string(::getppid());
  for (const std::string& name : std::vector<std::string>{"weights.pt.tmp." + dead, "checkpoint.pt.tmp." + live,
                                                          "loss.csv.tmp." + parent, "notes.tmp.x", "plain.txt", "a.tmp."})
    sot::write_file_atomically((dir / name).string(), "x");
  fs::create_directories(dir / ("folder.tmp." + dead) / "inside");
  EXPECT_EQ(sot::remove_dead_temporaries(dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / ("weights.pt.tmp." + dead)));
  EXPECT_FALSE(fs::exists(dir / ("folder.tmp." + dead)));
  for (const std::string& name : std::vector<std::string>{"checkpoint.pt.tmp." + live, "loss.csv.tmp." + parent, "notes.tmp.x",
                                                          "plain.txt", "a.tmp."})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(sot::remove_dead_temporaries((dir / "none").string()), 0);
}

TEST_F(BadInput, PointCloudFileEmptyOrADirectory) {
  const std::string empty = (dir / "empty.pcd.bin").string();
  sot::write_file_atomically(empty, "");
  EXPECT_EQ(message_of([&] { sot::read_pcd_bin(empty); }), empty + ": empty .pcd.bin (0 bytes; a LiDAR scan always has points)");
  fs::create_directories(dir / "scan.pcd.bin");
  EXPECT_NE(message_of([&] { sot::read_pcd_bin((dir / "scan.pcd.bin").string()); }).find("is a directory"), std::string::npos);
}

TEST_F(BadInput, WriteIntoADirectoryOrUnderAFile) {
  fs::create_directories(dir / "taken");
  EXPECT_NE(message_of([&] { sot::write_file_atomically((dir / "taken").string(), "x"); }).find("is a directory"), std::string::npos);
  sot::write_file_atomically((dir / "file").string(), "x");
  EXPECT_NE(message_of([&] { sot::write_file_atomically((dir / "file" / "sub.txt").string(), "x"); }).find("cannot create the output folder"),
            std::string::npos);
}

TEST_F(BadInput, StagedFolderReplacesWholeAndRefusesForeignFiles) {
  const fs::path out = dir / "out";
  const sot::ReplacePolicy reports{false, [](const std::string& n) { return n.rfind("r", 0) == 0; }, "hint"};
  {
    sot::StagedFolder staged(out.string(), reports);
    sot::write_file_atomically(staged.staging() + "/r1", "1");
    sot::write_file_atomically(staged.staging() + "/r2", "2");
    EXPECT_FALSE(fs::exists(out));  // nothing visible before commit
    staged.commit();
  }
  {
    sot::StagedFolder staged(out.string(), reports);
    sot::write_file_atomically(staged.staging() + "/r1", "new");
    staged.commit();
  }
  EXPECT_EQ(sot::read_file((out / "r1").string()), "new");
  EXPECT_FALSE(fs::exists(out / "r2"));  // the earlier run's extra file is gone
  {
    sot::StagedFolder abandoned(out.string(), reports);  // an error before commit: target untouched
    sot::write_file_atomically(abandoned.staging() + "/r1", "lost");
  }
  EXPECT_EQ(sot::read_file((out / "r1").string()), "new");
  sot::write_file_atomically((out / "thesis.tex").string(), "mine");
  EXPECT_EQ(message_of([&] { sot::StagedFolder s(out.string(), reports); }),
            out.string() + ": folder is not empty (it holds \"thesis.tex\"); hint");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // no staging sibling left
}

}  // namespace
