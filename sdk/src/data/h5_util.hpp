#pragma once
// Thin RAII and error helpers over the HDF5 C API for the episode format. Internal header.
// Every failure becomes a vtla::Error whose context is "<file>:<hdf5 path>" and whose message ends
// with HDF5's own innermost error description. HDF5's automatic error printing is switched off the
// first time any helper runs (quiet()), so nothing is ever printed to stderr.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vtla::data::h5 {

// Turns off HDF5's automatic error stack printing (idempotent).
void quiet();
// The deepest description on HDF5's current error stack ("" when empty), then clears the stack.
std::string last_error();
// Throws vtla::Error(file + ":" + obj, what + " (" + last_error() + ")").
[[noreturn]] void fail(const std::string& file, const std::string& obj, const std::string& what);

// Owns one hid_t and closes it with the matching H5*close.
class Hid {
 public:
  Hid() = default;
  explicit Hid(hid_t id) : id_(id) {}
  ~Hid() { reset(); }
  Hid(Hid&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) { reset(); id_ = o.id_; o.id_ = H5I_INVALID_HID; }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  hid_t get() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing (the caller closes and checks the status).
  hid_t release() noexcept { const hid_t id = id_; id_ = H5I_INVALID_HID; return id; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Whether the link `path` (relative to `loc`, '/'-separated) exists, checking each component.
bool exists(hid_t loc, const std::string& path);

// Object names directly under a group, in HDF5's name order.
std::vector<std::string> children(hid_t group, const std::string& file, const std::string& where);

// Attributes on object `obj` (a file/group/dataset id). `where` names obj in errors.
void write_attr_string(hid_t obj, const char* name, const std::string& value, const std::string& file, const std::string& where);
void write_attr_int(hid_t obj, const char* name, int64_t value, const std::string& file, const std::string& where);
void write_attr_double(hid_t obj, const char* name, double value, const std::string& file, const std::string& where);
bool has_attr(hid_t obj, const char* name);
// Fixed-length or variable-length strings.
std::string read_attr_string(hid_t obj, const char* name, const std::string& file, const std::string& where);
// Integer, enum (h5py bool) or float attributes, converted.
int64_t read_attr_int(hid_t obj, const char* name, const std::string& file, const std::string& where);
double read_attr_double(hid_t obj, const char* name, const std::string& file, const std::string& where);

// Datasets. `mem_type` is H5T_NATIVE_FLOAT or H5T_NATIVE_UINT8; `chunk_rows` > 0 with gzip_level > 0
// chunks one leading index per chunk and deflates.
void write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                   const std::vector<int64_t>& shape, const void* data, int gzip_level,
                   const std::string& file, const std::string& where);
// Shape of dataset `name` under `parent`; an Error naming the path when absent.
std::vector<int64_t> dataset_shape(hid_t parent, const std::string& name, const std::string& file, const std::string& where);
// Read a whole dataset into `out`: read_float accepts any float or integer class and converts to
// f32 (f64 recordings read as is); read_u8 accepts integer classes only (images). Return the shape.
std::vector<int64_t> read_float(hid_t parent, const std::string& name, std::vector<float>& out,
                                const std::string& file, const std::string& where);
std::vector<int64_t> read_u8(hid_t parent, const std::string& name, std::vector<uint8_t>& out,
                             const std::string& file, const std::string& where);

}  // namespace vtla::data::h5
