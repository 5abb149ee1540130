// vtla probe --encoder NAME|FILE --data OBJTAC: linear probes of a frozen tactile encoder on ObjTac
// (the paper's Table 2; vtla/objtac/encoder_probe.hpp, docs/representations.md "Linear probe").
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/encoder_probe.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/policy/threading.hpp"

namespace vtla::cli {

namespace {

struct Args {
  std::string encoder, data, by = "object", weights_dir, scale = "tiny", out, sensor = "paxini_gripper", preset;
  int splits = 5, epochs = 50, batch = 256, threads = 1;
  uint64_t seed = 0;
  bool raw_features = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run(const Args& a) {
  set_threads(a.threads);
  const auto t0 = std::chrono::steady_clock::now();
  EncoderProbeOptions po;
  if (a.by == "object") po.by = SplitBy::Object;
  else if (a.by == "trial") po.by = SplitBy::Trial;
  else throw Error("--by", "'" + a.by + "' is not one of object, trial");
  objtac_sensor(a.sensor, "--sensor");
  po.splits = a.splits;
  po.seed = a.seed;
  po.probe.epochs = a.epochs;
  po.probe.standardize = !a.raw_features;

  ProbeEncoderSpec spec;
  spec.encoder = a.encoder;
  spec.preset = a.preset;
  spec.scale = a.scale;
  spec.weights_dir = a.weights_dir;
  spec.sensor = a.sensor;
  const ProbeEncoderPlan plan = plan_probe_encoder(spec);  // names and files first: fail before reading data
  const ObjTacDataset data(a.data);
  const ProbeEncoder enc = build_probe_encoder(plan, default_registry(), a.seed);
  std::printf("encoder %s: preset %s (%s), %s, pooled width %lld, %dx%d tactile images\n", plan.label.c_str(),
              plan.preset.c_str(), a.scale.c_str(), plan.weights.empty() ? "random init" : plan.weights.c_str(),
              static_cast<long long>(enc.width), enc.image_size, enc.image_size);
  if (!enc.fresh_adapters.empty() || !enc.left_out.empty())
    std::printf("adapters: %zu fresh (not in the file), %zu in the file left out\n", enc.fresh_adapters.size(),
                enc.left_out.size());

  ObjTacFeatureOptions fo;
  fo.sensor = a.sensor;
  fo.image_size = enc.image_size;
  fo.batch = a.batch;
  ProgressBar bar("trials");
  fo.progress = [&bar](size_t done, size_t total, size_t samples) {
    bar.update(done, total, std::to_string(samples) + " samples");
  };
  const auto t1 = std::chrono::steady_clock::now();
  const ObjTacFeatures f = objtac_encoder_features(data, *enc.encoder, fo);
  const double features_s = seconds_since(t1);
  std::printf("features: %zu samples of %zu trials (sensor %s), [%lld, %lld] in %.1f s\n", f.rows.size(), f.trials,
              f.sensor.c_str(), static_cast<long long>(f.x.shape[0]), static_cast<long long>(f.x.shape[1]), features_s);

  const auto t2 = std::chrono::steady_clock::now();
  ProgressBar split_bar("splits");
  po.progress = [&split_bar](int done, int total) {
    split_bar.update(static_cast<size_t>(done), static_cast<size_t>(total), "");
  };
  const std::vector<EncoderProbeRow> rows = run_encoder_probe(data, f, plan.label, po);
  std::printf("probes: %d splits by %s x 3 targets, %d epochs, %s features, in %.1f s\n\n", a.splits, a.by.c_str(),
              a.epochs, a.raw_features ? "raw" : "standardised", seconds_since(t2));
  std::cout << encoder_probe_markdown(rows);
  if (!a.out.empty()) {
    const std::vector<EncoderProbeRow> all = write_encoder_probe(a.out, rows);
    std::printf("\nwrote %s/probe.csv (%zu rows) and %s/probe.md\n", a.out.c_str(), all.size(), a.out.c_str());
  }
  std::printf("total %.1f s\n", seconds_since(t0));
}

}  // namespace

void add_probe_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("probe", "Linear probes of a frozen tactile encoder on ObjTac (material, roughness, hardness)");
  auto a = std::make_shared<Args>();
  std::string names;
  for (const std::string& n : probe_encoder_names()) names += (names.empty() ? "" : "|") + n;
  cmd->add_option("--encoder", a->encoder, names + " or FILE.safetensors")->required();
  cmd->add_option("--data", a->data, "ObjTac root folder")->required();
  cmd->add_option("--by", a->by, "Split unit: object (unseen objects, default) or trial");
  cmd->add_option("--splits", a->splits, "Splits (split k uses seed + k); at least 5 for the interval")
      ->check(CLI::Range(5, 1000));
  cmd->add_option("--seed", a->seed, "First split seed (also the scratch encoder's init)");
  cmd->add_option("--epochs", a->epochs, "Probe epochs (AdamW, batch 64, lr 2e-4, weight decay 0.05)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--weights-dir", a->weights_dir, "Folder of the named weights (default $VTLA_WEIGHTS_DIR or ~/.cache/vtla/weights)");
  cmd->add_option("--scale", a->scale, "Scale file of the presets: tiny or paper");
  cmd->add_option("--preset", a->preset, "Preset of the encoder block (default per encoder; a file: tactile_tac)");
  cmd->add_option("--sensor", a->sensor, "Probe the trials of this sensor (" + objtac_sensor_names() + ")");
  cmd->add_option("--out", a->out, "Folder for probe.csv and probe.md (merged with an existing table)");
  cmd->add_flag("--raw-features", a->raw_features, "Probe the features as they are (default: standardised by the train split)");
  cmd->add_option("--batch", a->batch, "Samples per encoder pass")->check(CLI::Range(1, 65536));
  cmd->add_option("--threads", a->threads, "LibTorch intra-op and OpenBLAS threads (default 1)")->check(CLI::Range(1, 256));
  cmd->callback([a] { run(*a); });
}

}  // namespace vtla::cli
