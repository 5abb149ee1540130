#pragma once
// Linear probes of a frozen tactile encoder on ObjTac (the OmniVTLA paper's Table 2, AnyTouch's
// protocol; docs/representations.md "Linear probe"): which encoder (a name or a weights file, built
// from a scale preset through the plugin registry), its pooled features of every synchronised
// tactile sample of one sensor, and linear probes for material, roughness and hardness on object
// (or trial) splits. What `vtla probe` runs. The header is plain C++; the sources use LibTorch.
//
//   PluginRegistry reg; reg.load_default();
//   ProbeEncoder enc = build_probe_encoder(plan_probe_encoder({"tac-vit"}), reg);
//   ObjTacDataset data("out/objtac");
//   ObjTacFeatures f = objtac_encoder_features(data, *enc.encoder, {"paxini_gripper", enc.image_size});
//   std::vector<EncoderProbeRow> rows = run_encoder_probe(data, f, enc.plan.label, {});
//   write_encoder_probe("out/probe", rows);
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/export.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/objtac/linear_probe.hpp"
#include "vtla/objtac/probe_table.hpp"

namespace vtla {

class Encoder;
class PluginRegistry;

// The encoder names besides a .safetensors path, and what each is:
//   scratch  tactile_tac,    random init (the reference row)
//   clip     tactile_clip,   clip_vision.safetensors    (`vtla pretrain vision --arch clip`)
//   siglip   tactile_siglip, siglip_vision.safetensors  (`vtla pretrain vision --arch siglip`), MAP pooling
//   tac-vit  tactile_tac,    tac_vit_mae.safetensors    (`vtla pretrain tactile-mae`)
//   sa-vit   tactile_tac,    sa_vit.safetensors         (`vtla align`)
// A path is tactile_tac-shaped unless `preset` says otherwise.
VTLA_API const std::vector<std::string>& probe_encoder_names();

struct VTLA_API ProbeEncoderSpec {
  std::string encoder;                   // a name above or a .safetensors path
  std::string preset;                    // "" = the encoder's preset
  std::string scale = "tiny";            // the presets of scales/<scale>.yaml
  std::string weights_dir;               // "" = $VTLA_WEIGHTS_DIR, else ~/.cache/vtla/weights (find_named_weights)
  std::string sensor = "paxini_gripper"; // flavour tac: the sensor-token row
};

struct VTLA_API ProbeEncoderPlan {
  std::string label;    // the table's row: the name, or the weights file's stem
  std::string preset;   // tactile_tac ...
  std::string scale_file;
  ConfigNode block;     // the preset expanded, with one input, pooling cls (map for siglip), projection 0
  std::string weights;  // the file to load; "" = random init
};
// Resolves the name, the preset and the weights file. Errors: an unknown name (listing the known),
// a missing weights file (the folders tried and the command that makes it), an unknown scale or
// preset, a preset that is not an encoder.vit.
VTLA_API ProbeEncoderPlan plan_probe_encoder(const ProbeEncoderSpec& spec);

struct VTLA_API ProbeEncoder {
  std::shared_ptr<Encoder> encoder;  // eval mode
  ProbeEncoderPlan plan;
  int image_size = 0;                // the tactile image it reads, S x S
  int64_t width = 0;                 // D of the pooled feature
  std::vector<std::string> fresh_adapters, left_out;  // load_pretrained_encoder's report
};
// Builds the block through the registry and loads the plan's weights with load_pretrained_encoder.
// A file of another architecture is an Error naming the file and the missing / unexpected tensors.
// `seed` initialises what the file does not set (everything, for scratch).
VTLA_API ProbeEncoder build_probe_encoder(const ProbeEncoderPlan& plan, PluginRegistry& registry, uint64_t seed = 0);

struct VTLA_API ObjTacFeatureOptions {
  std::string sensor = "paxini_gripper";  // the trials probed
  int image_size = 32;                    // the encoder's input
  int batch = 256;                        // samples per encoder pass
  SyncOptions sync = {};                  // as the dataset was opened with (the default)
  // Called after each trial: (trials done, trials in all, samples so far).
  std::function<void(size_t, size_t, size_t)> progress;
};

struct VTLA_API ObjTacFeatures {
  std::string sensor;
  FloatArray x;                      // [N, D] pooled features
  std::vector<TrialRef> rows;        // the trial of each row
  std::vector<ProbeTarget> targets;  // material (objtac_materials() order), roughness (rough = 1), hardness (soft = 1)
  size_t trials = 0;
};
// The encoder's pooled feature for every synchronised sample of every trial of `sensor`: the
// video frames' tactile partners (sync_indices on the recorded timestamps, as
// ObjTacDataset::samples pairs them; the video itself is not decoded), each rendered by
// objtac_tactile_image at image_size and encoded without gradients. Errors: no trials of the
// sensor (naming the sensors present), an encoder that does not read a tactile image.
VTLA_API ObjTacFeatures objtac_encoder_features(const ObjTacDataset& data, Encoder& encoder,
                                                const ObjTacFeatureOptions& options = {});

struct VTLA_API EncoderProbeOptions {
  SplitBy by = SplitBy::Object;
  int splits = 5;              // split k uses seed + k
  uint64_t seed = 0;
  double test_fraction = 0.3;  // of the objects (or trials)
  LinearProbeOptions probe;    // its seed is replaced by each split's
  std::function<void(int, int)> progress;  // (splits done, splits)
};
// For each split: ObjTacDataset::split(by, 0, test_fraction, seed + k), the feature rows of its
// train and test trials, and linear_probe on every target. Error when a split leaves a side
// without samples (too few objects or trials of the sensor).
VTLA_API std::vector<EncoderProbeRow> run_encoder_probe(const ObjTacDataset& data, const ObjTacFeatures& features,
                                                        const std::string& encoder, const EncoderProbeOptions& options = {});

}  // namespace vtla
