// Benchmark metrics and their CSV / Markdown forms (docs/tasks.md, "Metrics").
#include "vtla/eval/metrics.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "data/atomic_file.hpp"
#include "vtla/core/error.hpp"

namespace vtla::eval {

double eef_smoothness(const std::vector<std::array<double, 3>>& p, double dt) {
  if (p.size() < 3) return 0.0;
  if (!(dt > 0.0)) throw Error("eef_smoothness", "dt must be > 0, got " + std::to_string(dt));
  std::vector<std::array<double, 3>> a(p.size() - 2);
  std::array<double, 3> mean{0, 0, 0};
  for (size_t t = 1; t + 1 < p.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      a[t - 1][k] = (p[t + 1][k] - 2.0 * p[t][k] + p[t - 1][k]) / (dt * dt);
      mean[k] += a[t - 1][k] / static_cast<double>(a.size());
    }
  double ss = 0.0;
  for (const auto& v : a)
    for (int k = 0; k < 3; ++k) ss += (v[k] - mean[k]) * (v[k] - mean[k]);
  return std::sqrt(ss / static_cast<double>(a.size()));
}

double gripper_smoothness(const std::vector<double>& g) {
  if (g.size() < 2) return 0.0;
  double s = 0.0;
  for (size_t t = 1; t < g.size(); ++t) s += std::abs(g[t] - g[t - 1]);
  return s / static_cast<double>(g.size() - 1);
}

double max_closure(const std::vector<double>& w) {
  double widest = -std::numeric_limits<double>::infinity(), closure = 0.0;
  for (double x : w) {
    widest = std::max(widest, x);
    closure = std::max(closure, widest - x);
  }
  return closure;
}

void fill_trajectory_metrics(const Trajectory& traj, EpisodeMetrics& m) {
  m.eef_smoothness = eef_smoothness(traj.eef_pos, traj.dt);
  m.gripper_smoothness = gripper_smoothness(traj.gripper_action);
  m.max_gripper_width = traj.gripper_width.empty() ? 0.0 : *std::max_element(traj.gripper_width.begin(), traj.gripper_width.end());
  m.max_gripper_closure = max_closure(traj.gripper_width);
}

MeanCi mean_ci(const std::vector<double>& v) {
  MeanCi r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());  // sum then divide: n equal values give exactly that value
  if (v.size() < 2) return r;
  double ss = 0.0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.half_width = 1.96 * std::sqrt(ss / static_cast<double>(v.size() - 1)) / std::sqrt(static_cast<double>(v.size()));
  return r;
}

namespace {

std::string num(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

// A CSV field: quoted when it holds a comma, quote or newline.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string cell(const MeanCi& c, double scale, int prec) {
  return num(c.mean * scale, prec) + " ± " + num(c.half_width * scale, prec);
}

}  // namespace

std::string metrics_csv(const std::vector<EpisodeMetrics>& rows) {
  std::ostringstream o;
  o << "episode,object,success,completion_steps,eef_smoothness,gripper_smoothness,max_gripper_width,failure,retries,max_gripper_closure\n";
  for (const auto& r : rows)
    o << r.episode << ',' << csv_field(r.object) << ',' << (r.success ? 1 : 0) << ',' << r.completion_steps << ','
      << num(r.eef_smoothness) << ',' << num(r.gripper_smoothness) << ',' << num(r.max_gripper_width) << ','
      << csv_field(r.failure) << ',' << r.retries << ',' << num(r.max_gripper_closure) << '\n';
  return o.str();
}

std::string summary_markdown(const std::vector<EpisodeMetrics>& rows, const std::string& title) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const EpisodeMetrics*>> by;
  for (const auto& r : rows) {
    if (!by.count(r.object)) order.push_back(r.object);
    by[r.object].push_back(&r);
  }
  std::vector<const EpisodeMetrics*> all;
  for (const auto& r : rows) all.push_back(&r);
  std::ostringstream o;
  o << "# " << title << "\n\n"
    << "Mean ± 95% CI half-width (1.96 s/sqrt(n)). SR: success rate; CT: completion steps of successful "
       "episodes (30 Hz); eef: end-effector smoothness [m/s^2]; grip: gripper smoothness [mm/step]; "
       "width: max gripper width [mm]; closure: max closing travel [mm] (the paper's soft-object max gripper width, "
       "lower is gentler); retries: grasp retries per episode.\n\n"
    << "| object | n | SR [%] | CT [steps] | eef smoothness | gripper smoothness | max width | closure | retries |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const std::vector<const EpisodeMetrics*>& rs) {
    std::vector<double> sr, ct, eef, gs, mw, mc, rt;
    for (const auto* r : rs) {
      sr.push_back(r->success ? 1.0 : 0.0);
      if (r->success) ct.push_back(r->completion_steps);
      eef.push_back(r->eef_smoothness);
      gs.push_back(r->gripper_smoothness);
      mw.push_back(r->max_gripper_width);
      mc.push_back(r->max_gripper_closure);
      rt.push_back(r->retries);
    }
    o << "| " << name << " | " << rs.size() << " | " << cell(mean_ci(sr), 100.0, 3) << " | "
      << (ct.empty() ? std::string("-") : cell(mean_ci(ct), 1.0, 4)) << " | " << cell(mean_ci(eef), 1.0, 3) << " | "
      << cell(mean_ci(gs), 1000.0, 3) << " | " << cell(mean_ci(mw), 1000.0, 3) << " | " << cell(mean_ci(mc), 1000.0, 3) << " | " << cell(mean_ci(rt), 1.0, 3)
      << " |\n";
  };
  for (const auto& name : order) row(name, by[name]);
  row("**all**", all);
  return o.str();
}

void write_text_atomic(const std::string& path, const std::string& text) {
  // A uniquely named hidden temp file beside the target (data/atomic_file.hpp): two writers of one
  // path never share a temp file, and the temps of killed writers are removed by the next write.
  data::AtomicFile out(path);
  const int fd = ::open(out.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw Error(path, std::string("cannot open temp file: ") + std::strerror(errno));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int e = errno;
      ::close(fd);
      throw Error(path, std::string("write failed: ") + std::strerror(e));
    }
    done += static_cast<size_t>(w);
  }
  if (::close(fd) != 0) throw Error(path, std::string("could not be written: ") + std::strerror(errno));
  out.commit();  // fsync, rename, fsync of the folder
}

}  // namespace vtla::eval
