#pragma once
// `vtla align` (docs/representations.md, "SA-ViT"): AnyTouch's stage 2 — the tactile tower,
// started from Tac-ViT, aligned with vision and language on ObjTac's tri-modal frames. A batch is
// one contact frame of each of `batch` distinct training objects (distinct, so no other row of the
// batch is the same object: with ObjTac's one description per object a duplicate would be a false
// negative): the tactile image (tower, trained), the video frame synchronised with it (the CLIP
// vision tower, frozen) and the object's text (the CLIP text tower, frozen). The loss is the
// paper's equation with one shared logit scale (initialised to ln(1/0.07), clamped at ln 100):
//   a_VL (L_V->L + L_L->V)/2 + a_VT (L_V->T + L_T->V)/2 + a_TL (L_T->L + L_L->T)/2
// (vtla/train/contrastive.hpp trimodal_loss), plus the MAE loss on the same frames (the decoder
// from stage 1 keeps training, as AnyTouch keeps it on). Every other step is a cross-sensor batch
// instead: anchors felt by one sensor, candidates felt by the other — the same object (label 1)
// or another (label 0), half each — scored by L2-normalised anchor * candidate -> Linear(D, 1) ->
// BCE, weighted 0.1. Held-out objects measure touch -> text retrieval. Writes <out>/sa_vit.safetensors.
// With options.distributed it is one rank of a data-parallel job (stage_run.hpp): each rank encodes
// its slice of the objects (or pairs) of a step, the touch features are gathered for the tri-modal
// loss (the frozen towers' video and text features are read globally), and rank 0 alone validates
// and writes; the batch of distinct objects must divide over the ranks.
#include <cstdint>
#include <string>

#include "vtla/export.hpp"
#include "vtla/pretrain/stage_run.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::pretrain {

struct VTLA_API AlignmentResult {
  std::string tower_file, run_dir;
  int64_t first_step = 0, steps = 0, train_frames = 0, val_frames = 0, train_objects = 0, val_objects = 0;
  double last_loss = 0, val_loss = 0;
  double touch_to_text = 0, touch_to_text_chance = 0;  // held-out frames: is the nearest object text its own
  double cross_sensor_accuracy = 0;                    // held-out cross-sensor pairs classified right
  int64_t truncated_texts = 0;                         // object texts cut at the text tower's max_length
  double wall_s = 0;
};

// options.data[0] is the ObjTac folder; options.init the tower's start (default: tac_vit_mae.safetensors
// from the weights search path); the CLIP towers and the MAE decoder come from the same search.
VTLA_API AlignmentResult align_tactile(const StageOptions& options, PluginRegistry& registry,
                                       const StageProgressFn& progress = {});

}  // namespace vtla::pretrain
