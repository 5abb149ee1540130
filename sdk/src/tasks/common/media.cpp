// Episode videos, trajectory plots and tactile strips (vtla/tasks/media.hpp), drawn with OpenCV.
#include "vtla/tasks/media.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "data/atomic_file.hpp"
#include "vtla/core/error.hpp"

namespace vtla::tasks {

namespace {

namespace fs = std::filesystem;

cv::Mat as_mat(const tactile::Image& im) {
  return cv::Mat(im.height, im.width, im.channels == 1 ? CV_8UC1 : CV_8UC3, const_cast<uint8_t*>(im.data.data())).clone();
}

tactile::Image as_image(const cv::Mat& m) {
  tactile::Image im(m.cols, m.rows, m.channels());
  cv::Mat dst(m.rows, m.cols, m.type(), im.data.data());
  m.copyTo(dst);
  return im;
}

// Plot colours (RGB; the canvas is RGB and only turned into BGR for encoding).
const cv::Scalar kRed(214, 39, 40), kGreen(44, 160, 44), kBlue(31, 119, 180), kBlack(20, 20, 20), kGrey(150, 150, 150),
    kGrid(225, 225, 225), kWhite(255, 255, 255);

std::string number(double v) {
  char b[32];
  const double a = std::fabs(v);
  std::snprintf(b, sizeof b, a >= 100 ? "%.0f" : a >= 1 ? "%.2f" : "%.3f", v);
  return b;
}

void text(cv::Mat& m, const std::string& s, cv::Point at, double scale = 0.45, const cv::Scalar& c = kBlack, int thick = 1) {
  cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, thick, cv::LINE_AA);
}

struct Line {
  std::vector<double> y;
  cv::Scalar colour;
  std::string label;
  bool dashed = false;
};

// One panel: axes box, y ticks (5), x ticks (steps), lines, legend in the upper right.
void panel(cv::Mat& m, cv::Rect box, const std::vector<Line>& lines, const std::string& ylabel, bool xlabel) {
  double lo = 1e300, hi = -1e300;
  size_t n = 0;
  for (const auto& l : lines) {
    n = std::max(n, l.y.size());
    for (double v : l.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (lo > hi) lo = 0, hi = 1;
  const double pad = std::max((hi - lo) * 0.08, 1e-3);
  lo -= pad, hi += pad;
  const double steps = std::max<double>(static_cast<double>(n) - 1, 1);
  auto px = [&](double i) { return box.x + static_cast<int>(std::lround(i / steps * box.width)); };
  auto py = [&](double v) { return box.y + box.height - static_cast<int>(std::lround((v - lo) / (hi - lo) * box.height)); };
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4.0;
    const int y = py(v);
    cv::line(m, {box.x, y}, {box.x + box.width, y}, kGrid, 1);
    text(m, number(v), {box.x - 58, y + 4}, 0.4);
  }
  const int xt = static_cast<int>(steps) >= 5 ? 5 : static_cast<int>(steps);
  for (int k = 0; k <= xt; ++k) {
    const double i = steps * k / xt;
    const int x = px(i);
    cv::line(m, {x, box.y + box.height}, {x, box.y + box.height + 5}, kBlack, 1);
    text(m, std::to_string(static_cast<long>(std::lround(i))), {x - 10, box.y + box.height + 20}, 0.4);
  }
  cv::rectangle(m, box, kBlack, 1);
  for (const auto& l : lines) {
    for (size_t i = 1; i < l.y.size(); ++i) {
      if (!std::isfinite(l.y[i - 1]) || !std::isfinite(l.y[i])) continue;
      if (l.dashed && (i / 4) % 2) continue;
      cv::line(m, {px(static_cast<double>(i - 1)), py(l.y[i - 1])}, {px(static_cast<double>(i)), py(l.y[i])}, l.colour, 2,
               cv::LINE_AA);
    }
  }
  // y label, written vertically: rotate a rendered strip.
  cv::Mat lab(22, box.height, CV_8UC3, kWhite);
  text(lab, ylabel, {std::max(0, box.height / 2 - static_cast<int>(ylabel.size()) * 4), 16}, 0.45);
  cv::Mat rot;
  cv::rotate(lab, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  rot.copyTo(m(cv::Rect(box.x - 84, box.y, rot.cols, rot.rows)));
  if (xlabel) text(m, "control step (30 Hz)", {box.x + box.width / 2 - 70, box.y + box.height + 40}, 0.45);
  int ly = box.y + 18;
  const int lx = box.x + box.width - 160;
  cv::rectangle(m, cv::Rect(lx - 6, box.y + 4, 162, 18 * static_cast<int>(lines.size()) + 6), kWhite, cv::FILLED);
  cv::rectangle(m, cv::Rect(lx - 6, box.y + 4, 162, 18 * static_cast<int>(lines.size()) + 6), kGrey, 1);
  for (const auto& l : lines) {
    cv::line(m, {lx, ly - 4}, {lx + 24, ly - 4}, l.colour, 2, cv::LINE_AA);
    text(m, l.label, {lx + 30, ly}, 0.42);
    ly += 18;
  }
}

class EpisodeMedia : public EpisodeRecorder {
 public:
  EpisodeMedia(const TaskConfig& task, MediaOptions o) : task_(task), o_(std::move(o)) {
    if (!o_.video.empty() || !o_.tactile_strip.empty()) {
      layout_ = tactile::TactileLayout::load(task.layout);
      // Pictures for people: each frame normalised to its own range (NormMode::PerFrame), so a
      // few newtons of grip show against the sensor's much larger fixed range; no contact stays dark.
      image_ = tactile::default_options(layout_);
      image_.mode = tactile::NormMode::PerFrame;
    }
    if (o_.strip_frames < 1) throw Error("tactile strip", "strip_frames must be at least 1");
  }

  void step(TaskEnv& env, const Eigen::VectorXd& a) override {
    const Eigen::Vector3d p = env.tcp_pose().translation();
    series_.tcp.push_back({p.x(), p.y(), p.z()});
    series_.gripper_action.push_back(a.size() > 9 ? a.tail(a.size() - 9).mean() : 0.0);
    series_.gripper_width.push_back(env.gripper_width());
    series_.hand = a.size() > 10;
    if (o_.video.empty() && o_.tactile_strip.empty()) return;
    const TaskObservation obs = env.observe();
    if (!o_.tactile_strip.empty()) forces_.push_back(obs.tactile);
    if (o_.video.empty()) return;
    if (obs.base_rgb.empty())
      throw Error(o_.video, "a rollout video needs camera images: the environment was built without rendering");
    const tactile::Image tac = tactile_rgb(obs.tactile, std::max(24, obs.height * scale(obs) / 3));
    const tactile::Image frame = video_frame(obs, tac, scale(obs), o_.title + "  step " + std::to_string(env.steps()));
    if (!writer_) open_video(frame.width, frame.height);
    cv::Mat rgb = as_mat(frame), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    writer_->write(bgr);
    ++frames_;
  }

  void finish(TaskEnv& env, const eval::EpisodeMetrics& m) override {
    for (const std::string* f : {&o_.plot, &o_.tactile_strip})
      if (!f->empty() && !fs::path(*f).parent_path().empty()) fs::create_directories(fs::path(*f).parent_path());
    const std::string outcome = m.success ? "success at step " + std::to_string(m.completion_steps)
                                          : "failure (" + m.failure + ")";
    if (!o_.plot.empty()) {
      const std::string png = encode_png(trajectory_plot(series_, o_.title + ": " + outcome), o_.plot);
      eval::write_text_atomic(o_.plot, png);
    }
    if (!o_.tactile_strip.empty()) write_strip();
    if (writer_) {
      writer_->release();
      writer_.reset();
      std::error_code ec;
      if (frames_ == 0 || fs::file_size(video_file_->temp_path(), ec) == 0 || ec)
        throw Error(o_.video, "OpenCV wrote an empty video");
      video_file_->commit();
      video_file_.reset();
    } else if (!o_.video.empty()) {
      throw Error(o_.video, "the episode ended before its first step: no video frames (" + env.task().name + ")");
    }
  }

 private:
  int scale(const TaskObservation& obs) const { return std::max(1, (o_.video_height + obs.height - 1) / std::max(1, obs.height)); }

  tactile::Image tactile_rgb(const tactile::TactileFrame& f, int size) const {
    tactile::ImageOptions io = image_;
    io.size = size;
    return tactile::visualise(tactile::tactile_image(layout_, f, io), tactile::View::Colormap);
  }

  void open_video(int w, int h) {
    const fs::path dir = fs::path(o_.video).parent_path();
    if (!dir.empty()) fs::create_directories(dir);
    video_file_ = std::make_unique<data::AtomicFile>(o_.video, ".mp4");  // OpenCV picks the container by extension
    writer_ = std::make_unique<cv::VideoWriter>(video_file_->temp_path(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                                task_.control_hz, cv::Size(w, h), true);
    if (!writer_->isOpened()) throw Error(o_.video, "OpenCV VideoWriter cannot open an mp4v stream (is FFmpeg support built in?)");
  }

  void write_strip() {
    const int k = std::min<int>(o_.strip_frames, std::max<int>(1, static_cast<int>(forces_.size())));
    const int size = 96, label = 18;
    cv::Mat strip(size + label, k * (size + 4) - 4, CV_8UC3, kWhite);
    for (int j = 0; j < k && !forces_.empty(); ++j) {
      const size_t t = k == 1 ? forces_.size() - 1 : static_cast<size_t>(std::lround(j * (forces_.size() - 1.0) / (k - 1)));
      const cv::Mat im = as_mat(tactile_rgb(forces_[t], size));
      im.copyTo(strip(cv::Rect(j * (size + 4), label, size, size)));
      text(strip, "t=" + std::to_string(t + 1), {j * (size + 4) + 2, 13}, 0.4);
    }
    eval::write_text_atomic(o_.tactile_strip, encode_png(as_image(strip), o_.tactile_strip));
  }

  TaskConfig task_;
  MediaOptions o_;
  tactile::TactileLayout layout_;
  tactile::ImageOptions image_;
  TrajectorySeries series_;
  std::vector<tactile::TactileFrame> forces_;
  std::unique_ptr<data::AtomicFile> video_file_;
  std::unique_ptr<cv::VideoWriter> writer_;
  int frames_ = 0;
};

}  // namespace

tactile::Image trajectory_plot(const TrajectorySeries& s, const std::string& title, int width, int height) {
  if (width < 300 || height < 240) throw Error("trajectory plot", "size " + std::to_string(width) + "x" + std::to_string(height) + " too small");
  cv::Mat m(height, width, CV_8UC3, kWhite);
  text(m, title, {20, 24}, 0.55, kBlack, 1);
  const int left = 100, right = 20, top = 44, gap = 56, bottom = 52;
  const int ph = (height - top - gap - bottom) / 2;
  std::vector<double> x, y, z;
  for (const auto& p : s.tcp) x.push_back(p[0]), y.push_back(p[1]), z.push_back(p[2]);
  panel(m, {left, top, width - left - right, ph}, {{x, kRed, "X"}, {y, kGreen, "Y"}, {z, kBlue, "Z"}}, "TCP position [m]", false);
  std::vector<Line> grip{{s.gripper_action, kBlack, s.hand ? "hand joints (mean)" : "gripper action"}};
  if (!s.hand) grip.push_back({s.gripper_width, kGrey, "measured width", true});
  panel(m, {left, top + ph + gap, width - left - right, ph}, grip, s.hand ? "hand action [rad]" : "gripper [m]", true);
  return as_image(m);
}

tactile::Image video_frame(const TaskObservation& obs, const tactile::Image& tactile_rgb, int scale, const std::string& caption) {
  if (obs.base_rgb.empty() || obs.wrist_rgb.empty()) throw Error("video frame", "the observation has no camera images");
  if (scale < 1) throw Error("video frame", "scale must be at least 1");
  const int w = obs.width * scale, h = obs.height * scale, bar = 22;
  cv::Mat frame(h + bar, 2 * w, CV_8UC3, cv::Scalar(30, 30, 30));
  auto place = [&](const std::vector<uint8_t>& rgb, int x0) {
    const cv::Mat src(obs.height, obs.width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
    cv::Mat big;
    cv::resize(src, big, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
    big.copyTo(frame(cv::Rect(x0, bar, w, h)));
  };
  place(obs.base_rgb, 0);
  place(obs.wrist_rgb, w);
  text(frame, caption, {6, 16}, 0.45, kWhite);
  text(frame, "base", {6, bar + 16}, 0.45, kWhite);
  text(frame, "wrist", {w + 6, bar + 16}, 0.45, kWhite);
  if (tactile_rgb.width > 0) {
    const cv::Mat tac = as_mat(tactile_rgb);
    const int tw = std::min(tac.cols, w - 8), th = std::min(tac.rows, h - 8);
    const cv::Rect at(2 * w - tw - 4, bar + h - th - 4, tw, th);
    cv::rectangle(frame, cv::Rect(at.x - 2, at.y - 2, tw + 4, th + 4), kWhite, cv::FILLED);
    tac(cv::Rect(0, 0, tw, th)).copyTo(frame(at));
  }
  // mp4v wants even sizes.
  const int ew = frame.cols & ~1, eh = frame.rows & ~1;
  return as_image(frame(cv::Rect(0, 0, ew, eh)).clone());
}

std::string encode_png(const tactile::Image& rgb, const std::string& what) {
  cv::Mat m = as_mat(rgb), bgr;
  if (rgb.channels == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else bgr = m;
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", bgr, buf)) throw Error(what, "OpenCV could not encode the PNG");
  return std::string(buf.begin(), buf.end());
}

std::unique_ptr<EpisodeRecorder> make_episode_media(const TaskConfig& task, MediaOptions options) {
  return std::make_unique<EpisodeMedia>(task, std::move(options));
}

}  // namespace vtla::tasks
