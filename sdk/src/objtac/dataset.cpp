// ObjTacDataset: the folder scan (with each trial's sensor), synchronised samples and object/trial splits.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "vtla/core/error.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {

namespace fs = std::filesystem;

namespace {

// "trial_<K>" -> K, or -1 for anything else.
int64_t trial_number(const std::string& name) {
  if (name.rfind("trial_", 0) != 0 || name.size() == 6 || name.size() > 24) return -1;
  for (size_t i = 6; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return -1;
  return std::stoll(name.substr(6));
}

}  // namespace

ObjTacDataset::ObjTacDataset(std::string root, SyncOptions sync) : root_(std::move(root)), sync_(sync) {
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) throw Error(root_, "not a folder");
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(root_))
    if (entry.is_directory() && fs::is_regular_file(entry.path() / "meta.yaml")) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    ObjTacObject obj;
    obj.dir = d.string();
    obj.meta = parse_object_meta((d / "meta.yaml").string());
    std::vector<std::pair<int64_t, std::string>> trials;
    for (const auto& entry : fs::directory_iterator(d)) {
      const std::string name = entry.path().filename().string();
      const int64_t k = trial_number(name);
      if (entry.is_directory() && k >= 0) trials.emplace_back(k, name);
    }
    std::sort(trials.begin(), trials.end());
    for (auto& t : trials) {
      obj.trial_sensors.push_back(read_objtac_trial_sensor((d / t.second).string()));
      obj.trials.push_back(t.second);
    }
    objects_.push_back(std::move(obj));
  }
}

std::string ObjTacDataset::trial_dir(size_t object, size_t trial) const {
  if (object >= objects_.size()) throw Error(root_, "object index " + std::to_string(object) + " out of range");
  const ObjTacObject& o = objects_[object];
  if (trial >= o.trials.size()) throw Error(o.dir, "trial index " + std::to_string(trial) + " out of range");
  return (fs::path(o.dir) / o.trials[trial]).string();
}

std::vector<TrialRef> ObjTacDataset::all_trials() const {
  std::vector<TrialRef> out;
  for (size_t o = 0; o < objects_.size(); ++o)
    for (size_t t = 0; t < objects_[o].trials.size(); ++t) out.push_back({o, t});
  return out;
}

std::vector<std::string> ObjTacDataset::sensors() const {
  std::vector<std::string> out;
  for (const ObjTacObject& o : objects_) out.insert(out.end(), o.trial_sensors.begin(), o.trial_sensors.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const std::string& ObjTacDataset::trial_sensor(const TrialRef& ref) const {
  (void)trial_dir(ref.object, ref.trial);  // the range checks
  return objects_[ref.object].trial_sensors[ref.trial];
}

std::vector<TrialRef> ObjTacDataset::trials_of(const std::string& sensor) const {
  std::vector<TrialRef> out;
  for (size_t o = 0; o < objects_.size(); ++o)
    for (size_t t = 0; t < objects_[o].trials.size(); ++t)
      if (objects_[o].trial_sensors[t] == sensor) out.push_back({o, t});
  return out;
}

std::vector<ObjTacSample> ObjTacDataset::samples(const TrialRef& ref, int64_t* dropped) const {
  const std::string dir = trial_dir(ref.object, ref.trial);
  const TactileStream tac = read_objtac_tactile(dir);
  const std::vector<double> vts = read_objtac_video_timestamps(dir);
  const ByteArray video = read_objtac_video(dir);
  const std::vector<int64_t> idx = sync_indices(vts, tac.timestamps, sync_);
  const std::string text = objtac_text(objects_[ref.object].meta);
  const std::string& sensor = objects_[ref.object].trial_sensors[ref.trial];
  const int64_t taxels = tac.forces.shape[1];
  std::vector<ObjTacSample> out;
  int64_t miss = 0;
  for (size_t f = 0; f < idx.size(); ++f) {
    if (idx[f] < 0) {
      ++miss;
      continue;
    }
    ObjTacSample s;
    s.object = ref.object;
    s.trial = ref.trial;
    s.frame = static_cast<int64_t>(f);
    s.tactile_index = idx[f];
    s.video_time = vts[f];
    s.tactile_time = tac.timestamps[static_cast<size_t>(idx[f])];
    s.image = ByteArray({video.shape[1], video.shape[2], 3},
                        std::vector<uint8_t>(video.row(static_cast<int64_t>(f)), video.row(static_cast<int64_t>(f)) + video.row_size()));
    s.forces = FloatArray({taxels, 3}, std::vector<float>(tac.forces.row(idx[f]), tac.forces.row(idx[f]) + tac.forces.row_size()));
    s.text = text;
    s.sensor = sensor;
    out.push_back(std::move(s));
  }
  if (dropped) *dropped = miss;
  return out;
}

ObjTacSplit ObjTacDataset::split(SplitBy by, double val_fraction, double test_fraction, uint64_t seed) const {
  if (!(val_fraction >= 0 && test_fraction >= 0 && val_fraction + test_fraction <= 1.0))
    throw Error(root_, "split fractions must be >= 0 and sum to at most 1");
  // The units that may not be divided: whole objects (each a list of its trials) or single trials.
  std::vector<std::vector<TrialRef>> units;
  if (by == SplitBy::Object) {
    for (size_t o = 0; o < objects_.size(); ++o) {
      std::vector<TrialRef> u;
      for (size_t t = 0; t < objects_[o].trials.size(); ++t) u.push_back({o, t});
      units.push_back(std::move(u));
    }
  } else {
    for (const TrialRef& r : all_trials()) units.push_back({r});
  }
  // Fisher-Yates with raw mt19937_64 draws (std::shuffle and the distributions are
  // implementation-defined; this order is the same on every standard library).
  std::mt19937_64 rng(seed);
  for (size_t i = units.size(); i > 1; --i) std::swap(units[i - 1], units[static_cast<size_t>(rng() % i)]);
  const size_t n = units.size();
  const size_t n_test = std::min(n, static_cast<size_t>(std::llround(test_fraction * static_cast<double>(n))));
  const size_t n_val = std::min(n - n_test, static_cast<size_t>(std::llround(val_fraction * static_cast<double>(n))));
  ObjTacSplit s;
  for (size_t i = 0; i < n; ++i) {
    std::vector<TrialRef>& dst = i < n_test ? s.test : (i < n_test + n_val ? s.val : s.train);
    dst.insert(dst.end(), units[i].begin(), units[i].end());
  }
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.val.begin(), s.val.end());
  std::sort(s.test.begin(), s.test.end());
  return s;
}

}  // namespace vtla
