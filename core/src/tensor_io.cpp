#include "vtla/core/tensor_io.hpp"

#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

#include <c10/util/Exception.h>

#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"

namespace vtla {
namespace {

torch::Dtype torch_dtype(StDtype d) {
  switch (d) {
    case StDtype::F32: return torch::kFloat32;
    case StDtype::F16: return torch::kFloat16;
    case StDtype::BF16: return torch::kBFloat16;
    case StDtype::F64: return torch::kFloat64;
    case StDtype::I64: return torch::kInt64;
    case StDtype::I32: return torch::kInt32;
    case StDtype::I8: return torch::kInt8;
    case StDtype::U8: return torch::kUInt8;
    case StDtype::BOOL: return torch::kBool;
  }
  return torch::kFloat32;
}

std::optional<StDtype> st_dtype(torch::Dtype d) {
  switch (d) {
    case torch::kFloat32: return StDtype::F32;
    case torch::kFloat16: return StDtype::F16;
    case torch::kBFloat16: return StDtype::BF16;
    case torch::kFloat64: return StDtype::F64;
    case torch::kInt64: return StDtype::I64;
    case torch::kInt32: return StDtype::I32;
    case torch::kInt8: return StDtype::I8;
    case torch::kUInt8: return StDtype::U8;
    case torch::kBool: return StDtype::BOOL;
    default: return std::nullopt;
  }
}

bool is_float(StDtype d) {
  return d == StDtype::F32 || d == StDtype::F16 || d == StDtype::BF16 || d == StDtype::F64;
}

std::string torch_dtype_name(torch::Dtype d) { return std::string(c10::toString(d)); }

torch::Tensor load_one(const SafetensorsEntry& e, std::optional<torch::Dtype> to) {
  const bool is_bool = e.dtype == StDtype::BOOL;
  const bool aligned = reinterpret_cast<uintptr_t>(e.data) % dtype_size(e.dtype) == 0;
  if (to && is_float(e.dtype) && torch_dtype(e.dtype) != *to && aligned && e.nbytes() > 0) {
    // One pass: convert straight out of the (read-only) mapping into an owning tensor of the
    // target dtype, instead of copying first and converting after.
    torch::Tensor view = torch::from_blob(const_cast<std::byte*>(e.data), e.shape,
                                          torch::TensorOptions().dtype(torch_dtype(e.dtype)));
    return view.to(*to);
  }
  // BOOL is read as bytes and normalised, so a file with bytes other than 0/1 cannot produce
  // torch bool tensors with out-of-range values.
  torch::Tensor t = torch::empty(e.shape, torch::TensorOptions().dtype(is_bool ? torch::kUInt8 : torch_dtype(e.dtype)));
  if (e.nbytes() > 0) std::memcpy(t.data_ptr(), e.data, e.nbytes());
  if (is_bool) t = t.ne(0);
  if (to && is_float(e.dtype) && t.scalar_type() != *to) t = t.to(*to);
  return t;
}

}  // namespace

TensorMap load_tensors(const std::string& path, std::optional<torch::Dtype> to) {
  if (to && !(*to == torch::kFloat32 || *to == torch::kFloat16 || *to == torch::kBFloat16 || *to == torch::kFloat64)) {
    throw Error(path, "load_tensors: the target dtype must be Float, Half, BFloat16 or Double, not " +
                          torch_dtype_name(*to));
  }
  SafetensorsFile file = SafetensorsFile::open(path);
  TensorMap out;
  for (const SafetensorsEntry& e : file.entries()) {
    try {
      out.emplace(e.name, load_one(e, to));
    } catch (const c10::Error& err) {
      throw Error(path, "tensor '" + e.name + "': " + err.what_without_backtrace());
    } catch (const std::bad_alloc&) {
      throw Error(path, "tensor '" + e.name + "': out of memory allocating " + std::to_string(e.nbytes()) + " bytes");
    }
  }
  return out;
}

void save_tensors(const std::string& path, const TensorMap& tensors, const std::map<std::string, std::string>& metadata) {
  std::vector<torch::Tensor> keep;  // contiguous CPU copies the views point into
  std::vector<SafetensorsTensorView> views;
  keep.reserve(tensors.size());
  views.reserve(tensors.size());
  for (const auto& [name, t] : tensors) {
    auto fail = [&](const std::string& msg) { throw Error(path, "tensor '" + name + "': " + msg); };
    if (!t.defined()) fail("undefined tensor");
    if (t.layout() != torch::kStrided) fail("only dense (strided) tensors can be saved");
    if (t.is_quantized()) fail("quantized tensors cannot be saved");
    if (t.is_meta()) fail("tensor is on the meta device and has no data");
    auto dtype = st_dtype(t.scalar_type());
    if (!dtype) {
      fail("unsupported dtype " + torch_dtype_name(t.scalar_type()) +
           " (supported: Float, Half, BFloat16, Double, Long, Int, Char, Byte, Bool)");
    }
    torch::Tensor c;
    try {
      c = t.detach().to(torch::kCPU).contiguous();
    } catch (const c10::Error& err) {
      fail(std::string("cannot copy to CPU: ") + err.what_without_backtrace());
    }
    SafetensorsTensorView v;
    v.name = name;
    v.dtype = *dtype;
    v.shape = c.sizes().vec();
    v.nbytes = static_cast<size_t>(c.numel()) * c.element_size();
    v.data = c.data_ptr();
    keep.push_back(std::move(c));
    views.push_back(std::move(v));
  }
  write_safetensors(path, views, metadata);
}

std::map<std::string, std::string> read_metadata(const std::string& path) {
  return SafetensorsFile::open(path).metadata();
}

}  // namespace vtla
