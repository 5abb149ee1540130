#pragma once
// Plain, LibTorch-free containers for the data formats (episodes.hpp, objtac.hpp): a row-major
// array is a shape plus a flat vector. They keep the data code fast to compile and usable without
// LibTorch; a torch-side dataset wraps them with torch::from_blob(a.data.data(), a.shape).
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

// Row-major N-d array of T. Invariant (checked by validate()): data.size() == product of shape.
template <typename T>
struct Array {
  std::vector<int64_t> shape;
  std::vector<T> data;

  Array() = default;
  Array(std::vector<int64_t> s, std::vector<T> d) : shape(std::move(s)), data(std::move(d)) {}
  // A zero-filled array of the given shape.
  explicit Array(std::vector<int64_t> s) : shape(std::move(s)), data(static_cast<size_t>(numel_of(shape))) {}

  bool empty() const noexcept { return shape.empty(); }  // "absent" (no shape), not "zero elements"
  int64_t numel() const noexcept { return numel_of(shape); }
  int64_t dim(size_t i) const { return shape.at(i); }
  // Elements per index of the leading axis (a frame, a time step).
  int64_t row_size() const noexcept {
    return shape.empty() ? 0 : (shape[0] == 0 ? numel_of({shape.begin() + 1, shape.end()}) : numel() / shape[0]);
  }
  const T* row(int64_t i) const { return data.data() + i * row_size(); }
  T* row(int64_t i) { return data.data() + i * row_size(); }

  static int64_t numel_of(const std::vector<int64_t>& s) noexcept {
    if (s.empty()) return 0;
    int64_t n = 1;
    for (int64_t d : s) n *= d;
    return n;
  }
};

using FloatArray = Array<float>;    // forces, states, actions
using ByteArray = Array<uint8_t>;   // images: [H, W, 3] or [T, H, W, 3], RGB

// Throws vtla::Error "<what>: ..." unless `a` has rank `rank` (when >= 0), no negative dims and
// data.size() == numel(shape).
VTLA_API void validate_array(const FloatArray& a, const std::string& what, int rank = -1);
VTLA_API void validate_array(const ByteArray& a, const std::string& what, int rank = -1);

}  // namespace vtla
