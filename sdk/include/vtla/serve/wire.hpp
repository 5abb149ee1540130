#pragma once
// The wire format of `vtla serve`: msgpack with numpy arrays in openpi's msgpack-numpy encoding
// (openpi_client/msgpack_numpy.py), so openpi's Python clients talk to the server unchanged.
//   ndarray:    {"__ndarray__": true, "data": <bin>, "dtype": "<f4", "shape": [H, W, 3]}
//   np scalar:  {"__npgeneric__": true, "data": <item>, "dtype": "<i8"}
// Python's packer writes those keys as bin (bytes); decoding accepts str or bin keys anywhere,
// encoding writes the ndarray keys as bin so the client's object hook recognises them.
// No msgpack or LibTorch in this header: the codec (msgpack-cxx) lives in wire.cpp.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::serve {

// A numpy array as it travels: dtype in numpy's dtype.str form ("|u1", "<f4", "<f8", "<i8", "|b1"),
// C-order raw bytes.
struct VTLA_API NdArray {
  std::string dtype;
  std::vector<int64_t> shape;
  std::string data;

  int64_t numel() const;
  size_t item_size() const;  // from dtype; 0 when the dtype string is not numpy's
};

// One decoded msgpack value. Numpy scalars decode to Bool/Int/Float/String with `dtype` set.
struct VTLA_API WireValue {
  enum class Kind { Nil, Bool, Int, Float, String, Bytes, List, Map, Array };
  Kind kind = Kind::Nil;
  bool boolean = false;
  int64_t integer = 0;
  double real = 0;
  std::string text;                                       // String, Bytes
  std::string dtype;                                      // numpy scalars only
  std::vector<WireValue> list;                            // List
  std::vector<std::pair<std::string, WireValue>> map;     // Map, in wire order
  NdArray array;                                          // Array

  static WireValue of(bool b);
  static WireValue of(int64_t i);
  static WireValue of(double d);
  static WireValue of(std::string s);
  static WireValue bytes(std::string b);
  static WireValue of(NdArray a);
  static WireValue new_map();
  static WireValue new_list();
  WireValue& set(const std::string& key, WireValue v);  // Map: appends (or replaces) `key`
  const WireValue* find(const std::string& key) const;  // Map: nullptr when absent
};

const char* kind_name(WireValue::Kind kind);

// Bounds on what one message may hold, so a hostile message is refused before it is expanded.
struct VTLA_API WireLimits {
  size_t max_depth = 32;          // nesting of maps and lists
  size_t max_entries = 1 << 16;   // entries of one map or list
  size_t max_string = 1 << 20;    // bytes of one str (prompts, keys)
  size_t max_bytes = 0;           // bytes of one bin (array data); 0 = the message size
};

// Decodes one message; an Error("request", ...) for malformed msgpack, trailing bytes, an ext
// type, a non-string map key, a limit exceeded, or an ndarray whose fields are missing or whose data
// length disagrees with dtype x shape (naming the path of the bad value, e.g. "images/cam_high").
VTLA_API WireValue decode_msgpack(const void* data, size_t size, const WireLimits& limits = {});
// Encodes a value (ndarrays in openpi's form).
VTLA_API std::string encode_msgpack(const WireValue& value);

}  // namespace vtla::serve
