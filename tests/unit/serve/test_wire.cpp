// The msgpack-numpy codec: openpi's encodings both ways, and hostile messages refused with a
// message, quickly, without expanding what a header claims.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <msgpack.hpp>

#include "error_of.hpp"
#include "vtla/serve/wire.hpp"

using namespace vtla::serve;
using vtla::test::error_of;

namespace {

// What openpi_client's Packer(default=pack_array) writes for one float32 [2,3] array under "x":
// str top-level key, bin keys inside, dtype.str as str, shape as a list.
std::string openpi_style_array() {
  msgpack::sbuffer buf;
  msgpack::packer<msgpack::sbuffer> pk(buf);
  auto bin = [&](const std::string& s) {
    pk.pack_bin(static_cast<uint32_t>(s.size()));
    pk.pack_bin_body(s.data(), static_cast<uint32_t>(s.size()));
  };
  pk.pack_map(2);
  pk.pack(std::string("x"));
  pk.pack_map(4);
  bin("__ndarray__");
  pk.pack_true();
  bin("data");
  std::string data(24, '\0');
  float values[6] = {1, 2, 3, 4, 5, 6};
  std::memcpy(data.data(), values, 24);
  bin(data);
  bin("dtype");
  pk.pack(std::string("<f4"));
  bin("shape");
  pk.pack_array(2);
  pk.pack(2);
  pk.pack(3);
  pk.pack(std::string("prompt"));
  pk.pack_map(3);  // np.str_ as openpi packs a numpy scalar
  bin("__npgeneric__");
  pk.pack_true();
  bin("data");
  pk.pack(std::string("pick up the can"));
  bin("dtype");
  pk.pack(std::string("<U15"));
  return std::string(buf.data(), buf.size());
}

WireValue decode(const std::string& s, const WireLimits& l = {}) { return decode_msgpack(s.data(), s.size(), l); }

}  // namespace

TEST(Wire, DecodesOpenpiArraysAndScalars) {
  const WireValue v = decode(openpi_style_array());
  ASSERT_EQ(v.kind, WireValue::Kind::Map);
  const WireValue* x = v.find("x");
  ASSERT_NE(x, nullptr);
  ASSERT_EQ(x->kind, WireValue::Kind::Array);
  EXPECT_EQ(x->array.dtype, "<f4");
  EXPECT_EQ(x->array.shape, (std::vector<int64_t>{2, 3}));
  float back[6];
  std::memcpy(back, x->array.data.data(), 24);
  EXPECT_EQ(back[5], 6.0f);
  const WireValue* p = v.find("prompt");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->kind, WireValue::Kind::String);
  EXPECT_EQ(p->text, "pick up the can");
  EXPECT_EQ(p->dtype, "<U15");
}

TEST(Wire, EncodesArraysWithBinKeysAsPythonsPackerDoes) {
  NdArray a{"<f4", {1, 2}, std::string(8, '\x01')};
  WireValue m = WireValue::new_map();
  m.set("actions", WireValue::of(a));
  m.set("n", WireValue::of(int64_t{-3}));
  const std::string bytes = encode_msgpack(m);
  // Independent reading with msgpack-cxx's object API.
  msgpack::object_handle oh = msgpack::unpack(bytes.data(), bytes.size());
  const msgpack::object& o = oh.get();
  ASSERT_EQ(o.type, msgpack::type::MAP);
  const msgpack::object_kv& actions = o.via.map.ptr[0];
  EXPECT_EQ(actions.key.type, msgpack::type::STR);
  ASSERT_EQ(actions.val.type, msgpack::type::MAP);
  for (uint32_t i = 0; i < actions.val.via.map.size; ++i)
    EXPECT_EQ(actions.val.via.map.ptr[i].key.type, msgpack::type::BIN) << "openpi's object hook looks for b\"__ndarray__\"";
  // And back through our decoder.
  const WireValue v = decode(bytes);
  EXPECT_EQ(v.find("actions")->array.shape, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(v.find("actions")->array.data, a.data);
  EXPECT_EQ(v.find("n")->integer, -3);
}

// msgpack-cxx's pack_double turns integral doubles into integers; a float field (server_timing's
// milliseconds, a metadata number) must stay a float64 whatever its value, as Python's packer
// writes it (the fuzz regression wire/float_integral_value.msgpack).
TEST(Wire, FloatsStayFloat64WhateverTheirValue) {
  WireValue m = WireValue::new_map();
  for (double d : {2.0, -163840.0, -0.0, 0.5, 1e300}) m.set(std::to_string(m.map.size()), WireValue::of(d));
  const std::string bytes = encode_msgpack(m);
  msgpack::object_handle oh = msgpack::unpack(bytes.data(), bytes.size());
  const msgpack::object& o = oh.get();
  ASSERT_EQ(o.type, msgpack::type::MAP);
  ASSERT_EQ(o.via.map.size, 5u);
  for (uint32_t i = 0; i < o.via.map.size; ++i) EXPECT_EQ(o.via.map.ptr[i].val.type, msgpack::type::FLOAT64) << i;
  const WireValue v = decode(bytes);
  EXPECT_EQ(v.find("1")->kind, WireValue::Kind::Float);
  EXPECT_EQ(v.find("1")->real, -163840.0);
  EXPECT_TRUE(std::signbit(v.find("2")->real));
}

TEST(Wire, MalformedMessagesAreRefusedWithAMessage) {
  const std::string good = openpi_style_array();
  EXPECT_NE(error_of([&] { decode(good.substr(0, good.size() - 5)); }).find("truncated"), std::string::npos);
  EXPECT_NE(error_of([&] { decode(good + "\xc0"); }).find("trailing"), std::string::npos);
  EXPECT_NE(error_of([&] { decode(std::string("\xc1", 1)); }).find("malformed"), std::string::npos);  // never-used byte
  EXPECT_NE(error_of([&] { decode(""); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([&] { decode(std::string("\xd4\x01\x00", 3)); }).find("ext"), std::string::npos);
  EXPECT_NE(error_of([&] { decode(std::string("\x81\x01\xc0", 3)); }).find("keys must be str or bin"), std::string::npos);
}

TEST(Wire, ClaimedSizesAreNotTrustedAndLimitsHold) {
  // An array32 header claiming 2^32-1 entries in 5 bytes: refused at once, nothing allocated.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(error_of([] { decode(std::string("\xdd\xff\xff\xff\xff", 5)); }).find("entries"), std::string::npos);
  // Within the entry limit the claim still costs nothing: the message ends first.
  WireLimits wide;
  wide.max_entries = 0xffffffffu;
  EXPECT_NE(error_of([&] { decode(std::string("\xdd\xff\xff\xff\xff", 5), wide); }).find("truncated"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // Depth: 40 nested lists against a limit of 32.
  EXPECT_NE(error_of([] { decode(std::string(40, '\x91') + "\xc0"); }).find("nesting"), std::string::npos);
  // A string over the string limit.
  WireLimits small;
  small.max_string = 4;
  EXPECT_NE(error_of([&] { decode(std::string("\xa6hello!", 7), small); }).find("string of 6 bytes"), std::string::npos);
}

TEST(Wire, NdarrayFieldsAreChecked) {
  auto array_msg = [](const std::string& dtype, std::vector<int64_t> shape, size_t bytes) {
    NdArray a{dtype, std::move(shape), std::string(bytes, '\0')};
    WireValue m = WireValue::new_map();
    m.set("images", WireValue::new_map().set("cam_high", WireValue::of(a)));
    return encode_msgpack(m);
  };
  EXPECT_NO_THROW(decode(array_msg("|u1", {2, 2, 3}, 12)));
  const std::string short_data = error_of([&] { decode(array_msg("|u1", {2, 2, 3}, 11)); });
  EXPECT_NE(short_data.find("images/cam_high"), std::string::npos) << short_data;
  EXPECT_NE(short_data.find("needs 12 bytes"), std::string::npos) << short_data;
  EXPECT_NE(error_of([&] { decode(array_msg("<c8", {1}, 8)); }).find("dtype '<c8'"), std::string::npos);
  EXPECT_NE(error_of([&] { decode(array_msg("|u1", {int64_t{1} << 40, int64_t{1} << 40}, 0)); }).find("overflows"),
            std::string::npos);
  // An __ndarray__ map missing its shape.
  WireValue m = WireValue::new_map();
  m.set("x", WireValue::new_map().set("__ndarray__", WireValue::of(true)).set("data", WireValue::bytes("abcd")));
  EXPECT_NE(error_of([&] { decode(encode_msgpack(m)); }).find("needs bin 'data', str 'dtype' and list 'shape'"),
            std::string::npos);
}
