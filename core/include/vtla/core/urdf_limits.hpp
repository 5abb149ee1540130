#pragma once
// Limits on a URDF document, checked before any XML parser sees it. urdfdom hands the text to
// tinyxml, which keeps a DOM node per element: a 10^6-link file would cost hundreds of MB before
// urdfdom could refuse it. Real robots have tens of links (the shipped ones: 14 to 41 links, at
// most 666 elements, 30 KB), so the limits leave a margin of 100x or more.
#include <cstddef>
#include <cstdint>
#include <string>

#include "vtla/core/export.hpp"

namespace vtla {

constexpr uint64_t kMaxUrdfBytes = 16ull << 20;  // the file, read whole before parsing
constexpr size_t kMaxUrdfLinks = 10000;          // <link> elements
constexpr size_t kMaxUrdfJoints = 10000;         // <joint> elements
constexpr size_t kMaxUrdfElements = 250000;      // every element (visual, origin, mesh, ...)

// The file's text; an Error "URDF '<path>': ..." when it cannot be read or is larger than
// kMaxUrdfBytes (checked on its size before reading, and again while reading).
VTLA_CORE_API std::string read_urdf_file(const std::string& path);

// Refuses `text` when it holds more elements, links or joints than the limits allow, naming the
// count and the limit. Counted on the raw text (start tags; tags inside comments count too), so
// the check costs one pass and no allocation.
VTLA_CORE_API void check_urdf_limits(const std::string& text, const std::string& source_name);

}  // namespace vtla
