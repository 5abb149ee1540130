#include "data/h5_util.hpp"

#include "data/h5_chunk_check.hpp"

#include <cstring>
#include <mutex>

#include "vtla/core/error.hpp"

namespace vtla::data::h5 {

void quiet() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

namespace {

herr_t walk_cb(unsigned /*n*/, const H5E_error2_t* err, void* client) {
  auto* out = static_cast<std::string*>(client);
  if (err && err->desc && *err->desc) *out = err->desc;  // walking downward: the last one is the root cause
  return 0;
}

}  // namespace

std::string last_error() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, &desc);
  H5Eclear2(H5E_DEFAULT);
  return desc;
}

void fail(const std::string& file, const std::string& obj, const std::string& what) {
  const std::string cause = last_error();
  throw Error(file + ":" + obj, cause.empty() ? what : what + " (" + cause + ")");
}

void Hid::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists fails (rather than returning false) when an intermediate group is missing, so walk
  // the path one component at a time.
  std::string prefix;
  size_t start = 0;
  while (start <= path.size()) {
    size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    if (slash > start) {
      prefix += (prefix.empty() ? "" : "/") + path.substr(start, slash - start);
      if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    start = slash + 1;
  }
  return true;
}

namespace {

herr_t iter_cb(hid_t /*g*/, const char* name, const H5L_info_t* /*info*/, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> children(hid_t group, const std::string& file, const std::string& where) {
  std::vector<std::string> names;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, iter_cb, &names) < 0)
    fail(file, where, "cannot list group");
  return names;
}

namespace {

Hid scalar_space() { return Hid(H5Screate(H5S_SCALAR)); }

void write_attr(hid_t obj, const char* name, hid_t type, const void* value, const std::string& file,
                const std::string& where) {
  if (H5Aexists(obj, name) > 0) H5Adelete(obj, name);
  Hid space = scalar_space();
  Hid attr(H5Acreate2(obj, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) fail(file, where, std::string("cannot create attribute '") + name + "'");
  if (H5Awrite(attr.get(), type, value) < 0) fail(file, where, std::string("cannot write attribute '") + name + "'");
}

Hid open_attr(hid_t obj, const char* name, const std::string& file, const std::string& where) {
  if (H5Aexists(obj, name) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error(file + ":" + where, std::string("missing attribute '") + name + "'");
  }
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT));
  if (!attr.valid()) fail(file, where, std::string("cannot open attribute '") + name + "'");
  // Every attribute of the format holds one value, and the readers read into room for one: an
  // attribute with an array dataspace would have H5Aread write past that room (and leak all
  // but the first of its variable-length strings).
  Hid space(H5Aget_space(attr.get()));
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n != 1)
    throw Error(file + ":" + where, std::string("attribute '") + name + "' holds " +
                                        (n < 0 ? std::string("an unreadable number of") : std::to_string(n)) +
                                        " values, expected one");
  return attr;
}

}  // namespace

void write_attr_string(hid_t obj, const char* name, const std::string& value, const std::string& file,
                       const std::string& where) {
  // Fixed-length, NUL-terminated ASCII/UTF-8 (what h5py reads back as str/bytes alike).
  Hid type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), value.size() + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  write_attr(obj, name, type.get(), value.c_str(), file, where);
}

void write_attr_int(hid_t obj, const char* name, int64_t value, const std::string& file, const std::string& where) {
  write_attr(obj, name, H5T_NATIVE_INT64, &value, file, where);
}

void write_attr_double(hid_t obj, const char* name, double value, const std::string& file, const std::string& where) {
  write_attr(obj, name, H5T_NATIVE_DOUBLE, &value, file, where);
}

bool has_attr(hid_t obj, const char* name) {
  const htri_t r = H5Aexists(obj, name);
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

constexpr size_t kMaxStringAttrBytes = 1u << 20;

std::string read_attr_string(hid_t obj, const char* name, const std::string& file, const std::string& where) {
  Hid attr = open_attr(obj, name, file, where);
  Hid ftype(H5Aget_type(attr.get()));
  const std::string what = std::string("attribute '") + name + "'";
  if (H5Tget_class(ftype.get()) != H5T_STRING) throw Error(file + ":" + where, what + " is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Hid mtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(mtype.get(), H5T_VARIABLE);
    H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get()));
    char* s = nullptr;
    if (H5Aread(attr.get(), mtype.get(), &s) < 0) fail(file, where, "cannot read " + what);
    std::string out = s ? s : "";
    Hid space(H5Aget_space(attr.get()));
    H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, &s);
    return out;
  }
  // The type's size is a 4-byte field a hostile file sets freely; the format's strings are names
  // and short metadata.
  const size_t n = H5Tget_size(ftype.get());
  if (n > kMaxStringAttrBytes)
    throw Error(file + ":" + where, what + " is a " + std::to_string(n) + "-byte string, over the " +
                                        std::to_string(kMaxStringAttrBytes) + "-byte limit");
  std::string buf(n, '\0');
  if (H5Aread(attr.get(), ftype.get(), buf.data()) < 0) fail(file, where, "cannot read " + what);
  const size_t nul = buf.find('\0');
  if (nul != std::string::npos) buf.resize(nul);
  while (!buf.empty() && buf.back() == ' ') buf.pop_back();  // H5T_STR_SPACEPAD
  return buf;
}

int64_t read_attr_int(hid_t obj, const char* name, const std::string& file, const std::string& where) {
  Hid attr = open_attr(obj, name, file, where);
  Hid ftype(H5Aget_type(attr.get()));
  const std::string what = std::string("attribute '") + name + "'";
  const H5T_class_t cls = H5Tget_class(ftype.get());
  if (cls == H5T_ENUM) {
    // h5py stores numpy bools as an int8 enum {FALSE, TRUE}: read the native enum, then decode its
    // base integer by size and sign.
    Hid base(H5Tget_super(ftype.get()));
    Hid mtype(H5Tget_native_type(ftype.get(), H5T_DIR_ASCEND));
    const size_t size = H5Tget_size(mtype.get());
    const bool is_signed = H5Tget_sign(base.get()) == H5T_SGN_2;
    if (size > 8) throw Error(file + ":" + where, what + " is an enum wider than 64 bits");
    unsigned char buf[8] = {0};
    if (H5Aread(attr.get(), mtype.get(), buf) < 0) fail(file, where, "cannot read " + what);
    switch (size) {
      case 1: { int8_t s; uint8_t u; std::memcpy(&s, buf, 1); std::memcpy(&u, buf, 1); return is_signed ? s : u; }
      case 2: { int16_t s; uint16_t u; std::memcpy(&s, buf, 2); std::memcpy(&u, buf, 2); return is_signed ? s : u; }
      case 4: { int32_t s; uint32_t u; std::memcpy(&s, buf, 4); std::memcpy(&u, buf, 4); return is_signed ? s : static_cast<int64_t>(u); }
      default: { int64_t s; std::memcpy(&s, buf, 8); return s; }
    }
  }
  if (cls == H5T_INTEGER) {
    int64_t v = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) fail(file, where, "cannot read " + what);
    return v;
  }
  if (cls == H5T_FLOAT) {
    double v = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail(file, where, "cannot read " + what);
    return static_cast<int64_t>(v);
  }
  throw Error(file + ":" + where, what + " is not a number");
}

double read_attr_double(hid_t obj, const char* name, const std::string& file, const std::string& where) {
  Hid attr = open_attr(obj, name, file, where);
  Hid ftype(H5Aget_type(attr.get()));
  const H5T_class_t cls = H5Tget_class(ftype.get());
  const std::string what = std::string("attribute '") + name + "'";
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) throw Error(file + ":" + where, what + " is not a number");
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail(file, where, "cannot read " + what);
  return v;
}

void write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
                   const std::vector<int64_t>& shape, const void* data, int gzip_level,
                   const std::string& file, const std::string& where) {
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (gzip_level > 0 && !dims.empty() && dims[0] > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;  // one time step per chunk: random access by t reads one chunk
    for (hsize_t d : chunk)
      if (d == 0) chunk.clear();
    if (!chunk.empty()) {
      H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
      H5Pset_deflate(dcpl.get(), static_cast<unsigned>(gzip_level));
    }
  }
  Hid ds(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!ds.valid()) fail(file, where + "/" + name, "cannot create dataset");
  if (H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(file, where + "/" + name, "cannot write dataset");
}

namespace {

Hid open_dataset(hid_t parent, const std::string& name, const std::string& file, const std::string& where) {
  if (!exists(parent, name)) throw Error(file + ":" + where + "/" + name, "missing dataset");
  Hid ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) fail(file, where + "/" + name, "cannot open dataset");
  return ds;
}

std::vector<int64_t> shape_of(hid_t ds) {
  Hid space(H5Dget_space(ds));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? static_cast<size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

// An array is read whole into memory, so its size is checked before allocating: a file can claim
// 2^40 elements in a few KB (a chunked dataset never written). The largest real array, an episode's
// camera frames, is ~0.6 GB at 3,000 frames of 256x256 RGB.
constexpr uint64_t kMaxDatasetBytes = 4ull << 30;

// The element count of `shape` when it and its byte size (elem_size each) are within the limit.
uint64_t checked_elements(const std::vector<int64_t>& shape, size_t elem_size, const std::string& file,
                          const std::string& path) {
  uint64_t n = 1, bytes = 0;
  bool overflow = false;
  for (int64_t d : shape) overflow = overflow || d < 0 || __builtin_mul_overflow(n, static_cast<uint64_t>(d), &n);
  overflow = overflow || __builtin_mul_overflow(n, static_cast<uint64_t>(elem_size), &bytes);
  if (overflow || bytes > kMaxDatasetBytes)
    throw Error(file + ":" + path, "refused: shape " + shape_string(shape) + " is " +
                                       (overflow ? std::string("over 2^64") : std::to_string(n)) + " elements (" +
                                       std::to_string(elem_size) + " bytes each in memory), over the " +
                                       std::to_string(kMaxDatasetBytes) + "-byte limit for one array read whole");
  return n;
}

// Deflate, the strongest filter h5py offers, expands at most ~1032:1; a filtered dataset that
// claims more than this per stored byte is refused rather than allocated.
constexpr uint64_t kMaxFilterExpansion = 1100;

// A dataset's shape is a header field: memory is allocated from it only when the file stores the
// bytes that fill it. Without this a few-KB file claims a 4 GiB array of fill values (a chunked
// dataset never written, a contiguous one with no address) and the reader allocates it.
// `bytes`: what the shape and the file's element type need.
void check_stored_bytes(hid_t ds, hid_t dcpl, uint64_t bytes, const std::string& file, const std::string& path) {
  if (bytes == 0) return;
  const bool filtered = H5Pget_nfilters(dcpl) > 0;
  const uint64_t storage = H5Dget_storage_size(ds);
  uint64_t covered = 0;
  if (__builtin_mul_overflow(storage, filtered ? kMaxFilterExpansion : 1, &covered)) covered = UINT64_MAX;
  if (covered < bytes)
    throw Error(file + ":" + path, "refused: the dataset stores " + std::to_string(storage) + " bytes" +
                                       (filtered ? " (filtered)" : "") + ", its shape and type need " +
                                       std::to_string(bytes) + " (never written, partly written or corrupt)");
}

// libhdf5 trusts a contiguous dataset's address and reads through bad pointers when the data it
// names lies past the end of the file (a truncated or hand-edited file): check the extent first.
void check_contiguous_extent(hid_t ds, hid_t dcpl, uint64_t bytes, const std::string& file, const std::string& path) {
  if (H5Pget_layout(dcpl) != H5D_CONTIGUOUS) return;
  const haddr_t offset = H5Dget_offset(ds);
  if (offset == HADDR_UNDEF) return;  // no storage: check_stored_bytes has refused a non-empty one
  // The layout message records the storage size separately from the shape; libhdf5 sizes its
  // buffers from one and copies by the other.
  const hsize_t storage = H5Dget_storage_size(ds);
  if (storage != bytes)
    throw Error(file + ":" + path, "refused: the dataset's storage holds " + std::to_string(storage) +
                                       " bytes, its shape and type need " + std::to_string(bytes) + " (corrupt)");
  Hid fid(H5Iget_file_id(ds));
  hsize_t file_size = 0;
  uint64_t end = 0;
  if (!fid.valid() || H5Fget_filesize(fid.get(), &file_size) < 0) fail(file, path, "cannot read the file size");
  if (__builtin_add_overflow(static_cast<uint64_t>(offset), bytes, &end) || end > file_size)
    throw Error(file + ":" + path, "refused: the dataset's " + std::to_string(bytes) + " bytes at offset " +
                                       std::to_string(offset) + " lie past the end of the " +
                                       std::to_string(file_size) + "-byte file (truncated or corrupt)");
}

template <typename T>
std::vector<int64_t> read_impl(hid_t parent, const std::string& name, std::vector<T>& out, hid_t mem_type,
                               bool allow_float, const std::string& file, const std::string& where) {
  Hid ds = open_dataset(parent, name, file, where);
  const std::string path = where + "/" + name;
  Hid ftype(H5Dget_type(ds.get()));
  const H5T_class_t cls = H5Tget_class(ftype.get());
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT))
    throw Error(file + ":" + path, allow_float ? "expected a numeric dataset" : "expected an integer (uint8) dataset");
  // The sizes the format and h5py write; a type's size is a header field a file sets freely.
  const size_t elem_size = H5Tget_size(ftype.get());
  const bool standard = cls == H5T_FLOAT ? (elem_size == 4 || elem_size == 8)
                                         : (elem_size == 1 || elem_size == 2 || elem_size == 4 || elem_size == 8);
  if (!standard)
    throw Error(file + ":" + path, "refused: a " + std::to_string(elem_size) + "-byte " +
                                       (cls == H5T_FLOAT ? "float" : "integer") + " element type (expected " +
                                       (cls == H5T_FLOAT ? "4 or 8" : "1, 2, 4 or 8") + " bytes)");
  std::vector<int64_t> shape = shape_of(ds.get());
  const uint64_t n = checked_elements(shape, sizeof(T), file, path);
  // No overflow: n is at most 2^32 (4 GiB of uint8) and an element at most 8 bytes.
  const uint64_t file_bytes = n * elem_size;
  Hid dcpl(H5Dget_create_plist(ds.get()));
  if (!dcpl.valid()) fail(file, path, "cannot read the dataset's storage properties");
  check_stored_bytes(ds.get(), dcpl.get(), file_bytes, file, path);
  check_contiguous_extent(ds.get(), dcpl.get(), file_bytes, file, path);
  check_chunks(ds.get(), dcpl.get(), n, elem_size, file, path);
  out.resize(static_cast<size_t>(n));
  if (n > 0 && H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(file, path, "cannot read dataset");
  return shape;
}

}  // namespace

std::vector<int64_t> dataset_shape(hid_t parent, const std::string& name, const std::string& file, const std::string& where) {
  Hid ds = open_dataset(parent, name, file, where);
  return shape_of(ds.get());
}

std::vector<int64_t> read_float(hid_t parent, const std::string& name, std::vector<float>& out,
                                const std::string& file, const std::string& where) {
  return read_impl(parent, name, out, H5T_NATIVE_FLOAT, true, file, where);
}

std::vector<int64_t> read_u8(hid_t parent, const std::string& name, std::vector<uint8_t>& out,
                             const std::string& file, const std::string& where) {
  return read_impl(parent, name, out, H5T_NATIVE_UINT8, false, file, where);
}

}  // namespace vtla::data::h5
