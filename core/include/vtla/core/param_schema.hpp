#pragma once
// Declared plugin parameters (VtlaParamSpec, C ABI) and the checker that validates a plugin's
// config block against them: unknown keys, wrong types, out-of-range values, bad choices and missing
// required keys are vtla::Error with file:line and the allowed keys. Defaults are filled in.
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/core/export.hpp"
#include "vtla/core/plugin_abi.h"

namespace vtla {

// Fluent constexpr builder for VtlaParamSpec, for plugin authors:
//   static constexpr VtlaParamSpec kParams[] = {
//     Param("width", "int").def("64").doc("token width").min(1),
//     Param("urdf", "path").required().doc("robot description"),
//   };
struct Param {
  VtlaParamSpec spec;
  constexpr Param(const char* name, const char* type)
      : spec{name, type, nullptr, "", 0u, 0.0, 0.0, nullptr} {}
  constexpr Param def(const char* yaml) const { Param p = *this; p.spec.default_yaml = yaml; return p; }
  constexpr Param doc(const char* text) const { Param p = *this; p.spec.doc = text; return p; }
  constexpr Param required() const { Param p = *this; p.spec.flags |= VTLA_PARAM_REQUIRED; return p; }
  constexpr Param min(double v) const { Param p = *this; p.spec.flags |= VTLA_PARAM_HAS_MIN; p.spec.min_value = v; return p; }
  constexpr Param max(double v) const { Param p = *this; p.spec.flags |= VTLA_PARAM_HAS_MAX; p.spec.max_value = v; return p; }
  constexpr Param choices(const char* bar_separated) const { Param p = *this; p.spec.choices = bar_separated; return p; }
  constexpr operator VtlaParamSpec() const { return spec; }  // NOLINT: intended implicit
};

// A type's schema as the checker sees it.
struct VTLA_CORE_API ParamSchema {
  std::string type;  // owning plugin type, e.g. "encoder.vit" (for messages)
  const VtlaParamSpec* params = nullptr;
  size_t n_params = 0;
  const VtlaParamSpec* find(const std::string& name) const;
  std::vector<std::string> names() const;
};

// Finds the schema of a nested plugin type ("component" params); nullopt = unknown type.
using SchemaLookup = std::function<std::optional<ParamSchema>(const std::string& type)>;

// Validates `block` (a map; its `type` key, if any, is allowed and kept) and returns a copy with
// defaults filled in, parsed from default_yaml (location "<default of encoder.vit.width>").
// "component" / "component_list" params are checked recursively through `lookup`.
VTLA_CORE_API ConfigNode check_params(const ConfigNode& block, const ParamSchema& schema,
                                      const SchemaLookup& lookup = nullptr);

// Checks the declarations themselves, as the plugin loader does when a library is loaded: every
// parameter has a name (letters, digits, '_'; not the reserved 'type'), no name twice, a known
// type, choices for a "choice", min <= max, and a default that parses as its type and is in range.
// Errors name the plugin type, the parameter and the default ("component" defaults are checked
// as maps with a 'type:' key; their nested schema is unknown until every library is loaded).
VTLA_CORE_API void check_schema(const ParamSchema& schema);

}  // namespace vtla
