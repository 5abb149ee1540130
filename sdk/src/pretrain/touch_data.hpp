#pragma once
// ObjTac frames for the tactile stages, held in memory: tactile images rendered through each
// trial's sensor layout (vtla/objtac/sensors.hpp), optionally the synchronised video frame resized
// for the vision tower, and the object/sensor/text of each. Only frames in contact are kept (total
// normal force above 0.2 N, the touch threshold of the ObjTac probe): a frame of the fingertip in
// the air says nothing about the object. Internal to libvtla.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/objtac/format.hpp"

namespace vtla::pretrain {

struct TouchSet {
  torch::Tensor tactile;             // uint8 [N,S,S,3]
  torch::Tensor video;               // uint8 [N,V,V,3], or undefined without video
  std::vector<int64_t> object;       // ObjTacDataset object index per frame (-1: a demonstration's)
  std::vector<std::string> sensor;   // the trial's sensor per frame
  int64_t size() const { return static_cast<int64_t>(object.size()); }
};

struct TouchSetOptions {
  int tactile_size = 32;
  int video_size = 0;        // > 0: synchronised video frames (decodes the videos); 0: tactile streams only
  int64_t stride = 2;        // every stride-th tactile sample (60 Hz streams) when there is no video
  double contact_n = 0.2;    // minimum total normal force of a kept frame
};

// The object split of the tactile stages: Error naming the folder when a side has no object.
ObjTacSplit split_by_object(const ObjTacDataset& data, double val_fraction, uint64_t seed);

// `progress(done, total)` after each trial.
TouchSet load_touch_set(const ObjTacDataset& data, const std::vector<TrialRef>& trials, const TouchSetOptions& options,
                        const std::function<void(size_t, size_t)>& progress = {});

// The tactile frames of recorded demonstrations (`vtla datagen demos` files, vtla/data/episodes.hpp)
// as ObjTac frames: each tactile group is read through the ObjTac sensor whose layout has as many
// taxels (the gripper's 2 x 54, the hand's), and every pad of that layout with the touched pad's
// grid is rendered alone, as an ObjTac frame of that sensor (the gripper's two pads, the hand's
// fingertips). Every stride-th time step; frames in contact only. Object index -1 (no ObjTac
// object), no video. Errors name the file and group: a file with no tactile group, a group whose
// taxel count matches no ObjTac sensor's layout, no frame in contact.
TouchSet load_demo_touch_set(const std::vector<std::string>& files, const TouchSetOptions& options);
// Appends `more`'s frames to `set` (neither has video).
void append_touch_set(TouchSet& set, const TouchSet& more);

}  // namespace vtla::pretrain
