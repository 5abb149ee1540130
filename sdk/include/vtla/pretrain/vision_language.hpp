#pragma once
// `vtla pretrain vision --arch siglip|clip` (docs/representations.md, "Vision-language
// pretraining"): a vision tower and a text tower trained contrastively on the SDK's rendered
// vision-language corpus (vtla/data/vl_corpus.hpp), with SigLIP's sigmoid loss (t' = ln 10,
// b = -10) or CLIP's symmetric InfoNCE (logit scale ln(1/0.07), clamped at ln 100 after every
// step). Each step takes `batch` training images without replacement and one of each image's
// captions, drawn from (seed, step). It writes <out>/siglip_vision.safetensors or
// clip_vision.safetensors (the names the `pretrained-siglip` / `pretrained-clip` init sources
// load) and the matching <arch>_text.safetensors (text tower + temperature), and measures
// zero-shot retrieval on the corpus' held-out images at every validation step and at the end.
// With options.distributed (world > 1) it is one rank of a data-parallel job (stage_run.hpp): the
// features are gathered over the ranks, and rank 0 alone validates and writes the files (the
// other ranks' results hold no retrieval score and no file names).
#include <cstdint>
#include <string>

#include "vtla/export.hpp"
#include "vtla/pretrain/retrieval.hpp"
#include "vtla/pretrain/stage_run.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::pretrain {

struct VTLA_API VisionLanguageResult {
  std::string vision_file, text_file, run_dir;
  int64_t first_step = 0, steps = 0;
  double last_loss = 0, wall_s = 0;
  int64_t captions = 0, truncated_captions = 0;  // captions longer than the text tower's max_length
  RetrievalScore retrieval;                       // held-out images, at the last step
};

// `arch` is siglip or clip; options.data[0] is the corpus folder. Captions longer than the text
// tower's max_length are truncated to it (as CLIP's tokenizer does) and counted in the result.
VTLA_API VisionLanguageResult pretrain_vision(const StageOptions& options, const std::string& arch,
                                              PluginRegistry& registry, const StageProgressFn& progress = {});

}  // namespace vtla::pretrain
