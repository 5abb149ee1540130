// Offline validation: predicted vs demonstrated chunks on recorded frames (offline_eval.hpp).
#include "vtla/train/offline_eval.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/chunk_frames.hpp"
#include "vtla/data/episode_dataset.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/train_batch.hpp"

namespace vtla::train {

namespace {

constexpr double kStdEps = 1e-6;  // the policy's z-score: (x - mean) / (std + 1e-6)

struct Sums {
  std::string object;
  std::vector<std::string> demos;
  int64_t chunks = 0, steps = 0, first = 0, dims = 0;
  double se = 0, se_norm = 0, se_first = 0, pos = 0, grip = 0;

  void add_demo(const std::string& d) {
    if (demos.empty() || demos.back() != d) demos.push_back(d);
  }
  OfflineScore score() const {
    OfflineScore s;
    s.object = object, s.demos = static_cast<int64_t>(demos.size()), s.chunks = chunks, s.steps = steps;
    const double n = static_cast<double>(std::max<int64_t>(steps, 1));
    s.mse = se / (n * static_cast<double>(std::max<int64_t>(dims, 1)));
    s.mse_normalised = se_norm / (n * static_cast<double>(std::max<int64_t>(dims, 1)));
    s.mse_first = se_first / (static_cast<double>(std::max<int64_t>(first, 1)) * static_cast<double>(std::max<int64_t>(dims, 1)));
    s.position_mm = 1000.0 * pos / n;
    s.gripper_mm = 1000.0 * grip / n;
    return s;
  }
};

std::array<double, 4> point_of(const EffectorCommand& c) {
  const Eigen::Vector3d p = c.tool_pose.translation();
  return {p.x(), p.y(), p.z(), c.gripper_width};
}

Eigen::MatrixXd rows_of(const torch::Tensor& chunk) {  // [H,A] float64 contiguous
  const int64_t H = chunk.size(0), A = chunk.size(1);
  Eigen::MatrixXd m(H, A);
  const double* p = chunk.data_ptr<double>();
  for (int64_t h = 0; h < H; ++h)
    for (int64_t j = 0; j < A; ++j) m(h, j) = p[h * A + j];
  return m;
}

}  // namespace

OfflineEvalResult evaluate_offline(Policy& policy, const OfflineEvalOptions& o,
                                   const std::function<void(size_t, size_t)>& on_progress) {
  if (o.data.empty()) throw Error("vtla eval offline", "no demonstrations: give at least one --data FILE.h5");
  if (o.stride < 1) throw Error("vtla eval offline", "stride must be >= 1, got " + std::to_string(o.stride));
  if (o.batch < 1) throw Error("vtla eval offline", "batch must be >= 1, got " + std::to_string(o.batch));
  if (!policy.norm_stats())
    throw Error("vtla eval offline", "the policy has no normalisation statistics (a trained checkpoint has them)");
  const NormStats& stats = *policy.norm_stats();
  const auto effector = policy.composition().end_effector();
  const std::vector<ObservationKey> keys = policy.observation_keys();
  const int64_t H = policy.horizon(), A = policy.action_dim();
  const torch::Tensor mean = torch::tensor(std::vector<double>(stats.actions.mean.begin(), stats.actions.mean.end()), torch::kFloat64);
  const torch::Tensor std = torch::tensor(std::vector<double>(stats.actions.std.begin(), stats.actions.std.end()), torch::kFloat64) + kStdEps;
  Eigen::Array<double, 1, Eigen::Dynamic> std_row(A);  // the same z-score divisor, for the normalised MSE
  for (int64_t j = 0; j < A; ++j) std_row(j) = static_cast<double>(stats.actions.std[static_cast<size_t>(j)]) + kStdEps;
  policy.train(false);

  OfflineEvalResult result;
  result.horizon = H;
  result.dim_names = effector->action_space().names;
  result.dim_mse.assign(static_cast<size_t>(A), 0.0);
  std::map<std::string, Sums> by_object;
  Sums all;
  all.object = "all";
  all.dims = A;

  // What to evaluate: (file, dataset index) of every stride-th frame.
  std::vector<std::unique_ptr<EpisodeDataset>> sets;
  std::vector<std::pair<size_t, std::vector<size_t>>> work;  // file -> its indices
  size_t total = 0;
  for (const std::string& path : o.data) {
    EpisodeDatasetOptions dopt;
    dopt.n_obs_steps = policy.history();
    dopt.horizon = H;
    dopt.effector = effector;
    EpisodeReader::verify_in_child(path);  // a file that crashes libhdf5 is refused, not fatal
    std::vector<std::string> demos = EpisodeReader(path).demos();
    if (demos.empty()) throw Error(path, "holds no demonstrations");
    if (o.max_demos > 0 && static_cast<int64_t>(demos.size()) > o.max_demos) demos.resize(static_cast<size_t>(o.max_demos));
    dopt.demos = demos;
    auto ds = std::make_unique<EpisodeDataset>(path, dopt);
    check_dataset_fits(*ds, path, keys, A);
    std::vector<size_t> idx;
    for (size_t i = 0; i < ds->size(); ++i)
      if (ds->locate(i).second % o.stride == 0) idx.push_back(i);
    total += idx.size();
    work.emplace_back(sets.size(), std::move(idx));
    sets.push_back(std::move(ds));
  }

  std::map<std::string, size_t> plotted;  // object -> index into result.trajectories
  size_t done = 0;
  for (const auto& [f, indices] : work) {
    const EpisodeDataset& ds = *sets[f];
    for (size_t begin = 0; begin < indices.size(); begin += static_cast<size_t>(o.batch)) {
      const std::vector<size_t> idx(indices.begin() + static_cast<std::ptrdiff_t>(begin),
                                    indices.begin() + static_cast<std::ptrdiff_t>(std::min(indices.size(), begin + static_cast<size_t>(o.batch))));
      const EpisodeBatch eb = ds.get_batch(idx);
      const TrainBatch b = make_train_batch(eb, keys, nullptr, 0);
      ActOptions ao;
      ao.steps = o.flow_steps;
      ao.seed = o.seed * 0x9E3779B97F4A7C15ull + f * 0xBF58476D1CE4E5B9ull + begin;
      const torch::Tensor predicted = (policy.predict(b.obs, ao).to(torch::kFloat64) * std + mean).contiguous();
      const torch::Tensor demonstrated = b.actions.to(torch::kFloat64).contiguous();
      for (size_t k = 0; k < idx.size(); ++k) {
        const auto [e, t] = ds.locate(idx[k]);
        const Episode& ep = ds.episode(static_cast<size_t>(e));
        const std::string& demo = ds.demos()[static_cast<size_t>(e)];
        const std::string object = ep.attrs.object.empty() ? "(none)" : ep.attrs.object;
        Sums& s = by_object[object];
        s.object = object, s.dims = A;
        s.add_demo(o.data[f] + ":" + demo);
        all.add_demo(o.data[f] + ":" + demo);
        // Scored on the CPU in Eigen: one conversion per chunk, no per-element tensor reads.
        const Eigen::MatrixXd P = rows_of(predicted[static_cast<int64_t>(k)]), D = rows_of(demonstrated[static_cast<int64_t>(k)]);
        const Eigen::ArrayXXd diff = (P - D).array();
        const Eigen::ArrayXXd err = diff.square(), err_norm = (diff.rowwise() / std_row).square();
        const RobotState rs = robot_state_from_q(*effector, ep.robot_q.data.data() + t * ep.robot_q.row_size(), ep.robot_q.row_size());
        const std::vector<EffectorCommand> pc = effector->decode_poses(P, rs);
        const std::vector<EffectorCommand> dc = effector->decode_poses(D, rs);
        // Plot the first demo of each object.
        OfflineTrajectory* traj = nullptr;
        auto it = plotted.find(object);
        if (it == plotted.end()) {
          OfflineTrajectory tr;
          tr.file = o.data[f], tr.demo = demo, tr.object = object;
          const double nan = std::nan("");
          tr.demonstrated.assign(static_cast<size_t>(ep.length()), {nan, nan, nan, nan});
          result.trajectories.push_back(tr);
          it = plotted.emplace(object, result.trajectories.size() - 1).first;
        }
        if (result.trajectories[it->second].demo == demo && result.trajectories[it->second].file == o.data[f])
          traj = &result.trajectories[it->second];
        if (traj) traj->chunks.push_back({t, {}});
        const int64_t valid = std::min<int64_t>(H, ep.length() - t);  // steps past the end are padding
        for (Sums* acc : {&s, &all}) {
          ++acc->chunks, ++acc->first;
          acc->se_first += err.row(0).sum();
        }
        for (int64_t h = 0; h < valid; ++h) {
          const double se = err.row(h).sum(), sn = err_norm.row(h).sum();
          const auto pp = point_of(pc[static_cast<size_t>(h)]), dp = point_of(dc[static_cast<size_t>(h)]);
          const double dpos = std::sqrt((pp[0] - dp[0]) * (pp[0] - dp[0]) + (pp[1] - dp[1]) * (pp[1] - dp[1]) + (pp[2] - dp[2]) * (pp[2] - dp[2]));
          for (Sums* acc : {&s, &all}) {
            ++acc->steps;
            acc->se += se, acc->se_norm += sn, acc->pos += dpos, acc->grip += std::abs(pp[3] - dp[3]);
          }
          for (int64_t j = 0; j < A; ++j) result.dim_mse[static_cast<size_t>(j)] += err(h, j);
          if (traj) traj->chunks.back().predicted.push_back(pp);
        }
        // The demonstrated absolute targets along the demo, from the chunks' steps (gaps stay NaN
        // when the stride is longer than a chunk).
        if (traj)
          for (int64_t h = 0; h < valid; ++h) traj->demonstrated[static_cast<size_t>(t + h)] = point_of(dc[static_cast<size_t>(h)]);
      }
      done += idx.size();
      if (on_progress) on_progress(done, total);
    }
  }
  for (double& v : result.dim_mse) v /= static_cast<double>(std::max<int64_t>(all.steps, 1));
  for (const auto& [name, s] : by_object) result.objects.push_back(s.score());
  result.objects.push_back(all.score());
  return result;
}

std::string offline_markdown(const OfflineEvalResult& r, const std::string& title) {
  std::string out = "# " + title + "\n\n";
  out += "Offline MSE between predicted and demonstrated " + std::to_string(r.dim_names.size()) +
         "-D action chunks (" + std::to_string(r.horizon) +
         " steps, in the policy's decoding frame, robot units: m, 6-D rotation, m or rad), over the chunk steps "
         "inside each demo. normalised: the same on z-scored actions. first: step 0 only. position / gripper: mean "
         "error of the decoded absolute tool position and gripper width.\n\n";
  out += "| object | demos | chunks | MSE | MSE normalised | MSE first step | position [mm] | gripper [mm] |\n";
  out += "|---|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const OfflineScore& s : r.objects) {
    const std::string name = s.object == "all" ? "**all**" : s.object;
    std::snprintf(buf, sizeof buf, "| %s | %lld | %lld | %.4g | %.4g | %.4g | %.1f | %.1f |\n", name.c_str(),
                  static_cast<long long>(s.demos), static_cast<long long>(s.chunks), s.mse, s.mse_normalised, s.mse_first,
                  s.position_mm, s.gripper_mm);
    out += buf;
  }
  out += "\n| dim | MSE |\n|---|---|\n";
  for (size_t j = 0; j < r.dim_mse.size(); ++j) {
    std::snprintf(buf, sizeof buf, "| %s | %.4g |\n", j < r.dim_names.size() ? r.dim_names[j].c_str() : std::to_string(j).c_str(),
                  r.dim_mse[j]);
    out += buf;
  }
  return out;
}

std::string offline_csv(const OfflineEvalResult& r) {
  std::string out = "object,demos,chunks,steps,mse,mse_normalised,mse_first,position_mm,gripper_mm\n";
  char buf[256];
  for (const OfflineScore& s : r.objects) {
    std::snprintf(buf, sizeof buf, "%s,%lld,%lld,%lld,%.6g,%.6g,%.6g,%.4f,%.4f\n", s.object.c_str(), static_cast<long long>(s.demos),
                  static_cast<long long>(s.chunks), static_cast<long long>(s.steps), s.mse, s.mse_normalised, s.mse_first,
                  s.position_mm, s.gripper_mm);
    out += buf;
  }
  return out;
}

void write_offline_plot(const OfflineTrajectory& tr, const std::string& png_path) {
  const int W = 900, panel_h = 150, left = 70, right = 20, top = 34, gap = 24;
  const int H = top + 4 * (panel_h + gap) + 10;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::string title = tr.object + " (" + tr.demo + "): demonstrated (black) vs predicted chunks (colour)";
  cv::putText(img, title, {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  const char* names[4] = {"X [m]", "Y [m]", "Z [m]", "gripper [m]"};
  const double T = static_cast<double>(std::max<size_t>(tr.demonstrated.size(), 2));
  for (int d = 0; d < 4; ++d) {
    double y0 = 1e300, y1 = -1e300;
    for (const auto& p : tr.demonstrated)
      if (std::isfinite(p[d])) y0 = std::min(y0, p[d]), y1 = std::max(y1, p[d]);
    for (const auto& c : tr.chunks)
      for (const auto& p : c.predicted) y0 = std::min(y0, p[d]), y1 = std::max(y1, p[d]);
    if (!(y1 > y0)) y0 -= 0.01, y1 += 0.01;
    const int py = top + d * (panel_h + gap);
    auto to_px = [&](double x, double y) {
      return cv::Point(left + static_cast<int>(x / (T - 1) * (W - left - right)),
                       py + panel_h - static_cast<int>((y - y0) / (y1 - y0) * panel_h));
    };
    cv::rectangle(img, {left, py}, {W - right, py + panel_h}, {0, 0, 0}, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", y1);
    cv::putText(img, buf, {5, py + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "%.3f", y0);
    cv::putText(img, buf, {5, py + panel_h}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, names[d], {left + 6, py + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    for (size_t i = 1; i < tr.demonstrated.size(); ++i)
      if (std::isfinite(tr.demonstrated[i - 1][d]) && std::isfinite(tr.demonstrated[i][d]))
        cv::line(img, to_px(static_cast<double>(i - 1), tr.demonstrated[i - 1][d]), to_px(static_cast<double>(i), tr.demonstrated[i][d]),
               {0, 0, 0}, 2, cv::LINE_AA);
    for (size_t c = 0; c < tr.chunks.size(); ++c) {
      const auto& ch = tr.chunks[c];
      const cv::Scalar colour = c % 2 ? cv::Scalar(40, 40, 220) : cv::Scalar(200, 100, 30);
      for (size_t h = 1; h < ch.predicted.size(); ++h)
        cv::line(img, to_px(static_cast<double>(ch.t) + static_cast<double>(h - 1), ch.predicted[h - 1][d]),
                 to_px(static_cast<double>(ch.t) + static_cast<double>(h), ch.predicted[h][d]), colour, 1, cv::LINE_AA);
      if (!ch.predicted.empty()) cv::circle(img, to_px(static_cast<double>(ch.t), ch.predicted[0][d]), 2, colour, -1);
    }
  }
  cv::putText(img, "step (30 Hz)", {W / 2 - 40, H - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw Error(png_path, "PNG encoding failed");
  eval::write_text_atomic(png_path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace vtla::train
