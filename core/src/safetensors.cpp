#include "vtla/core/safetensors.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vtla/core/error.hpp"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "safetensors.cpp assumes a little-endian host (the format is little-endian)"
#endif

namespace vtla {
namespace {

using json = nlohmann::json;

// Headers larger than this are refused before parsing, on the length field alone (the mapped
// header is not touched). The reference implementation allows 100 MB; 16 MiB holds ~150,000
// tensor entries of ~100 bytes.
constexpr uint64_t kMaxHeaderSize = 16ull << 20;
// JSON values (objects, arrays, numbers, strings; keys not counted) in one header, counted while
// before the JSON tree is built: the tree costs up to ~35 bytes per header byte ("[{},{},...]"), so
// the byte limit alone would let 16 MiB take ~550 MB. A tensor entry is ~10 values: 10^6 is
// ~100,000 tensors.
constexpr uint64_t kMaxHeaderValues = 1000000;

// Counts a header's JSON values on nlohmann's event stream, building nothing; stops (returns
// false) past kMaxHeaderValues or at a syntax error, which the DOM parse then words.
struct HeaderValueCounter : nlohmann::json_sax<json> {
  uint64_t values = 0;
  bool more() { return ++values <= kMaxHeaderValues; }
  bool null() override { return more(); }
  bool boolean(bool) override { return more(); }
  bool number_integer(number_integer_t) override { return more(); }
  bool number_unsigned(number_unsigned_t) override { return more(); }
  bool number_float(number_float_t, const string_t&) override { return more(); }
  bool string(string_t&) override { return more(); }
  bool binary(binary_t&) override { return more(); }
  bool start_object(std::size_t) override { return more(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return more(); }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

constexpr StDtype kAllDtypes[] = {StDtype::F32, StDtype::F16, StDtype::BF16, StDtype::F64, StDtype::I64,
                                  StDtype::I32, StDtype::I8,  StDtype::U8,   StDtype::BOOL};

std::string supported_dtypes() {
  std::string out;
  for (StDtype d : kAllDtypes) {
    if (!out.empty()) out += ", ";
    out += dtype_name(d);
  }
  return out;
}

std::string errno_string(int err) { return std::strerror(err); }

std::string json_type(const json& j) { return j.type_name(); }

std::string tensor_ctx(const std::string& name) { return "tensor '" + name + "'"; }

// numel(shape) * elem_size with overflow checks; nullopt on overflow.
std::optional<uint64_t> checked_bytes(const std::vector<int64_t>& shape, size_t elem_size) {
  uint64_t n = elem_size;
  for (int64_t d : shape) {
    if (d < 0) return std::nullopt;
    if (__builtin_mul_overflow(n, static_cast<uint64_t>(d), &n)) return std::nullopt;
  }
  // Spans are size_t in memory and int64 in LibTorch; keep totals representable in both.
  if (n > static_cast<uint64_t>(INT64_MAX)) return std::nullopt;
  return n;
}

uint64_t read_u64_le(const std::byte* p) {
  uint64_t v = 0;
  std::memcpy(&v, p, sizeof(v));  // host is little-endian (checked above)
  return v;
}

// Reads a non-negative JSON integer; throws the Error built by `fail` otherwise.
template <typename Fail>
uint64_t json_uint(const json& j, Fail&& fail) {
  if (j.is_number_unsigned()) return j.get<uint64_t>();
  if (j.is_number_integer()) {
    int64_t v = j.get<int64_t>();
    if (v < 0) fail("is negative (" + std::to_string(v) + ")");
    return static_cast<uint64_t>(v);
  }
  if (j.is_number_float()) fail("is not an integer (" + j.dump() + ")");
  fail("is not a number (got " + json_type(j) + ")");
  return 0;  // unreachable: fail throws
}

SafetensorsEntry parse_entry(const std::string& path, const std::string& name, const json& j,
                             uint64_t buffer_size, const std::byte* buffer) {
  auto fail = [&](const std::string& msg) { throw Error(path, tensor_ctx(name) + ": " + msg); };
  if (!j.is_object()) fail("header entry is not a JSON object (got " + json_type(j) + ")");
  for (const char* key : {"dtype", "shape", "data_offsets"}) {
    if (!j.contains(key)) fail(std::string("header entry has no \"") + key + "\"");
  }

  SafetensorsEntry e;
  e.name = name;

  const json& jd = j.at("dtype");
  if (!jd.is_string()) fail("\"dtype\" is not a string (got " + json_type(jd) + ")");
  const std::string dname = jd.get<std::string>();
  auto dtype = parse_dtype(dname);
  if (!dtype) fail("unsupported dtype '" + dname + "' (supported: " + supported_dtypes() + ")");
  e.dtype = *dtype;

  const json& js = j.at("shape");
  if (!js.is_array()) fail("\"shape\" is not an array (got " + json_type(js) + ")");
  e.shape.reserve(js.size());
  for (size_t i = 0; i < js.size(); ++i) {
    const json& d = js[i];
    if (d.is_number_integer() && !d.is_number_unsigned() && d.get<int64_t>() < 0) {
      fail("negative dimension " + std::to_string(d.get<int64_t>()) + " in shape " + js.dump());
    }
    uint64_t v = json_uint(d, [&](const std::string& m) { fail("shape dimension " + std::to_string(i) + " " + m); });
    if (v > static_cast<uint64_t>(INT64_MAX)) fail("shape dimension " + std::to_string(i) + " is too large (" + std::to_string(v) + ")");
    e.shape.push_back(static_cast<int64_t>(v));
  }
  auto bytes = checked_bytes(e.shape, dtype_size(e.dtype));
  if (!bytes) {
    fail("shape " + shape_string(e.shape) + " of " + dname + " overflows: its byte size is not representable");
  }

  const json& jo = j.at("data_offsets");
  if (!jo.is_array() || jo.size() != 2) {
    fail("\"data_offsets\" is not an array of two integers (got " + jo.dump() + ")");
  }
  e.begin = json_uint(jo[0], [&](const std::string& m) { fail("data_offsets begin " + m); });
  e.end = json_uint(jo[1], [&](const std::string& m) { fail("data_offsets end " + m); });
  const std::string offs = "data_offsets [" + std::to_string(e.begin) + ", " + std::to_string(e.end) + "]";
  if (e.begin > e.end) fail(offs + ": begin is after end");
  if (e.end > buffer_size) {
    fail(offs + " run past the end of the data buffer (" + std::to_string(buffer_size) +
         " bytes; file truncated?)");
  }
  if (e.end - e.begin != *bytes) {
    fail("shape " + shape_string(e.shape) + " of " + dname + " needs " + std::to_string(*bytes) + " bytes but " +
         offs + " span " + std::to_string(e.end - e.begin));
  }
  e.data = buffer + e.begin;
  return e;
}

// The file descriptor of a temp file and its name; removes the file unless committed.
struct TempFile {
  std::string name;
  int fd = -1;
  bool committed = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!committed && !name.empty()) ::unlink(name.c_str());
  }
};

void write_all(int fd, const void* data, size_t n, const std::string& path, const std::string& tmp) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    size_t chunk = std::min<size_t>(n, size_t{1} << 30);
    ssize_t w = ::write(fd, p, chunk);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw Error(path, "writing temporary file '" + tmp + "' failed: " + errno_string(errno));
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
}

}  // namespace

const char* dtype_name(StDtype dtype) {
  switch (dtype) {
    case StDtype::F32: return "F32";
    case StDtype::F16: return "F16";
    case StDtype::BF16: return "BF16";
    case StDtype::F64: return "F64";
    case StDtype::I64: return "I64";
    case StDtype::I32: return "I32";
    case StDtype::I8: return "I8";
    case StDtype::U8: return "U8";
    case StDtype::BOOL: return "BOOL";
  }
  return "?";
}

size_t dtype_size(StDtype dtype) {
  switch (dtype) {
    case StDtype::F64:
    case StDtype::I64: return 8;
    case StDtype::F32:
    case StDtype::I32: return 4;
    case StDtype::F16:
    case StDtype::BF16: return 2;
    case StDtype::I8:
    case StDtype::U8:
    case StDtype::BOOL: return 1;
  }
  return 0;
}

std::optional<StDtype> parse_dtype(std::string_view name) {
  for (StDtype d : kAllDtypes) {
    if (name == dtype_name(d)) return d;
  }
  return std::nullopt;
}

int64_t SafetensorsEntry::numel() const noexcept {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;  // validated on open: cannot overflow
  return n;
}

// ---------------------------------------------------------------------------------------------
// Reader

struct SafetensorsFile::Impl {
  std::string path;
  void* map = nullptr;
  size_t map_size = 0;
  uint64_t file_size = 0;
  uint64_t header_size = 0;
  std::vector<SafetensorsEntry> entries;  // sorted by name
  std::map<std::string, std::string> metadata;
  ~Impl() {
    if (map != nullptr) ::munmap(map, map_size);
  }
};

SafetensorsFile::SafetensorsFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SafetensorsFile::SafetensorsFile(SafetensorsFile&&) noexcept = default;
SafetensorsFile& SafetensorsFile::operator=(SafetensorsFile&&) noexcept = default;
SafetensorsFile::~SafetensorsFile() = default;

const std::string& SafetensorsFile::path() const noexcept { return impl_->path; }
uint64_t SafetensorsFile::file_size() const noexcept { return impl_->file_size; }
uint64_t SafetensorsFile::header_size() const noexcept { return impl_->header_size; }
const std::vector<SafetensorsEntry>& SafetensorsFile::entries() const noexcept { return impl_->entries; }
const std::map<std::string, std::string>& SafetensorsFile::metadata() const noexcept { return impl_->metadata; }

const SafetensorsEntry* SafetensorsFile::find(const std::string& name) const {
  const auto& es = impl_->entries;
  auto it = std::lower_bound(es.begin(), es.end(), name,
                             [](const SafetensorsEntry& e, const std::string& n) { return e.name < n; });
  return (it != es.end() && it->name == name) ? &*it : nullptr;
}

const SafetensorsEntry& SafetensorsFile::at(const std::string& name) const {
  if (const SafetensorsEntry* e = find(name)) return *e;
  throw Error(impl_->path, "no tensor named '" + name + "' (the file has " + std::to_string(impl_->entries.size()) +
                               " tensors)");
}

SafetensorsFile SafetensorsFile::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;

  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path, "cannot open safetensors file: " + errno_string(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int err = errno;
    ::close(fd);
    throw Error(path, "cannot stat safetensors file: " + errno_string(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(path, "not a regular file");
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  impl->file_size = size;
  if (size < 8) {
    ::close(fd);
    throw Error(path, "file is " + std::to_string(size) +
                          " bytes, shorter than the 8-byte header length (empty or not a safetensors file)");
  }
  void* map = ::mmap(nullptr, static_cast<size_t>(size), PROT_READ, MAP_PRIVATE, fd, 0);
  int map_err = errno;
  ::close(fd);  // the mapping keeps the file alive
  if (map == MAP_FAILED) throw Error(path, "mmap failed: " + errno_string(map_err));
  impl->map = map;
  impl->map_size = static_cast<size_t>(size);
  const auto* bytes = static_cast<const std::byte*>(map);

  const uint64_t n = read_u64_le(bytes);
  impl->header_size = n;
  if (n == 0) throw Error(path, "header length is 0 (not a safetensors file)");
  if (n > kMaxHeaderSize) {
    throw Error(path, "header length " + std::to_string(n) + " exceeds the " + std::to_string(kMaxHeaderSize) +
                          "-byte limit (corrupt or not a safetensors file)");
  }
  if (n > size - 8) {
    throw Error(path, "header length " + std::to_string(n) + " runs past the end of the file (" +
                          std::to_string(size) + " bytes; truncated?)");
  }

  json header;
  const char* hbegin = reinterpret_cast<const char*>(bytes + 8);
  try {
    HeaderValueCounter counter;
    if (!json::sax_parse(hbegin, hbegin + n, &counter) && counter.values > kMaxHeaderValues)
      throw Error(path, "header holds more than " + std::to_string(kMaxHeaderValues) +
                            " JSON values, the limit for one header (corrupt or not a safetensors file)");
    header = json::parse(hbegin, hbegin + n);
  } catch (const json::exception& e) {
    throw Error(path, std::string("header is not valid JSON: ") + e.what());
  }
  if (!header.is_object()) throw Error(path, "header is not a JSON object (got " + json_type(header) + ")");

  const std::byte* buffer = bytes + 8 + n;
  const uint64_t buffer_size = size - 8 - n;
  for (const auto& [key, value] : header.items()) {
    if (key == "__metadata__") {
      if (!value.is_object()) throw Error(path, "\"__metadata__\" is not a JSON object (got " + json_type(value) + ")");
      for (const auto& [mk, mv] : value.items()) {
        if (!mv.is_string()) {
          throw Error(path, "metadata key '" + mk + "': value is not a string (got " + json_type(mv) + ")");
        }
        impl->metadata.emplace(mk, mv.get<std::string>());
      }
      continue;
    }
    impl->entries.push_back(parse_entry(path, key, value, buffer_size, buffer));
  }

  // Overlap check: sort the non-empty ranges by begin; each must start at or after the end of
  // every range before it. (Gaps are allowed; every read is bounds-checked above.)
  std::vector<const SafetensorsEntry*> by_begin;
  for (const auto& e : impl->entries) {
    if (e.end > e.begin) by_begin.push_back(&e);
  }
  std::sort(by_begin.begin(), by_begin.end(), [](const SafetensorsEntry* a, const SafetensorsEntry* b) {
    return a->begin != b->begin ? a->begin < b->begin : a->end < b->end;
  });
  const SafetensorsEntry* furthest = nullptr;
  for (const SafetensorsEntry* e : by_begin) {
    if (furthest != nullptr && e->begin < furthest->end) {
      throw Error(path, tensor_ctx(e->name) + ": data_offsets [" + std::to_string(e->begin) + ", " +
                            std::to_string(e->end) + "] overlap tensor '" + furthest->name + "' [" +
                            std::to_string(furthest->begin) + ", " + std::to_string(furthest->end) + "]");
    }
    if (furthest == nullptr || e->end > furthest->end) furthest = e;
  }

  std::sort(impl->entries.begin(), impl->entries.end(),
            [](const SafetensorsEntry& a, const SafetensorsEntry& b) { return a.name < b.name; });
  return SafetensorsFile(std::move(impl));
}

// ---------------------------------------------------------------------------------------------
// Writer

void write_safetensors(const std::string& path, const std::vector<SafetensorsTensorView>& tensors,
                       const std::map<std::string, std::string>& metadata) {
  // Validate everything before touching the file system.
  std::vector<size_t> order(tensors.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tensors[a].name < tensors[b].name; });
  for (size_t k = 0; k < order.size(); ++k) {
    const SafetensorsTensorView& t = tensors[order[k]];
    if (t.name.empty()) throw Error(path, "cannot save a tensor with an empty name");
    if (t.name == "__metadata__") throw Error(path, "'__metadata__' is reserved and cannot name a tensor");
    if (k > 0 && tensors[order[k - 1]].name == t.name) throw Error(path, tensor_ctx(t.name) + ": duplicate name");
    for (int64_t d : t.shape) {
      if (d < 0) throw Error(path, tensor_ctx(t.name) + ": negative dimension in shape " + shape_string(t.shape));
    }
    auto bytes = checked_bytes(t.shape, dtype_size(t.dtype));
    if (!bytes) throw Error(path, tensor_ctx(t.name) + ": shape " + shape_string(t.shape) + " overflows");
    if (*bytes != t.nbytes) {
      throw Error(path, tensor_ctx(t.name) + ": shape " + shape_string(t.shape) + " of " + dtype_name(t.dtype) +
                            " needs " + std::to_string(*bytes) + " bytes but " + std::to_string(t.nbytes) +
                            " were given");
    }
    if (t.nbytes > 0 && t.data == nullptr) throw Error(path, tensor_ctx(t.name) + ": data is null");
  }

  json header = json::object();
  uint64_t offset = 0;
  for (size_t i : order) {
    const SafetensorsTensorView& t = tensors[i];
    header[t.name] = {{"dtype", dtype_name(t.dtype)}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.nbytes}}};
    offset += t.nbytes;
  }
  if (!metadata.empty()) header["__metadata__"] = metadata;
  std::string text;
  try {
    text = header.dump();
  } catch (const json::exception& e) {  // e.g. a name or metadata string that is not UTF-8
    throw Error(path, std::string("cannot encode the header: ") + e.what());
  }
  text.append((8 - text.size() % 8) % 8, ' ');
  if (text.size() > kMaxHeaderSize) {
    throw Error(path, "header would be " + std::to_string(text.size()) + " bytes, over the " +
                          std::to_string(kMaxHeaderSize) + "-byte limit readers enforce");
  }

  const std::filesystem::path target(path);
  if (!target.has_filename()) throw Error(path, "not a file path");
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";

  static std::atomic<uint64_t> counter{0};
  TempFile tmp;
  for (int attempt = 0; attempt < 100 && tmp.fd < 0; ++attempt) {
    std::ostringstream name;
    name << "." << target.filename().string() << ".tmp-" << ::getpid() << "-" << counter.fetch_add(1);
    const std::string candidate = (dir / name.str()).string();
    int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      tmp.fd = fd;
      tmp.name = candidate;
    } else if (errno != EEXIST) {
      throw Error(path, "cannot create a temporary file in '" + dir.string() + "': " + errno_string(errno));
    }
  }
  if (tmp.fd < 0) throw Error(path, "cannot create a temporary file in '" + dir.string() + "': too many collisions");

  unsigned char len[8];
  uint64_t n = text.size();
  std::memcpy(len, &n, sizeof(len));  // little-endian host
  write_all(tmp.fd, len, sizeof(len), path, tmp.name);
  write_all(tmp.fd, text.data(), text.size(), path, tmp.name);
  for (size_t i : order) write_all(tmp.fd, tensors[i].data, tensors[i].nbytes, path, tmp.name);

  if (::fsync(tmp.fd) != 0) throw Error(path, "fsync of '" + tmp.name + "' failed: " + errno_string(errno));
  int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) throw Error(path, "closing '" + tmp.name + "' failed: " + errno_string(errno));
  if (::rename(tmp.name.c_str(), path.c_str()) != 0) {
    throw Error(path, "renaming '" + tmp.name + "' into place failed: " + errno_string(errno));
  }
  tmp.committed = true;
  // Make the rename itself durable; best effort (some file systems refuse fsync on directories).
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

// ---------------------------------------------------------------------------------------------
// Half / bfloat16

uint16_t float_to_half(float value) noexcept {
  uint32_t x;
  std::memcpy(&x, &value, sizeof(x));
  const uint16_t sign = static_cast<uint16_t>((x >> 16) & 0x8000u);
  const uint32_t ax = x & 0x7fffffffu;
  if (ax >= 0x7f800000u) {  // inf / NaN
    if (ax > 0x7f800000u) return static_cast<uint16_t>(sign | 0x7e00u | ((ax >> 13) & 0x3ffu));
    return static_cast<uint16_t>(sign | 0x7c00u);
  }
  if (ax >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);  // >= 65520 rounds to inf
  if (ax >= 0x38800000u) {                                              // normal half (>= 2^-14)
    const uint32_t e = ax - 0x38000000u;                                // rebias exponent 127 -> 15
    const uint32_t r = e + 0xfffu + ((e >> 13) & 1u);                   // round to nearest even
    return static_cast<uint16_t>(sign | (r >> 13));
  }
  // Subnormal half: value / 2^-24, rounded to nearest even.
  const uint32_t exp = ax >> 23;
  if (exp < 102) return sign;  // < 2^-25 (float subnormals included): rounds to zero
  const uint32_t m = (ax & 0x7fffffu) | 0x800000u;
  const uint32_t shift = 126 - exp;  // 14..24
  uint32_t q = m >> shift;
  const uint32_t rem = m & ((1u << shift) - 1u);
  const uint32_t half = 1u << (shift - 1);
  if (rem > half || (rem == half && (q & 1u))) ++q;
  return static_cast<uint16_t>(sign | q);
}

float half_to_float(uint16_t h) noexcept {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  int32_t e = (h >> 10) & 0x1f;
  uint32_t m = h & 0x3ffu;
  uint32_t bits;
  if (e == 0x1f) {
    bits = sign | 0x7f800000u | (m << 13);
  } else if (e == 0) {
    if (m == 0) {
      bits = sign;
    } else {
      e = 1;
      while ((m & 0x400u) == 0) {
        m <<= 1;
        --e;
      }
      m &= 0x3ffu;
      bits = sign | (static_cast<uint32_t>(e + 112) << 23) | (m << 13);
    }
  } else {
    bits = sign | (static_cast<uint32_t>(e + 112) << 23) | (m << 13);
  }
  float f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

uint16_t float_to_bf16(float value) noexcept {
  uint32_t x;
  std::memcpy(&x, &value, sizeof(x));
  if ((x & 0x7fffffffu) > 0x7f800000u) return static_cast<uint16_t>((x >> 16) | 0x40u);  // quiet NaN
  x += 0x7fffu + ((x >> 16) & 1u);
  return static_cast<uint16_t>(x >> 16);
}

float bf16_to_float(uint16_t bits) noexcept {
  const uint32_t x = static_cast<uint32_t>(bits) << 16;
  float f;
  std::memcpy(&f, &x, sizeof(f));
  return f;
}

}  // namespace vtla
