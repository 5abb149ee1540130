#include "vtla/core/registry.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "vtla/core/action_head.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/version.hpp"

// The opaque C handle that carries the C++ creation arguments through the C entry point.
struct VtlaCreateArgs {
  const vtla::PluginArgs* args;
};

namespace vtla {

namespace fs = std::filesystem;

struct LoadedLibrary {
  std::string path;
  void* handle = nullptr;  // never dlclose'd: LibTorch-linked libraries crash when unloaded
  const VtlaPluginDescriptor* descriptor = nullptr;
};

struct PluginRegistry::Entry {
  PluginTypeInfo info;
  const VtlaFactory* factory = nullptr;
  std::shared_ptr<LoadedLibrary> library;
};

namespace detail {
void write_error(VtlaErrorBuf* err, const char* message) noexcept {
  if (!err || !err->data || err->capacity == 0) return;
  std::strncpy(err->data, message ? message : "", err->capacity - 1);
  err->data[err->capacity - 1] = '\0';
}
const PluginArgs& unwrap(const VtlaCreateArgs* args) noexcept { return *args->args; }
}  // namespace detail

namespace {

const std::set<std::string>& known_kinds() {
  static const std::set<std::string> kinds = {Encoder::kKind, Fusion::kKind, ActionHead::kKind, EndEffector::kKind};
  return kinds;
}

std::string str_or(const char* s, const char* fallback) { return s ? std::string(s) : std::string(fallback); }

// Limits on what one descriptor may declare. A descriptor is read in place from the library's
// memory, so a count larger than its array would read past it: the shipped libraries declare one
// type each, and a type has at most ~30 parameters.
constexpr uint32_t kMaxFactoriesPerLibrary = 256;
constexpr uint32_t kMaxParamsPerType = 256;
constexpr size_t kMaxTypeNameLength = 128;
constexpr size_t kMaxTextLength = 4096;  // a version, library name or one-line doc

// `text` with every control character (and a non-ASCII byte, where `ascii_only`) written as \xNN,
// so a hostile string cannot drive the terminal that prints the message.
std::string escaped(const std::string& text, bool ascii_only = false) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || (ascii_only && u >= 0x80)) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// A string field of the descriptor, read at most `max_length` + 1 bytes far: "" for null; an
// Error naming the field when it is longer or holds a control character.
std::string read_text(const char* s, size_t max_length, const std::string& where, const std::string& field) {
  if (!s) return "";
  const size_t n = strnlen(s, max_length + 1);
  const std::string text(s, n);
  if (n > max_length)
    throw Error(where, field + " '" + escaped(text.substr(0, 64)) + "...' is longer than " + std::to_string(max_length) +
                           " characters");
  if (std::any_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw Error(where, field + " '" + escaped(text) + "' contains control characters");
  return text;
}

// "kind.name": the kind, then letters, digits, '_', '-' and '.' (ASCII only, as configs spell it).
bool is_type_name(const std::string& type, const std::string& kind) {
  if (type.rfind(kind + ".", 0) != 0 || type.size() <= kind.size() + 1) return false;
  return std::all_of(type.begin() + static_cast<std::ptrdiff_t>(kind.size()) + 1, type.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
  });
}

// "1.13.0" -> "1.13" (LibTorch breaks ABI between minor releases, not patch releases).
std::string major_minor(const std::string& v) {
  auto first = v.find('.');
  if (first == std::string::npos) return v;
  auto second = v.find('.', first + 1);
  return second == std::string::npos ? v : v.substr(0, second);
}

std::string major_of(const std::string& v) { return v.substr(0, v.find('.')); }

std::string library_dir_of_core() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&PluginRegistry::default_search_dirs), &info) && info.dli_fname) {
    fs::path p = fs::absolute(info.dli_fname).parent_path();
    return p.string();
  }
  return {};
}

std::string executable_dir() {
  char buf[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return {};
  buf[n] = '\0';
  return fs::path(buf).parent_path().string();
}

std::string canonical_or_same(const std::string& p) {
  std::error_code ec;
  auto c = fs::weakly_canonical(p, ec);
  return ec ? p : c.string();
}

}  // namespace

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::default_search_dirs() {
  std::vector<std::string> dirs;
  auto add = [&](const std::string& d) {
    if (d.empty()) return;
    std::string c = canonical_or_same(d);
    if (std::find(dirs.begin(), dirs.end(), c) == dirs.end()) dirs.push_back(c);
  };
  if (const char* env = std::getenv("VTLA_PLUGIN_PATH"))
    for (const auto& d : split_search_path(env)) add(d);
  if (auto core = library_dir_of_core(); !core.empty()) add((fs::path(core) / "vtla" / "plugins").string());
#ifdef VTLA_INSTALL_PLUGIN_DIR
  add(VTLA_INSTALL_PLUGIN_DIR);
#endif
  add(executable_dir());
  return dirs;
}

void PluginRegistry::load_library(const std::string& path_in) {
  const std::string path = canonical_or_same(path_in);
  const std::string where = "plugin library '" + path + "'";
  for (const auto& lib : libraries_)
    if (lib->path == path) return;  // already loaded
  if (!fs::exists(path)) throw Error(where, "no such file");

  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw Error(where, std::string("dlopen failed: ") + str_or(dlerror(), "unknown error"));
  dlerror();
  auto init = reinterpret_cast<VtlaPluginInitFn>(dlsym(handle, VTLA_PLUGIN_ENTRY_SYMBOL));
  if (!init)
    throw Error(where, std::string("has no entry symbol '") + VTLA_PLUGIN_ENTRY_SYMBOL +
                           "' (not an OmniVTLA plugin, or built without VTLA_DEFINE_PLUGIN)");

  const VtlaPluginDescriptor* d = nullptr;
  try {
    d = init(VTLA_PLUGIN_ABI_VERSION);
  } catch (const std::exception& e) {
    throw Error(where, std::string("entry '") + VTLA_PLUGIN_ENTRY_SYMBOL + "' threw: " + e.what());
  } catch (...) {
    throw Error(where, std::string("entry '") + VTLA_PLUGIN_ENTRY_SYMBOL + "' threw a non-standard exception");
  }
  if (!d)
    throw Error(where, "entry returned no descriptor for host plugin ABI " + std::to_string(VTLA_PLUGIN_ABI_VERSION));

  // Checks in order of what can be read safely: the struct size guards every later field.
  if (d->struct_size < offsetof(VtlaPluginDescriptor, abi_version) + sizeof(uint32_t))
    throw Error(where, "descriptor struct_size " + std::to_string(d->struct_size) + " is too small");
  if (d->abi_version != VTLA_PLUGIN_ABI_VERSION)
    throw Error(where, "plugin ABI version " + std::to_string(d->abi_version) + " does not match this SDK's plugin ABI version " +
                           std::to_string(VTLA_PLUGIN_ABI_VERSION) + "; rebuild the plugin against SDK " + VTLA_SDK_VERSION);
  if (d->struct_size < sizeof(VtlaPluginDescriptor))
    throw Error(where, "descriptor struct_size " + std::to_string(d->struct_size) + " is smaller than ABI " +
                           std::to_string(VTLA_PLUGIN_ABI_VERSION) + "'s " + std::to_string(sizeof(VtlaPluginDescriptor)));
  if (d->api_version < VTLA_PLUGIN_API_VERSION)
    throw Error(where, "plugin API version " + std::to_string(d->api_version) + " is older than the required API version " +
                           std::to_string(VTLA_PLUGIN_API_VERSION));
  const std::string sdk = str_or(d->sdk_version, "");
  if (major_of(sdk) != major_of(VTLA_SDK_VERSION))
    throw Error(where, "built for SDK version '" + sdk + "', this SDK is " + VTLA_SDK_VERSION);
  const std::string torch = str_or(d->torch_version, "");
  if (major_minor(torch) != major_minor(VTLA_TORCH_VERSION))
    throw Error(where, "built against LibTorch '" + torch + "', this SDK uses LibTorch " + VTLA_TORCH_VERSION);
  if (d->cxx11_abi != VTLA_CXX11_ABI)
    throw Error(where, "built with _GLIBCXX_USE_CXX11_ABI=" + std::to_string(d->cxx11_abi) + ", this SDK uses " +
                           std::to_string(VTLA_CXX11_ABI));
  if (d->n_factories > kMaxFactoriesPerLibrary)
    throw Error(where, "descriptor claims " + std::to_string(d->n_factories) + " factories, over the limit of " +
                           std::to_string(kMaxFactoriesPerLibrary) + " per library (a corrupt descriptor?)");
  if (d->n_factories > 0 && !d->factories) throw Error(where, "descriptor lists factories but the array is null");

  auto library = std::make_shared<LoadedLibrary>();
  library->path = path;
  library->handle = handle;
  library->descriptor = d;
  std::string lib_name = read_text(d->name, kMaxTextLength, where, "library name");
  if (lib_name.empty()) lib_name = fs::path(path).filename().string();

  std::vector<std::unique_ptr<Entry>> fresh;
  for (uint32_t i = 0; i < d->n_factories; ++i) {
    const VtlaFactory& f = d->factories[i];
    const std::string fw = where + ", factory #" + std::to_string(i);
    if (f.struct_size < sizeof(VtlaFactory))
      throw Error(fw, "factory struct_size " + std::to_string(f.struct_size) + " is smaller than " + std::to_string(sizeof(VtlaFactory)));
    const std::string kind = f.kind ? std::string(f.kind, strnlen(f.kind, kMaxTypeNameLength + 1)) : "";
    const std::string type = f.type ? std::string(f.type, strnlen(f.type, kMaxTypeNameLength + 1)) : "";
    if (!known_kinds().count(kind))
      throw Error(fw, "unknown kind '" + escaped(kind, true) + "' (expected encoder, fusion, action_head or end_effector)");
    if (type.size() > kMaxTypeNameLength)
      throw Error(fw, "type name '" + escaped(type.substr(0, 64), true) + "...' is longer than " +
                          std::to_string(kMaxTypeNameLength) + " characters");
    if (!is_type_name(type, kind))
      throw Error(fw, "type name '" + escaped(type, true) + "' must be '" + kind +
                          ".<name>', the name of ASCII letters, digits, '_', '-' and '.'");
    if (!f.create || !f.destroy) throw Error(fw, "type '" + type + "' has no create/destroy function");
    if (f.n_params > kMaxParamsPerType)
      throw Error(fw, "type '" + type + "' claims " + std::to_string(f.n_params) + " parameters, over the limit of " +
                          std::to_string(kMaxParamsPerType) + " per type");
    if (f.n_params > 0 && !f.params) throw Error(fw, "type '" + type + "' lists parameters but the array is null");
    const std::string version = read_text(f.version, kMaxTextLength, fw, "type '" + type + "': version");
    const std::string doc = read_text(f.doc, kMaxTextLength, fw, "type '" + type + "': doc");
    const ParamSchema schema{type, f.params, f.n_params};
    try {
      check_schema(schema);  // a default that does not parse would otherwise fail every block later
    } catch (const Error& e) {
      throw Error(fw, escaped(e.what()));
    }
    for (const auto& e : fresh)
      if (e->info.type == type) throw Error(where, "declares type '" + type + "' twice");
    for (const auto& e : entries_)
      if (e->info.type == type)
        throw Error(where, "duplicate type '" + type + "': already registered from '" + e->info.library_path + "'");
    auto entry = std::make_unique<Entry>();
    entry->info = PluginTypeInfo{kind, type, version.empty() ? "?" : version, doc, lib_name, path, schema};
    entry->factory = &f;
    entry->library = library;
    fresh.push_back(std::move(entry));
  }
  libraries_.push_back(library);
  for (auto& e : fresh) entries_.push_back(std::move(e));
}

int PluginRegistry::scan_directory(const std::string& dir_in) {
  const std::string dir = canonical_or_same(dir_in);
  if (std::find(scanned_dirs_.begin(), scanned_dirs_.end(), dir) == scanned_dirs_.end()) scanned_dirs_.push_back(dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<std::string> files;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    const std::string name = item.path().filename().string();
    if (item.is_regular_file(ec) && name.rfind("libvtla_", 0) == 0 && item.path().extension() == ".so")
      files.push_back(item.path().string());
  }
  std::sort(files.begin(), files.end());
  int loaded = 0;
  for (const auto& f : files) {
    try {
      size_t before = libraries_.size();
      load_library(f);
      if (libraries_.size() > before) ++loaded;
    } catch (const Error& e) {
      diagnostics_.push_back(e.what());
    }
  }
  return loaded;
}

int PluginRegistry::load_default() {
  int n = 0;
  for (const auto& d : default_search_dirs()) {
    if (std::find(scanned_dirs_.begin(), scanned_dirs_.end(), d) != scanned_dirs_.end()) continue;
    n += scan_directory(d);
  }
  return n;
}

std::vector<PluginTypeInfo> PluginRegistry::types(const std::string& kind) const {
  std::vector<PluginTypeInfo> out;
  for (const auto& e : entries_)
    if (kind.empty() || e->info.kind == kind) out.push_back(e->info);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.type < b.type; });
  return out;
}

const PluginTypeInfo& PluginRegistry::find(const std::string& kind, const std::string& type) const {
  for (const auto& e : entries_)
    if (e->info.type == type) {
      if (e->info.kind != kind)
        throw Error("type '" + type + "' is a " + e->info.kind + " plugin, but a " + kind + " is expected here");
      return e->info;
    }
  std::string known;
  for (const auto& info : types(kind)) known += (known.empty() ? " " : ", ") + info.type + " (from " + info.library_path + ")";
  if (known.empty()) {
    std::string dirs;
    for (const auto& d : scanned_dirs_) dirs += (dirs.empty() ? "" : ", ") + d;
    throw Error("unknown " + kind + " type '" + type + "'; no " + kind + " plugins are loaded (searched: " +
                (dirs.empty() ? "nothing yet" : dirs) + "; set VTLA_PLUGIN_PATH)");
  }
  throw Error("unknown " + kind + " type '" + type + "'; known " + kind + " types:" + known);
}

std::optional<ParamSchema> PluginRegistry::schema_of(const std::string& type) const {
  for (const auto& e : entries_)
    if (e->info.type == type) return e->info.schema;
  return std::nullopt;
}

ConfigNode PluginRegistry::check_block(const std::string& kind, const ConfigNode& block) const {
  if (!block.is_map()) throw Error(block.loc().str(), "a " + kind + " block must be a map with a 'type' key");
  const ConfigNode* type = block.find("type");
  if (!type || !type->is_scalar())
    throw Error(block.loc().str(), "the " + kind + " block has no 'type' key (e.g. type: " + kind + ".<name>)");
  const PluginTypeInfo* info = nullptr;
  try {
    info = &find(kind, type->as_string());
  } catch (const Error& e) {
    throw Error(type->loc().str(), e.what());
  }
  return check_params(block, info->schema, [this](const std::string& t) { return schema_of(t); });
}

void* PluginRegistry::create_raw(const std::string& kind, const ConfigNode& block, const BuildOptions& build,
                                 std::shared_ptr<LoadedLibrary>& library, const VtlaFactory*& factory) {
  ConfigNode checked = check_block(kind, block);
  const std::string type = checked.at("type").as_string();
  const Entry* entry = nullptr;
  for (const auto& e : entries_)
    if (e->info.type == type) entry = e.get();
  PluginArgs args{checked, build, this, type};
  VtlaCreateArgs c_args{&args};
  char message[4096] = {0};
  VtlaErrorBuf err{message, sizeof(message)};
  void* object = entry->factory->create(&c_args, &err);
  if (!object)
    throw Error(block.loc().str(), "creating " + type + " (" + entry->info.library_path + "): " +
                                       (message[0] ? message : "factory returned null"));
  library = entry->library;
  factory = entry->factory;
  return object;
}

template <class T>
std::shared_ptr<T> PluginRegistry::create_as(const std::string& kind, const ConfigNode& block, const BuildOptions& build) {
  std::shared_ptr<LoadedLibrary> library;
  const VtlaFactory* factory = nullptr;
  void* raw = create_raw(kind, block, build, library, factory);
  auto destroy = factory->destroy;
  // The deleter holds the library: an object may outlive the registry that made it.
  return std::shared_ptr<T>(static_cast<T*>(raw), [library, destroy](T* p) { destroy(static_cast<void*>(p)); });
}

std::shared_ptr<Encoder> PluginRegistry::create_encoder(const ConfigNode& block, const BuildOptions& build) {
  return create_as<Encoder>(Encoder::kKind, block, build);
}
std::shared_ptr<Fusion> PluginRegistry::create_fusion(const ConfigNode& block, const BuildOptions& build) {
  return create_as<Fusion>(Fusion::kKind, block, build);
}
std::shared_ptr<ActionHead> PluginRegistry::create_action_head(const ConfigNode& block, const BuildOptions& build) {
  return create_as<ActionHead>(ActionHead::kKind, block, build);
}
std::shared_ptr<EndEffector> PluginRegistry::create_end_effector(const ConfigNode& block, const BuildOptions& build) {
  return create_as<EndEffector>(EndEffector::kKind, block, build);
}

}  // namespace vtla
