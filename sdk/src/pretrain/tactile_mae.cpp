// The tactile MAE stage (tactile_mae.hpp).
#include "vtla/pretrain/tactile_mae.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <numeric>
#include <random>

#include "pretrain/stage_util.hpp"
#include "pretrain/touch_data.hpp"
#include "pretrain/touch_tower.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/pretrain/mae.hpp"
#include "vtla/tactile/tactile.hpp"

namespace fs = std::filesystem;

namespace vtla::pretrain {

namespace {

// Originals, masked inputs and reconstructions (visible patches pasted back) of a few frames, one
// column each, as a PNG.
void write_reconstructions(const std::string& path, const torch::Tensor& images, const torch::Tensor& predicted,
                           const torch::Tensor& removed, int64_t patch) {
  const int64_t n = images.size(0), S = images.size(2), g = S / patch, scale = 4;
  auto unpatch = [&](const torch::Tensor& p) {  // [n, N, P*P*3] -> [n, 3, S, S]
    return p.reshape({n, g, g, patch, patch, 3}).permute({0, 5, 1, 3, 2, 4}).reshape({n, 3, S, S});
  };
  const torch::Tensor target = patchify(images, patch), m = removed.unsqueeze(-1);
  const torch::Tensor masked = unpatch(target * (1 - m) + m * -1.0);
  const torch::Tensor recon = unpatch(target * (1 - m) + predicted * m);
  const torch::Tensor rows[] = {images, masked, recon};
  tactile::Image out(static_cast<int>(n * S * scale + (n + 1) * 4), static_cast<int>(3 * S * scale + 16), 3, 255);
  for (int r = 0; r < 3; ++r) {
    const torch::Tensor px_t = ((rows[r].clamp(-1, 1) + 1) * 127.5).round().to(torch::kByte).permute({0, 2, 3, 1}).contiguous();
    const auto px = px_t.accessor<uint8_t, 4>();
    for (int64_t i = 0; i < n; ++i)
      for (int64_t y = 0; y < S * scale; ++y)
        for (int64_t x = 0; x < S * scale; ++x)
          for (int c = 0; c < 3; ++c)
            out.at(static_cast<int>(4 + r * (S * scale + 4) + y), static_cast<int>(4 + i * (S * scale + 4) + x), c) =
                px[i][y / scale][x / scale][c];
  }
  tactile::write_png(path, out);
}

}  // namespace

TactileMaeResult pretrain_tactile_mae(const StageOptions& options, PluginRegistry& registry, const StageProgressFn& progress) {
  if (options.data.size() != 1) throw Error("vtla pretrain tactile-mae", "needs one --data ObjTac folder");
  const auto t_start = std::chrono::steady_clock::now();
  StageRun run(options, "tactile_mae", {"universal_prob", "mean_patch_loss"}, progress);
  const train::TrainRecipe& recipe = run.recipe();
  if (run.block("objective").as_string() != "mae") throw Error(options.config, "pretrain.objective must be mae for this stage");
  TouchTower tower(registry, run.block("tactile"), stage_build(options.seed, 0), options.config);
  if (!options.init.empty()) tower.load(options.init);
  auto decoder = std::make_shared<MaeDecoder>(tower.decoder_config(run.block("decoder")), stage_build(options.seed, 1));
  const double mask_ratio = run.block("mask_ratio").as_float();
  const double p0 = run.block("universal_prob").at("start").as_float(), p1 = run.block("universal_prob").at("end").as_float();

  const ObjTacDataset data(options.data[0]);
  const ObjTacSplit split = split_by_object(data, recipe.val_fraction, options.seed);
  TouchSetOptions to;
  to.tactile_size = static_cast<int>(tower.image_size());
  TouchSet train_set = load_touch_set(data, split.train, to);
  const TouchSet val_set = load_touch_set(data, split.val, to);
  TactileMaeResult result;
  if (!options.demos.empty()) {
    const TouchSet demo_set = load_demo_touch_set(options.demos, to);
    result.demo_frames = demo_set.size();
    append_touch_set(train_set, demo_set);
  }
  result.train_frames = train_set.size(), result.val_frames = val_set.size();

  auto as_float = [](const torch::Tensor& u8) { return u8.permute({0, 3, 1, 2}).to(torch::kFloat) / 127.5 - 1.0; };
  // The mean-patch baseline: the training frames' mean patch, scored on every validation patch.
  const torch::Tensor mean_patch = patchify(as_float(train_set.tactile), tower.patch()).mean(std::vector<int64_t>{0, 1});
  result.mean_patch_loss = (patchify(as_float(val_set.tactile), tower.patch()) - mean_patch).pow(2).mean().item<double>();

  run.add_module("tower", tower.encoder(), true);
  run.add_module("decoder", decoder, true);
  result.first_step = run.begin();
  result.run_dir = run.run_dir();

  std::vector<int64_t> pool(static_cast<size_t>(train_set.size()));
  std::iota(pool.begin(), pool.end(), 0);
  // The loss on rows [from, from + n) of the batch `idx` (all of it by default): masks and sensor
  // rows are drawn for the whole batch, so a rank's slice sees what one process would.
  auto loss_on = [&](const TouchSet& set, const std::vector<int64_t>& idx, uint64_t seed, double universal,
                     torch::Tensor* pred_out, PatchMasking* mask_out, int64_t from = 0, int64_t n = -1) {
    if (n < 0) n = static_cast<int64_t>(idx.size());
    PatchMasking m = random_masking(static_cast<int64_t>(idx.size()), tower.patches(), mask_ratio, seed);
    m.keep = m.keep.narrow(0, from, n), m.removed = m.removed.narrow(0, from, n);
    const torch::Tensor rows = tower.sensor_rows(set, idx, universal, seed).narrow(0, from, n);
    const std::vector<int64_t> mine(idx.begin() + from, idx.begin() + from + n);
    const torch::Tensor images = as_float(set.tactile.index_select(0, torch::tensor(mine, torch::kLong)));
    const torch::Tensor tokens = tower.encode(images, m.keep, rows);
    const torch::Tensor pred = decoder->forward(tokens, m.keep, tokens.size(1) - m.keep.size(1));
    if (pred_out) *pred_out = pred.detach();
    if (mask_out) *mask_out = m;
    return masked_patch_mse(pred, patchify(images, tower.patch()), m.removed);
  };
  // Validation: the same frames and masks every time.
  std::vector<int64_t> val_idx(static_cast<size_t>(std::min<int64_t>(val_set.size(), recipe.batch * recipe.val_batches)));
  std::iota(val_idx.begin(), val_idx.end(), 0);
  auto validate = [&] {
    torch::NoGradGuard no_grad;
    tower.encoder()->train(false), decoder->train(false);
    double sum = 0;
    int64_t batches = 0;
    for (size_t s = 0; s < val_idx.size(); s += static_cast<size_t>(recipe.batch), ++batches) {
      std::vector<int64_t> idx(val_idx.begin() + s, val_idx.begin() + std::min(val_idx.size(), s + recipe.batch));
      sum += loss_on(val_set, idx, stage_seed(options.seed, static_cast<int64_t>(s), 9), 0.0, nullptr, nullptr).item<double>();
    }
    tower.encoder()->train(true), decoder->train(true);
    return sum / static_cast<double>(std::max<int64_t>(batches, 1));
  };

  for (int64_t step = result.first_step; step < recipe.steps; ++step) {
    std::mt19937_64 rng(stage_seed(options.seed, step));
    const std::vector<int64_t> idx = sample_without_replacement(pool, recipe.batch, rng);
    const double universal = p0 + (p1 - p0) * static_cast<double>(step) / static_cast<double>(std::max<int64_t>(recipe.steps - 1, 1));
    torch::manual_seed(stage_seed(options.seed, step, 1));
    // This rank's equal slice: the mean of the ranks' losses is the global batch's, and so is
    // the average of their gradients.
    const int64_t from = static_cast<int64_t>(run.rank()) * recipe.batch / run.world();
    const torch::Tensor loss = loss_on(train_set, idx, stage_seed(options.seed, step, 2), universal, nullptr, nullptr, from,
                                       recipe.batch / run.world());
    const double norm = run.step(step, loss);
    double val = -1;
    if (run.validating(step)) {
      if (run.rank0()) result.val_loss = val = validate();
      run.rank0_done("the validation", step);
    }
    result.last_loss = run.mean(loss.item<double>(), step);
    run.end_step(step, result.last_loss, norm, static_cast<int64_t>(idx.size()), val, {universal, result.mean_patch_loss});
    result.steps = step + 1;
  }
  if (!run.rank0()) {  // rank 0 measures and writes the files
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return result;
  }
  if (result.first_step >= recipe.steps) result.val_loss = validate(), result.steps = recipe.steps;

  {  // What the reconstructions look like on held-out frames.
    torch::NoGradGuard no_grad;
    tower.encoder()->train(false), decoder->train(false);
    std::vector<int64_t> idx;
    for (int64_t i = 0; i < 8 && i < val_set.size(); ++i) idx.push_back(i * std::max<int64_t>(val_set.size() / 8, 1));
    torch::Tensor pred;
    PatchMasking m;
    loss_on(val_set, idx, stage_seed(options.seed, 0, 10), 0.0, &pred, &m);
    write_reconstructions((fs::path(run.run_dir()) / "reconstructions.png").string(),
                          as_float(val_set.tactile.index_select(0, torch::tensor(idx, torch::kLong))), pred, m.removed, tower.patch());
  }
  const std::map<std::string, std::string> meta = {
      {"format", "vtla-pretrained-tower"}, {"stage", "vtla pretrain tactile-mae"}, {"steps", std::to_string(result.steps)},
      {"val_masked_mse", std::to_string(result.val_loss)}, {"mean_patch_mse", std::to_string(result.mean_patch_loss)}};
  result.tower_file = (fs::path(options.out) / "tac_vit_mae.safetensors").string();
  result.decoder_file = (fs::path(options.out) / "tac_vit_mae_decoder.safetensors").string();
  save_tensors(result.tower_file, run.state("tower"), meta);
  save_tensors(result.decoder_file, run.state("decoder"), meta);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

}  // namespace vtla::pretrain
