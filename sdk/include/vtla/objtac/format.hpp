#pragma once
// ObjTac: objects touched by a tactile sensor while a camera films them (docs/data.md, "ObjTac
// format"). The same layout holds recorded and synthetic data:
//
//   <root>/<object>/meta.yaml          name, material, roughness, hardness, description
//   <root>/<object>/trial_<K>/tactile.safetensors   timestamps [N] F64 (s), forces [N, n_taxels, 3] F32 (N)
//   <root>/<object>/trial_<K>/video.mp4             RGB frames (mp4v), nominally 30 FPS
//   <root>/<object>/trial_<K>/video_timestamps.safetensors   timestamps [M] F64 (s), one per frame
//   <root>/<object>/trial_<K>/sensor.yaml           optional: which sensor touched it (name, layout, pad);
//                                                   absent = the primary sensor, paxini_gripper
//
// The reader pairs each video frame with one tactile sample by timestamp (SyncRule) and yields
// tri-modal samples (image, forces, text); the tactile image is made from the forces by the tactile
// pipeline (vtla/objtac/sensors.hpp renders it through the trial's sensor layout). Splits are made
// of whole objects or whole trials, never of frames.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/data/arrays.hpp"
#include "vtla/export.hpp"

namespace vtla {

// The paper's ten material categories, in its order.
VTLA_API const std::vector<std::string>& objtac_materials();

struct VTLA_API ObjectMeta {
  std::string name;         // e.g. "ceramic mug"
  std::string material;     // one of objtac_materials()
  std::string roughness;    // rough | smooth
  std::string hardness;     // rigid | soft
  std::string description;  // free text
};

// Parses and validates a meta.yaml: all five keys, no others, each a non-empty string, labels from
// their closed sets. Errors are "<file>:<line>:<col>: ..." at the offending value or key.
VTLA_API ObjectMeta parse_object_meta(const std::string& path);
// Validates (the same rules) and writes atomically.
VTLA_API void write_object_meta(const std::string& path, const ObjectMeta& meta);
// The text modality: "<description> Material: <m>. Roughness: <r>. Hardness: <h>."
VTLA_API std::string objtac_text(const ObjectMeta& meta);
// The folder name the writer uses for an object: lower case, runs of other than [a-z0-9] -> '_'.
VTLA_API std::string objtac_slug(const std::string& name);

struct VTLA_API TactileStream {
  std::vector<double> timestamps;  // [N] seconds, strictly increasing
  FloatArray forces;               // [N, n_taxels, 3] newtons (fx, fy, fz)
};

struct VTLA_API ObjTacTrial {
  TactileStream tactile;
  ByteArray video;                       // [M, H, W, 3] RGB
  std::vector<double> video_timestamps;  // [M] seconds, strictly increasing
  double video_fps = 30.0;               // container frame rate written to the mp4
  // The sensor that touched it (an objtac_sensors() name): written as trial_<K>/sensor.yaml and
  // its taxel count checked against the sensor's pad. "" writes no record (read as the primary).
  std::string sensor;
};

// Creates <root>/<objtac_slug(meta.name)>/meta.yaml and returns the object folder.
VTLA_API std::string write_objtac_object(const std::string& root, const ObjectMeta& meta);
// Writes <object_dir>/trial_<k>/ atomically as a whole (built in a temp folder beside it, then swapped
// into place), over an existing trial too. Shapes and timestamps are validated first.
VTLA_API void write_objtac_trial(const std::string& object_dir, int64_t k, const ObjTacTrial& trial);

VTLA_API TactileStream read_objtac_tactile(const std::string& trial_dir);
VTLA_API std::vector<double> read_objtac_video_timestamps(const std::string& trial_dir);
// Decodes video.mp4 to RGB [M, H, W, 3]; an Error when the frame count differs from the timestamps'.
VTLA_API ByteArray read_objtac_video(const std::string& trial_dir);

// The sensor of a trial without a sensor.yaml: every ObjTac folder written before trials recorded
// their sensor was touched by it. "paxini_gripper".
VTLA_API const std::string& objtac_primary_sensor();
// The sensor name recorded in <trial_dir>/sensor.yaml, or objtac_primary_sensor() when there is
// none. An unknown sensor, a missing or unknown key, or a layout/pad that is not the sensor's is an
// Error at "<trial_dir>/sensor.yaml:<line>:<col>".
VTLA_API std::string read_objtac_trial_sensor(const std::string& trial_dir);

// How a video frame at time v is paired with a tactile sample (timestamps in seconds):
//   Nearest:        argmin |t_i - v|, ties to the earlier sample;
//   LatestNotAfter: the largest t_i <= v (causal: what a live system could have seen).
// The pair is kept only when |t_i - v| <= tolerance_s; otherwise the frame has no partner (-1).
enum class SyncRule { Nearest, LatestNotAfter };
struct VTLA_API SyncOptions {
  SyncRule rule = SyncRule::Nearest;
  double tolerance_s = 1.0 / 60.0;  // one tactile period at 60 Hz
};
// For each video timestamp, the index of its tactile sample or -1. Both inputs sorted ascending.
VTLA_API std::vector<int64_t> sync_indices(const std::vector<double>& video_ts, const std::vector<double>& tactile_ts,
                                           const SyncOptions& options = {});

struct VTLA_API ObjTacObject {
  std::string dir;                  // the object folder
  ObjectMeta meta;
  std::vector<std::string> trials;  // trial folder names, numeric order (trial_0, trial_1, ...)
  std::vector<std::string> trial_sensors;  // parallel to trials: the sensor that touched each
};

// One synchronised frame.
struct VTLA_API ObjTacSample {
  size_t object = 0;        // index into ObjTacDataset::objects()
  size_t trial = 0;         // index into that object's trials
  int64_t frame = 0;        // video frame index
  int64_t tactile_index = 0;
  double video_time = 0.0;
  double tactile_time = 0.0;
  ByteArray image;          // [H, W, 3] RGB
  FloatArray forces;        // [n_taxels, 3]
  std::string text;         // objtac_text(meta)
  std::string sensor;       // the trial's sensor (objtac_tactile_image renders forces through its layout)
};

// A trial, named by object and trial index: the unit of splitting.
struct VTLA_API TrialRef {
  size_t object = 0;
  size_t trial = 0;
  friend bool operator==(const TrialRef& a, const TrialRef& b) { return a.object == b.object && a.trial == b.trial; }
  friend bool operator<(const TrialRef& a, const TrialRef& b) {
    return a.object != b.object ? a.object < b.object : a.trial < b.trial;
  }
};

enum class SplitBy { Object, Trial };
struct VTLA_API ObjTacSplit {
  std::vector<TrialRef> train, val, test;
};

class VTLA_API ObjTacDataset {
 public:
  // Scans <root>: every sub-folder with a meta.yaml is an object (sorted by folder name); its
  // trial_<K> folders are its trials, each with its sensor (read_objtac_trial_sensor). meta.yaml and
  // sensor.yaml errors propagate with file:line.
  explicit ObjTacDataset(std::string root, SyncOptions sync = {});

  const std::string& root() const noexcept { return root_; }
  const std::vector<ObjTacObject>& objects() const noexcept { return objects_; }
  std::string trial_dir(size_t object, size_t trial) const;
  std::vector<TrialRef> all_trials() const;
  // The sensors present, sorted and distinct (a folder without sensor records: {"paxini_gripper"};
  // an empty folder: {}).
  std::vector<std::string> sensors() const;
  const std::string& trial_sensor(const TrialRef& ref) const;
  // The trials touched by `sensor`, sorted (empty when none).
  std::vector<TrialRef> trials_of(const std::string& sensor) const;

  // Reads one trial and returns its synchronised samples (frames without a tactile partner within
  // tolerance are dropped; `dropped`, when given, receives their count).
  std::vector<ObjTacSample> samples(const TrialRef& ref, int64_t* dropped = nullptr) const;

  // Deterministic split (seeded mt19937_64, own Fisher-Yates so every platform agrees). By Object:
  // all trials of an object land in one split; by Trial: each trial is a unit. Fractions of the
  // units go to val and test (rounded to nearest), the rest to train; each list is sorted.
  ObjTacSplit split(SplitBy by, double val_fraction, double test_fraction, uint64_t seed) const;

 private:
  std::string root_;
  SyncOptions sync_;
  std::vector<ObjTacObject> objects_;
};

}  // namespace vtla
