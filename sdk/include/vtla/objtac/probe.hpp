#pragma once
// A linear-probe sanity check for ObjTac touch data (docs/data.md, "Linear probe"): hand-made,
// pooled tactile features per touch (one press-hold-slide contact) and logistic regression on them,
// trained and tested on object or trial splits (never frames). It asks whether the labels can be
// felt at all: hardness and roughness from touch alone should be well above chance. CPU, no
// LibTorch.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {

// The features' names, in the order touch_features() gives them.
VTLA_API const std::vector<std::string>& touch_feature_names();
// One feature vector per touch of a trial: a touch is a run of at least `min_samples` consecutive
// samples whose total normal force exceeds `threshold_n`. Features pool the forces over the touch:
// force level and spread, shear/normal ratio, contact area and spatial variation, per-taxel and
// total temporal variation, the loading rate.
VTLA_API std::vector<std::vector<double>> touch_features(const TactileStream& stream, double threshold_n = 0.2,
                                                         int min_samples = 6);

struct VTLA_API ProbeOptions {
  SplitBy by = SplitBy::Object;
  double test_fraction = 0.3;
  uint64_t seed = 0;
  int repeats = 5;      // splits with seeds seed, seed+1, ...; accuracies are averaged
  double l2 = 1e-3;     // weight decay
  int iterations = 2000;  // full-batch gradient descent on standardised features
  // Only the trials this sensor touched take part ("" = objtac_primary_sensor(), paxini_gripper):
  // the features pool one pad's taxels, and pads of other geometries (54 vs 35 taxels) would mix
  // two feature distributions in one probe. The split is still made over all trials.
  std::string sensor;
};

struct VTLA_API ProbeTask {
  std::string name;              // material | roughness | hardness
  int classes = 0;
  double accuracy = 0.0;         // per touch, mean over repeats
  double accuracy_std = 0.0;     // over repeats
  double trial_accuracy = 0.0;   // per trial (mean of its touches' probabilities), mean over repeats
  double chance = 0.0;           // the train split's majority class, scored on the test split
  double uniform = 0.0;          // 1 / classes
};

struct VTLA_API ProbeReport {
  std::string sensor;                 // the sensor probed
  size_t other_sensor_trials = 0;     // trials of other sensors, left out
  size_t objects = 0, trials = 0, touches = 0;  // trials: the probed sensor's
  double train_touches = 0, test_touches = 0, train_trials = 0, test_trials = 0;  // means over repeats
  std::vector<ProbeTask> tasks;
};

// Reads the tactile stream (not the video) of every trial of options.sensor, extracts touches and
// runs the probe for material (softmax), roughness and hardness (each a logistic unit). Error when
// the folder has no trials of that sensor or a split leaves a side without touches.
VTLA_API ProbeReport run_objtac_probe(const ObjTacDataset& data, const ProbeOptions& options = {});

}  // namespace vtla
