// The reader of np.save'd dicts (src/core/npy_dict.hpp): the files this machine's numpy wrote
// (tests/data/mvp-npy, values in its expected.json), then hostile files built here byte by byte.
#include "src/core/npy_dict.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::npy::Dict;

const std::string kFolder = std::string(SOTBENCH_TEST_DATA) + "/mvp-npy/";

nlohmann::json expected_files() {
  std::ifstream in(kFolder + "expected.json");
  return nlohmann::json::parse(in);
}

// --- a pickle written by hand, for the hostile files ------------------------------------------
struct Pickle {
  std::string b;
  Pickle& op(char c) { return b.push_back(c), *this; }
  Pickle& raw(const std::string& s) { return b += s, *this; }
  Pickle& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<char>(v >> (8 * i)));
    return *this;
  }
  Pickle& proto(int p) { return op('\x80').le(static_cast<std::uint64_t>(p), 1); }
  Pickle& global(const std::string& module, const std::string& name) { return op('c').raw(module + "\n" + name + "\n"); }
  Pickle& text(const std::string& s) { return op('X').le(s.size(), 4).raw(s); }
  Pickle& bytes(const std::string& s) { return op('B').le(s.size(), 4).raw(s); }
  Pickle& integer(std::int64_t v) {
    if (v >= 0 && v < 256) return op('K').le(static_cast<std::uint64_t>(v), 1);
    return op('\x8a').op('\x08').le(static_cast<std::uint64_t>(v), 8);  // LONG1 of 8 bytes
  }
  // dtype(code) with its state, the way numpy pickles it.
  Pickle& dtype(const std::string& code, const std::string& order) {
    global("numpy", "dtype").op('(').text(code).op('\x89').op('\x88').op('t').op('R');
    return op('(').integer(3).text(order).op('N').op('N').op('N').op('J').le(0xffffffff, 4).op('J').le(0xffffffff, 4)
        .integer(code == "O8" ? 63 : 0).op('t').op('b');
  }
  // An ndarray of the given shape, dtype and state data (written by `data`).
  template <class Data>
  Pickle& array(const std::vector<std::int64_t>& shape, const std::string& code, const std::string& order, Data&& data) {
    global("numpy.core.multiarray", "_reconstruct").global("numpy", "ndarray").integer(0).op('\x85').bytes("b").op('\x87').op('R');
    op('(').integer(1).op('(');
    for (const auto d : shape) integer(d);
    op('t').dtype(code, order).op('\x89');
    data(*this);
    return op('t').op('b');
  }
};

std::string npy_header(const std::string& dict_text, int major = 1) {
  std::string header = dict_text;
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  header.append((64 - (8 + len_bytes + header.size() + 1) % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY", 6);
  out.push_back(static_cast<char>(major)), out.push_back('\0');
  for (std::size_t i = 0; i < len_bytes; ++i) out.push_back(static_cast<char>(header.size() >> (8 * i)));
  return out + header;
}
const std::string kObjectHeader = "{'descr': '|O', 'fortran_order': False, 'shape': (), }";

// A whole file: np.save of {key: <value>}, where `value` pushes the value's pickle.
template <class Value>
std::string dict_file(const std::string& key, Value&& value, int protocol = 3) {
  Pickle p;
  p.proto(protocol).array({}, "O8", "|", [&](Pickle& q) {
    q.op(']').op('}').op('(').text(key);
    value(q);
    q.op('u').op('a');
  });
  return npy_header(kObjectHeader) + p.op('.').b;
}

std::string error_of(const std::string& bytes) {
  return sot::testing::input_error_of([&] { sot::npy::parse_npy_dict(bytes, "hostile.npy"); });
}

std::string read_bytes(const std::string& name) { return sot::read_file(kFolder + name); }

// --- numpy's files ------------------------------------------------------------------------------

TEST(NpyDictFiles, EveryFileNumpyWroteGivesItsExpectedArraysExactly) {
  const nlohmann::json files = expected_files();
  ASSERT_EQ(files.size(), 16u);
  for (const auto& [name, want] : files.items()) {
    SCOPED_TRACE(name);
    const Dict d = sot::npy::read_npy_dict(kFolder + name);
    std::vector<std::string> keys;
    for (const auto& [key, a] : d.arrays) keys.push_back(key);
    std::vector<std::string> want_keys;
    for (const auto& [key, a] : want["arrays"].items()) want_keys.push_back(key);
    EXPECT_EQ(keys, want_keys);
    EXPECT_EQ(d.other_keys, want["other_keys"].get<std::vector<std::string>>());
    for (const auto& [key, a] : want["arrays"].items()) {
      SCOPED_TRACE(key);
      if (!d.arrays.count(key)) continue;
      const sot::npy::Array& got = d.arrays.at(key);
      EXPECT_EQ(got.shape, a["shape"].get<std::vector<std::int64_t>>());
      EXPECT_EQ(std::string(1, got.kind), a["kind"].get<std::string>());
      EXPECT_EQ(got.item_bytes, a["item_bytes"].get<int>());
      EXPECT_EQ(got.size(), got.values.size());
      EXPECT_EQ(got.values, a["values"].get<std::vector<double>>());  // exact, element by element
    }
  }
}

TEST(NpyDictFiles, TheReleaseFileHasTheThreeArraysOfTheMvcTrackLayout) {
  const Dict d = sot::npy::read_npy_dict(kFolder + "release.npy");
  ASSERT_EQ(d.arrays.size(), 3u);
  EXPECT_TRUE(d.other_keys.empty());
  const auto& v = d.arrays.at("virtual_points");
  EXPECT_EQ(v.shape, (std::vector<std::int64_t>{5, 14}));
  EXPECT_EQ(v.kind, 'f');
  EXPECT_EQ(v.item_bytes, 4);
  for (std::int64_t i = 0; i < 5; ++i) {  // the script's one-hot: class i % 10, in columns 3..12
    for (std::int64_t c = 0; c < 10; ++c) EXPECT_EQ(v.values[static_cast<std::size_t>(i * 14 + 3 + c)], c == i % 10 ? 1.0 : 0.0);
  }
  EXPECT_EQ(d.arrays.at("real_points").shape, (std::vector<std::int64_t>{4, 15}));
  const auto& idx = d.arrays.at("real_points_indice");
  EXPECT_EQ(idx.shape, (std::vector<std::int64_t>{4}));
  EXPECT_EQ(idx.kind, 'i');
  EXPECT_EQ(idx.item_bytes, 8);
}

TEST(NpyDictFiles, FormatVersionsProtocolsAndNumpy2NamesGiveTheSameArrays) {
  const Dict base = sot::npy::read_npy_dict(kFolder + "release.npy");
  for (const char* name : {"version2.npy", "version3.npy", "protocol2.npy", "protocol4.npy", "protocol5.npy"}) {
    SCOPED_TRACE(name);
    const Dict d = sot::npy::read_npy_dict(kFolder + name);
    ASSERT_EQ(d.arrays.size(), 3u);
    for (const auto& [key, a] : base.arrays) EXPECT_EQ(d.arrays.at(key).values, a.values);
  }
  // The same dict, C order and Fortran order (both the BUILD state and protocol 5's _frombuffer).
  const Dict f = sot::npy::read_npy_dict(kFolder + "fortran.npy"), f5 = sot::npy::read_npy_dict(kFolder + "protocol5_fortran.npy");
  for (const auto& [key, a] : f.arrays) EXPECT_EQ(f5.arrays.at(key).values, a.values);
  const std::string numpy2 = read_bytes("numpy2.npy");
  EXPECT_NE(numpy2.find("numpy._core.multiarray"), std::string::npos);
  EXPECT_EQ(numpy2.find("numpy.core"), std::string::npos);
  const Dict n2 = sot::npy::read_npy_dict(kFolder + "numpy2.npy"), n1 = sot::npy::read_npy_dict(kFolder + "extra_keys.npy");
  EXPECT_EQ(n2.other_keys, n1.other_keys);
  for (const auto& [key, a] : n1.arrays) EXPECT_EQ(n2.arrays.at(key).values, a.values);
}

TEST(NpyDictFiles, EveryTruncationOfAValidFileIsAnInputError) {
  for (const char* name : {"release.npy", "protocol2_extra_keys.npy", "protocol5.npy", "version3.npy", "numpy2.npy"}) {
    const std::string bytes = read_bytes(name);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const std::string message = error_of(bytes.substr(0, n));
      ASSERT_NE(message, sot::testing::kNoError) << name << " cut to " << n << " bytes";
      ASSERT_NE(message.find("hostile.npy"), std::string::npos) << message;
    }
    EXPECT_EQ(error_of(bytes), sot::testing::kNoError);
  }
}

TEST(NpyDictFiles, TrailingBytesAfterThePickleAreRefused) {
  const std::string message = error_of(read_bytes("release.npy") + "x");
  EXPECT_NE(message.find("1 bytes after the pickle's STOP"), std::string::npos) << message;
}

// --- the header ---------------------------------------------------------------------------------

TEST(NpyDictHeader, KeyOrderQuotesAndPaddingVariantsAreRead) {
  const std::string pickle = read_bytes("release.npy").substr(128);
  for (const std::string h : {"{'descr': '|O', 'fortran_order': False, 'shape': (), }",
                              "{\"shape\": (), \"descr\": \"|O\", \"fortran_order\": False}",
                              "{'fortran_order':False,'descr':'|O','shape':()}"}) {
    SCOPED_TRACE(h);
    for (int major : {1, 2, 3}) EXPECT_EQ(error_of(npy_header(h, major) + pickle), sot::testing::kNoError);
    EXPECT_EQ(error_of(std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(h.size() + 1) + '\0' + h + "\n" + pickle),
              sot::testing::kNoError);  // no padding
  }
}

TEST(NpyDictHeader, APlainNumericNpyOrAnotherVersionIsOneClearError) {
  const std::string numeric = npy_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }") + std::string(8, '\0');
  EXPECT_NE(error_of(numeric).find("descr \"<f4\": a plain numeric .npy, not np.save of a dict"), std::string::npos) << error_of(numeric);
  std::string v4 = read_bytes("release.npy");
  v4[6] = '\x04';
  EXPECT_NE(error_of(v4).find(".npy format version 4.0 is not read"), std::string::npos);
  EXPECT_NE(error_of("PK\x03\x04 a zip").find("not a .npy file"), std::string::npos);
  const std::string shaped = npy_header("{'descr': '|O', 'fortran_order': False, 'shape': (2,), }");
  EXPECT_NE(error_of(shaped).find("not the 0-d one"), std::string::npos);
  const std::string extra_key = npy_header("{'descr': '|O', 'fortran_order': False, 'shape': (), 'x': 1}");
  EXPECT_NE(error_of(extra_key).find("unexpected or repeated key \"x\""), std::string::npos);
  std::string huge = std::string("\x93NUMPY\x02\x00", 8);
  huge += std::string("\xff\xff\xff\x7f", 4);
  EXPECT_NE(error_of(huge).find("over the bound of 10000 bytes"), std::string::npos);
}

// --- hostile pickles ------------------------------------------------------------------------------

TEST(NpyDictHostile, AnyOtherGlobalIsRefusedAndNothingRuns) {
  const sot::testing::ScratchDir scratch("npy-hostile");
  const std::string marker = scratch / "ran";
  for (const auto& global : std::vector<std::pair<std::string, std::string>>{
           {"posix", "system"}, {"os", "system"}, {"builtins", "eval"}, {"subprocess", "Popen"}, {"numpy", "load"}}) {
    const std::string &module = global.first, &name = global.second;  // (clang before 16 captures no structured bindings)
    SCOPED_TRACE(module + "." + name);
    // The callable as the value of a key, and as the pickle's top object.
    const std::string in_dict = dict_file("virtual_points", [&](Pickle& q) {
      q.global(module, name).text("touch " + marker).op('\x85').op('R');
    });
    const std::string top = npy_header(kObjectHeader) + Pickle().proto(3).global(module, name).text("touch " + marker).op('\x85').op('R').op('.').b;
    for (const std::string& bytes : {in_dict, top}) {
      const std::string message = error_of(bytes);
      EXPECT_NE(message.find("global \"" + module + "." + name + "\" is not allowed"), std::string::npos) << message;
    }
  }
  EXPECT_FALSE(fs::exists(marker));
}

TEST(NpyDictHostile, OpcodesOutsideTheFormatAreRefused) {
  const auto with = [](const std::string& op) { return dict_file("k", [&](Pickle& q) { q.raw(op); }); };
  EXPECT_NE(error_of(with("\x97")).find("out-of-band buffer"), std::string::npos);  // NEXT_BUFFER
  EXPECT_NE(error_of(with("\x98")).find("out-of-band buffer"), std::string::npos);  // READONLY_BUFFER
  EXPECT_NE(error_of(with("\x81")).find("opcode NEWOBJ is not part of this format"), std::string::npos);
  EXPECT_NE(error_of(with("ios\nsystem\n")).find("opcode INST is not part of this format"), std::string::npos);
  EXPECT_NE(error_of(with("P0\n")).find("opcode PERSID"), std::string::npos);
  EXPECT_NE(error_of(with("\xff")).find("unknown opcode 0xff"), std::string::npos);
  EXPECT_NE(error_of(npy_header(kObjectHeader) + Pickle().proto(1).op('N').op('.').b).find("pickle protocol 1 is not read"), std::string::npos);
}

TEST(NpyDictHostile, ARecursiveListThroughTheMemoIsRefused) {
  const std::string bytes = dict_file("k", [](Pickle& q) { q.op(']').op('q').le(200, 1).op('h').le(200, 1).op('a'); });
  EXPECT_NE(error_of(bytes).find("a recursive list (it contains itself through the memo)"), std::string::npos) << error_of(bytes);
  // The dict itself inside its own value.
  const std::string self = npy_header(kObjectHeader) + [] {
    Pickle p;
    p.proto(3).array({}, "O8", "|", [](Pickle& q) { q.op(']').op('}').op('q').le(7, 1).op('(').text("me").op('h').le(7, 1).op('u').op('a'); });
    return p.op('.').b;
  }();
  EXPECT_NE(error_of(self).find("a recursive dict"), std::string::npos) << error_of(self);
}

TEST(NpyDictHostile, NestingIsBoundedAtItsDocumentedDepth) {
  const auto nested = [](int lists) {  // the dict is level 1, its value's lists levels 2..lists+1
    return dict_file("k", [&](Pickle& q) {
      for (int i = 0; i < lists; ++i) q.op(']');
      for (int i = 1; i < lists; ++i) q.op('a');
    });
  };
  EXPECT_EQ(error_of(nested(sot::npy::kMaxNesting - 1)), sot::testing::kNoError);
  EXPECT_NE(error_of(nested(sot::npy::kMaxNesting)).find("nested deeper than 16"), std::string::npos);
  EXPECT_NE(error_of(nested(100000)).find("nested deeper than 16"), std::string::npos);
  // Deep through a shared part: a list reached again after it was checked still counts its height.
  const std::string shared = dict_file("k", [&](Pickle& q) {
    q.op(']').op('(');
    for (int i = 0; i < sot::npy::kMaxNesting - 2; ++i) q.op(']');
    for (int i = 1; i < sot::npy::kMaxNesting - 2; ++i) q.op('a');
    q.op('q').le(50, 1);                          // the deep chain, 14 lists, checked first at level 3
    q.op(']').op(']').op('h').le(50, 1).op('a').op('a');  // then reached at level 5
    q.op('e');
  });
  EXPECT_NE(error_of(shared).find("nested deeper than 16"), std::string::npos) << error_of(shared);
}

TEST(NpyDictHostile, MemoIndicesThatWereNeverStoredAreRefused) {
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('h').le(99, 1); })).find("memo index 99 was never stored"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('j').le(0xffffffff, 4); })).find("memo index 4294967295"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.raw("g12x\n"); })).find("not a decimal number"), std::string::npos);
}

TEST(NpyDictHostile, ShapesAreCheckedAgainstTheBytesPresentBeforeAnyAllocation) {
  const auto array_file = [](const std::vector<std::int64_t>& shape, const std::string& code, const std::string& data) {
    return dict_file("virtual_points", [&](Pickle& q) { q.array(shape, code, "<", [&](Pickle& r) { r.bytes(data); }); });
  };
  EXPECT_EQ(error_of(array_file({2}, "f4", std::string(8, '\0'))), sot::testing::kNoError);
  // 2^40 elements with 8 bytes of data; and 2^62 x 2^62 (the product overflows 64 bits).
  EXPECT_NE(error_of(array_file({std::int64_t{1} << 20, std::int64_t{1} << 20}, "f8", std::string(8, '\0'))).find("has more elements than its data holds"),
            std::string::npos);
  EXPECT_NE(error_of(array_file({std::int64_t{1} << 62, std::int64_t{1} << 62}, "u1", std::string(8, '\0'))).find("has more elements than its data holds"),
            std::string::npos);
  EXPECT_NE(error_of(array_file({3}, "f4", std::string(8, '\0'))).find("shape (3,) has more elements than its data holds (8 bytes of 4-byte items)"),
            std::string::npos);
  EXPECT_NE(error_of(array_file({2}, "f4", std::string(10, '\0'))).find("needs 8 bytes, the data has 10"), std::string::npos);
  EXPECT_NE(error_of(array_file({1}, "f4", std::string(8, '\0'))).find("needs 4 bytes, the data has 8"), std::string::npos);
  EXPECT_NE(error_of(array_file({-1}, "f4", "")).find("negative"), std::string::npos);
  EXPECT_EQ(error_of(array_file({std::int64_t{1} << 62, 0}, "f4", "")), sot::testing::kNoError);  // zero elements
  EXPECT_NE(error_of(array_file({2}, "U4", std::string(32, '\0'))).find("dtype \"U4\" is not read"), std::string::npos);
}

TEST(NpyDictHostile, IntegersBeyondTwoToThe53AreRefusedNotRounded) {
  const auto int64_file = [](std::int64_t v) {
    std::string data(8, '\0');
    std::memcpy(data.data(), &v, 8);
    return dict_file("real_points_indice", [&](Pickle& q) { q.array({1}, "i8", "<", [&](Pickle& r) { r.bytes(data); }); });
  };
  const std::int64_t two53 = std::int64_t{1} << 53;
  EXPECT_EQ(sot::npy::parse_npy_dict(int64_file(-two53), "x").arrays.at("real_points_indice").values, std::vector<double>{-9007199254740992.0});
  EXPECT_NE(error_of(int64_file(two53 + 1)).find("beyond 2^53 (9007199254740993)"), std::string::npos);
  EXPECT_NE(error_of(int64_file(-two53 - 1)).find("beyond 2^53"), std::string::npos);
}

TEST(NpyDictHostile, DeclaredLengthsBeyondTheFileAreRefused) {
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('\x8d').le(std::uint64_t{1} << 62, 8).raw("abc"); })).find("truncated: 4611686018427387904 bytes declared"),
            std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('\x96').le(~std::uint64_t{0}, 8); })).find("bytes declared"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('\x95').le(std::uint64_t{1} << 40, 8); })).find("the frame declares"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.op('X').le(2, 4).raw("\xff\xfe"); })).find("not valid UTF-8"), std::string::npos);
}

TEST(NpyDictHostile, DataReusedManyTimesIsBoundedByTheFileSize) {
  // One 64 KiB bytes object, memoized, given as the data of 100 arrays: 6.4 MB of values from a
  // 64 KiB file is refused.
  const std::string reuse = [] {
    Pickle p;
    p.proto(3).array({}, "O8", "|", [](Pickle& q) {
      q.op(']').op('}').op('(').text("list").op(']').op('(');
      for (int i = 0; i < 100; ++i) {
        q.array({1 << 14}, "f4", "<", [&](Pickle& r) {
          if (i == 0) r.bytes(std::string(1 << 16, '\0')).op('q').le(90, 1);
          else r.op('h').le(90, 1);
        });
      }
      q.op('e').op('u').op('a');
    });
    return npy_header(kObjectHeader) + p.op('.').b;
  }();
  EXPECT_NE(error_of(reuse).find("decodes more data than the file holds (one buffer used again and again)"), std::string::npos)
      << error_of(reuse);
  // The same with protocol 2's bytes: one 64 KiB text given to _codecs.encode 100 times.
  const std::string reencode = dict_file("list", [](Pickle& q) {
    q.op(']').op('(');
    q.global("_codecs", "encode").op('q').le(92, 1).text(std::string(1 << 16, 'a')).op('q').le(91, 1).text("latin1").op('q').le(93, 1).op('\x86').op('R');
    for (int i = 1; i < 100; ++i) q.op('h').le(92, 1).op('h').le(91, 1).op('h').le(93, 1).op('\x86').op('R');
    q.op('e');
  }, 2);
  EXPECT_NE(error_of(reencode).find("decodes more data than the file holds (_codecs.encode of one text again and again)"), std::string::npos)
      << error_of(reencode);
}

TEST(NpyDictHostile, NonDictContentsAreOneClearError) {
  const std::string list_in_array = npy_header(kObjectHeader) + [] {
    Pickle p;
    p.proto(3).array({}, "O8", "|", [](Pickle& q) { q.op(']').op(']').op('a'); });
    return p.op('.').b;
  }();
  EXPECT_NE(error_of(list_in_array).find("the object array holds a list, not a dict"), std::string::npos);
  const std::string bare_dict = npy_header(kObjectHeader) + Pickle().proto(3).op('}').op('.').b;
  EXPECT_NE(error_of(bare_dict).find("the pickled object is a dict, not the 0-d object array"), std::string::npos);
  const std::string int_key = npy_header(kObjectHeader) + [] {
    Pickle p;
    p.proto(3).array({}, "O8", "|", [](Pickle& q) { q.op(']').op('}').integer(1).op('N').op('s').op('a'); });
    return p.op('.').b;
  }();
  EXPECT_NE(error_of(int_key).find("a key of the dict is a int, not a string"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.global("numpy", "ndarray"); })).find("a global as a value"), std::string::npos);
  EXPECT_NE(error_of(dict_file("k", [](Pickle& q) { q.global("numpy", "ndarray").op(')').op('R'); })).find("REDUCE of numpy.ndarray"), std::string::npos);
}

// --- files on disk ------------------------------------------------------------------------------

TEST(NpyDictRead, MissingDirectoryEmptyAndOversizedFilesNameTheFile) {
  const sot::testing::ScratchDir scratch("npy-read");
  const auto message = [](const std::string& path) {
    return sot::testing::input_error_of([&] { sot::npy::read_npy_dict(path); });
  };
  EXPECT_NE(message(scratch / "missing.npy").find("missing.npy"), std::string::npos);
  EXPECT_NE(message(scratch / "missing.npy").find("cannot open file"), std::string::npos);
  EXPECT_NE(message(scratch.str()).find("is a directory"), std::string::npos);
  { std::ofstream(scratch / "empty.npy"); }
  EXPECT_NE(message(scratch / "empty.npy").find("empty file"), std::string::npos);
  // A sparse file one byte over the bound: refused from its size, before any byte is read.
  { std::ofstream(scratch / "big.npy"); }
  fs::resize_file(scratch / "big.npy", sot::npy::kMaxFileBytes + 1);
  const std::string big = message(scratch / "big.npy");
  EXPECT_NE(big.find("big.npy"), std::string::npos);
  EXPECT_NE(big.find("1073741825 bytes is larger than the 1024 MiB"), std::string::npos) << big;
}

}  // namespace
