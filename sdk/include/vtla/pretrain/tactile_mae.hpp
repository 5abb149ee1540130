#pragma once
// `vtla pretrain tactile-mae` (docs/representations.md, "Tac-ViT"): AnyTouch's stage 1 at the
// config's scale. The tactile tower (encoder.vit, flavour tac: CLIP's architecture plus sensor
// tokens) encodes the visible quarter of each tactile image's patches (mask ratio 0.75, per-sample
// random masking) with its sensor's token row; the MAE decoder (vtla/pretrain/mae.hpp)
// reconstructs the rest; the loss is the masked patches' pixel MSE. Each sample's sensor row is
// replaced by the universal row with a probability rising linearly from `universal_prob.start` to
// `.end` over the run (0 -> 0.75). Frames come from ObjTac (every sensor present), split by
// object for validation. It writes <out>/tac_vit_mae.safetensors (the tower: what the `tac-vit`
// init source loads), tac_vit_mae_decoder.safetensors (the decoder, which the alignment stage
// keeps training) and, in the run directory, reconstructions.png. With options.distributed it is
// one rank of a data-parallel job (stage_run.hpp): masks and sensor rows are drawn for the global
// batch and each rank takes its slice; rank 0 alone validates and writes the files.
#include <cstdint>
#include <string>

#include "vtla/export.hpp"
#include "vtla/pretrain/stage_run.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::pretrain {

struct VTLA_API TactileMaeResult {
  std::string tower_file, decoder_file, run_dir;
  int64_t first_step = 0, steps = 0, train_frames = 0, val_frames = 0;
  int64_t demo_frames = 0;  // of train_frames, from options.demos
  double last_loss = 0, val_loss = 0;
  double mean_patch_loss = 0;  // validation MSE of predicting the training set's mean patch everywhere
  double wall_s = 0;
};

// options.data[0] is the ObjTac folder; options.init, when set, a weights file the tower starts
// from (AnyTouch starts from CLIP: the pretrained-clip tower, PI-resized to the tactile patch).
// options.demos (--demos F.h5, repeatable): demonstration files whose tactile frames join the
// training frames, each pad rendered as an ObjTac frame of the sensor with its layout (the
// gripper's two pads as paxini_gripper frames); validation stays on ObjTac's held-out objects.
VTLA_API TactileMaeResult pretrain_tactile_mae(const StageOptions& options, PluginRegistry& registry,
                                               const StageProgressFn& progress = {});

}  // namespace vtla::pretrain
