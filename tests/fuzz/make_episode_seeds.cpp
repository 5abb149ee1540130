// Writes the seed episode files of corpus/episode/ with the SDK's EpisodeWriter (the format the
// reader expects), small enough to mutate quickly:
//   make_episode_seeds <dir>   ->  <dir>/minimal.hdf5 (one demo, actions + state),
//                                   <dir>/full.hdf5 (images, tactile, robot_q, two demos),
//                                   <dir>/gzip.hdf5 (chunked + deflate)
#include <cstdio>
#include <string>

#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace {

template <class T>
vtla::Array<T> ramp(std::vector<int64_t> shape, double scale) {
  vtla::Array<T> a;
  a.shape = std::move(shape);
  size_t n = 1;
  for (int64_t d : a.shape) n *= static_cast<size_t>(d);
  for (size_t i = 0; i < n; ++i) a.data.push_back(static_cast<T>(static_cast<double>(i % 97) * scale));
  return a;
}

vtla::Episode episode(int64_t T, bool rich) {
  vtla::Episode ep;
  ep.actions = ramp<float>({T, 10}, 0.01);
  ep.state = ramp<float>({T, 10}, 0.02);
  ep.attrs = {"pick up the can", "pick_place_gripper", "can", true, 30.0};
  if (rich) {
    ep.base_rgb = ramp<uint8_t>({T, 4, 4, 3}, 1.0);
    ep.wrist_rgb = ramp<uint8_t>({T, 4, 4, 3}, 2.0);
    ep.tactile["gripper"] = ramp<float>({T, 6, 3}, 0.1);
    ep.robot_q = ramp<float>({T, 8}, 0.03);
  }
  return ep;
}

void write(const std::string& path, std::initializer_list<vtla::Episode> demos, int gzip) {
  vtla::EpisodeWriter w(path, {"fuzz seed", gzip});
  for (const vtla::Episode& ep : demos) w.append(ep);
  w.finish();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_episode_seeds <dir>\n");
    return 2;
  }
  const std::string dir = argv[1];
  try {
    write(dir + "/minimal.hdf5", {episode(2, false)}, 0);
    write(dir + "/full.hdf5", {episode(2, true), episode(3, true)}, 0);
    write(dir + "/gzip.hdf5", {episode(2, true)}, 4);
  } catch (const vtla::Error& e) {
    std::fprintf(stderr, "make_episode_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
