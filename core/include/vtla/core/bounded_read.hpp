#pragma once
// Reading a whole file under a size limit, so that a hostile or mistaken path (a sparse 10 GB
// file, /dev/zero, a pipe) is refused instead of filling memory.
#include <cstdint>
#include <optional>
#include <string>

#include "vtla/core/export.hpp"

namespace vtla {

// The file's bytes, or nullopt when it cannot be opened (callers word that themselves). A file
// over `max_bytes` is refused on its size before anything is read, and a stream with no size (a
// pipe) once it passes the limit: Error(context, "refused: the file is N bytes, over the
// M-byte limit for <what>").
VTLA_CORE_API std::optional<std::string> read_file_bounded(const std::string& path, uint64_t max_bytes,
                                                           const std::string& context, const std::string& what);

}  // namespace vtla
