#pragma once
// The safetensors file format at the byte level, without LibTorch: an 8-byte little-endian header
// length N, N bytes of JSON header ({"name": {"dtype", "shape", "data_offsets": [begin, end]},
// "__metadata__": {str: str}}), then the data buffer (offsets are relative to its start).
//
// SafetensorsFile maps a file read-only and validates the whole header up front, so that every
// entry it exposes is a byte span known to lie inside the file. write_safetensors() writes a file
// atomically (temp file + fsync + rename). tensor_io.hpp bridges both to torch::Tensor.
// See docs/weights.md for the supported subset and the validation rules.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vtla/core/export.hpp"

namespace vtla {

// The dtypes this SDK reads and writes (a subset of the format's: no U16/U32/U64/I16/F8_*).
enum class StDtype : uint8_t { F32, F16, BF16, F64, I64, I32, I8, U8, BOOL };

VTLA_CORE_API const char* dtype_name(StDtype dtype);                 // "F32", "BF16", ...
VTLA_CORE_API size_t dtype_size(StDtype dtype);                      // bytes per element
VTLA_CORE_API std::optional<StDtype> parse_dtype(std::string_view name);  // nullopt if unsupported

// One tensor of an open file. `data` points into the mapping (valid while the file is open) and is
// not necessarily aligned for the dtype: copy it out with memcpy.
struct VTLA_CORE_API SafetensorsEntry {
  std::string name;
  StDtype dtype = StDtype::F32;
  std::vector<int64_t> shape;
  uint64_t begin = 0;  // offsets into the data buffer, as in the header
  uint64_t end = 0;
  const std::byte* data = nullptr;  // buffer start + begin
  size_t nbytes() const noexcept { return static_cast<size_t>(end - begin); }
  int64_t numel() const noexcept;
};

// A read-only, validated view of one safetensors file (mmap, MAP_PRIVATE). Move-only; entry data
// pointers stay valid across moves and until the object is destroyed.
class VTLA_CORE_API SafetensorsFile {
 public:
  // Maps and validates `path`. Every problem is a vtla::Error whose context is the path and whose
  // message names the tensor (docs/weights.md lists the rules).
  static SafetensorsFile open(const std::string& path);

  SafetensorsFile(SafetensorsFile&&) noexcept;
  SafetensorsFile& operator=(SafetensorsFile&&) noexcept;
  ~SafetensorsFile();

  const std::string& path() const noexcept;
  uint64_t file_size() const noexcept;
  uint64_t header_size() const noexcept;  // N
  // Entries sorted by name.
  const std::vector<SafetensorsEntry>& entries() const noexcept;
  const SafetensorsEntry* find(const std::string& name) const;  // nullptr if absent
  const SafetensorsEntry& at(const std::string& name) const;    // Error naming file and tensor
  const std::map<std::string, std::string>& metadata() const noexcept;

 private:
  struct Impl;
  explicit SafetensorsFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One tensor to write: `nbytes` bytes at `data`, which must equal numel(shape) * dtype_size(dtype).
struct VTLA_CORE_API SafetensorsTensorView {
  std::string name;
  StDtype dtype = StDtype::F32;
  std::vector<int64_t> shape;
  const void* data = nullptr;
  size_t nbytes = 0;
};

// Writes `tensors` (and `metadata`, omitted when empty) to `path` atomically: a temp file in the
// same directory is written, fsync'ed and renamed over `path`; on any failure the temp file is
// removed and an existing `path` is left untouched. Tensors are laid out sorted by name (whatever
// the order of `tensors`); the header is padded with spaces to a multiple of 8 bytes, as the
// reference implementation does. Duplicate, empty or "__metadata__" names are an Error.
VTLA_CORE_API void write_safetensors(const std::string& path, const std::vector<SafetensorsTensorView>& tensors,
                                     const std::map<std::string, std::string>& metadata = {});

// IEEE half and bfloat16 <-> float. Narrowing rounds to nearest, ties to even; overflow gives
// infinity; NaN stays NaN (quiet, sign kept); widening is exact.
VTLA_CORE_API uint16_t float_to_half(float value) noexcept;
VTLA_CORE_API float half_to_float(uint16_t bits) noexcept;
VTLA_CORE_API uint16_t float_to_bf16(float value) noexcept;
VTLA_CORE_API float bf16_to_float(uint16_t bits) noexcept;

}  // namespace vtla
