// generate_objtac: every object of the table through the touch process, written in the ObjTac
// folder format by the existing writers (meta.yaml, then each trial's files, each atomically).
// Seeds: object i uses derive_seed(seed, i + 1); its trial k derive_seed(object seed, 100 + k); the
// trial count derive_seed(object seed, 99). So a table prefix (--limit) gives the same objects.
#include <filesystem>
#include <random>

#include "vtla/core/error.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {

GenerateReport generate_objtac(const std::string& out, const std::vector<ObjectSpec>& objects, const TouchOptions& options,
                               const std::function<void(const GenerateProgress&)>& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A dataset folder holds one run: stale trials of an earlier run would mix with the new ones.
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw Error(out, "already exists and is not an empty folder (remove it or choose another output)");
  fs::create_directories(out, ec);
  if (ec) throw Error(out, "cannot create folder: " + ec.message());
  if (options.min_trials < 1 || options.max_trials < options.min_trials)
    throw Error(out, "trials per object must satisfy 1 <= min <= max");

  std::vector<uint64_t> seeds;
  std::vector<int> counts;
  GenerateProgress pr;
  pr.objects_total = objects.size();
  for (size_t i = 0; i < objects.size(); ++i) {
    seeds.push_back(derive_seed(options.seed, i + 1));
    const uint64_t span = static_cast<uint64_t>(options.max_trials - options.min_trials + 1);
    counts.push_back(options.min_trials + static_cast<int>(derive_seed(seeds.back(), 99) % span));
    pr.trials_total += static_cast<size_t>(counts.back());
  }
  GenerateReport rep;
  // One renderer for all objects (attached to each object's scene in turn).
  std::unique_ptr<sim::Renderer> renderer;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& spec = objects[i];
    pr.current = spec.name;
    TouchProcess tp(spec, options, seeds[i], renderer.get());
    if (options.video && !renderer) renderer = tp.release_renderer();
    const std::string dir = write_objtac_object(out, object_meta(spec, seeds[i]));
    for (int k = 0; k < counts[i]; ++k) {
      ObjTacTrial trial;
      TrialStats st;
      try {
        st = tp.run(tp.plan(derive_seed(seeds[i], 100 + static_cast<uint64_t>(k))), trial);
      } catch (const sim::EglError&) {
        throw;
      } catch (const Error& e) {
        throw e.with_context(spec.name + " trial " + std::to_string(k));
      }
      write_objtac_trial(dir, k, trial);
      rep.trials++;
      rep.tactile_samples += st.tactile_samples;
      rep.frames += st.frames;
      rep.steps += st.steps;
      rep.sim_seconds += st.sim_seconds;
      pr.trials_done++;
      if (progress) progress(pr);
    }
    rep.objects++;
    pr.objects_done++;
  }
  return rep;
}

}  // namespace vtla::synth
