// EpisodeDataset: sample index, history padding at the start, action chunks padded at the end,
// batch shapes, and normalisation statistics against values computed by hand.
#include <cmath>

#include "data_test_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episode_dataset.hpp"

namespace vtla {
namespace {

using test::TempDir;
using Loc = std::pair<int64_t, int64_t>;

EpisodeDatasetOptions opts(int64_t n_obs, int64_t horizon) {
  EpisodeDatasetOptions o;
  o.n_obs_steps = n_obs;
  o.horizon = horizon;
  return o;
}

// Values that encode where they came from: state[t] = {100e + t, -t}, actions[t] = {10e + t}.
Episode coded_episode(int64_t e, int64_t T) {
  Episode ep;
  ep.state = FloatArray({T, 2});
  ep.actions = FloatArray({T, 1});
  ep.base_rgb = ByteArray({T, 2, 2, 3});
  ep.tactile["pad"] = FloatArray({T, 4, 3});
  for (int64_t t = 0; t < T; ++t) {
    ep.state.data[static_cast<size_t>(t * 2)] = static_cast<float>(100 * e + t);
    ep.state.data[static_cast<size_t>(t * 2 + 1)] = static_cast<float>(-t);
    ep.actions.data[static_cast<size_t>(t)] = static_cast<float>(10 * e + t);
    for (int64_t k = 0; k < 12; ++k) ep.base_rgb.data[static_cast<size_t>(t * 12 + k)] = static_cast<uint8_t>(t);
    for (int64_t k = 0; k < 12; ++k) ep.tactile["pad"].data[static_cast<size_t>(t * 12 + k)] = static_cast<float>(t);
  }
  ep.attrs.prompt = "episode " + std::to_string(e);
  ep.attrs.fps = 10;
  return ep;
}

class EpisodeDatasetTest : public TempDir {
 protected:
  void SetUp() override {
    TempDir::SetUp();
    file_ = path("ds.hdf5");
    EpisodeWriter w(file_);
    w.append(coded_episode(0, 4));
    w.append(coded_episode(1, 3));
    w.finish();
  }
  std::string file_;
};

TEST_F(EpisodeDatasetTest, IndexCoversEveryStep) {
  EpisodeDataset ds(file_, opts(2, 3));
  ASSERT_EQ(ds.size(), 7u);
  EXPECT_EQ(ds.locate(0), Loc(0, 0));
  EXPECT_EQ(ds.locate(3), Loc(0, 3));
  EXPECT_EQ(ds.locate(4), Loc(1, 0));
  EXPECT_THROW(ds.locate(7), Error);
}

TEST_F(EpisodeDatasetTest, HistoryRepeatsFirstFrameAtStart) {
  EpisodeDataset ds(file_, opts(3, 2));
  const EpisodeSample s = ds.get(4);  // episode 1, t = 0
  EXPECT_EQ(s.state.shape, (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(s.state.data, (std::vector<float>{100, 0, 100, 0, 100, 0}));
  EXPECT_EQ(s.obs_is_pad, (std::vector<uint8_t>{1, 1, 0}));
  const EpisodeSample s2 = ds.get(5);  // t = 1: frames -1 (pad -> 0), 0, 1
  EXPECT_EQ(s2.state.data, (std::vector<float>{100, 0, 100, 0, 101, -1}));
  EXPECT_EQ(s2.obs_is_pad, (std::vector<uint8_t>{1, 0, 0}));
  EXPECT_EQ(s2.base_rgb.shape, (std::vector<int64_t>{3, 2, 2, 3}));
  EXPECT_EQ(s2.base_rgb.data[0], 0);
  EXPECT_EQ(s2.base_rgb.data[24], 1);  // third frame = t 1
  EXPECT_EQ(s2.tactile.at("pad").shape, (std::vector<int64_t>{3, 4, 3}));
  EXPECT_EQ(s2.tactile.at("pad").data[24], 1.f);
  EXPECT_EQ(s2.prompt, "episode 1");
}

TEST_F(EpisodeDatasetTest, ActionChunkPadsWithLastActionAndMask) {
  EpisodeDataset ds(file_, opts(1, 4));
  const EpisodeSample s = ds.get(2);  // episode 0 (T 4), t = 2: actions 2, 3, then 3, 3 padded
  EXPECT_EQ(s.actions.shape, (std::vector<int64_t>{4, 1}));
  EXPECT_EQ(s.actions.data, (std::vector<float>{2, 3, 3, 3}));
  EXPECT_EQ(s.action_is_pad, (std::vector<uint8_t>{0, 0, 1, 1}));
  const EpisodeSample s0 = ds.get(0);
  EXPECT_EQ(s0.actions.data, (std::vector<float>{0, 1, 2, 3}));
  EXPECT_EQ(s0.action_is_pad, (std::vector<uint8_t>{0, 0, 0, 0}));
  const EpisodeSample last = ds.get(6);  // episode 1, t = 2 = T-1
  EXPECT_EQ(last.actions.data, (std::vector<float>{12, 12, 12, 12}));
  EXPECT_EQ(last.action_is_pad, (std::vector<uint8_t>{0, 1, 1, 1}));
}

TEST_F(EpisodeDatasetTest, BatchStacksSamples) {
  EpisodeDataset ds(file_, opts(2, 3));
  const EpisodeBatch b = ds.get_batch({0, 3, 6});
  EXPECT_EQ(b.state.shape, (std::vector<int64_t>{3, 2, 2}));
  EXPECT_EQ(b.actions.shape, (std::vector<int64_t>{3, 3, 1}));
  EXPECT_EQ(b.base_rgb.shape, (std::vector<int64_t>{3, 2, 2, 2, 3}));
  EXPECT_TRUE(b.wrist_rgb.empty());
  EXPECT_EQ(b.tactile.at("pad").shape, (std::vector<int64_t>{3, 2, 4, 3}));
  EXPECT_EQ(b.obs_is_pad.shape, (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(b.obs_is_pad.data, (std::vector<uint8_t>{1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(b.action_is_pad.shape, (std::vector<int64_t>{3, 3}));
  EXPECT_EQ(b.action_is_pad.data, (std::vector<uint8_t>{0, 0, 0, 0, 1, 1, 0, 1, 1}));
  EXPECT_EQ(b.actions.data, (std::vector<float>{0, 1, 2, 3, 3, 3, 12, 12, 12}));
  EXPECT_EQ(b.prompts, (std::vector<std::string>{"episode 0", "episode 0", "episode 1"}));
  EXPECT_THROW(ds.get_batch({}), Error);
  EXPECT_THROW(ds.get_batch({9}), Error);
}

TEST_F(EpisodeDatasetTest, DemoSubsetAndNoImages) {
  EpisodeDatasetOptions o;
  o.demos = {"demo_1"};
  o.load_images = false;
  EpisodeDataset ds(file_, o);
  EXPECT_EQ(ds.size(), 3u);
  EXPECT_TRUE(ds.get(0).base_rgb.empty());
  o.demos = {"demo_9"};
  EXPECT_THROW(EpisodeDataset(file_, o), Error);
  EXPECT_THROW(EpisodeDataset(file_, opts(0, 1)), Error);
}

TEST_F(EpisodeDatasetTest, NormStatsMatchHandComputedValuesAndRoundTrip) {
  EpisodeDataset ds(file_, opts(1, 1));
  const NormStats s = ds.compute_stats();
  // 7 steps. state[:,0] = {0,1,2,3,100,101,102}; state[:,1] = {0,-1,-2,-3,0,-1,-2};
  // actions = {0,1,2,3,10,11,12}.
  auto mean = [](std::vector<double> v) { double m = 0; for (double x : v) m += x; return m / v.size(); };
  auto pstd = [&](std::vector<double> v) { const double m = mean(v); double q = 0; for (double x : v) q += (x - m) * (x - m); return std::sqrt(q / v.size()); };
  const std::vector<double> s0 = {0, 1, 2, 3, 100, 101, 102}, s1 = {0, -1, -2, -3, 0, -1, -2}, a = {0, 1, 2, 3, 10, 11, 12};
  EXPECT_EQ(s.count, 7);
  ASSERT_EQ(s.state.dims(), 2u);
  EXPECT_NEAR(s.state.mean[0], 309.0 / 7, 1e-4);
  EXPECT_NEAR(s.state.mean[1], mean(s1), 1e-5);
  EXPECT_NEAR(s.state.std[0], pstd(s0), 1e-4);
  EXPECT_NEAR(s.state.std[1], pstd(s1), 1e-5);
  EXPECT_EQ(s.state.min[0], 0.f);
  EXPECT_EQ(s.state.max[0], 102.f);
  EXPECT_EQ(s.state.min[1], -3.f);
  EXPECT_EQ(s.state.max[1], 0.f);
  EXPECT_NEAR(s.actions.mean[0], 39.0 / 7, 1e-5);
  EXPECT_NEAR(s.actions.std[0], pstd(a), 1e-5);
  EXPECT_EQ(s.actions.min[0], 0.f);
  EXPECT_EQ(s.actions.max[0], 12.f);

  const std::string p = path("stats.safetensors");
  s.save(p);
  const NormStats back = NormStats::load(p);
  EXPECT_EQ(back.count, 7);
  EXPECT_EQ(back.state.mean, s.state.mean);
  EXPECT_EQ(back.state.std, s.state.std);
  EXPECT_EQ(back.actions.min, s.actions.min);
  EXPECT_EQ(back.actions.max, s.actions.max);
  EXPECT_THROW(NormStats::load(file_), Error);  // an HDF5 file is not a stats file
}

}  // namespace
}  // namespace vtla
