// The linear probe: touches -> standardised features -> logistic regression (softmax for the
// material's 10 classes, one logit each for roughness and hardness), fitted by full-batch gradient
// descent with L2 on the train split, scored on the test split. The split is ObjTacDataset::split,
// by object or by trial, so no touch of a test trial (or object) is ever seen in training.
#include <algorithm>
#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/objtac/probe.hpp"

namespace vtla {

namespace {

struct Touch {
  std::vector<double> x;
  int material = 0, rough = 0, soft = 0;
  TrialRef trial;
};

// Multinomial logistic regression; K = 2 is fitted the same way (a softmax over two logits is one
// logistic unit). Returns class probabilities for `test`.
std::vector<std::vector<double>> fit_predict(const std::vector<std::vector<double>>& X, const std::vector<int>& y, int K,
                                             const std::vector<std::vector<double>>& Xt, const ProbeOptions& o) {
  const size_t n = X.size(), d = X[0].size();
  std::vector<double> W(static_cast<size_t>(K) * (d + 1), 0.0), G(W.size());
  std::vector<double> p(static_cast<size_t>(K));
  const double lr = 0.5;
  auto logits = [&](const std::vector<double>& x, std::vector<double>& out) {
    double mx = -1e300;
    for (int k = 0; k < K; ++k) {
      const double* w = &W[static_cast<size_t>(k) * (d + 1)];
      double z = w[d];
      for (size_t j = 0; j < d; ++j) z += w[j] * x[j];
      out[static_cast<size_t>(k)] = z;
      mx = std::max(mx, z);
    }
    double s = 0;
    for (double& z : out) s += (z = std::exp(z - mx));
    for (double& z : out) z /= s;
  };
  for (int it = 0; it < o.iterations; ++it) {
    std::fill(G.begin(), G.end(), 0.0);
    for (size_t i = 0; i < n; ++i) {
      logits(X[i], p);
      for (int k = 0; k < K; ++k) {
        const double e = (p[static_cast<size_t>(k)] - (y[i] == k ? 1.0 : 0.0)) / static_cast<double>(n);
        double* g = &G[static_cast<size_t>(k) * (d + 1)];
        for (size_t j = 0; j < d; ++j) g[j] += e * X[i][j];
        g[d] += e;
      }
    }
    for (size_t j = 0; j < W.size(); ++j) W[j] -= lr * (G[j] + ((j % (d + 1)) == d ? 0.0 : o.l2 * W[j]));
  }
  std::vector<std::vector<double>> out;
  for (const auto& x : Xt) {
    logits(x, p);
    out.push_back(p);
  }
  return out;
}

int argmax(const std::vector<double>& v) { return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin()); }

}  // namespace

ProbeReport run_objtac_probe(const ObjTacDataset& data, const ProbeOptions& o) {
  if (o.repeats < 1 || o.iterations < 1) throw Error(data.root(), "probe repeats and iterations must be >= 1");
  const std::vector<std::string>& materials = objtac_materials();
  std::vector<Touch> touches;
  ProbeReport rep;
  rep.objects = data.objects().size();
  rep.sensor = o.sensor.empty() ? objtac_primary_sensor() : o.sensor;
  const std::vector<TrialRef> probed = data.trials_of(rep.sensor);
  rep.other_sensor_trials = data.all_trials().size() - probed.size();
  if (probed.empty() && rep.other_sensor_trials > 0) {
    std::string present;
    for (const std::string& s : data.sensors()) present += (present.empty() ? "" : ", ") + s;
    throw Error(data.root(), "has no trials touched by '" + rep.sensor + "' to probe (sensors present: " + present +
                                 "; choose one with --sensor)");
  }
  for (const TrialRef& r : probed) {
    const ObjectMeta& m = data.objects()[r.object].meta;
    const int mat = static_cast<int>(std::find(materials.begin(), materials.end(), m.material) - materials.begin());
    for (auto& x : touch_features(read_objtac_tactile(data.trial_dir(r.object, r.trial))))
      touches.push_back({std::move(x), mat, m.roughness == "rough" ? 1 : 0, m.hardness == "soft" ? 1 : 0, r});
    rep.trials++;
  }
  rep.touches = touches.size();
  if (touches.empty()) throw Error(data.root(), "no touches found in the tactile streams (is anything pressing?)");
  const size_t d = touches[0].x.size();
  struct Task {
    const char* name;
    int K;
    int Touch::*label;
  };
  const Task tasks[] = {{"material", static_cast<int>(materials.size()), &Touch::material},
                        {"roughness", 2, &Touch::rough},
                        {"hardness", 2, &Touch::soft}};
  std::vector<std::vector<double>> acc(3), tacc(3), chance(3);
  for (int rpt = 0; rpt < o.repeats; ++rpt) {
    const ObjTacSplit split = data.split(o.by, 0.0, o.test_fraction, o.seed + static_cast<uint64_t>(rpt));
    auto in = [](const std::vector<TrialRef>& v, const TrialRef& r) { return std::binary_search(v.begin(), v.end(), r); };
    std::vector<const Touch*> tr, te;
    for (const Touch& t : touches) (in(split.test, t.trial) ? te : tr).push_back(&t);
    if (tr.empty() || te.empty()) throw Error(data.root(), "the split leaves no touches on one side (too few objects or trials?)");
    rep.train_touches += static_cast<double>(tr.size()) / o.repeats;
    rep.test_touches += static_cast<double>(te.size()) / o.repeats;
    // The split lists every sensor's trials; count the probed sensor's.
    auto count = [&](const std::vector<TrialRef>& v) {
      return static_cast<double>(std::count_if(v.begin(), v.end(), [&](const TrialRef& r) { return data.trial_sensor(r) == rep.sensor; }));
    };
    rep.train_trials += count(split.train) / o.repeats;
    rep.test_trials += count(split.test) / o.repeats;
    // Standardise with the train split's statistics only.
    std::vector<double> mu(d, 0.0), sd(d, 0.0);
    for (const Touch* t : tr)
      for (size_t j = 0; j < d; ++j) mu[j] += t->x[j] / static_cast<double>(tr.size());
    for (const Touch* t : tr)
      for (size_t j = 0; j < d; ++j) sd[j] += (t->x[j] - mu[j]) * (t->x[j] - mu[j]) / static_cast<double>(tr.size());
    for (double& s : sd) s = s > 1e-12 ? std::sqrt(s) : 1.0;
    auto z = [&](const std::vector<const Touch*>& v) {
      std::vector<std::vector<double>> X;
      for (const Touch* t : v) {
        std::vector<double> x(d);
        for (size_t j = 0; j < d; ++j) x[j] = (t->x[j] - mu[j]) / sd[j];
        X.push_back(std::move(x));
      }
      return X;
    };
    const auto Xtr = z(tr), Xte = z(te);
    for (int ti = 0; ti < 3; ++ti) {
      const Task& task = tasks[ti];
      std::vector<int> y;
      std::vector<double> counts(static_cast<size_t>(task.K), 0.0);
      for (const Touch* t : tr) y.push_back(t->*task.label), counts[static_cast<size_t>(t->*task.label)]++;
      const int major = argmax(counts);
      const auto P = fit_predict(Xtr, y, task.K, Xte, o);
      double hit = 0, hit_major = 0;
      std::vector<std::pair<TrialRef, std::vector<double>>> per_trial;
      for (size_t i = 0; i < te.size(); ++i) {
        hit += argmax(P[i]) == te[i]->*task.label;
        hit_major += major == te[i]->*task.label;
        if (per_trial.empty() || !(per_trial.back().first == te[i]->trial)) per_trial.push_back({te[i]->trial, std::vector<double>(P[i].size(), 0.0)});
        for (size_t k = 0; k < P[i].size(); ++k) per_trial.back().second[k] += P[i][k];
      }
      double thit = 0;
      size_t ti_idx = 0;
      for (const auto& [ref, prob] : per_trial) {
        while (ti_idx < te.size() && !(te[ti_idx]->trial == ref)) ++ti_idx;
        thit += argmax(prob) == te[ti_idx]->*task.label;
      }
      acc[static_cast<size_t>(ti)].push_back(hit / static_cast<double>(te.size()));
      tacc[static_cast<size_t>(ti)].push_back(thit / static_cast<double>(per_trial.size()));
      chance[static_cast<size_t>(ti)].push_back(hit_major / static_cast<double>(te.size()));
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  for (int ti = 0; ti < 3; ++ti) {
    ProbeTask t;
    t.name = tasks[ti].name;
    t.classes = tasks[ti].K;
    const auto& a = acc[static_cast<size_t>(ti)];
    t.accuracy = mean(a);
    double v = 0;
    for (double x : a) v += (x - t.accuracy) * (x - t.accuracy) / static_cast<double>(a.size());
    t.accuracy_std = std::sqrt(v);
    t.trial_accuracy = mean(tacc[static_cast<size_t>(ti)]);
    t.chance = mean(chance[static_cast<size_t>(ti)]);
    t.uniform = 1.0 / t.classes;
    rep.tasks.push_back(t);
  }
  return rep;
}

}  // namespace vtla
