// Requests -> observations -> the policy -> replies (the protocol is in policy_service.hpp).
#include "vtla/serve/policy_service.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/version.hpp"
#include "vtla/policy/policy.hpp"

namespace vtla::serve {

namespace {

using Kind = WireValue::Kind;

// Nested maps -> "a/b" paths; ndarrays, strings and scalars are leaves.
void flatten(const WireValue& v, const std::string& path, std::vector<std::pair<std::string, const WireValue*>>& out) {
  if (v.kind == Kind::Map && !path.empty() && v.map.empty()) {
    out.emplace_back(path, &v);
    return;
  }
  if (v.kind != Kind::Map) {
    out.emplace_back(path, &v);
    return;
  }
  for (const auto& [k, child] : v.map) flatten(child, path.empty() ? k : path + "/" + k, out);
}

torch::ScalarType torch_dtype(const NdArray& a, const std::string& key) {
  if (a.dtype[0] == '>') throw Error(key, "big-endian dtype '" + a.dtype + "' (send little-endian arrays)");
  const char kind = a.dtype[1];
  const size_t n = a.item_size();
  if (kind == 'u' && n == 1) return torch::kUInt8;
  if (kind == 'b' && n == 1) return torch::kBool;
  if (kind == 'i' && n == 1) return torch::kInt8;
  if (kind == 'i' && n == 2) return torch::kInt16;
  if (kind == 'i' && n == 4) return torch::kInt32;
  if (kind == 'i' && n == 8) return torch::kInt64;
  if (kind == 'f' && n == 2) return torch::kHalf;
  if (kind == 'f' && n == 4) return torch::kFloat32;
  if (kind == 'f' && n == 8) return torch::kFloat64;
  throw Error(key, "dtype '" + a.dtype + "' has no tensor type here");
}

torch::Tensor to_tensor(const NdArray& a, const std::string& key) {
  const torch::ScalarType t = torch_dtype(a, key);
  torch::Tensor out = torch::empty(a.shape, torch::TensorOptions().dtype(t));
  if (!a.data.empty()) std::memcpy(out.data_ptr(), a.data.data(), a.data.size());
  return out;
}

std::string numpy_dtype_name(const std::string& dtype) {
  if (dtype.size() < 3) return dtype;
  const char kind = dtype[1];
  const std::string bits = std::to_string(8 * std::stoi(dtype.substr(2)));
  if (kind == 'u') return "uint" + bits;
  if (kind == 'i') return "int" + bits;
  if (kind == 'f') return "float" + bits;
  if (kind == 'b') return "bool";
  return dtype;
}

// A float32 tensor's first non-finite value, named by its index (a plain scan: this runs on every
// request, where a handful of tensor ops would cost more than the scan).
void check_finite(const torch::Tensor& t, const std::string& key) {
  const float* p = t.data_ptr<float>();
  const int64_t n = t.numel();
  for (int64_t i = 0; i < n; ++i) {
    if (std::isfinite(p[i])) continue;
    std::string index;
    int64_t rest = i;
    std::vector<int64_t> at(static_cast<size_t>(t.dim()));
    for (int64_t d = t.dim() - 1; d >= 0; --d) {
      at[static_cast<size_t>(d)] = rest % t.size(d);
      rest /= t.size(d);
    }
    for (size_t d = 0; d < at.size(); ++d) index += (d ? "," : "") + std::to_string(at[d]);
    throw Error(key, "value at [" + index + "] is " + std::to_string(p[i]) + " (not finite)");
  }
}

// openpi's resize_with_pad: scale to fit inside S x S keeping the aspect ratio (bilinear), then
// pad with black around the centre. uint8 [H,W,3] in, uint8 [S,S,3] out.
torch::Tensor resize_with_pad(const torch::Tensor& hwc, int64_t S) {
  const int64_t H = hwc.size(0), W = hwc.size(1);
  const double ratio = std::max(static_cast<double>(W) / S, static_cast<double>(H) / S);
  const int64_t rh = std::max<int64_t>(1, static_cast<int64_t>(H / ratio)), rw = std::max<int64_t>(1, static_cast<int64_t>(W / ratio));
  torch::Tensor x = hwc.permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32);
  x = torch::nn::functional::interpolate(
      x, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{rh, rw}).mode(torch::kBilinear).align_corners(false));
  x = x.round().clamp(0, 255).to(torch::kUInt8)[0].permute({1, 2, 0});
  torch::Tensor out = torch::zeros({S, S, 3}, torch::kUInt8);
  const int64_t top = (S - rh) / 2, left = (S - rw) / 2;
  out.narrow(0, top, rh).narrow(1, left, rw).copy_(x);
  return out;
}

}  // namespace

PolicyService::PolicyService(std::shared_ptr<Policy> policy, KeyMap map, ServiceOptions options)
    : policy_(std::move(policy)), map_(std::move(map)), options_(options) {
  if (!policy_) throw Error("serve", "no policy");
  policy_->train(false);
  keys_ = policy_->observation_keys();
  default_prompt_ = policy_->config().at("policy").at("observation").at("prompt").as_string();
  // Every policy key must be reachable under some client name.
  std::vector<std::string> names;
  for (const auto& k : keys_) names.push_back(k.key);
  for (const auto& k : keys_) {
    const std::string client = map_.client_key(k.key);
    if (map_.policy_key(client, names) != k.key)
      throw Error(map_.source, "the policy reads '" + k.key + "' but the key map feeds it from no client key (map one to it, or set passthrough: true)");
  }
}

PolicyService::~PolicyService() = default;

WireValue PolicyService::metadata_value() const {
  WireValue obs = WireValue::new_map();
  const int64_t T = policy_->history();
  for (const auto& k : keys_) {
    std::vector<int64_t> shape = k.shape;
    if (T > 1) shape.insert(shape.begin(), T);
    WireValue dims = WireValue::new_list();
    for (int64_t d : shape) dims.list.push_back(WireValue::of(d));
    WireValue entry = WireValue::new_map();
    entry.set("key", WireValue::of(k.key));
    entry.set("dtype", WireValue::of(k.dtype));
    entry.set("shape", std::move(dims));
    entry.set("doc", WireValue::of(k.doc));
    obs.set(map_.client_key(k.key), std::move(entry));
  }
  WireValue m = WireValue::new_map();
  m.set("variant", WireValue::of(policy_->composition().name()));
  m.set("server", WireValue::of(std::string("vtla-serve ") + VTLA_SDK_VERSION));
  m.set("action_dim", WireValue::of(policy_->action_dim()));
  m.set("horizon", WireValue::of(policy_->horizon()));
  m.set("history", WireValue::of(T));
  m.set("state_dim", WireValue::of(policy_->state_dim()));
  m.set("prompt", WireValue::of(default_prompt_));
  m.set("prompt_key", WireValue::of(map_.client_key("prompt")));
  m.set("key_map", WireValue::of(map_.source));
  m.set("normalised", WireValue::of(policy_->norm_stats().has_value()));
  m.set("observation", std::move(obs));
  return m;
}

std::string PolicyService::metadata() { return encode_msgpack(metadata_value()); }

Observation PolicyService::observation(const WireValue& request) const {
  if (request.kind != Kind::Map)
    throw Error("request", std::string("a request is a msgpack map of observations, got a ") + kind_name(request.kind));
  const std::vector<ObservationKey>& wanted = keys_;
  const int64_t T = policy_->history();
  std::vector<std::string> names;
  for (const auto& k : wanted) names.push_back(k.key);
  names.push_back("prompt");
  auto expected = [&] {
    std::string s;
    for (const auto& k : wanted) {
      std::vector<int64_t> shape = k.shape;
      if (T > 1) shape.insert(shape.begin(), T);
      s += (s.empty() ? "" : ", ") + map_.client_key(k.key) + " " + k.dtype + " " + shape_string(shape);
    }
    return s + ", " + map_.client_key("prompt") + " str (optional)";
  };

  std::vector<std::pair<std::string, const WireValue*>> flat;
  flatten(request, "", flat);
  std::map<std::string, std::pair<std::string, const WireValue*>> by_key;  // policy key -> (client path, value)
  std::vector<std::string> unexpected;
  for (const auto& [path, value] : flat) {
    const std::string key = map_.policy_key(path, names);
    if (key == "-") continue;
    if (key.empty()) {
      unexpected.push_back("'" + path + "'");
      continue;
    }
    if (by_key.count(key))
      throw Error("request", "'" + path + "' and '" + by_key[key].first + "' both feed " + key);
    by_key[key] = {path, value};
  }
  if (!unexpected.empty()) {
    std::string list;
    for (const auto& u : unexpected) list += (list.empty() ? "" : ", ") + u;
    throw Error("request", "unexpected key" + std::string(unexpected.size() > 1 ? "s " : " ") + list + " (key map " +
                               map_.source + "); expected: " + expected());
  }
  std::string missing;
  for (const auto& k : wanted)
    if (!by_key.count(k.key)) missing += (missing.empty() ? "'" : ", '") + map_.client_key(k.key) + "'";
  if (!missing.empty())
    throw Error("request", "missing " + missing + " (key map " + map_.source + "); expected: " + expected());

  Observation obs;
  for (const auto& k : wanted) {
    const auto& [path, value] = by_key.at(k.key);
    const std::string where = "'" + path + "'" + (path == k.key ? "" : " (" + k.key + ")");
    std::vector<int64_t> shape = k.shape;
    if (T > 1) shape.insert(shape.begin(), T);
    if (value->kind != Kind::Array)
      throw Error(where, std::string("expected an ndarray ") + k.dtype + " " + shape_string(shape) + ", got a " +
                             kind_name(value->kind) + (value->kind == Kind::List ? " (send numpy arrays: msgpack-numpy)" : ""));
    const NdArray& a = value->array;
    torch::Tensor t = to_tensor(a, where);
    const std::string got = numpy_dtype_name(a.dtype) + " " + shape_string(a.shape);
    const size_t lead = T > 1 ? 1 : 0;  // the history dim
    if (T > 1 && (t.dim() < 1 || t.size(0) != T))
      throw Error(where, "expected " + k.dtype + " " + shape_string(shape) + " (" + std::to_string(T) +
                             " observation steps first, oldest first), got " + got);
    if (k.key.rfind("images/", 0) == 0) {
      if (t.scalar_type() != torch::kUInt8) throw Error(where, "expected a uint8 image " + shape_string(shape) + ", got " + got);
      const int64_t S = k.shape[0];
      if (t.dim() != static_cast<int64_t>(3 + lead))
        throw Error(where, "expected a uint8 image " + shape_string(shape) + " (or channel-first [3,H,W]), got " + got);
      // Channel-first (openpi's ALOHA client) -> channel-last.
      if (t.size(lead + 2) != 3 && t.size(lead) == 3) t = lead ? t.permute({0, 2, 3, 1}) : t.permute({1, 2, 0});
      if (t.size(lead + 2) != 3)
        throw Error(where, "expected a uint8 image " + shape_string(shape) + " (or channel-first [3,H,W]), got " + got);
      if (t.size(lead) != S || t.size(lead + 1) != S) {
        if (!map_.resize_images)
          throw Error(where, "expected a uint8 image " + shape_string(shape) + ", got " + got +
                                 " (resize on the client, or serve with a key map that has resize_images: pad)");
        if (lead) {
          std::vector<torch::Tensor> steps;
          for (int64_t s = 0; s < T; ++s) steps.push_back(resize_with_pad(t[s], S));
          t = torch::stack(steps);
        } else {
          t = resize_with_pad(t, S);
        }
      }
      obs.images[k.key] = t.contiguous().unsqueeze(0);
      continue;
    }
    // Tactile forces and the state: floats of the declared shape, finite.
    if (!torch::isFloatingType(t.scalar_type()))
      throw Error(where, "expected float32 " + shape_string(shape) + ", got " + got);
    if (t.sizes().vec() != shape) throw Error(where, "expected float32 " + shape_string(shape) + ", got " + got);
    if (t.scalar_type() != torch::kFloat32) t = t.to(torch::kFloat32);
    check_finite(t, where);
    if (k.key == "state") obs.state = t.unsqueeze(0);
    else obs.tactile[k.key] = t.unsqueeze(0);
  }
  std::string prompt = default_prompt_;
  if (by_key.count("prompt")) {
    const auto& [path, value] = by_key.at("prompt");
    if (value->kind != Kind::String && value->kind != Kind::Bytes)
      throw Error("'" + path + "'", std::string("the prompt is a str, got a ") + kind_name(value->kind));
    prompt = value->text;
  }
  obs.prompt = {prompt};
  return obs;
}

torch::Tensor PolicyService::infer(const Observation& observation) {
  ActOptions o;
  o.seed = options_.seed;
  o.steps = options_.steps;
  torch::Tensor normalised = policy_->predict(observation, o);
  return policy_->raw_actions(normalised)[0].to(torch::kFloat32).contiguous();
}

std::string PolicyService::handle(const std::string& request, const RequestTiming& timing) {
  const auto start = std::chrono::steady_clock::now();
  const Observation obs = observation(decode_msgpack(request.data(), request.size(), options_.limits));
  const auto t0 = std::chrono::steady_clock::now();  // infer_ms: the policy alone (predict, unnormalise)
  torch::Tensor actions = infer(obs);
  const double infer_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  NdArray a;
  a.dtype = "<f4";
  a.shape = actions.sizes().vec();
  a.data.assign(static_cast<const char*>(actions.data_ptr()), static_cast<size_t>(actions.numel()) * sizeof(float));
  WireValue timing_map = WireValue::new_map();
  timing_map.set("infer_ms", WireValue::of(infer_ms));
  if (timing.prev_total_ms >= 0) timing_map.set("prev_total_ms", WireValue::of(timing.prev_total_ms));
  timing_map.set("handle_ms", WireValue::of(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()));
  WireValue reply = WireValue::new_map();
  reply.set("actions", WireValue::of(std::move(a)));
  reply.set("server_timing", std::move(timing_map));
  return encode_msgpack(reply);
}

}  // namespace vtla::serve
