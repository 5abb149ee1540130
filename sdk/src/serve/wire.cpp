// msgpack-numpy codec on msgpack-cxx. Decoding goes through msgpack-cxx's visitor parser straight
// into WireValue, so sizes claimed by array/map headers are never preallocated (a 5-byte header
// claiming 4 billion entries costs nothing) and every limit is checked as the parser walks.
#include "vtla/serve/wire.hpp"

#include <cstring>
#include <limits>

#include <msgpack.hpp>

#include "vtla/core/error.hpp"

namespace vtla::serve {

namespace {

constexpr size_t kMaxNodes = 1 << 22;  // values in one message, whatever their nesting

int64_t dtype_items(const std::string& dtype) {  // item size of a numpy dtype.str, 0 if unknown
  if (dtype.size() < 3 || (dtype[0] != '<' && dtype[0] != '>' && dtype[0] != '|' && dtype[0] != '=')) return 0;
  const char kind = dtype[1];
  if (kind != 'u' && kind != 'i' && kind != 'f' && kind != 'b') return 0;
  int64_t n = 0;
  for (size_t i = 2; i < dtype.size(); ++i) {
    if (dtype[i] < '0' || dtype[i] > '9' || n > 64) return 0;
    n = n * 10 + (dtype[i] - '0');
  }
  return n == 1 || n == 2 || n == 4 || n == 8 ? n : 0;
}

// Builds the tree as the parser walks it. `stack_` holds the containers being filled; a map entry
// is filled key first (a String/Bytes value), then its value.
class TreeBuilder {
 public:
  TreeBuilder(const WireLimits& limits, size_t message_size) : limits_(limits), message_size_(message_size) {}

  bool visit_nil() { return put(WireValue{}); }
  bool visit_boolean(bool v) { return put(WireValue::of(v)); }
  bool visit_positive_integer(uint64_t v) {
    if (v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) return fail("an integer above 2^63-1");
    return put(WireValue::of(static_cast<int64_t>(v)));
  }
  bool visit_negative_integer(int64_t v) { return put(WireValue::of(v)); }
  bool visit_float32(float v) { return put(WireValue::of(static_cast<double>(v))); }
  bool visit_float64(double v) { return put(WireValue::of(v)); }
  bool visit_str(const char* v, uint32_t size) {
    if (size > limits_.max_string)
      return fail("a string of " + std::to_string(size) + " bytes (limit " + std::to_string(limits_.max_string) + ")");
    return put(WireValue::of(std::string(v, size)));
  }
  bool visit_bin(const char* v, uint32_t size) {
    const size_t cap = limits_.max_bytes ? limits_.max_bytes : message_size_;
    if (size > cap) return fail("a bin of " + std::to_string(size) + " bytes (limit " + std::to_string(cap) + ")");
    return put(WireValue::bytes(std::string(v, size)));
  }
  bool visit_ext(const char*, uint32_t) { return fail("a msgpack ext value (not part of msgpack-numpy)"); }

  bool start_array(uint32_t n) { return open(WireValue::new_list(), n); }
  bool start_array_item() { return true; }
  bool end_array_item() { return true; }
  bool end_array() { return close(); }
  bool start_map(uint32_t n) { return open(WireValue::new_map(), n); }
  bool start_map_key() { return true; }
  bool end_map_key() { return true; }
  bool start_map_value() { return true; }
  bool end_map_value() { return true; }
  bool end_map() { return close(); }
  void parse_error(size_t, size_t at) { error_ = "malformed msgpack at byte " + std::to_string(at); }
  void insufficient_bytes(size_t, size_t at) {
    error_ = "truncated msgpack: the message ends at byte " + std::to_string(at) + " inside a value";
  }
  bool referenced() const { return false; }
  void set_referenced(bool) {}

  WireValue take() { return std::move(root_); }
  const std::string& error() const { return error_; }

 private:
  struct Open {
    WireValue value;
    uint32_t expected = 0;
    bool want_key = true;  // maps: the next value is a key
    std::string key;
  };

  bool fail(const std::string& what) {
    error_ = what + where();
    return false;
  }
  std::string where() const {
    std::string path;
    for (const Open& o : stack_)
      if (o.value.kind == WireValue::Kind::Map && !o.want_key) path += (path.empty() ? "" : "/") + o.key;
    return path.empty() ? "" : " at '" + path + "'";
  }
  bool count() {
    if (++nodes_ > kMaxNodes) return fail("more than " + std::to_string(kMaxNodes) + " values in one message");
    return true;
  }
  bool open(WireValue v, uint32_t n) {
    if (!count()) return false;
    if (n > limits_.max_entries)
      return fail("a " + std::string(kind_name(v.kind)) + " of " + std::to_string(n) + " entries (limit " +
                  std::to_string(limits_.max_entries) + ")");
    if (stack_.size() >= limits_.max_depth)
      return fail("nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    if (!stack_.empty() && stack_.back().value.kind == WireValue::Kind::Map && stack_.back().want_key)
      return fail("a map key that is a " + std::string(kind_name(v.kind)) + " (keys must be str or bin)");
    stack_.push_back(Open{std::move(v), n, true, {}});
    return true;
  }
  bool close() {
    Open o = std::move(stack_.back());
    stack_.pop_back();
    --nodes_;  // put() counts it again
    return put(std::move(o.value));
  }
  bool put(WireValue v) {
    if (!count()) return false;
    if (stack_.empty()) {
      root_ = std::move(v);
      return true;
    }
    Open& top = stack_.back();
    if (top.value.kind == WireValue::Kind::List) {
      top.value.list.push_back(std::move(v));
      return true;
    }
    if (top.want_key) {
      if (v.kind != WireValue::Kind::String && v.kind != WireValue::Kind::Bytes)
        return fail("a map key that is a " + std::string(kind_name(v.kind)) + " (keys must be str or bin)");
      top.key = std::move(v.text);
      top.want_key = false;
      return true;
    }
    top.value.map.emplace_back(std::move(top.key), std::move(v));
    top.want_key = true;
    return true;
  }

  WireLimits limits_;
  size_t message_size_;
  size_t nodes_ = 0;
  std::vector<Open> stack_;
  WireValue root_;
  std::string error_;
};

const WireValue* field(const WireValue& m, const char* key) { return m.find(key); }

// Turns openpi's {"__ndarray__": ...} / {"__npgeneric__": ...} maps into Array / typed scalars.
void lift_numpy(WireValue& v, const std::string& path) {
  auto here = [&] { return path.empty() ? std::string("the message") : "'" + path + "'"; };
  if (v.kind == WireValue::Kind::List) {
    for (size_t i = 0; i < v.list.size(); ++i) lift_numpy(v.list[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (v.kind != WireValue::Kind::Map) return;
  if (const WireValue* flag = field(v, "__ndarray__"); flag && flag->kind == WireValue::Kind::Bool && flag->boolean) {
    const WireValue* data = field(v, "data");
    const WireValue* dtype = field(v, "dtype");
    const WireValue* shape = field(v, "shape");
    if (!data || (data->kind != WireValue::Kind::Bytes && data->kind != WireValue::Kind::String) || !dtype ||
        (dtype->kind != WireValue::Kind::String && dtype->kind != WireValue::Kind::Bytes) || !shape ||
        shape->kind != WireValue::Kind::List)
      throw Error("request", "ndarray " + here() + " needs bin 'data', str 'dtype' and list 'shape'");
    NdArray a;
    a.dtype = dtype->text;
    if (!a.item_size())
      throw Error("request", "ndarray " + here() + " has dtype '" + a.dtype +
                                 "' (supported: bool, int8-64, uint8-64, float16-64 as numpy's dtype.str, e.g. <f4, |u1)");
    int64_t n = 1;
    for (const WireValue& d : shape->list) {
      if (d.kind != WireValue::Kind::Int || d.integer < 0 || d.integer > (int64_t{1} << 40))
        throw Error("request", "ndarray " + here() + " has a shape entry that is not a size in [0, 2^40]");
      a.shape.push_back(d.integer);
      if (d.integer && n > std::numeric_limits<int64_t>::max() / d.integer)
        throw Error("request", "ndarray " + here() + " shape " + shape_string(a.shape) + " overflows");
      n *= d.integer;
    }
    const auto want = static_cast<unsigned __int128>(n) * a.item_size();
    if (want != data->text.size())
      throw Error("request", "ndarray " + here() + " " + a.dtype + " " + shape_string(a.shape) + " needs " +
                                 std::to_string(static_cast<uint64_t>(want)) + " bytes of data, got " +
                                 std::to_string(data->text.size()));
    a.data = data->text;
    v = WireValue::of(std::move(a));
    return;
  }
  if (const WireValue* flag = field(v, "__npgeneric__"); flag && flag->kind == WireValue::Kind::Bool && flag->boolean) {
    const WireValue* data = field(v, "data");
    const WireValue* dtype = field(v, "dtype");
    if (!data || !dtype || (dtype->kind != WireValue::Kind::String && dtype->kind != WireValue::Kind::Bytes) ||
        data->kind == WireValue::Kind::Map || data->kind == WireValue::Kind::List)
      throw Error("request", "numpy scalar " + here() + " needs a scalar 'data' and a str 'dtype'");
    WireValue s = *data;
    s.dtype = dtype->text;
    v = std::move(s);
    return;
  }
  for (auto& [k, child] : v.map) lift_numpy(child, path.empty() ? k : path + "/" + k);
}

// A float64 (0xcb + big-endian IEEE bits) whatever its value. msgpack-cxx's pack_double writes a
// double with an integral value as an integer (2.0 arrives as 2, -0.0 as 0), so a client would see
// the type of a float field change with its value.
void pack_float64(msgpack::sbuffer& out, double d) {
  uint64_t bits = 0;
  std::memcpy(&bits, &d, sizeof bits);
  char buf[9];
  buf[0] = static_cast<char>(0xcbu);
  for (int i = 0; i < 8; ++i) buf[1 + i] = static_cast<char>(bits >> (56 - 8 * i));
  out.write(buf, sizeof buf);
}

// `pk` packs into `out`; both are passed so that floats can be written without pack_double.
void pack(msgpack::sbuffer& out, msgpack::packer<msgpack::sbuffer>& pk, const WireValue& v) {
  using K = WireValue::Kind;
  switch (v.kind) {
    case K::Nil: pk.pack_nil(); break;
    case K::Bool: v.boolean ? pk.pack_true() : pk.pack_false(); break;
    case K::Int: pk.pack_int64(v.integer); break;
    case K::Float: pack_float64(out, v.real); break;
    case K::String:
      pk.pack_str(static_cast<uint32_t>(v.text.size()));
      pk.pack_str_body(v.text.data(), static_cast<uint32_t>(v.text.size()));
      break;
    case K::Bytes:
      pk.pack_bin(static_cast<uint32_t>(v.text.size()));
      pk.pack_bin_body(v.text.data(), static_cast<uint32_t>(v.text.size()));
      break;
    case K::List:
      pk.pack_array(static_cast<uint32_t>(v.list.size()));
      for (const WireValue& x : v.list) pack(out, pk, x);
      break;
    case K::Map:
      pk.pack_map(static_cast<uint32_t>(v.map.size()));
      for (const auto& [k, x] : v.map) {
        pk.pack_str(static_cast<uint32_t>(k.size()));
        pk.pack_str_body(k.data(), static_cast<uint32_t>(k.size()));
        pack(out, pk, x);
      }
      break;
    case K::Array: {  // openpi's form: bin keys, as Python packs b"__ndarray__"
      auto bin_key = [&](const char* k) {
        const auto n = static_cast<uint32_t>(std::char_traits<char>::length(k));
        pk.pack_bin(n);
        pk.pack_bin_body(k, n);
      };
      pk.pack_map(4);
      bin_key("__ndarray__");
      pk.pack_true();
      bin_key("data");
      pk.pack_bin(static_cast<uint32_t>(v.array.data.size()));
      pk.pack_bin_body(v.array.data.data(), static_cast<uint32_t>(v.array.data.size()));
      bin_key("dtype");
      pk.pack_str(static_cast<uint32_t>(v.array.dtype.size()));
      pk.pack_str_body(v.array.dtype.data(), static_cast<uint32_t>(v.array.dtype.size()));
      bin_key("shape");
      pk.pack_array(static_cast<uint32_t>(v.array.shape.size()));
      for (int64_t d : v.array.shape) pk.pack_int64(d);
      break;
    }
  }
}

}  // namespace

int64_t NdArray::numel() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

size_t NdArray::item_size() const { return static_cast<size_t>(dtype_items(dtype)); }

WireValue WireValue::of(bool b) {
  WireValue v;
  v.kind = Kind::Bool;
  v.boolean = b;
  return v;
}
WireValue WireValue::of(int64_t i) {
  WireValue v;
  v.kind = Kind::Int;
  v.integer = i;
  return v;
}
WireValue WireValue::of(double d) {
  WireValue v;
  v.kind = Kind::Float;
  v.real = d;
  return v;
}
WireValue WireValue::of(std::string s) {
  WireValue v;
  v.kind = Kind::String;
  v.text = std::move(s);
  return v;
}
WireValue WireValue::bytes(std::string b) {
  WireValue v;
  v.kind = Kind::Bytes;
  v.text = std::move(b);
  return v;
}
WireValue WireValue::of(NdArray a) {
  WireValue v;
  v.kind = Kind::Array;
  v.array = std::move(a);
  return v;
}
WireValue WireValue::new_map() {
  WireValue v;
  v.kind = Kind::Map;
  return v;
}
WireValue WireValue::new_list() {
  WireValue v;
  v.kind = Kind::List;
  return v;
}

WireValue& WireValue::set(const std::string& key, WireValue v) {
  for (auto& [k, x] : map)
    if (k == key) {
      x = std::move(v);
      return *this;
    }
  map.emplace_back(key, std::move(v));
  return *this;
}

const WireValue* WireValue::find(const std::string& key) const {
  for (const auto& [k, x] : map)
    if (k == key) return &x;
  return nullptr;
}

const char* kind_name(WireValue::Kind kind) {
  switch (kind) {
    case WireValue::Kind::Nil: return "nil";
    case WireValue::Kind::Bool: return "bool";
    case WireValue::Kind::Int: return "int";
    case WireValue::Kind::Float: return "float";
    case WireValue::Kind::String: return "str";
    case WireValue::Kind::Bytes: return "bin";
    case WireValue::Kind::List: return "list";
    case WireValue::Kind::Map: return "map";
    case WireValue::Kind::Array: return "ndarray";
  }
  return "?";
}

WireValue decode_msgpack(const void* data, size_t size, const WireLimits& limits) {
  if (size == 0) throw Error("request", "an empty message (expected a msgpack map)");
  TreeBuilder builder(limits, size);
  size_t offset = 0;
  bool ok = false;
  try {
    ok = msgpack::v2::parse(static_cast<const char*>(data), size, offset, builder);
  } catch (const std::exception& e) {  // msgpack-cxx throws for some malformed input
    throw Error("request", std::string("malformed msgpack: ") + e.what());
  }
  if (!ok) throw Error("request", builder.error().empty() ? "malformed msgpack" : builder.error());
  if (offset != size)
    throw Error("request", std::to_string(size - offset) + " trailing bytes after the msgpack value (one value per message)");
  WireValue v = builder.take();
  lift_numpy(v, "");
  return v;
}

std::string encode_msgpack(const WireValue& value) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> pk(buffer);
  pack(buffer, pk, value);
  return std::string(buffer.data(), buffer.size());
}

}  // namespace vtla::serve
