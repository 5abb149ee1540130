// The byte-level reader and writer (safetensors.hpp): layout, validation of hostile files, atomic
// writes. No LibTorch here; tensor_io is tested in test_tensor_io.cpp.
#include <signal.h>
#include <sys/resource.h>

#include <random>

#include "st_test_util.hpp"
#include "vtla/core/safetensors.hpp"

namespace vtla::test {
namespace {

using Format = ScratchDir;

std::string f32_bytes(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

TEST(SafetensorsDtype, NamesSizesAndParsing) {
  const std::vector<std::pair<StDtype, size_t>> all = {
      {StDtype::F32, 4}, {StDtype::F16, 2}, {StDtype::BF16, 2}, {StDtype::F64, 8}, {StDtype::I64, 8},
      {StDtype::I32, 4}, {StDtype::I8, 1},  {StDtype::U8, 1},   {StDtype::BOOL, 1}};
  for (auto [d, size] : all) {
    EXPECT_EQ(dtype_size(d), size) << dtype_name(d);
    EXPECT_EQ(parse_dtype(dtype_name(d)), d);
  }
  EXPECT_FALSE(parse_dtype("U16"));
  EXPECT_FALSE(parse_dtype("f32"));
  EXPECT_FALSE(parse_dtype("F8_E4M3"));
}

TEST_F(Format, WriterLayoutIsSortedPaddedAndContiguous) {
  const std::vector<float> a = {1, 2, 3};
  const uint8_t b[5] = {1, 2, 3, 4, 5};
  const std::string path = file("w.safetensors");
  // Given out of order: the file is laid out by name.
  write_safetensors(path, {{"zeta", StDtype::U8, {5}, b, 5}, {"alpha", StDtype::F32, {3}, a.data(), 12}},
                    {{"k", "v"}});
  const std::string bytes = read_bytes(path);
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ(n % 8, 0u) << "header is padded to 8 bytes";
  const std::string header = bytes.substr(8, n);
  EXPECT_EQ(header.front(), '{');
  EXPECT_EQ(header.find_last_not_of(' '), header.find_last_of('}')) << "padding is spaces after the JSON";
  EXPECT_EQ(bytes.size(), 8 + n + 12 + 5);
  EXPECT_EQ(bytes.substr(8 + n, 12), f32_bytes(a)) << "alpha first";
  EXPECT_EQ(bytes.substr(8 + n + 12), std::string(reinterpret_cast<const char*>(b), 5));

  SafetensorsFile f = SafetensorsFile::open(path);
  ASSERT_EQ(f.entries().size(), 2u);
  EXPECT_EQ(f.entries()[0].name, "alpha");
  EXPECT_EQ(f.entries()[0].begin, 0u);
  EXPECT_EQ(f.entries()[0].end, 12u);
  EXPECT_EQ(f.entries()[1].name, "zeta");
  EXPECT_EQ(f.entries()[1].begin, 12u);
  EXPECT_EQ(f.at("zeta").dtype, StDtype::U8);
  EXPECT_EQ(f.at("zeta").shape, std::vector<int64_t>{5});
  EXPECT_EQ(std::memcmp(f.at("zeta").data, b, 5), 0);
  EXPECT_EQ(f.metadata(), (std::map<std::string, std::string>{{"k", "v"}}));
  EXPECT_EQ(f.header_size(), n);
  EXPECT_EQ(f.file_size(), bytes.size());
  EXPECT_EQ(f.find("nope"), nullptr);
  expect_error([&] { f.at("nope"); }, {path, "no tensor named 'nope'"});

  // Moving keeps data pointers valid.
  const std::byte* p = f.at("alpha").data;
  SafetensorsFile g = std::move(f);
  EXPECT_EQ(g.at("alpha").data, p);
  float first;
  std::memcpy(&first, p, 4);
  EXPECT_EQ(first, 1.0f);
}

TEST_F(Format, MetadataRoundTripAndAbsentMetadata) {
  const std::map<std::string, std::string> md = {{"format", "pt"}, {"empty", ""}, {"utf8", "gr\xC3\xBC\xC3\x9F"},
                                                 {"quote\"s", "line\nbreak"}};
  const std::string path = file("m.safetensors");
  write_safetensors(path, {}, md);
  EXPECT_EQ(SafetensorsFile::open(path).metadata(), md);
  EXPECT_TRUE(SafetensorsFile::open(path).entries().empty());
  write_safetensors(path, {}, {});
  EXPECT_TRUE(SafetensorsFile::open(path).metadata().empty());
  EXPECT_EQ(read_bytes(path).find("__metadata__"), std::string::npos) << "no metadata -> no __metadata__ key";
}

TEST_F(Format, ScalarsAndZeroSizedTensors) {
  const float s = 2.5f;
  const std::string path = file("z.safetensors");
  write_safetensors(path, {{"scalar", StDtype::F32, {}, &s, 4}, {"empty", StDtype::F32, {0, 7}, nullptr, 0},
                           {"empty2", StDtype::I64, {3, 0}, nullptr, 0}});
  SafetensorsFile f = SafetensorsFile::open(path);
  EXPECT_EQ(f.at("scalar").numel(), 1);
  EXPECT_TRUE(f.at("scalar").shape.empty());
  EXPECT_EQ(f.at("empty").numel(), 0);
  EXPECT_EQ(f.at("empty").nbytes(), 0u);
  EXPECT_EQ(f.at("empty2").shape, (std::vector<int64_t>{3, 0}));
}

TEST_F(Format, WriterRejectsBadInputBeforeTouchingTheFile) {
  const float v[2] = {1, 2};
  const std::string path = file("bad.safetensors");
  expect_error([&] { write_safetensors(path, {{"a", StDtype::F32, {2}, v, 8}, {"a", StDtype::F32, {2}, v, 8}}); },
               {path, "tensor 'a'", "duplicate name"});
  expect_error([&] { write_safetensors(path, {{"__metadata__", StDtype::F32, {2}, v, 8}}); }, {path, "reserved"});
  expect_error([&] { write_safetensors(path, {{"", StDtype::F32, {2}, v, 8}}); }, {path, "empty name"});
  expect_error([&] { write_safetensors(path, {{"a", StDtype::F32, {3}, v, 8}}); },
               {path, "tensor 'a'", "needs 12 bytes but 8 were given"});
  expect_error([&] { write_safetensors(path, {{"a", StDtype::F32, {-1}, v, 8}}); }, {path, "negative dimension"});
  expect_error([&] { write_safetensors(path, {{"a", StDtype::F32, {INT64_MAX, 4}, v, 8}}); }, {path, "overflows"});
  expect_error([&] { write_safetensors(path, {{"bad\xff", StDtype::F32, {2}, v, 8}}); }, {path, "cannot encode"});
  EXPECT_TRUE(listing().empty()) << "nothing created, no temp left";
}

TEST_F(Format, FailedWriteIntoMissingDirectory) {
  const std::string path = file("no/such/dir/x.safetensors");
  expect_error([&] { write_safetensors(path, {}); }, {path, "cannot create a temporary file", "No such file"});
}

TEST_F(Format, FailedWriteLeavesExistingFileIntact) {
  const std::string path = file("keep.safetensors");
  const float v[2] = {1, 2};
  write_safetensors(path, {{"old", StDtype::F32, {2}, v, 8}});
  const std::string before = read_bytes(path);

  // Rejected input.
  expect_error([&] { write_safetensors(path, {{"new", StDtype::F32, {3}, v, 8}}); }, {"needs 12 bytes"});
  EXPECT_EQ(read_bytes(path), before);

  // A failure in the middle of writing the data: the file-size limit makes write() fail with
  // EFBIG after the header is out. The temp file must be removed and the old file kept.
  std::vector<float> big(1 << 16, 3.0f);
  struct rlimit old_limit {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  auto old_handler = signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old_limit;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string what;
  try {
    write_safetensors(path, {{"big", StDtype::F32, {static_cast<int64_t>(big.size())}, big.data(), big.size() * 4}});
  } catch (const vtla::Error& e) {
    threw = true;
    what = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  EXPECT_NE(what.find("writing temporary file"), std::string::npos) << what;
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.safetensors"}) << "temp file removed";

  // And a successful write replaces it.
  write_safetensors(path, {{"new", StDtype::F32, {2}, v, 8}});
  EXPECT_NE(SafetensorsFile::open(path).find("new"), nullptr);
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.safetensors"});
}

// ---- hostile files -----------------------------------------------------------------------------

class Hostile : public ScratchDir {
 protected:
  // Writes the bytes and expects open() to fail with an Error naming the file and `parts`.
  void expect_rejected(const std::string& bytes, const std::vector<std::string>& parts) {
    const std::string path = file("hostile.safetensors");
    write_bytes(path, bytes);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expect_error([&] { SafetensorsFile::open(path); }, all);
  }
};

const std::string kData24 = std::string(24, '\x01');

TEST_F(Hostile, EmptyAndShortFiles) {
  expect_rejected("", {"file is 0 bytes", "shorter than the 8-byte header length"});
  expect_rejected(std::string("\x05\x00\x00", 3), {"file is 3 bytes"});
}

TEST_F(Hostile, MissingFileAndDirectory) {
  expect_error([&] { SafetensorsFile::open(file("absent.safetensors")); }, {"absent.safetensors", "cannot open"});
  expect_error([&] { SafetensorsFile::open(dir_.string()); }, {dir_.string(), "not a regular file"});
}

TEST_F(Hostile, HeaderLengthZeroTooLargeOrPastEnd) {
  expect_rejected(u64le(0) + "{}", {"header length is 0"});
  expect_rejected(st_bytes("{}", "", 1000), {"header length 1000 runs past the end of the file (10 bytes"});
  expect_rejected(st_bytes("{}", "", 200'000'000), {"exceeds the 16777216-byte limit"});
  expect_rejected(u64le(0xfffffffffffffffeull) + "{}", {"exceeds"});
}

TEST_F(Hostile, HeaderNotJsonOrNotObject) {
  expect_rejected(st_bytes("{\"a\": ", ""), {"header is not valid JSON"});
  expect_rejected(st_bytes("not json at all", ""), {"header is not valid JSON"});
  expect_rejected(st_bytes(std::string("{\"a\":\"\xff\"}"), ""), {"header is not valid JSON"});  // bad UTF-8
  expect_rejected(st_bytes("[1, 2, 3]", ""), {"header is not a JSON object (got array)"});
  expect_rejected(st_bytes("{} trailing", ""), {"header is not valid JSON"});
}

TEST_F(Hostile, EntryFieldsMissingOrMistyped) {
  const std::string off = R"("data_offsets":[0,24])";
  expect_rejected(st_bytes(R"({"w":{"shape":[6],)" + off + "}}", kData24), {"tensor 'w'", "no \"dtype\""});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32",)" + off + "}}", kData24), {"tensor 'w'", "no \"shape\""});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6]}})", kData24), {"tensor 'w'", "no \"data_offsets\""});
  expect_rejected(st_bytes(R"({"w":[1]})", kData24), {"tensor 'w'", "not a JSON object (got array)"});
  expect_rejected(st_bytes(R"({"w":{"dtype":4,"shape":[6],)" + off + "}}", kData24), {"tensor 'w'", "\"dtype\" is not a string"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":"6",)" + off + "}}", kData24), {"tensor 'w'", "\"shape\" is not an array"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[2.5],)" + off + "}}", kData24), {"tensor 'w'", "not an integer"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":["6"],)" + off + "}}", kData24), {"tensor 'w'", "not a number"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[0,24,48]}})", kData24),
                  {"tensor 'w'", "not an array of two integers"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":{"a":1}}})", kData24),
                  {"tensor 'w'", "not an array of two integers"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[-4,24]}})", kData24),
                  {"tensor 'w'", "data_offsets begin is negative"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[0,1e3]}})", kData24),
                  {"tensor 'w'", "data_offsets end is not an integer"});
}

TEST_F(Hostile, UnsupportedDtypeNamed) {
  expect_rejected(st_bytes(R"({"w":{"dtype":"U16","shape":[12],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "unsupported dtype 'U16'", "supported: F32, F16, BF16"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F8_E4M3","shape":[24],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "'F8_E4M3'"});
}

TEST_F(Hostile, NegativeAndOverflowingShapes) {
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[3,-2],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "negative dimension -2"});
  // 2^32 * 2^32 elements: the element count alone overflows 64 bits.
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[4294967296,4294967296],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "overflows"});
  // Fits u64 elements but not bytes, or beyond int64.
  expect_rejected(st_bytes(R"({"w":{"dtype":"F64","shape":[4611686018427387904],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "overflows"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"U8","shape":[18446744073709551615],"data_offsets":[0,24]}})", kData24),
                  {"tensor 'w'", "too large"});
  // A product that wraps to exactly the span must still be caught: 2^62 * 4 bytes wraps to 0.
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[4611686018427387904],"data_offsets":[0,0]}})", ""),
                  {"tensor 'w'", "overflows"});
}

TEST_F(Hostile, SizeMismatchOffsetsPastEndAndReversed) {
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[0,20]}})", kData24),
                  {"tensor 'w'", "needs 24 bytes but data_offsets [0, 20] span 20"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[0,24]}})", std::string(16, 'x')),
                  {"tensor 'w'", "run past the end of the data buffer (16 bytes"});
  expect_rejected(st_bytes(R"({"w":{"dtype":"F32","shape":[0],"data_offsets":[24,0]}})", kData24),
                  {"tensor 'w'", "begin is after end"});
}

TEST_F(Hostile, OverlappingRanges) {
  const std::string h = R"({"a":{"dtype":"F32","shape":[4],"data_offsets":[0,16]},)"
                        R"("b":{"dtype":"F32","shape":[2],"data_offsets":[16,24]},)"
                        R"("c":{"dtype":"F32","shape":[2],"data_offsets":[12,20]}})";
  expect_rejected(st_bytes(h, kData24), {"tensor 'c'", "overlap tensor 'a'"});
  // A range nested inside an earlier, longer one.
  const std::string h2 = R"({"big":{"dtype":"U8","shape":[24],"data_offsets":[0,24]},)"
                         R"("x":{"dtype":"U8","shape":[2],"data_offsets":[4,6]},)"
                         R"("y":{"dtype":"U8","shape":[2],"data_offsets":[8,10]}})";
  expect_rejected(st_bytes(h2, kData24), {"overlap tensor 'big'"});
  // Identical ranges.
  const std::string h3 = R"({"p":{"dtype":"F32","shape":[6],"data_offsets":[0,24]},)"
                         R"("q":{"dtype":"I32","shape":[6],"data_offsets":[0,24]}})";
  expect_rejected(st_bytes(h3, kData24), {"overlap"});
  // Empty tensors anywhere and gaps between tensors are fine.
  const std::string ok = R"({"e":{"dtype":"F32","shape":[0],"data_offsets":[8,8]},)"
                         R"("a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                         R"("b":{"dtype":"F32","shape":[2],"data_offsets":[16,24]}})";
  const std::string path = file("ok.safetensors");
  write_bytes(path, st_bytes(ok, kData24));
  EXPECT_EQ(SafetensorsFile::open(path).entries().size(), 3u);
}

TEST_F(Hostile, MetadataMustBeStrings) {
  expect_rejected(st_bytes(R"({"__metadata__":{"n":3}})", ""), {"metadata key 'n': value is not a string (got number)"});
  expect_rejected(st_bytes(R"({"__metadata__":["a"]})", ""), {"\"__metadata__\" is not a JSON object"});
}

TEST_F(Hostile, TruncatedValidFile) {
  std::vector<float> v(64, 1.5f);
  const std::string path = file("full.safetensors");
  write_safetensors(path, {{"w", StDtype::F32, {64}, v.data(), v.size() * 4}});
  const std::string bytes = read_bytes(path);
  expect_rejected(bytes.substr(0, bytes.size() - 1), {"tensor 'w'", "run past the end of the data buffer"});
  expect_rejected(bytes.substr(0, 20), {"runs past the end of the file"});
}

// Every prefix of a valid file, and every header byte replaced by a few values, either opens or
// throws vtla::Error -- never anything else, never a crash (run under ASan, see docs/weights.md).
TEST_F(Hostile, TruncationsAndByteFlipsNeverCrash) {
  std::vector<float> v(8, 2.0f);
  const uint8_t flags[3] = {1, 0, 1};
  const std::string good = file("good.safetensors");
  write_safetensors(good, {{"a", StDtype::F32, {2, 4}, v.data(), 32}, {"m", StDtype::BOOL, {3}, flags, 3}},
                    {{"k", "v"}});
  const std::string bytes = read_bytes(good);
  const std::string path = file("mut.safetensors");
  auto try_open = [&](const std::string& b) {
    write_bytes(path, b);
    try {
      SafetensorsFile f = SafetensorsFile::open(path);
      for (const auto& e : f.entries()) {
        // Every exposed span lies inside the file.
        ASSERT_LE(e.end, f.file_size() - 8 - f.header_size());
        volatile std::byte sink{};
        for (size_t i = 0; i < e.nbytes(); ++i) sink = e.data[i];
        (void)sink;
      }
    } catch (const vtla::Error&) {
    }
  };
  for (size_t len = 0; len < bytes.size(); ++len) try_open(bytes.substr(0, len));
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  for (size_t i = 0; i < 8 + n; ++i) {
    for (char c : {'\0', '"', '9', '-', '}', '\xff'}) {
      std::string b = bytes;
      b[i] = c;
      try_open(b);
    }
  }
}

}  // namespace
}  // namespace vtla::test
