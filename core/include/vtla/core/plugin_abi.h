/* The OmniVTLA plugin ABI: the C structures a plugin library hands to the loader.
 *
 * A plugin library exports exactly one symbol:
 *
 *     const VtlaPluginDescriptor* vtla_plugin_init(uint32_t host_abi_version) noexcept;
 *
 * It returns a static descriptor (never freed) or NULL when it cannot serve that host ABI.
 * The loader checks, in order: struct_size, abi_version == host, api_version >= what the host
 * needs, the SDK major version, the LibTorch version string and the _GLIBCXX_USE_CXX11_ABI flag,
 * and refuses with a message naming the library and both versions.
 *
 * Versioning (as ggml backends / OpenCV videoio plugins do): VTLA_PLUGIN_ABI_VERSION changes on
 * any break of these structs or of the C++ interfaces' layout; VTLA_PLUGIN_API_VERSION grows on
 * compatible additions (new optional fields at the end, guarded by struct_size).
 *
 * Nothing in this header needs C++; the C++ side (vtla/core/plugin.hpp) fills it for you. */
#ifndef VTLA_CORE_PLUGIN_ABI_H
#define VTLA_CORE_PLUGIN_ABI_H

#include <stdint.h>

/* 3: Encoder::tactile_form, EndEffector::decode_poses and EndEffector::decoding_config. */
#define VTLA_PLUGIN_ABI_VERSION 3u
#define VTLA_PLUGIN_API_VERSION 1u
#define VTLA_PLUGIN_ENTRY_SYMBOL "vtla_plugin_init"

#ifdef __cplusplus
extern "C" {
#endif

/* Flags of a parameter. */
#define VTLA_PARAM_REQUIRED 0x1u /* must be present; default_yaml is ignored */
#define VTLA_PARAM_HAS_MIN 0x2u  /* numeric (or each list element) >= min_value */
#define VTLA_PARAM_HAS_MAX 0x4u  /* numeric (or each list element) <= max_value */

/* One declared parameter of a plugin type. `type` is one of:
 *   "int" "float" "bool" "string" "path" "choice" "int_list" "float_list" "string_list"
 *   "map"            any mapping, passed through unchecked (e.g. weight-map rules)
 *   "component"      a nested plugin config (a map with `type:`), checked against that type's schema
 *   "component_list" a list of nested plugin configs
 *   "any"            anything
 * `default_yaml` is the default as YAML text (NULL: no default; the key may be absent). */
typedef struct VtlaParamSpec {
  const char* name;
  const char* type;
  const char* default_yaml;
  const char* doc;
  uint32_t flags;
  double min_value;
  double max_value;
  const char* choices; /* for "choice": allowed values separated by '|' */
} VtlaParamSpec;

/* Host-side creation arguments; opaque to C. The C++ view is vtla::PluginArgs. */
typedef struct VtlaCreateArgs VtlaCreateArgs;

/* Error buffer the factory writes into when creation fails (never throws across the boundary). */
typedef struct VtlaErrorBuf {
  char* data;
  uint32_t capacity;
} VtlaErrorBuf;

typedef struct VtlaFactory {
  uint32_t struct_size;     /* sizeof(VtlaFactory) as the plugin was compiled */
  const char* kind;         /* "encoder" | "fusion" | "action_head" | "end_effector" */
  const char* type;         /* dotted type name, e.g. "encoder.vit"; must start with kind + "." */
  const char* version;      /* the plugin type's own version, e.g. "1.0.0" */
  const char* doc;          /* one line: what it computes */
  const VtlaParamSpec* params;
  uint32_t n_params;
  /* Returns a new object (a vtla::Encoder*, vtla::Fusion*, ... according to kind) or NULL with a
   * message in *err. Must not throw. */
  void* (*create)(const VtlaCreateArgs* args, VtlaErrorBuf* err);
  /* Destroys what create returned. Must not throw. */
  void (*destroy)(void* object);
} VtlaFactory;

typedef struct VtlaPluginDescriptor {
  uint32_t struct_size;  /* sizeof(VtlaPluginDescriptor) as the plugin was compiled */
  uint32_t abi_version;  /* VTLA_PLUGIN_ABI_VERSION the plugin was built against */
  uint32_t api_version;  /* VTLA_PLUGIN_API_VERSION the plugin was built against */
  const char* sdk_version;   /* "0.1.0" */
  const char* torch_version; /* TORCH_VERSION the plugin was compiled with, e.g. "1.13.0" */
  int32_t cxx11_abi;         /* _GLIBCXX_USE_CXX11_ABI of the plugin's compilation */
  const char* name;          /* library name, e.g. "parallel_gripper" */
  const VtlaFactory* factories;
  uint32_t n_factories;
} VtlaPluginDescriptor;

typedef const VtlaPluginDescriptor* (*VtlaPluginInitFn)(uint32_t host_abi_version);

#ifdef __cplusplus
}
#endif

#endif /* VTLA_CORE_PLUGIN_ABI_H */
