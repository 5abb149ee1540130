// Fuzz target: one `vtla serve` request as the server decodes it (decode_msgpack, msgpack-numpy,
// the default WireLimits), then the two things the server does before it builds tensors: it encodes
// replies with the same codec (re-encoding the decoded value must decode to the same value, numpy
// scalar dtypes aside, which the encoder does not write) and maps every client path of the request
// through a key map (the shipped libero map) to the policy's keys.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/serve/key_map.hpp"
#include "vtla/serve/wire.hpp"

namespace {

using vtla::serve::WireValue;

// Equal as values; numpy scalars' dtype is not compared (encode_msgpack writes them plain).
bool same(const WireValue& a, const WireValue& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case WireValue::Kind::Nil: return true;
    case WireValue::Kind::Bool: return a.boolean == b.boolean;
    case WireValue::Kind::Int: return a.integer == b.integer;
    case WireValue::Kind::Float: return std::memcmp(&a.real, &b.real, sizeof a.real) == 0;
    case WireValue::Kind::String:
    case WireValue::Kind::Bytes: return a.text == b.text;
    case WireValue::Kind::List:
      if (a.list.size() != b.list.size()) return false;
      for (size_t i = 0; i < a.list.size(); ++i)
        if (!same(a.list[i], b.list[i])) return false;
      return true;
    case WireValue::Kind::Map:
      if (a.map.size() != b.map.size()) return false;
      for (size_t i = 0; i < a.map.size(); ++i)
        if (a.map[i].first != b.map[i].first || !same(a.map[i].second, b.map[i].second)) return false;
      return true;
    case WireValue::Kind::Array:
      return a.array.dtype == b.array.dtype && a.array.shape == b.array.shape && a.array.data == b.array.data;
  }
  return false;
}

// The request's client paths as the server flattens nested maps ("images/cam_high").
void paths(const WireValue& v, const std::string& prefix, std::vector<std::string>& out) {
  if (v.kind != WireValue::Kind::Map) {
    out.push_back(prefix);
    return;
  }
  for (const auto& [k, child] : v.map) paths(child, prefix.empty() ? k : prefix + "/" + k, out);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vtla::serve::KeyMap map = vtla::serve::KeyMap::load(vtla::fuzz::source_file("configs/serve/libero.yaml"));
  static const std::vector<std::string> policy_keys = {"images/base", "images/wrist", "tactile/gripper", "state", "prompt"};
  try {
    const WireValue request = vtla::serve::decode_msgpack(data, size);
    const std::string again = vtla::serve::encode_msgpack(request);
    if (!same(vtla::serve::decode_msgpack(again.data(), again.size()), request))
      throw std::logic_error("a decoded request does not survive encode_msgpack + decode_msgpack");
    if (request.kind == WireValue::Kind::Map) {
      std::vector<std::string> client;
      paths(request, "", client);
      for (const std::string& p : client) {
        const std::string key = map.policy_key(p, policy_keys);
        if (!key.empty() && key != "-" && map.client_key(key).empty())
          throw std::logic_error("policy key '" + key + "' has no client key");
      }
    }
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile message.
  }
  return 0;
}
