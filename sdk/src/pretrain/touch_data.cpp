#include "pretrain/touch_data.hpp"

#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <cstring>

#include "vtla/core/error.hpp"
#include "vtla/objtac/sensors.hpp"

namespace vtla::pretrain {

namespace {

double total_fz(const float* forces, int64_t taxels) {
  double s = 0;
  for (int64_t i = 0; i < taxels; ++i) s += forces[i * 3 + 2];
  return s;
}

}  // namespace

ObjTacSplit split_by_object(const ObjTacDataset& data, double val_fraction, uint64_t seed) {
  const ObjTacSplit split = data.split(SplitBy::Object, val_fraction, 0.0, seed);
  if (split.val.empty() || split.train.empty())
    throw Error(data.root(), "its " + std::to_string(data.objects().size()) + " objects split with validation fraction " +
                                 std::to_string(val_fraction) + " leave no " + (split.val.empty() ? "held-out" : "training") +
                                 " object (set train.validation.fraction)");
  return split;
}

TouchSet load_touch_set(const ObjTacDataset& data, const std::vector<TrialRef>& trials, const TouchSetOptions& o,
                        const std::function<void(size_t, size_t)>& progress) {
  const int64_t S = o.tactile_size, V = o.video_size;
  std::vector<uint8_t> tactile, video;
  TouchSet set;
  auto add_tactile = [&](const tactile::Image& img) {
    if (img.width != S || img.height != S || img.channels != 3)
      throw Error("load_touch_set", "tactile image is " + std::to_string(img.width) + "x" + std::to_string(img.height) + "x" +
                                        std::to_string(img.channels) + ", expected " + std::to_string(S) + "x" + std::to_string(S) + "x3");
    tactile.insert(tactile.end(), img.data.begin(), img.data.end());
  };
  for (size_t t = 0; t < trials.size(); ++t) {
    const TrialRef& ref = trials[t];
    const std::string& sensor = data.trial_sensor(ref);
    if (V > 0) {
      for (const ObjTacSample& s : data.samples(ref)) {
        const int64_t n = s.forces.dim(0);
        if (total_fz(s.forces.data.data(), n) <= o.contact_n) continue;
        add_tactile(objtac_tactile_image(s, static_cast<int>(S)));
        const int h = static_cast<int>(s.image.dim(0)), w = static_cast<int>(s.image.dim(1));
        cv::Mat frame(h, w, CV_8UC3, const_cast<uint8_t*>(s.image.data.data())), small;
        cv::resize(frame, small, cv::Size(static_cast<int>(V), static_cast<int>(V)), 0, 0,
                   V < w ? cv::INTER_AREA : cv::INTER_LINEAR);
        video.insert(video.end(), small.data, small.data + V * V * 3);
        set.object.push_back(static_cast<int64_t>(ref.object));
        set.sensor.push_back(sensor);
      }
    } else {
      const TactileStream stream = read_objtac_tactile(data.trial_dir(ref.object, ref.trial));
      const int64_t n = stream.forces.dim(1);
      for (int64_t i = 0; i < stream.forces.dim(0); i += std::max<int64_t>(o.stride, 1)) {
        if (total_fz(stream.forces.row(i), n) <= o.contact_n) continue;
        add_tactile(objtac_tactile_image(sensor, stream.forces.row(i), n, static_cast<int>(S)));
        set.object.push_back(static_cast<int64_t>(ref.object));
        set.sensor.push_back(sensor);
      }
    }
    if (progress) progress(t + 1, trials.size());
  }
  const int64_t N = set.size();
  if (N == 0) throw Error(data.root(), "has no frames in contact in the chosen trials (total normal force > " +
                                           std::to_string(o.contact_n) + " N)");
  set.tactile = torch::from_blob(tactile.data(), {N, S, S, 3}, torch::kByte).clone();
  if (V > 0) set.video = torch::from_blob(video.data(), {N, V, V, 3}, torch::kByte).clone();
  return set;
}

}  // namespace vtla::pretrain
