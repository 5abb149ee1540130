// generate_objtac: every object of the table through the touch process, written in the ObjTac
// folder format by the existing writers (meta.yaml, then each trial's files, each atomically).
// Seeds: object i uses derive_seed(seed, i + 1); a sensor's trials draw from a sensor seed — the
// object seed itself for the primary sensor (paxini_gripper, or no sensor record), derive_seed(object
// seed, 1000 + r) for the r-th sensor of objtac_sensors() — its trial k from derive_seed(sensor seed,
// 100 + k) and its trial count from derive_seed(sensor seed, 99). So a table prefix (--limit) gives
// the same objects, and adding a sensor leaves the primary sensor's trials as they were.
#include <algorithm>
#include <filesystem>
#include <random>

#include "vtla/core/error.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {

namespace {

// One fingertip that touches every object: its options, seed index and record.
struct SensorRun {
  TouchOptions options;
  std::string record;  // the trials' sensor.yaml name; "" = none
  uint64_t index = 0;  // position in objtac_sensors(): 0 = primary
};

std::vector<SensorRun> sensor_runs(const std::string& out, const TouchOptions& options) {
  std::vector<SensorRun> runs;
  if (options.sensors.empty()) {
    runs.push_back({options, "", 0});
    return runs;
  }
  const std::vector<ObjTacSensor>& known = objtac_sensors();
  std::vector<size_t> idx;
  for (const std::string& name : options.sensors) {
    const ObjTacSensor& s = objtac_sensor(name, out);
    const size_t r = static_cast<size_t>(&s - known.data());
    if (std::find(idx.begin(), idx.end(), r) != idx.end()) throw Error(out, "sensor '" + name + "' is listed twice");
    idx.push_back(r);
  }
  std::sort(idx.begin(), idx.end());  // objtac_sensors() order, whatever order they were given in
  for (size_t r : idx) {
    SensorRun run{options, known[r].name, r};
    run.options.layout = objtac_sensor_layout(known[r].name).path;
    run.options.pad = known[r].pad;
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace

GenerateReport generate_objtac(const std::string& out, const std::vector<ObjectSpec>& objects, const TouchOptions& options,
                               const std::function<void(const GenerateProgress&)>& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::vector<SensorRun> runs = sensor_runs(out, options);
  // A dataset folder holds one run: stale trials of an earlier run would mix with the new ones.
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw Error(out, "already exists and is not an empty folder (remove it or choose another output)");
  if (options.min_trials < 1 || options.max_trials < options.min_trials)
    throw Error(out, "trials per object must satisfy 1 <= min <= max");
  fs::create_directories(out, ec);
  if (ec) throw Error(out, "cannot create folder: " + ec.message());

  std::vector<uint64_t> seeds;
  std::vector<std::vector<uint64_t>> sensor_seeds;  // [object][run]
  std::vector<std::vector<int>> counts;             // [object][run]
  GenerateProgress pr;
  pr.objects_total = objects.size();
  const uint64_t span = static_cast<uint64_t>(options.max_trials - options.min_trials + 1);
  for (size_t i = 0; i < objects.size(); ++i) {
    seeds.push_back(derive_seed(options.seed, i + 1));
    sensor_seeds.emplace_back();
    counts.emplace_back();
    for (const SensorRun& run : runs) {
      const uint64_t s = run.index == 0 ? seeds.back() : derive_seed(seeds.back(), 1000 + run.index);
      sensor_seeds.back().push_back(s);
      counts.back().push_back(options.min_trials + static_cast<int>(derive_seed(s, 99) % span));
      pr.trials_total += static_cast<size_t>(counts.back().back());
    }
  }
  GenerateReport rep;
  for (const SensorRun& run : runs) rep.sensors.push_back({run.record, 0, 0, 0});
  // One renderer for all objects and sensors (attached to each scene in turn).
  std::unique_ptr<sim::Renderer> renderer;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& spec = objects[i];
    pr.current = spec.name;
    std::string dir;
    int64_t k = 0;  // trial folders run on across the sensors
    for (size_t j = 0; j < runs.size(); ++j) {
      // The same object (physics and appearance from its seed) under this sensor's fingertip.
      TouchProcess tp(spec, runs[j].options, seeds[i], renderer.get());
      if (options.video && !renderer) renderer = tp.release_renderer();
      if (j == 0) dir = write_objtac_object(out, object_meta(spec, seeds[i]));
      for (int t = 0; t < counts[i][j]; ++t, ++k) {
        ObjTacTrial trial;
        TrialStats st;
        try {
          st = tp.run(tp.plan(derive_seed(sensor_seeds[i][j], 100 + static_cast<uint64_t>(t))), trial);
        } catch (const sim::EglError&) {
          throw;
        } catch (const Error& e) {
          throw e.with_context(spec.name + " trial " + std::to_string(k) +
                               (runs[j].record.empty() ? "" : " (sensor " + runs[j].record + ")"));
        }
        trial.sensor = runs[j].record;
        write_objtac_trial(dir, k, trial);
        rep.trials++;
        rep.tactile_samples += st.tactile_samples;
        rep.frames += st.frames;
        rep.steps += st.steps;
        rep.sim_seconds += st.sim_seconds;
        rep.sensors[j].trials++;
        rep.sensors[j].tactile_samples += st.tactile_samples;
        rep.sensors[j].frames += st.frames;
        pr.trials_done++;
        if (progress) progress(pr);
      }
    }
    rep.objects++;
    pr.objects_done++;
  }
  return rep;
}

}  // namespace vtla::synth
