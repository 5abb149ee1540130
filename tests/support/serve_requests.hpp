#pragma once
// Shared by the serve tests and bench_serve: tensors <-> msgpack-numpy arrays, and requests in the project's or
// openpi's key names built from a policy's example observation.
#include <cstring>
#include <stdexcept>
#include <string>

#include <torch/torch.h>

#include "vtla/core/types.hpp"
#include "vtla/serve/wire.hpp"

namespace vtla::test {

inline serve::NdArray ndarray(const torch::Tensor& t) {
  torch::Tensor c = t.contiguous();
  serve::NdArray a;
  a.dtype = c.scalar_type() == torch::kUInt8 ? "|u1" : c.scalar_type() == torch::kFloat64 ? "<f8" : "<f4";
  if (c.scalar_type() != torch::kUInt8 && c.scalar_type() != torch::kFloat64) c = c.to(torch::kFloat32);
  a.shape = c.sizes().vec();
  a.data.assign(static_cast<const char*>(c.data_ptr()), static_cast<size_t>(c.numel() * c.element_size()));
  return a;
}

inline torch::Tensor tensor(const serve::NdArray& a) {  // float32 replies
  if (a.dtype != "<f4") throw std::runtime_error("expected a <f4 array, got " + a.dtype);
  torch::Tensor t = torch::empty(a.shape, torch::kFloat32);
  std::memcpy(t.data_ptr(), a.data.data(), a.data.size());
  return t;
}

// One observation (batch element 0) as a request under the policy's own key names, nested
// {"images": {"base": ...}} when `nested`.
inline serve::WireValue request_of(const Observation& obs, bool nested = false) {
  serve::WireValue r = serve::WireValue::new_map();
  serve::WireValue images = serve::WireValue::new_map();
  for (const auto& [k, v] : obs.images) {
    if (nested) images.set(k.substr(7), serve::WireValue::of(ndarray(v[0])));
    else r.set(k, serve::WireValue::of(ndarray(v[0])));
  }
  if (nested) r.set("images", images);
  for (const auto& [k, v] : obs.tactile) r.set(k, serve::WireValue::of(ndarray(v[0])));
  if (obs.state.defined()) r.set("state", serve::WireValue::of(ndarray(obs.state[0])));
  if (!obs.prompt.empty()) r.set("prompt", serve::WireValue::of(obs.prompt[0]));
  return r;
}

}  // namespace vtla::test
