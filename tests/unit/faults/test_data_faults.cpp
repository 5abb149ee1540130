// SIGKILL during the data writers: an episode HDF5 file (EpisodeWriter, read back with
// EpisodeReader), an ObjTac meta.yaml and an ObjTac trial folder (tactile.safetensors, video.mp4,
// video_timestamps.safetensors), the last both over an existing trial and as a first write; the
// ObjTac ones are read back through ObjTacDataset, the listing a training run uses.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "fault_test_util.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla::test {
namespace {

namespace fs = std::filesystem;

// Names in `dir` that do not begin with '.': what a listing or a glob sees.
std::vector<std::string> visible_entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind('.', 0) != 0) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_only(const fs::path& dir, const std::vector<std::string>& allowed) {
  for (const std::string& n : visible_entries(dir))
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end())
      throw std::runtime_error("'" + (dir / n).string() + "' is visible beside the target");
}

constexpr int kDemos = 3;
constexpr int64_t kT = 40;

// Demo d of episode-file version v: every value is a function of (v, d, index).
Episode demo(int64_t v, int d) {
  Episode ep;
  const float base = static_cast<float>(v) + 0.125f * static_cast<float>(d);
  auto fill = [&](FloatArray& a, std::vector<int64_t> shape, float scale) {
    a = FloatArray(std::move(shape));
    for (size_t i = 0; i < a.data.size(); ++i) a.data[i] = base + scale * static_cast<float>(i % 997);
  };
  fill(ep.state, {kT, 8}, 1e-3f);
  fill(ep.actions, {kT, 7}, 2e-3f);
  fill(ep.robot_q, {kT, 7}, 3e-3f);
  fill(ep.tactile["gripper"], {kT, 16, 3}, 4e-3f);
  ep.base_rgb = ByteArray({kT, 48, 48, 3});
  for (size_t i = 0; i < ep.base_rgb.data.size(); ++i) ep.base_rgb.data[i] = static_cast<uint8_t>(i * 31 + v * 7 + d);
  ep.attrs.prompt = "version " + std::to_string(v) + " demo " + std::to_string(d);
  ep.attrs.task = "pick_place", ep.attrs.object = "can", ep.attrs.success = d % 2 == 0, ep.attrs.fps = 30;
  return ep;
}

TEST_F(FaultDir, EpisodeHdf5) {
  const std::string target = (dir_ / "episodes.h5").string();
  std::vector<Episode> demos;
  WriterUnderTest w;
  w.name = "episode HDF5 (EpisodeWriter)";
  w.target = target;
  w.prepare = [&](int64_t v) {
    demos.clear();
    for (int d = 0; d < kDemos; ++d) demos.push_back(demo(v, d));
  };
  w.write = [&](int64_t) {
    EpisodeWriter writer(target, {"faults", 0});
    for (const Episode& ep : demos) writer.append(ep);
    writer.finish();
  };
  w.observe = [&]() -> std::optional<int64_t> {
    expect_only(dir_, {"episodes.h5"});
    if (!fs::exists(target)) return std::nullopt;
    EpisodeReader reader(target);
    const std::vector<std::string> names = reader.demos();
    if (names.size() != kDemos) throw std::runtime_error(std::to_string(names.size()) + " demos");
    if (reader.total() != kDemos * kT) throw std::runtime_error("/data@total is " + std::to_string(reader.total()));
    const Episode first = reader.read(names[0]);
    const int64_t v = static_cast<int64_t>(std::lround(first.state.data.at(0)));
    for (int d = 0; d < kDemos; ++d) {
      const Episode got = d == 0 ? first : reader.read(names[static_cast<size_t>(d)]);
      const Episode want = demo(v, d);
      if (got.state.data != want.state.data || got.actions.data != want.actions.data || got.robot_q.data != want.robot_q.data ||
          got.tactile.at("gripper").data != want.tactile.at("gripper").data || got.base_rgb.data != want.base_rgb.data ||
          got.attrs.prompt != want.attrs.prompt)
        throw std::runtime_error(names[static_cast<size_t>(d)] + " is not demo " + std::to_string(d) + " of version " + std::to_string(v));
    }
    return v;
  };
  expect_atomic(w, 201);
}

ObjectMeta meta(int64_t v) {
  ObjectMeta m;
  m.name = "ceramic mug", m.material = objtac_materials()[static_cast<size_t>(v) % 10];
  m.roughness = v % 2 ? "rough" : "smooth", m.hardness = v % 3 ? "rigid" : "soft";
  m.description = "version " + std::to_string(v) + ": a mug with a handle, touched on its side. " + std::string(400, 'x');
  return m;
}

TEST_F(FaultDir, ObjTacMetaYaml) {
  const fs::path root = dir_ / "objtac";
  const std::string object = write_objtac_object(root.string(), meta(0));
  const std::string target = (fs::path(object) / "meta.yaml").string();
  ObjectMeta m;
  WriterUnderTest w;
  w.name = "ObjTac meta.yaml (write_object_meta)";
  w.target = target;
  w.prepare = [&](int64_t v) { m = meta(v); };
  w.write = [&](int64_t) { write_object_meta(target, m); };
  w.observe = [&]() -> std::optional<int64_t> {
    expect_only(object, {"meta.yaml"});
    const ObjTacDataset data(root.string());
    if (data.objects().empty()) return std::nullopt;
    if (data.objects().size() != 1) throw std::runtime_error(std::to_string(data.objects().size()) + " objects listed");
    const ObjectMeta& got = data.objects()[0].meta;
    const int64_t v = std::stoll(got.description.substr(8));
    const ObjectMeta want = meta(v);
    if (got.name != want.name || got.material != want.material || got.roughness != want.roughness ||
        got.hardness != want.hardness || got.description != want.description)
      throw std::runtime_error("meta.yaml is not version " + std::to_string(v));
    return v;
  };
  expect_atomic(w, 202);
}

// Trial version v: its sample and frame counts and every value depend on v.
ObjTacTrial trial(int64_t v) {
  ObjTacTrial t;
  const int64_t n = 60 + v % 4, m = 6 + v % 3;
  for (int64_t i = 0; i < n; ++i) t.tactile.timestamps.push_back(static_cast<double>(i) / 60.0);
  t.tactile.forces = FloatArray({n, 16, 3});
  for (size_t i = 0; i < t.tactile.forces.data.size(); ++i)
    t.tactile.forces.data[i] = static_cast<float>(v) + 1e-3f * static_cast<float>(i % 991);
  t.video = ByteArray({m, 32, 32, 3});
  const uint8_t grey = static_cast<uint8_t>(20 + (v * 37) % 200);
  std::fill(t.video.data.begin(), t.video.data.end(), grey);
  for (int64_t j = 0; j < m; ++j) t.video_timestamps.push_back(static_cast<double>(j) / 30.0);
  return t;
}

// The trial as ObjTacDataset lists and reads it: its version, nullopt when no trial is listed.
std::optional<int64_t> observe_trial(const fs::path& root, const fs::path& object) {
  expect_only(object, {"meta.yaml", "trial_0"});
  const ObjTacDataset data(root.string());
  if (data.objects().size() != 1) throw std::runtime_error(std::to_string(data.objects().size()) + " objects listed");
  const std::vector<std::string>& trials = data.objects()[0].trials;
  if (trials.empty()) return std::nullopt;
  if (trials != std::vector<std::string>{"trial_0"}) throw std::runtime_error("unexpected trials listed");
  const std::string dir = data.trial_dir(0, 0);
  const TactileStream tac = read_objtac_tactile(dir);
  const int64_t v = static_cast<int64_t>(std::lround(tac.forces.data.at(0)));
  const ObjTacTrial want = trial(v);
  if (tac.timestamps != want.tactile.timestamps || tac.forces.data != want.tactile.forces.data)
    throw std::runtime_error("tactile.safetensors is not version " + std::to_string(v));
  if (read_objtac_video_timestamps(dir) != want.video_timestamps)
    throw std::runtime_error("video_timestamps.safetensors is not version " + std::to_string(v));
  const ByteArray video = read_objtac_video(dir);  // an Error when the frame count differs from the timestamps'
  double mean = 0;
  for (uint8_t x : video.data) mean += x;
  mean /= static_cast<double>(video.data.size());
  if (std::abs(mean - want.video.data[0]) > 8)
    throw std::runtime_error("video.mp4 is not version " + std::to_string(v) + " (mean grey " + std::to_string(mean) + ")");
  if (data.samples({0, 0}).empty()) throw std::runtime_error("the trial yields no samples");
  return v;
}

class ObjTacTrialFaults : public FaultDir {
 protected:
  void SetUp() override {
    FaultDir::SetUp();
    root_ = dir_ / "objtac";
    object_ = write_objtac_object(root_.string(), meta(0));
  }
  WriterUnderTest writer(const std::string& name) {
    WriterUnderTest w;
    w.name = name;
    w.target = (object_ / "trial_0").string();
    w.prepare = [this](int64_t v) { trial_ = trial(v); };
    w.write = [this](int64_t) { write_objtac_trial(object_.string(), 0, trial_); };
    w.observe = [this] { return observe_trial(root_, object_); };
    return w;
  }
  fs::path root_, object_;
  ObjTacTrial trial_;
};

TEST_F(ObjTacTrialFaults, OverAnExistingTrial) { expect_atomic(writer("ObjTac trial folder, replaced (write_objtac_trial)"), 203); }

TEST_F(ObjTacTrialFaults, FirstWrite) {
  WriterUnderTest w = writer("ObjTac trial folder, first write (write_objtac_trial)");
  w.fresh = true;
  expect_atomic(w, 204);
}

}  // namespace
}  // namespace vtla::test
