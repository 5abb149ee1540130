#pragma once
// Linear probes on frozen features (AnyTouch's protocol, the OmniVTLA paper's Table 2): one linear
// layer per target on [N, D] features, trained on the train rows and scored on the test rows. A
// target with 2 classes is one logit with a binary cross-entropy, more classes a softmax
// cross-entropy. Each feature is standardised with the train rows' mean and standard deviation
// first (MAE's linear probe puts a BatchNorm without affine before the layer for the same reason):
// an affine change of the features, so the probe is still linear in them, but the fixed learning
// rate and epochs then do not depend on the encoder's feature scale — a random ViT on faint tactile
// images varies its features by 1e-4 around values of order 1. LibTorch in the source only.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/data/arrays.hpp"
#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API ProbeTarget {
  std::string name;         // "material"
  int classes = 0;          // >= 2
  std::vector<int> labels;  // one per feature row, in [0, classes)
};

struct VTLA_API LinearProbeOptions {
  int epochs = 50;
  int batch = 64;
  double lr = 2e-4;
  double weight_decay = 0.05;  // AdamW's decoupled decay, on weights and biases
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  uint64_t seed = 0;           // the order of the train rows in each epoch
  bool standardize = true;     // per feature, by the train rows' mean and std (false: raw features)
};

struct VTLA_API LinearProbeResult {
  std::string target;
  double accuracy = 0.0;  // test rows predicted right (argmax; a binary logit > 0 is class 1)
  double chance = 0.0;    // the train rows' majority class, scored on the test rows
};

// Trains one zero-initialised linear layer per target with AdamW on the `train` rows of `x`
// ([N, D] float), mini-batches of options.batch in a seeded shuffled order, every target on the same
// batches (their parameters are disjoint, so this is each layer trained alone), and scores the `test`
// rows. Errors: x not [N, D], labels not N long or out of range, an empty or out-of-range index list.
VTLA_API std::vector<LinearProbeResult> linear_probe(const FloatArray& x, const std::vector<ProbeTarget>& targets,
                                                     const std::vector<size_t>& train, const std::vector<size_t>& test,
                                                     const LinearProbeOptions& options = {});

}  // namespace vtla
