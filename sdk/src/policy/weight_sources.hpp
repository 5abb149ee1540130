#pragma once
// `init:` sources: scratch, the named pretrained weights this SDK's own commands produce, or a
// safetensors path (with an optional weight_map). Internal to libvtla.
#include <string>
#include <vector>

#include "vtla/policy/composition.hpp"
#include "vtla/core/tensor_map.hpp"

namespace vtla::detail {

// Where named sources live: `dir` if given, else $VTLA_WEIGHTS_DIR, else
// $XDG_CACHE_HOME/vtla/weights, else ~/.cache/vtla/weights.
std::string weights_dir(const std::string& dir);
// The folders searched for a named source, in order: weights_dir(dir), then the committed tiny
// encoders (models/encoders beside each config directory), last, unless VTLA_WEIGHTS_FALLBACK=0.
std::vector<std::string> weights_search_path(const std::string& dir);

// The file an init names ("" for scratch). A missing file is an Error naming the init's
// file:line, the path tried and the command that produces it.
std::string init_file(const InitSource& source, const std::string& dir);

// The tensors of a source, renamed by its weight_map (if any) and prefixed with source.prefix.
TensorMap load_init(const InitSource& source, const std::string& file);

}  // namespace vtla::detail
