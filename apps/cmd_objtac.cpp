// vtla objtac probe DIR: the linear-probe sanity check on an ObjTac folder (vtla/objtac/probe.hpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/probe.hpp"
#include "vtla/objtac/sensors.hpp"

namespace vtla::cli {

namespace {

struct ProbeArgs {
  std::string dir, by = "object", sensor;
  double test = 0.3;
  uint64_t seed = 0;
  int repeats = 5;
};

void probe(const ProbeArgs& a) {
  ProbeOptions o;
  if (a.by == "object") o.by = SplitBy::Object;
  else if (a.by == "trial") o.by = SplitBy::Trial;
  else throw Error("--by", "'" + a.by + "' is not one of object, trial");
  o.test_fraction = a.test;
  o.seed = a.seed;
  o.repeats = a.repeats;
  if (!a.sensor.empty()) objtac_sensor(a.sensor, "--sensor");
  o.sensor = a.sensor;
  const ObjTacDataset data(a.dir);
  const ProbeReport r = run_objtac_probe(data, o);
  std::printf("objtac probe: %zu objects, %zu trials, %zu touches; split by %s, test %.0f %%, %d repeats\n", r.objects,
              r.trials, r.touches, a.by.c_str(), 100 * a.test, a.repeats);
  if (r.other_sensor_trials > 0)
    std::printf("sensor %s (%zu trials of other sensors left out: the probe reads one pad's features)\n", r.sensor.c_str(),
                r.other_sensor_trials);
  std::printf("mean split: train %.1f trials / %.1f touches, test %.1f trials / %.1f touches\n", r.train_trials,
              r.train_touches, r.test_trials, r.test_touches);
  std::printf("| task | classes | accuracy (touch) | accuracy (trial) | chance (majority) | chance (uniform) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const ProbeTask& t : r.tasks)
    std::printf("| %s | %d | %.3f +- %.3f | %.3f | %.3f | %.3f |\n", t.name.c_str(), t.classes, t.accuracy, t.accuracy_std,
                t.trial_accuracy, t.chance, t.uniform);
}

}  // namespace

void add_objtac_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("objtac", "ObjTac datasets: checks on recorded or synthetic data");
  cmd->require_subcommand(1);
  auto a = std::make_shared<ProbeArgs>();
  auto* p = cmd->add_subcommand("probe", "Linear probe (logistic regression on pooled touch features) for material, roughness, hardness");
  p->add_option("dir", a->dir, "ObjTac root folder")->required();
  p->add_option("--by", a->by, "Split unit: object (unseen objects, default) or trial");
  p->add_option("--test", a->test, "Test fraction of the units")->check(CLI::Range(0.05, 0.95));
  p->add_option("--seed", a->seed, "Split seed (repeat r uses seed + r)");
  p->add_option("--repeats", a->repeats, "Number of splits to average")->check(CLI::Range(1, 1000));
  p->add_option("--sensor", a->sensor, "Probe the trials of this sensor only (" + objtac_sensor_names() + "; default paxini_gripper)");
  p->callback([a] { probe(*a); });
}

}  // namespace vtla::cli
