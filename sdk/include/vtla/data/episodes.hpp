#pragma once
// Episode files: robomimic-style HDF5 (docs/data.md, "Episode format"). One file holds many demos:
//
//   /data                      attrs: total (int64, sum of T), env (str), format ("vtla-episodes"),
//                                     format_version (int64)
//   /data/demo_N/actions       [T, A]  f32
//   /data/demo_N/obs/base_rgb  [T, H, W, 3] u8    (optional)
//   /data/demo_N/obs/wrist_rgb [T, H, W, 3] u8    (optional)
//   /data/demo_N/obs/tactile/<group> [T, n_taxels, 3] f32, raw forces in N (optional, any number)
//   /data/demo_N/obs/state     [T, S]  f32
//   /data/demo_N/obs/robot_q   [T, Q]  f32, the measured joints: arm, then effector (optional;
//                                     re-basing action chunks needs it, chunk_frames.hpp)
//   demo attrs: prompt, task, object (str), success (int), fps (f64), num_samples (int64 = T)
//
// EpisodeWriter writes a whole file atomically (a temp file in the same directory, fsync, rename on
// finish()); EpisodeReader reads it (or one written by h5py: variable-length strings, f64 states and
// bool/enum success are accepted). Every error is a vtla::Error naming the file and the HDF5 path;
// HDF5's own error printing is switched off. HDF5 here is not thread-safe: one reader per thread.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vtla/data/arrays.hpp"
#include "vtla/export.hpp"

namespace vtla {

inline constexpr int64_t kEpisodeFormatVersion = 1;

// Per-demo attributes.
struct VTLA_API EpisodeAttrs {
  std::string prompt;   // the language instruction
  std::string task;     // task id, e.g. "pick_place"
  std::string object;   // object id, e.g. "metal_cup"
  bool success = false;
  double fps = 0.0;     // control / recording rate
};

// One demo in memory. Empty (shape-less) images or tactile maps are simply not stored.
struct VTLA_API Episode {
  ByteArray base_rgb;                         // [T, H, W, 3] or empty
  ByteArray wrist_rgb;                        // [T, H, W, 3] or empty
  std::map<std::string, FloatArray> tactile;  // group -> [T, n_taxels, 3]
  FloatArray state;                           // [T, S]
  FloatArray robot_q;                         // [T, Q] arm joints then effector joints, or empty
  FloatArray actions;                         // [T, A]
  EpisodeAttrs attrs;

  int64_t length() const noexcept { return actions.shape.empty() ? 0 : actions.shape[0]; }
};

// Throws vtla::Error (context `what`) unless every array has its documented rank, T >= 1 is the
// same everywhere, images have 3 channels and tactile groups have 3 force axes.
VTLA_API void validate_episode(const Episode& ep, const std::string& what = "episode");

struct VTLA_API EpisodeWriterOptions {
  std::string env;       // free text stored in /data@env (simulator name, robot, ...)
  int gzip_level = 0;    // 0: contiguous datasets; 1..9: chunked (one time step) + deflate
};

// Writes an episode file. Nothing appears at `path` until finish() succeeds; if the writer is
// destroyed before that (an exception, an early return) the temp file is removed and an existing
// `path` is left exactly as it was.
class VTLA_API EpisodeWriter {
 public:
  explicit EpisodeWriter(std::string path, EpisodeWriterOptions options = {});
  ~EpisodeWriter();
  EpisodeWriter(const EpisodeWriter&) = delete;
  EpisodeWriter& operator=(const EpisodeWriter&) = delete;

  // Validates, then appends `ep` as demo_<count()>; returns its name. A validation error leaves the
  // writer usable; an HDF5 failure while writing poisons it (finish() then throws).
  std::string append(const Episode& ep);
  int64_t count() const noexcept;
  // Writes the file attributes, closes, fsyncs and renames the temp file over `path`.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Read access to an episode file. Move-only.
class VTLA_API EpisodeReader {
 public:
  // Opens read-only. Missing, truncated and non-HDF5 files, and files without /data, are Errors.
  explicit EpisodeReader(const std::string& path);
  ~EpisodeReader();
  EpisodeReader(EpisodeReader&&) noexcept;
  EpisodeReader& operator=(EpisodeReader&&) noexcept;

  const std::string& path() const noexcept;
  // Demo names under /data, in numeric order (demo_2 before demo_10).
  std::vector<std::string> demos() const;
  int64_t total() const;           // /data@total
  std::string env() const;         // /data@env ("" when absent)
  int64_t format_version() const;  // /data@format_version (0 when absent: a foreign robomimic file)

  EpisodeAttrs attrs(const std::string& demo) const;   // prompt/task/object may be absent ("")
  int64_t length(const std::string& demo) const;       // T, from the actions' shape
  // The whole demo. With `load_images` false, base_rgb/wrist_rgb stay empty (cheap).
  Episode read(const std::string& demo, bool load_images = true) const;

  // Reads the whole file (every demo, images included) once in a forked child process, for files
  // from others: libhdf5 1.10 crashes on some corrupt files (a NULL copy in its metadata cache)
  // that no check before the call can recognise. Returns when the read succeeds; throws the
  // read's own Error, or an Error naming the signal when the read killed the child or ran past
  // `timeout_s` (then the child is killed). Costs one extra read of the file; call it before
  // threads that hold locks libhdf5 or malloc need exist in the child (only this thread does).
  static void verify_in_child(const std::string& path, double timeout_s = 600);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla
