// Fuzz target: one ObjTac object as the dataset reader meets it. The input is up to three files
// separated by "\n--8<--\n": <root>/obj/meta.yaml, obj/trial_0/tactile.safetensors and
// obj/trial_0/video_timestamps.safetensors. ObjTacDataset scans the root (parsing meta.yaml), then
// the trial's two streams are read and paired frame by frame under both sync rules, as samples()
// does before it decodes the video (OpenCV/FFmpeg, not fuzzed here).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kNames[] = {"objtac/obj/meta.yaml", "objtac/obj/trial_0/tactile.safetensors",
                                       "objtac/obj/trial_0/video_timestamps.safetensors"};
  const auto parts = vtla::fuzz::split_files(data, size, std::size(kNames));
  const std::filesystem::path root = vtla::fuzz::scratch_dir() / "objtac";
  std::filesystem::remove_all(root);
  for (size_t i = 0; i < parts.size(); ++i) vtla::fuzz::write_scratch(kNames[i], parts[i]);
  try {
    const vtla::ObjTacDataset dataset(root.string());
    for (const vtla::ObjTacObject& object : dataset.objects()) {
      (void)vtla::objtac_text(object.meta);
      (void)vtla::objtac_slug(object.meta.name);
    }
    for (const vtla::TrialRef& trial : dataset.all_trials()) {
      const std::string dir = dataset.trial_dir(trial.object, trial.trial);
      const vtla::TactileStream tactile = vtla::read_objtac_tactile(dir);
      const std::vector<double> video = vtla::read_objtac_video_timestamps(dir);
      for (auto rule : {vtla::SyncRule::Nearest, vtla::SyncRule::LatestNotAfter}) {
        const std::vector<int64_t> pairs = vtla::sync_indices(video, tactile.timestamps, {rule, 1.0 / 60.0});
        if (pairs.size() != video.size()) throw std::logic_error("sync_indices gives one index per video frame");
        for (int64_t k : pairs)
          if (k < -1 || k >= static_cast<int64_t>(tactile.timestamps.size()))
            throw std::logic_error("sync_indices index out of range");
      }
    }
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}
