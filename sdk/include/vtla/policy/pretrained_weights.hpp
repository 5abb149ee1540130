#pragma once
// Loading a pretrained tower into an encoder block: what the composer does for `init:` sources, and
// what the probe and the alignment stage do with a weights file. A tower is the trunk a pretraining
// stage produced (patch and position embeddings, blocks, norms); the block around it has adapters
// of its own — its output projection `proj.*`, its pooling head `head.*`, the tactile ViT's sensor
// tokens `sensor_tokens` — that a pretraining stage may not have trained (pi0 starts its SigLIP
// projection fresh; AnyTouch adds sensor tokens to CLIP). So the rule is:
//   - every other tensor of the block must come from the file, and the file may hold no other
//     tensor: otherwise one Error names the file's architecture mismatch, listing the missing
//     (block names) and unexpected (file names) tensors;
//   - adapters the file lacks keep their initialisation; adapters the file holds that the block
//     lacks, or holds in another shape, are left out; the report says which.
#include <string>
#include <vector>

#include "vtla/core/encoder.hpp"
#include "vtla/core/tensor_map.hpp"
#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API PretrainedLoad {
  std::vector<std::string> loaded;         // block names
  std::vector<std::string> fresh_adapters;  // block adapters the file did not provide
  std::vector<std::string> left_out;        // file adapters the block has no place for
};

// `tensors` are in the block's names (after any weight map), each prefixed with `prefix` when the
// tower is a child of the block (encoder.dual: "encoders.1."). `what` names the file in errors.
VTLA_API PretrainedLoad load_pretrained_encoder(Encoder& encoder, TensorMap tensors, const std::string& what,
                                                const std::string& prefix = "");

// True for the adapter names above (after the prefix).
VTLA_API bool is_block_adapter(const std::string& name);

// The path of a weights file by name ("clip_vision.safetensors"): the first folder of the weights
// search path holding it — `dir` (or $VTLA_WEIGHTS_DIR, else ~/.cache/vtla/weights), then the
// committed models/encoders/. Otherwise an Error naming the folders tried and, for the files this
// SDK's commands write, the command that makes it.
VTLA_API std::string find_named_weights(const std::string& file, const std::string& dir = "");

}  // namespace vtla
