// ObjTac trial files: tactile.safetensors, video.mp4 (OpenCV, mp4v), video_timestamps.safetensors and,
// when the trial names its sensor, sensor.yaml.
#include <cmath>
#include <cstring>
#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "data/atomic_dir.hpp"
#include "objtac/sensor_record.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {

namespace fs = std::filesystem;

namespace {

void check_timestamps(const std::vector<double>& ts, const std::string& where) {
  for (size_t i = 0; i < ts.size(); ++i) {
    if (!std::isfinite(ts[i])) throw Error(where, "timestamp " + std::to_string(i) + " is not finite");
    if (i > 0 && !(ts[i] > ts[i - 1]))
      throw Error(where, "timestamps must be strictly increasing (index " + std::to_string(i) + ")");
  }
}

void check_trial(const ObjTacTrial& t, const std::string& where) {
  validate_array(t.tactile.forces, where + ": tactile forces", 3);
  if (t.tactile.forces.shape[0] != static_cast<int64_t>(t.tactile.timestamps.size()) || t.tactile.forces.shape[2] != 3)
    throw Error(where, "tactile forces must be [N, n_taxels, 3] with N = " + std::to_string(t.tactile.timestamps.size()) +
                           " timestamps, got " + shape_string(t.tactile.forces.shape));
  for (float f : t.tactile.forces.data)
    if (!std::isfinite(f)) throw Error(where, "tactile forces contain NaN or Inf");
  check_timestamps(t.tactile.timestamps, where + ": tactile");
  validate_array(t.video, where + ": video", 4);
  if (t.video.shape[0] != static_cast<int64_t>(t.video_timestamps.size()) || t.video.shape[3] != 3)
    throw Error(where, "video must be [M, H, W, 3] with M = " + std::to_string(t.video_timestamps.size()) +
                           " timestamps, got " + shape_string(t.video.shape));
  if (t.video.shape[0] < 1 || t.video.shape[1] < 2 || t.video.shape[2] < 2)
    throw Error(where, "video needs at least one frame of 2x2 pixels, got " + shape_string(t.video.shape));
  check_timestamps(t.video_timestamps, where + ": video");
  if (!(t.video_fps > 0.0)) throw Error(where, "video_fps must be > 0");
}

void write_timestamps(const std::string& path, const std::vector<double>& ts) {
  write_safetensors(path, {{"timestamps", StDtype::F64, {static_cast<int64_t>(ts.size())}, ts.data(), ts.size() * sizeof(double)}},
                    {{"format", "vtla-objtac"}, {"version", "1"}});
}

std::vector<double> read_f64_vector(const SafetensorsFile& f, const std::string& name) {
  const SafetensorsEntry& e = f.at(name);
  if (e.dtype != StDtype::F64 || e.shape.size() != 1)
    throw Error(f.path(), name + ": expected F64 [N], got " + dtype_name(e.dtype) + " " + shape_string(e.shape));
  std::vector<double> out(static_cast<size_t>(e.shape[0]));
  if (!out.empty()) std::memcpy(out.data(), e.data, e.nbytes());
  check_timestamps(out, f.path() + ": " + name);
  return out;
}

}  // namespace

std::string write_objtac_object(const std::string& root, const ObjectMeta& meta) {
  const fs::path dir = fs::path(root) / objtac_slug(meta.name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string(), "cannot create folder: " + ec.message());
  write_object_meta((dir / "meta.yaml").string(), meta);
  return dir.string();
}

void write_objtac_trial(const std::string& object_dir, int64_t k, const ObjTacTrial& trial) {
  if (k < 0) throw Error(object_dir, "trial index must be >= 0");
  const fs::path dir = fs::path(object_dir) / ("trial_" + std::to_string(k));
  check_trial(trial, dir.string());
  if (!trial.sensor.empty()) objtac::check_trial_sensor(trial.sensor, trial.tactile.forces.shape[1], dir.string());
  std::error_code ec;
  fs::create_directories(object_dir, ec);
  if (ec) throw Error(object_dir, "cannot create folder: " + ec.message());
  // The three files are written into a temp folder beside the trial, which then replaces it in one
  // step (data/atomic_dir.hpp): a listing never shows a trial with a file missing or with files of
  // two versions.
  data::AtomicDir out(dir.string());
  const fs::path tmp = out.temp_path();

  const TactileStream& tac = trial.tactile;
  write_safetensors((tmp / "tactile.safetensors").string(),
                    {{"timestamps", StDtype::F64, {static_cast<int64_t>(tac.timestamps.size())}, tac.timestamps.data(),
                      tac.timestamps.size() * sizeof(double)},
                     {"forces", StDtype::F32, tac.forces.shape, tac.forces.data.data(), tac.forces.data.size() * sizeof(float)}},
                    {{"format", "vtla-objtac"}, {"version", "1"}, {"units", "N"}});
  write_timestamps((tmp / "video_timestamps.safetensors").string(), trial.video_timestamps);
  if (!trial.sensor.empty()) objtac::write_sensor_record(tmp.string(), trial.sensor);

  // OpenCV picks the container from the extension.
  const std::string video_path = (dir / "video.mp4").string();
  const std::string video_temp = (tmp / "video.mp4").string();
  const int H = static_cast<int>(trial.video.shape[1]);
  const int W = static_cast<int>(trial.video.shape[2]);
  {
    cv::VideoWriter writer(video_temp, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), trial.video_fps, cv::Size(W, H), true);
    if (!writer.isOpened()) throw Error(video_path, "OpenCV VideoWriter cannot open an mp4v stream (is FFmpeg support built in?)");
    cv::Mat bgr;
    for (int64_t i = 0; i < trial.video.shape[0]; ++i) {
      const cv::Mat rgb(H, W, CV_8UC3, const_cast<uint8_t*>(trial.video.row(i)));
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // OpenCV frames are BGR
      writer.write(bgr);
    }
    writer.release();
  }
  if (fs::file_size(video_temp, ec) == 0 || ec) throw Error(video_path, "OpenCV wrote an empty video");
  out.commit();
}

TactileStream read_objtac_tactile(const std::string& trial_dir) {
  const SafetensorsFile f = SafetensorsFile::open((fs::path(trial_dir) / "tactile.safetensors").string());
  TactileStream s;
  s.timestamps = read_f64_vector(f, "timestamps");
  const SafetensorsEntry& e = f.at("forces");
  if (e.dtype != StDtype::F32 || e.shape.size() != 3 || e.shape[2] != 3 || e.shape[0] != static_cast<int64_t>(s.timestamps.size()))
    throw Error(f.path(), "forces: expected F32 [" + std::to_string(s.timestamps.size()) + ", n_taxels, 3], got " +
                              dtype_name(e.dtype) + " " + shape_string(e.shape));
  s.forces.shape = e.shape;
  s.forces.data.resize(static_cast<size_t>(e.numel()));
  if (e.nbytes() > 0) std::memcpy(s.forces.data.data(), e.data, e.nbytes());
  return s;
}

std::vector<double> read_objtac_video_timestamps(const std::string& trial_dir) {
  const SafetensorsFile f = SafetensorsFile::open((fs::path(trial_dir) / "video_timestamps.safetensors").string());
  return read_f64_vector(f, "timestamps");
}

ByteArray read_objtac_video(const std::string& trial_dir) {
  const std::string path = (fs::path(trial_dir) / "video.mp4").string();
  if (!fs::is_regular_file(path)) throw Error(path, "no such file");
  const std::vector<double> ts = read_objtac_video_timestamps(trial_dir);
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) throw Error(path, "OpenCV cannot open the video");
  ByteArray out;
  cv::Mat bgr, rgb;
  int64_t frames = 0;
  while (cap.read(bgr) && !bgr.empty()) {
    if (bgr.type() != CV_8UC3) throw Error(path, "decoded frame is not 8-bit 3-channel");
    if (frames == 0) out.shape = {0, bgr.rows, bgr.cols, 3};
    else if (bgr.rows != out.shape[1] || bgr.cols != out.shape[2]) throw Error(path, "frame size changes mid-stream");
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    out.data.insert(out.data.end(), rgb.data, rgb.data + rgb.total() * 3);
    ++frames;
  }
  if (frames != static_cast<int64_t>(ts.size()))
    throw Error(path, "decoded " + std::to_string(frames) + " frames, video_timestamps has " + std::to_string(ts.size()));
  out.shape[0] = frames;
  return out;
}

}  // namespace vtla
