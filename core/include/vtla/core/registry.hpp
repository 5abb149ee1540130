#pragma once
// The plugin loader and type registry. Libraries are dlopen'ed (RTLD_NOW | RTLD_LOCAL) and never
// dlclose'd; every object created keeps a reference to its library. Every descriptor is checked
// (struct size, ABI ==, API >=, SDK major, LibTorch major.minor, cxx11 ABI flag) and refused with
// an Error naming the library and both versions.
//
// Search order for default_search_dirs(): each entry of $VTLA_PLUGIN_PATH (':'-separated), then
// <prefix>/lib/vtla/plugins (next to libvtla_core, so build trees and relocated installs work, then
// the configured install prefix), then the running executable's directory.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/core/export.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/core/plugin_abi.h"

namespace vtla {

class Encoder;
class Fusion;
class ActionHead;
class EndEffector;

struct LoadedLibrary;  // the dlopen handle and descriptor; shared by every object it created

struct VTLA_CORE_API PluginTypeInfo {
  std::string kind;
  std::string type;
  std::string version;
  std::string doc;
  std::string library_name;
  std::string library_path;
  ParamSchema schema;
};

class VTLA_CORE_API PluginRegistry : public PluginHost {
 public:
  PluginRegistry();
  ~PluginRegistry() override;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  static std::vector<std::string> default_search_dirs();

  // Loads one library; throws Error on any failed check (the library's types are not added).
  void load_library(const std::string& path);
  // Loads every regular file named libvtla_*.so in `dir` (sorted; other files are ignored);
  // failures are kept in diagnostics(), not thrown.
  // Returns the number of libraries loaded.
  int scan_directory(const std::string& dir);
  // scan_directory over default_search_dirs(), skipping directories already scanned.
  int load_default();
  // Messages of libraries that scan_directory could not load ("<path>: <why>").
  const std::vector<std::string>& diagnostics() const { return diagnostics_; }

  // Registered types, optionally of one kind, sorted by type name.
  std::vector<PluginTypeInfo> types(const std::string& kind = "") const;
  // Throws Error "unknown encoder type 'encoder.x'; known encoder types: encoder.vit (from /path) ..."
  const PluginTypeInfo& find(const std::string& kind, const std::string& type) const;
  std::optional<ParamSchema> schema_of(const std::string& type) const;

  // Creates an object from a config block `{type: ..., params...}`: checks the block against the
  // type's schema (filling defaults), then calls the factory. Errors name the block's file:line.
  std::shared_ptr<Encoder> create_encoder(const ConfigNode& block, const BuildOptions& build) override;
  std::shared_ptr<Fusion> create_fusion(const ConfigNode& block, const BuildOptions& build) override;
  std::shared_ptr<ActionHead> create_action_head(const ConfigNode& block, const BuildOptions& build) override;
  std::shared_ptr<EndEffector> create_end_effector(const ConfigNode& block, const BuildOptions& build) override;

  // The checked block (defaults filled) as the factory would see it; the create_* calls run it
  // before the factory.
  ConfigNode check_block(const std::string& kind, const ConfigNode& block) const;

 private:
  struct Entry;
  void* create_raw(const std::string& kind, const ConfigNode& block, const BuildOptions& build,
                   std::shared_ptr<LoadedLibrary>& library, const VtlaFactory*& factory);
  template <class T>
  std::shared_ptr<T> create_as(const std::string& kind, const ConfigNode& block, const BuildOptions& build);

  std::vector<std::shared_ptr<LoadedLibrary>> libraries_;
  std::vector<std::unique_ptr<Entry>> entries_;
  std::vector<std::string> scanned_dirs_;
  std::vector<std::string> diagnostics_;
};

}  // namespace vtla
