#include "pretrain/touch_data.hpp"

#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <cstring>

#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"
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

TouchSet load_demo_touch_set(const std::vector<std::string>& files, const TouchSetOptions& o) {
  const int64_t S = o.tactile_size;
  std::vector<uint8_t> tactile;
  TouchSet set;
  for (const std::string& file : files) {
    const EpisodeReader reader(file);
    int64_t groups = 0, before = set.size();
    for (const std::string& demo : reader.demos()) {
      const Episode ep = reader.read(demo, false);
      for (const auto& [group, forces] : ep.tactile) {
        ++groups;
        const int64_t T = forces.dim(0), n = forces.dim(1);
        const ObjTacSensorLayout* match = nullptr;
        for (const ObjTacSensor& s : objtac_sensors())
          if (objtac_sensor_layout(s.name).layout.total_taxels() == n) match = &objtac_sensor_layout(s.name);
        if (!match) {
          std::string known;
          for (const ObjTacSensor& s : objtac_sensors())
            known += (known.empty() ? "" : ", ") + s.name + " " + std::to_string(objtac_sensor_layout(s.name).layout.total_taxels());
          throw Error(file + ": /data/" + demo + "/obs/tactile/" + group,
                      "has " + std::to_string(n) + " taxels, the layout of no ObjTac sensor has as many (" + known + ")");
        }
        const tactile::PadGeometry& touched = match->layout.pads[static_cast<size_t>(match->pad)];
        for (int64_t t = 0; t < T; t += std::max<int64_t>(o.stride, 1)) {
          int64_t first = 0;  // the pad's first taxel in the group's row
          for (const tactile::PadGeometry& pad : match->layout.pads) {
            const float* p = forces.row(t) + 3 * first;
            first += pad.taxels();
            if (pad.rows != touched.rows || pad.cols != touched.cols) continue;
            if (total_fz(p, pad.taxels()) <= o.contact_n) continue;
            tactile::Image img;
            try {
              img = objtac_tactile_image(match->sensor.name, p, pad.taxels(), static_cast<int>(S));
            } catch (const Error& e) {
              throw e.with_context(file + ": /data/" + demo + "/obs/tactile/" + group + " step " + std::to_string(t));
            }
            tactile.insert(tactile.end(), img.data.begin(), img.data.end());
            set.object.push_back(-1);
            set.sensor.push_back(match->sensor.name);
          }
        }
      }
    }
    if (groups == 0) throw Error(file, "has no tactile observations (/data/<demo>/obs/tactile/<group>)");
    if (set.size() == before)
      throw Error(file, "has no tactile frames in contact (total normal force of a pad > " + std::to_string(o.contact_n) + " N)");
  }
  set.tactile = torch::from_blob(tactile.data(), {set.size(), S, S, 3}, torch::kByte).clone();
  return set;
}

void append_touch_set(TouchSet& set, const TouchSet& more) {
  if (set.video.defined() || more.video.defined()) throw Error("append_touch_set", "frames with video cannot be appended");
  set.tactile = torch::cat({set.tactile, more.tactile});
  set.object.insert(set.object.end(), more.object.begin(), more.object.end());
  set.sensor.insert(set.sensor.end(), more.sensor.begin(), more.sensor.end());
}

}  // namespace vtla::pretrain
