// load_tensors / save_tensors / read_metadata: exact round trips of every dtype, a file written
// by numpy, dtype conversion on load, and failing saves that keep the old file.
#include <torch/torch.h>

#include <cmath>
#include <limits>

#include "st_test_util.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/core/tensor_io.hpp"

namespace vtla::test {
namespace {

using TensorIo = ScratchDir;

const std::string kNumpyFixture = std::string(VTLA_FIXTURES_DIR) + "/safetensors/numpy_written.safetensors";

// Byte-for-byte equality (so NaN payloads, -0 and bool bytes count), plus dtype and shape.
void expect_identical(const torch::Tensor& a, const torch::Tensor& b, const std::string& what) {
  ASSERT_EQ(a.scalar_type(), b.scalar_type()) << what;
  ASSERT_EQ(a.sizes(), b.sizes()) << what;
  torch::Tensor ca = a.contiguous(), cb = b.contiguous();
  if (ca.numel() == 0) return;  // data_ptr() may be null
  ASSERT_EQ(std::memcmp(ca.data_ptr(), cb.data_ptr(), ca.numel() * ca.element_size()), 0) << what;
}

torch::Tensor from_u16_bits(const std::vector<uint16_t>& bits, torch::Dtype dtype) {
  auto t = torch::empty({static_cast<int64_t>(bits.size())}, torch::TensorOptions().dtype(dtype));
  std::memcpy(t.data_ptr(), bits.data(), bits.size() * 2);
  return t;
}

TensorMap every_dtype() {
  const float inf = std::numeric_limits<float>::infinity();
  const double dinf = std::numeric_limits<double>::infinity();
  TensorMap m;
  m["f32"] = torch::tensor({0.0f, -0.0f, 1.5f, -inf, inf, std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max()})
                 .reshape({2, 4});
  // F16: +-0, +-inf, quiet NaN, a NaN with payload, smallest subnormal, max, 1.0.
  m["f16"] = from_u16_bits({0x0000, 0x8000, 0x7c00, 0xfc00, 0x7e00, 0x7d01, 0x0001, 0x7bff, 0x3c00}, torch::kHalf);
  m["bf16"] = from_u16_bits({0x0000, 0x8000, 0x7f80, 0xff80, 0x7fc0, 0x7f81, 0x0001, 0x7f7f, 0x3f80}, torch::kBFloat16);
  m["f64"] = torch::tensor({-0.0, 1.0 / 3.0, -dinf, std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::max()}, torch::kFloat64);
  m["i64"] = torch::tensor({std::numeric_limits<int64_t>::min(), int64_t{-1}, int64_t{0},
                            std::numeric_limits<int64_t>::max()}, torch::kInt64);
  m["i32"] = torch::tensor({std::numeric_limits<int32_t>::min(), -1, 7, std::numeric_limits<int32_t>::max()}, torch::kInt32);
  m["i8"] = torch::tensor({-128, -1, 0, 127}, torch::kInt8);
  m["u8"] = torch::arange(256, torch::kInt64).to(torch::kUInt8).reshape({16, 16});
  m["bool"] = torch::tensor({true, false, false, true, true});
  m["scalar"] = torch::tensor(4.25);  // 0-d
  m["empty"] = torch::zeros({0, 3});
  m["nested.name.0.weight"] = torch::arange(6, torch::kFloat32).reshape({2, 3});
  return m;
}

TEST_F(TensorIo, RoundTripOfEveryDtypeIsExact) {
  const TensorMap in = every_dtype();
  const std::string path = file("all.safetensors");
  save_tensors(path, in);
  const TensorMap out = load_tensors(path);
  ASSERT_EQ(out.size(), in.size());
  for (const auto& [name, t] : in) {
    ASSERT_TRUE(out.count(name)) << name;
    expect_identical(out.at(name), t, name);
  }
  // The file speaks the format's dtype names.
  SafetensorsFile f = SafetensorsFile::open(path);
  EXPECT_EQ(f.at("bool").dtype, StDtype::BOOL);
  EXPECT_EQ(f.at("bf16").dtype, StDtype::BF16);
  EXPECT_EQ(f.at("f16").dtype, StDtype::F16);
  EXPECT_EQ(f.at("i8").dtype, StDtype::I8);
  EXPECT_EQ(f.at("u8").dtype, StDtype::U8);
}

TEST_F(TensorIo, NonContiguousAndGradTensorsSaveTheirValues) {
  torch::Tensor base = torch::arange(12, torch::kFloat32).reshape({3, 4});
  torch::Tensor param = torch::ones({2}, torch::requires_grad());
  const std::string path = file("views.safetensors");
  save_tensors(path, {{"t", base.t()}, {"slice", base.index({torch::indexing::Slice(), 1})}, {"p", param}});
  TensorMap out = load_tensors(path);
  expect_identical(out.at("t"), base.t().contiguous(), "t");
  expect_identical(out.at("slice"), torch::tensor({1.0f, 5.0f, 9.0f}), "slice");
  EXPECT_FALSE(out.at("p").requires_grad());
}

TEST_F(TensorIo, LoadedTensorsOwnTheirMemory) {
  const std::string path = file("own.safetensors");
  save_tensors(path, {{"w", torch::full({4}, 2.0f)}});
  TensorMap out = load_tensors(path);
  save_tensors(path, {{"w", torch::full({4}, 9.0f)}});  // replaces (and unlinks) the old file
  std::filesystem::remove(path);
  EXPECT_TRUE(torch::equal(out.at("w"), torch::full({4}, 2.0f)));
  out.at("w").add_(1);  // writable
  EXPECT_TRUE(torch::equal(out.at("w"), torch::full({4}, 3.0f)));
}

// numpy_written.safetensors comes from make_numpy_fixture.py; these formulas mirror it.
TEST(TensorIoNumpy, LoadsFileWrittenByNumpy) {
  TensorMap m = load_tensors(kNumpyFixture);
  ASSERT_EQ(m.size(), 11u);
  auto ar = [](int64_t n, torch::Dtype d) { return torch::arange(n, torch::TensorOptions().dtype(torch::kInt64)).to(d); };

  expect_identical(m.at("u8"), ar(256, torch::kUInt8).reshape({16, 16}), "u8");
  expect_identical(m.at("bool"), ar(7, torch::kInt64).remainder(3).eq(0), "bool");
  expect_identical(m.at("i8"), (ar(15, torch::kInt64) * 17 - 120).to(torch::kInt8), "i8");
  expect_identical(m.at("f16"), (ar(12, torch::kFloat32) * 0.25 - 1.0).to(torch::kHalf).reshape({3, 4}), "f16");
  expect_identical(m.at("bf16"), (ar(8, torch::kFloat32) * 0.5 - 2.0).to(torch::kBFloat16), "bf16");
  expect_identical(m.at("model.layers.0.weight"), (ar(24, torch::kFloat32) * 0.5 - 3.0).reshape({2, 3, 4}), "f32");
  expect_identical(m.at("f64"), ar(6, torch::kFloat64) / 3.0, "f64");
  expect_identical(m.at("i64"), (ar(10, torch::kInt64) * -7 + 3).reshape({2, 5}), "i64");
  expect_identical(m.at("i32"), (ar(8, torch::kInt32) * 1000 - 4000), "i32");
  expect_identical(m.at("scalar"), torch::tensor(3.5f), "scalar");
  expect_identical(m.at("empty"), torch::zeros({0, 3}), "empty");
  // Spot-check values independently of torch arithmetic.
  EXPECT_EQ(m.at("i8")[14].item<int8_t>(), static_cast<int8_t>(14 * 17 - 120));
  EXPECT_EQ(m.at("f16")[2][3].item<float>(), 11 * 0.25f - 1.0f);
  EXPECT_EQ(m.at("bool")[3].item<bool>(), true);
  EXPECT_EQ(m.at("bool")[4].item<bool>(), false);

  EXPECT_EQ(read_metadata(kNumpyFixture),
            (std::map<std::string, std::string>{{"format", "pt"}, {"writer", "make_numpy_fixture.py"}}));
}

TEST(TensorIoNumpy, ConvertsFloatingTensorsOnLoad) {
  TensorMap m = load_tensors(kNumpyFixture, torch::kFloat32);
  auto ar = [](int64_t n) { return torch::arange(n, torch::TensorOptions().dtype(torch::kFloat32)); };
  expect_identical(m.at("f16"), (ar(12) * 0.25 - 1.0).reshape({3, 4}), "F16 -> F32");
  expect_identical(m.at("bf16"), ar(8) * 0.5 - 2.0, "BF16 -> F32");
  expect_identical(m.at("f64"), (torch::arange(6, torch::kFloat64) / 3.0).to(torch::kFloat32), "F64 -> F32");
  // Integer and bool tensors keep their dtype.
  EXPECT_EQ(m.at("i64").scalar_type(), torch::kInt64);
  EXPECT_EQ(m.at("u8").scalar_type(), torch::kUInt8);
  EXPECT_EQ(m.at("bool").scalar_type(), torch::kBool);
}

TEST_F(TensorIo, NarrowingOnLoadRoundsToNearestEven) {
  torch::Tensor src = torch::tensor({1.0f + std::ldexp(1.0f, -11), 1.0f + std::ldexp(3.0f, -11), 65520.0f, 1e-8f,
                                     std::nanf("")});
  const std::string path = file("f32.safetensors");
  save_tensors(path, {{"x", src}});
  torch::Tensor h = load_tensors(path, torch::kHalf).at("x");
  ASSERT_EQ(h.scalar_type(), torch::kHalf);
  const auto* bits = static_cast<const uint16_t*>(h.data_ptr());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(bits[i], float_to_half(src[i].item<float>())) << i;
  EXPECT_EQ(bits[0], 0x3c00);
  EXPECT_EQ(bits[1], 0x3c02);
  EXPECT_EQ(bits[2], 0x7c00);
  EXPECT_TRUE(std::isnan(half_to_float(bits[4])));
  torch::Tensor b = load_tensors(path, torch::kBFloat16).at("x");
  const auto* bb = static_cast<const uint16_t*>(b.data_ptr());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(bb[i], float_to_bf16(src[i].item<float>())) << i;
  torch::Tensor d = load_tensors(path, torch::kFloat64).at("x");
  EXPECT_EQ(d[0].item<double>(), static_cast<double>(src[0].item<float>()));
}

TEST_F(TensorIo, NonFloatingTargetDtypeIsAnError) {
  expect_error([&] { load_tensors(kNumpyFixture, torch::kInt64); }, {kNumpyFixture, "target dtype", "Long"});
}

TEST_F(TensorIo, BoolBytesOtherThanOneAreTrue) {
  const std::string path = file("bool.safetensors");
  write_bytes(path, st_bytes(R"({"m":{"dtype":"BOOL","shape":[4],"data_offsets":[0,4]}})", std::string("\x00\x01\x02\xff", 4)));
  torch::Tensor m = load_tensors(path).at("m");
  ASSERT_EQ(m.scalar_type(), torch::kBool);
  EXPECT_TRUE(torch::equal(m, torch::tensor({false, true, true, true})));
  EXPECT_EQ(m.to(torch::kUInt8).sum().item<int64_t>(), 3) << "stored as 0/1";
}

TEST_F(TensorIo, MetadataRoundTrip) {
  const std::string path = file("md.safetensors");
  const std::map<std::string, std::string> md = {{"format", "pt"}, {"vtla.variant", "omnivtla"}, {"step", "1200"}};
  save_tensors(path, {{"w", torch::ones({1})}}, md);
  EXPECT_EQ(read_metadata(path), md);
  save_tensors(path, {{"w", torch::ones({1})}});
  EXPECT_TRUE(read_metadata(path).empty());
}

TEST_F(TensorIo, HostileFileErrorsComeThrough) {
  const std::string path = file("bad.safetensors");
  write_bytes(path, st_bytes(R"({"w":{"dtype":"F32","shape":[6],"data_offsets":[0,20]}})", std::string(20, 'x')));
  expect_error([&] { load_tensors(path); }, {path, "tensor 'w'", "needs 24 bytes"});
  expect_error([&] { read_metadata(path); }, {path, "tensor 'w'"});
}

TEST_F(TensorIo, UnsupportedTensorsAreRejectedAndTheOldFileKept) {
  const std::string path = file("keep.safetensors");
  save_tensors(path, {{"w", torch::arange(4, torch::kFloat32)}});
  const std::string before = read_bytes(path);

  expect_error([&] { save_tensors(path, {{"a", torch::ones({2})}, {"s16", torch::ones({2}, torch::kInt16)}}); },
               {path, "tensor 's16'", "unsupported dtype Short"});
  expect_error([&] { save_tensors(path, {{"c", torch::ones({2}, torch::kComplexFloat)}}); },
               {path, "tensor 'c'", "unsupported dtype ComplexFloat"});
  expect_error([&] { save_tensors(path, {{"u", torch::Tensor()}}); }, {path, "tensor 'u'", "undefined"});
  expect_error([&] { save_tensors(path, {{"m", torch::empty({2}, torch::TensorOptions().device(torch::kMeta))}}); },
               {path, "tensor 'm'", "meta"});
  expect_error([&] { save_tensors(path, {{"sp", torch::eye(3).to_sparse()}}); }, {path, "tensor 'sp'", "dense"});
  expect_error([&] { save_tensors(path, {{"__metadata__", torch::ones({1})}}); }, {path, "reserved"});
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_EQ(listing(), std::vector<std::string>{"keep.safetensors"});

  expect_error([&] { save_tensors(file("missing/dir/x.safetensors"), {{"w", torch::ones({1})}}); },
               {"missing/dir/x.safetensors", "cannot create a temporary file"});
  EXPECT_EQ(read_bytes(path), before);
}

}  // namespace
}  // namespace vtla::test
