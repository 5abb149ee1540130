#include "vtla/data/arrays.hpp"

#include "vtla/core/error.hpp"

namespace vtla {

namespace {

template <typename T>
void validate_impl(const Array<T>& a, const std::string& what, int rank) {
  if (rank >= 0 && static_cast<int>(a.shape.size()) != rank)
    throw Error(what, "expected rank " + std::to_string(rank) + ", got shape " + shape_string(a.shape));
  for (int64_t d : a.shape)
    if (d < 0) throw Error(what, "negative dimension in shape " + shape_string(a.shape));
  if (static_cast<int64_t>(a.data.size()) != a.numel())
    throw Error(what, "shape " + shape_string(a.shape) + " needs " + std::to_string(a.numel()) +
                          " elements, data has " + std::to_string(a.data.size()));
}

}  // namespace

void validate_array(const FloatArray& a, const std::string& what, int rank) { validate_impl(a, what, rank); }
void validate_array(const ByteArray& a, const std::string& what, int rank) { validate_impl(a, what, rank); }

}  // namespace vtla
