// SIGKILL during the single-file writers: the training log (metrics.csv through MetricsLog, its
// loss-curve PNG), a rollout's metrics.csv and summary.md (eval::write_text_atomic, as `vtla
// rollout` writes them), tactile PNGs (tactile::write_png) and, in simulator builds, the episode
// trajectory plot the media recorder writes. Each target is read back with the SDK's reader
// (MetricsLog, a CSV parse, OpenCV's PNG decoder) and compared with every version it may hold.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "fault_test_util.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/tactile/tactile.hpp"
#include "vtla/train/metrics_log.hpp"
#if VTLA_FAULTS_MEDIA
#include "vtla/tasks/media.hpp"
#endif

namespace vtla::test {
namespace {

namespace fs = std::filesystem;

// Versions a campaign can reach: version 0, three measured writes, the kills, repairs, the final write.
int64_t max_version() { return 2 * kills_per_writer() + 8; }

// Which of `expected` equals `bytes`: its version; an Error (corrupted) when none does.
int64_t match(const std::string& what, const std::string& bytes, const std::vector<std::string>& expected) {
  for (size_t v = 0; v < expected.size(); ++v)
    if (expected[v] == bytes) return static_cast<int64_t>(v);
  throw std::runtime_error(what + ": " + std::to_string(bytes.size()) + " bytes that are no version's content");
}

// The training log: row i of a long run.
train::MetricsRow training_row(int64_t i) {
  train::MetricsRow r;
  r.step = i + 1, r.epoch = i / 100, r.loss = 2.0 / (1.0 + 0.01 * static_cast<double>(i));
  r.val_loss = i % 50 == 0 ? 0.9 * r.loss : -1;
  r.lr = 1e-4 * (1 + i % 7), r.grad_norm = 0.5 + 0.001 * static_cast<double>(i), r.samples_per_s = 100 + i % 13;
  r.data_wait_fraction = 0.01 * (i % 5), r.eval_success_rate = i % 100 == 0 ? 0.25 : -1;
  return r;
}

constexpr int64_t kBaseRows = 1500;  // version v of the log has kBaseRows + v rows (~110 KB)

// A metrics.csv with `rows` rows in the trainer's format, written directly (not through the writer).
void write_source_log(const std::string& path, int64_t rows) {
  std::ofstream o(path);
  o.precision(9);
  o << "step,epoch,loss,val_loss,lr,grad_norm,samples_per_s,data_wait_fraction,eval_success_rate\n";
  for (int64_t i = 0; i < rows; ++i) {
    const train::MetricsRow r = training_row(i);
    o << r.step << ',' << r.epoch << ',' << r.loss << ',';
    if (r.val_loss >= 0) o << r.val_loss;
    o << ',' << r.lr << ',' << r.grad_norm << ',' << r.samples_per_s << ',' << r.data_wait_fraction << ',';
    if (r.eval_success_rate >= 0) o << r.eval_success_rate;
    o << '\n';
  }
}

bool same_row(const train::MetricsRow& a, const train::MetricsRow& b) {
  return a.step == b.step && a.epoch == b.epoch && a.loss == b.loss && a.val_loss == b.val_loss && a.lr == b.lr &&
         a.grad_norm == b.grad_norm && a.samples_per_s == b.samples_per_s && a.data_wait_fraction == b.data_wait_fraction &&
         a.eval_success_rate == b.eval_success_rate;
}

TEST_F(FaultDir, TrainingMetricsCsvAppend) {
  // The trainer's pattern: a MetricsLog read from the file, one row appended, the file rewritten.
  const std::string source = (dir_ / "source.csv").string();
  write_source_log(source, kBaseRows + max_version() + 1);
  const std::vector<train::MetricsRow> all = train::MetricsLog(source, 1 << 30).rows();
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  const std::string target = (run / "metrics.csv").string();
  fs::copy_file(source, target);
  std::unique_ptr<train::MetricsLog> log;
  WriterUnderTest w;
  w.name = "training metrics.csv (MetricsLog::append)";
  w.target = target;
  w.prepare = [&](int64_t v) { log = std::make_unique<train::MetricsLog>(target, kBaseRows + v - 1); };
  w.write = [&](int64_t v) { log->append(all.at(static_cast<size_t>(kBaseRows + v - 1))); };
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> text = read_whole(target);
    if (!text) return std::nullopt;
    // Whole lines only: the header, then one 9-field row per line (MetricsLog itself skips odd lines).
    std::istringstream in(*text);
    std::string line;
    std::getline(in, line);
    if (line != "step,epoch,loss,val_loss,lr,grad_norm,samples_per_s,data_wait_fraction,eval_success_rate")
      throw std::runtime_error("metrics.csv header '" + line + "'");
    for (int n = 2; std::getline(in, line); ++n)
      if (std::count(line.begin(), line.end(), ',') != 8) throw std::runtime_error("metrics.csv line " + std::to_string(n) + " is torn");
    if (text->empty() || text->back() != '\n') throw std::runtime_error("metrics.csv does not end with a whole line");
    const std::vector<train::MetricsRow> rows = train::MetricsLog(target, 1 << 30).rows();
    for (size_t i = 0; i < rows.size(); ++i)
      if (!same_row(rows[i], all.at(i))) throw std::runtime_error("metrics.csv row " + std::to_string(i) + " differs");
    return static_cast<int64_t>(rows.size()) - kBaseRows;
  };
  expect_atomic(w, 101);
}

TEST_F(FaultDir, LossCurvePng) {
  const std::string source = (dir_ / "source.csv").string();
  write_source_log(source, kBaseRows + max_version() + 1);
  const std::string target = (dir_ / "loss.png").string();
  // The expected bytes of every version (the encoder is deterministic), from the same plot call.
  std::vector<std::string> expected;
  for (int64_t v = 0; v <= max_version(); ++v) {
    const std::string p = (dir_ / "expected.png").string();
    train::MetricsLog(source, kBaseRows + v).plot(p);
    expected.push_back(*read_whole(p));
  }
  fs::remove(dir_ / "expected.png");
  std::unique_ptr<train::MetricsLog> log;
  WriterUnderTest w;
  w.name = "loss curve PNG (MetricsLog::plot)";
  w.target = target;
  w.prepare = [&](int64_t v) { log = std::make_unique<train::MetricsLog>(source, kBaseRows + v); };
  w.write = [&](int64_t) { log->plot(target); };
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> bytes = read_whole(target);
    if (!bytes) return std::nullopt;
    const cv::Mat img = cv::imdecode(std::vector<uchar>(bytes->begin(), bytes->end()), cv::IMREAD_COLOR);
    if (img.empty() || img.cols != 720 || img.rows != 360) throw std::runtime_error("loss.png does not decode as a 720x360 image");
    return match("loss.png", *bytes, expected);
  };
  expect_atomic(w, 102);
}

// A rollout's per-episode rows: version v has 300 + v episodes.
std::vector<eval::EpisodeMetrics> rollout_rows(int64_t v) {
  std::vector<eval::EpisodeMetrics> rows;
  const char* objects[] = {"can", "gum_tin", "metal_cup", "sponge"};
  for (int64_t i = 0; i < 300 + v; ++i) {
    eval::EpisodeMetrics m;
    m.episode = static_cast<int>(i), m.object = objects[i % 4], m.success = (i * 7 + v) % 3 != 0;
    m.completion_steps = static_cast<int>(40 + (i * 13) % 200), m.eef_smoothness = 0.1 + 0.001 * static_cast<double>(i);
    m.gripper_smoothness = 0.002, m.max_gripper_width = 0.08, m.failure = m.success ? "" : "timeout";
    m.retries = static_cast<int>(i % 2), m.max_gripper_closure = 0.01 * static_cast<double>(i % 5);
    rows.push_back(m);
  }
  return rows;
}

TEST_F(FaultDir, RolloutMetricsCsv) {
  const std::string target = (dir_ / "metrics.csv").string();
  std::vector<std::string> expected;
  for (int64_t v = 0; v <= max_version(); ++v) expected.push_back(eval::metrics_csv(rollout_rows(v)));
  std::string text;
  WriterUnderTest w;
  w.name = "rollout metrics.csv (write_text_atomic)";
  w.target = target;
  w.prepare = [&](int64_t v) { text = expected.at(static_cast<size_t>(v)); };
  w.write = [&](int64_t) { eval::write_text_atomic(target, text); };
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> got = read_whole(target);
    if (!got) return std::nullopt;
    std::istringstream in(*got);
    std::string line;
    std::getline(in, line);
    if (line.rfind("episode,object,success,", 0) != 0) throw std::runtime_error("metrics.csv header '" + line + "'");
    int64_t rows = 0;
    for (; std::getline(in, line); ++rows)
      if (std::count(line.begin(), line.end(), ',') != 9) throw std::runtime_error("metrics.csv row " + std::to_string(rows) + " is torn");
    const int64_t v = match("metrics.csv", *got, expected);
    if (rows != 300 + v) throw std::runtime_error("metrics.csv has " + std::to_string(rows) + " rows");
    return v;
  };
  expect_atomic(w, 103);
}

TEST_F(FaultDir, RolloutSummaryMarkdown) {
  const std::string target = (dir_ / "summary.md").string();
  std::vector<std::string> expected;
  for (int64_t v = 0; v <= max_version(); ++v)
    expected.push_back(eval::summary_markdown(rollout_rows(v), "version " + std::to_string(v)));
  std::string text;
  WriterUnderTest w;
  w.name = "rollout summary.md (write_text_atomic)";
  w.target = target;
  w.prepare = [&](int64_t v) { text = expected.at(static_cast<size_t>(v)); };
  w.write = [&](int64_t) { eval::write_text_atomic(target, text); };
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> got = read_whole(target);
    if (!got) return std::nullopt;
    if (got->find("| **all** |") == std::string::npos) throw std::runtime_error("summary.md has no 'all' row");
    return match("summary.md", *got, expected);
  };
  expect_atomic(w, 104);
}

// A 256x256 RGB picture that differs in every pixel from version to version: pixel i is
// i * 7 + (i >> 9) * 3 + v * 13 (mod 256), so pixel 0 names v (mod 256; 197 = 13^-1 mod 256).
tactile::Image picture(int64_t v) {
  tactile::Image im(256, 256, 3);
  for (size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<uint8_t>(i * 7 + (i >> 9) * 3 + static_cast<size_t>(v) * 13);
  return im;
}

TEST_F(FaultDir, TactilePng) {
  const std::string target = (dir_ / "tactile.png").string();
  tactile::Image image;
  WriterUnderTest w;
  w.name = "tactile PNG (tactile::write_png)";
  w.target = target;
  w.prepare = [&](int64_t v) { image = picture(v); };
  w.write = [&](int64_t) { tactile::write_png(target, image); };
  w.observe = [&]() -> std::optional<int64_t> {
    if (!fs::exists(target)) return std::nullopt;
    cv::Mat bgr = cv::imread(target, cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.cols != 256 || bgr.rows != 256) throw std::runtime_error("tactile.png does not decode as 256x256");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const std::vector<uint8_t> px(rgb.data, rgb.data + rgb.total() * 3);
    for (int64_t v = (px[0] * 197) % 256; v <= max_version(); v += 256)
      if (picture(v).data == px) return v;
    throw std::runtime_error("tactile.png holds no version's pixels");
  };
  expect_atomic(w, 105);
}

#if VTLA_FAULTS_MEDIA
// The episode media recorder's trajectory plot: trajectory_plot, encode_png, write_text_atomic,
// the calls EpisodeMedia::finish makes for MediaOptions::plot.
tasks::TrajectorySeries series(int64_t v) {
  tasks::TrajectorySeries s;
  for (int t = 0; t < 120; ++t) {
    const double x = 0.01 * t;
    s.tcp.push_back({0.4 + 0.1 * std::sin(x + 0.1 * static_cast<double>(v)), 0.1 * std::cos(x), 0.2 + 0.001 * t});
    s.gripper_action.push_back(t < 60 ? 0.08 : 0.0);
    s.gripper_width.push_back(t < 60 ? 0.08 : 0.03 + 0.0001 * static_cast<double>(v));
  }
  return s;
}

TEST_F(FaultDir, EpisodeTrajectoryPlotPng) {
  const std::string target = (dir_ / "plot.png").string();
  std::vector<std::string> expected;
  for (int64_t v = 0; v <= max_version(); ++v)
    expected.push_back(tasks::encode_png(tasks::trajectory_plot(series(v), "episode " + std::to_string(v)), target));
  std::string png;
  WriterUnderTest w;
  w.name = "episode trajectory plot PNG (media recorder)";
  w.target = target;
  w.prepare = [&](int64_t v) { png = expected.at(static_cast<size_t>(v)); };
  w.write = [&](int64_t) { eval::write_text_atomic(target, png); };
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> bytes = read_whole(target);
    if (!bytes) return std::nullopt;
    const cv::Mat img = cv::imdecode(std::vector<uchar>(bytes->begin(), bytes->end()), cv::IMREAD_COLOR);
    if (img.empty() || img.cols != 900 || img.rows != 640) throw std::runtime_error("plot.png does not decode as 900x640");
    return match("plot.png", *bytes, expected);
  };
  expect_atomic(w, 106);
}
#endif

}  // namespace
}  // namespace vtla::test
