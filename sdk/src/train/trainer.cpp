// The training loop behind `vtla train` (trainer.hpp).
#include "vtla/train/trainer.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <memory>

#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/data/episode_dataset.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/policy/allocator.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/train/batch_sampler.hpp"
#include "vtla/train/checkpoint.hpp"
#include "vtla/train/ema.hpp"
#include "vtla/train/episode_split.hpp"
#include "vtla/train/loader.hpp"
#include "vtla/train/metrics_log.hpp"
#include "vtla/train/optimizer.hpp"
#include "vtla/train/recipe.hpp"
#include "vtla/train/run_config.hpp"
#include "train/data_parallel.hpp"
#include "train/seed_mix.hpp"

namespace fs = std::filesystem;

namespace vtla::train {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using detail::mix;  // independent streams per (seed, step, purpose)

// One episode file's training (and validation) demos.
struct Part {
  std::string path;
  std::unique_ptr<EpisodeDataset> train, val;
};

template <typename T>
Array<T> concat(const std::vector<const Array<T>*>& parts) {
  Array<T> out;
  for (const Array<T>* p : parts) {
    if (p->empty()) continue;
    if (out.empty()) {
      out = *p;
      continue;
    }
    out.shape[0] += p->shape[0];
    out.data.insert(out.data.end(), p->data.begin(), p->data.end());
  }
  return out;
}

// A global batch from samples spread over the files: each file's samples stacked, then joined.
EpisodeBatch gather(const std::vector<Part>& parts, const std::vector<size_t>& offsets, const std::vector<size_t>& indices,
                    bool val) {
  std::vector<EpisodeBatch> per(parts.size());
  std::vector<std::vector<size_t>> local(parts.size());
  for (size_t i : indices) {
    const size_t p = static_cast<size_t>(std::upper_bound(offsets.begin(), offsets.end(), i) - offsets.begin()) - 1;
    local[p].push_back(i - offsets[p]);
  }
  std::vector<const EpisodeBatch*> used;
  for (size_t p = 0; p < parts.size(); ++p)
    if (!local[p].empty()) {
      per[p] = (val ? parts[p].val : parts[p].train)->get_batch(local[p]);
      used.push_back(&per[p]);
    }
  if (used.size() == 1) return *used.front();
  EpisodeBatch b;
  auto bytes = [&](auto member) {
    std::vector<const ByteArray*> v;
    for (const EpisodeBatch* e : used) v.push_back(&(e->*member));
    return concat(v);
  };
  auto floats = [&](auto member) {
    std::vector<const FloatArray*> v;
    for (const EpisodeBatch* e : used) v.push_back(&(e->*member));
    return concat(v);
  };
  b.base_rgb = bytes(&EpisodeBatch::base_rgb);
  b.wrist_rgb = bytes(&EpisodeBatch::wrist_rgb);
  b.obs_is_pad = bytes(&EpisodeBatch::obs_is_pad);
  b.action_is_pad = bytes(&EpisodeBatch::action_is_pad);
  b.state = floats(&EpisodeBatch::state);
  b.actions = floats(&EpisodeBatch::actions);
  for (const auto& [g, a] : used.front()->tactile) {
    std::vector<const FloatArray*> v;
    for (const EpisodeBatch* e : used) v.push_back(&e->tactile.at(g));
    b.tactile[g] = concat(v);
  }
  for (const EpisodeBatch* e : used) {
    b.indices.insert(b.indices.end(), e->indices.begin(), e->indices.end());
    b.prompts.insert(b.prompts.end(), e->prompts.begin(), e->prompts.end());
  }
  return b;
}

// Statistics of several files' training splits, merged (Chan et al.'s parallel mean / variance).
DimStats merge(const std::vector<std::pair<DimStats, int64_t>>& parts) {
  DimStats out = parts.front().first;
  double n = static_cast<double>(parts.front().second);
  for (size_t k = 1; k < parts.size(); ++k) {
    const DimStats& s = parts[k].first;
    const double m = static_cast<double>(parts[k].second), total = n + m;
    for (size_t d = 0; d < out.dims(); ++d) {
      const double delta = s.mean[d] - out.mean[d];
      const double var = (n * out.std[d] * out.std[d] + m * s.std[d] * s.std[d] + delta * delta * n * m / total) / total;
      out.mean[d] = static_cast<float>(out.mean[d] + delta * m / total);
      out.std[d] = static_cast<float>(std::sqrt(std::max(0.0, var)));
      out.min[d] = std::min(out.min[d], s.min[d]);
      out.max[d] = std::max(out.max[d], s.max[d]);
    }
    n = total;
  }
  return out;
}

}  // namespace

TrainResult train(const TrainOptions& o, PluginRegistry& registry, const std::function<void(const TrainProgress&)>& on_progress) {
  const auto t_start = Clock::now();
  reuse_freed_tensor_memory();  // no page faults for every step's buffers (allocator.hpp)
  if (o.data.empty()) throw Error("vtla train", "no demonstrations: give at least one --data FILE.h5");
  if (o.out.empty()) throw Error("vtla train", "no run directory: give --out DIR");
  const ConfigNode config = load_variant(o.variant, o.scale, o.overrides);
  const ConfigNode train_block = config.has("train") ? config.at("train") : ConfigNode::map(config.loc());
  const TrainRecipe recipe = TrainRecipe::from_config(train_block);

  // Data parallel: each rank takes an equal slice of every global batch; only rank 0 writes.
  BatchSampler::check_world(recipe.batch, o.distributed.enabled() ? o.distributed.world : 1);
  DataParallel dp(o.distributed);

  // The run directory: usable, and either new or (with --resume) this same run.
  const RunConfig run = make_run_config(config, train_block, o);
  if (dp.rank0()) prepare_run_dir(o.out, run, o.resume);

  PolicyOptions po;
  po.random_init = o.random_init;
  Policy policy = Policy::from_node(config, registry, po);
  if (o.threads > 0) set_threads(o.threads);
  const std::vector<ObservationKey> keys = policy.observation_keys();
  const int64_t H = policy.horizon(), A = policy.action_dim();
  if (recipe.n_obs_steps != 0 && recipe.n_obs_steps != policy.history())
    throw Error(train_block.at("n_obs_steps").loc().str(),
                "train.n_obs_steps " + std::to_string(recipe.n_obs_steps) + " but the policy reads " +
                    std::to_string(policy.history()) + " observation step(s) (policy.observation.history, with the fusion's history and the head's "
                    "conditioning sized for it); change the policy, or give 0 to follow it");

  // Data: each file split by episode, chunks re-based into the policy's decoding frame.
  std::vector<Part> parts;
  std::vector<size_t> offsets, val_offsets;
  size_t n_train = 0, n_val = 0;
  for (const std::string& path : o.data) {
    EpisodeReader::verify_in_child(path);  // a file that crashes libhdf5 is refused, not fatal
    const std::vector<std::string> demos = EpisodeReader(path).demos();
    if (demos.empty()) throw Error(path, "holds no demonstrations");
    const EpisodeSplit split = split_episodes(demos, recipe.val_fraction, o.seed);
    EpisodeDatasetOptions dopt;
    dopt.n_obs_steps = policy.history();
    dopt.horizon = H;
    dopt.effector = policy.composition().end_effector();
    dopt.demos = split.train;
    Part p;
    p.path = path;
    p.train = std::make_unique<EpisodeDataset>(path, dopt);
    check_dataset_fits(*p.train, path, keys, A);
    if (!split.val.empty()) {
      dopt.demos = split.val;
      p.val = std::make_unique<EpisodeDataset>(path, dopt);
      check_dataset_fits(*p.val, path, keys, A);  // a NaN there would poison the validation loss
    }
    offsets.push_back(n_train);
    val_offsets.push_back(n_val);
    n_train += p.train->size();
    n_val += p.val ? p.val->size() : 0;
    parts.push_back(std::move(p));
  }
  dp.check_samples(n_train, o.data.front());
  if (n_train < static_cast<size_t>(recipe.batch))
    throw Error(o.data.front(), "the training split has " + std::to_string(n_train) + " samples, fewer than one batch of " +
                                    std::to_string(recipe.batch) + " (more demonstrations, or --batch)");
  {
    std::vector<std::pair<DimStats, int64_t>> st, ac;
    for (const Part& p : parts) {
      const NormStats s = p.train->compute_stats();
      st.emplace_back(s.state, static_cast<int64_t>(p.train->size()));  // one state row per time step
      ac.emplace_back(s.actions, s.count);                                // every re-based chunk step
    }
    NormStats stats;
    stats.state = merge(st);
    stats.actions = merge(ac);
    for (const auto& [s, n] : ac) stats.count += n;
    policy.set_norm_stats(stats);
  }
  dp.connect(policy);  // every rank's checks passed: join the job, take rank 0's initial weights
  if (dp.rank0()) write_run_record(o.out, run);  // the data fits: from here on the directory holds this run

  // Optimiser, EMA, and where a resume continues from.
  const ParamGroups groups = group_parameters(policy.named_parameters(false), recipe);
  auto optimizer = make_optimizer(groups, recipe.optimizer, recipe.schedule.at(0));
  NamedTensors trainable = groups.decay;
  trainable.insert(trainable.end(), groups.no_decay.begin(), groups.no_decay.end());
  std::unique_ptr<Ema> ema = recipe.ema.enabled ? std::make_unique<Ema>(trainable, recipe.ema) : nullptr;
  TrainResult result;
  if (dp.rank0()) remove_stale_temporaries(o.out);  // a killed run's half-written checkpoint
  int64_t step0 = 0;
  if (o.resume) {
    if (const auto last = latest_checkpoint(o.out)) {
      step0 = read_checkpoint(*last, policy, ema.get(), *optimizer);
      result.last_checkpoint = *last;
    }
    dp.check_same_step(step0);
  }
  result.first_step = result.steps = step0;
  if (step0 >= recipe.steps) return result;

  MetricsLog log((fs::path(o.out) / "metrics.csv").string(), o.resume ? step0 : -1);
  BatchSampler sampler(n_train, recipe.batch, o.seed);
  const int64_t per_epoch = sampler.batches_per_epoch();
  sampler.seek({step0 / per_epoch, step0 % per_epoch});
  const AugmentSpec* augment = recipe.augment.enabled ? &recipe.augment : nullptr;
  Loader loader([&](int64_t) { return dp.local(sampler.next()); },
                [&](int64_t step, const std::vector<size_t>& idx) {
                  return make_train_batch(gather(parts, offsets, idx, false), keys, augment, mix(o.seed, static_cast<uint64_t>(step), 1),
                                          dp.local_offset(recipe.batch));
                },
                step0, static_cast<int>(recipe.loader_workers), static_cast<int>(recipe.prefetch));

  // Validation: the same fixed batches every time, no augmentation, fixed noise.
  std::vector<std::vector<size_t>> val_batches;
  if (n_val > 0 && recipe.val_every > 0) {
    const int64_t vb = std::min<int64_t>(recipe.batch, static_cast<int64_t>(n_val));
    BatchSampler vs(n_val, vb, mix(o.seed, 0, 2));
    for (int64_t k = 0; k < std::min(recipe.val_batches, vs.batches_per_epoch()); ++k) val_batches.push_back(vs.next());
  }
  auto validate = [&]() {
    torch::NoGradGuard no_grad;
    double sum = 0;
    for (size_t k = 0; k < val_batches.size(); ++k) {
      const TrainBatch b = make_train_batch(gather(parts, val_offsets, val_batches[k], true), keys, nullptr, 0);
      torch::Generator g = at::detail::createCPUGenerator(mix(o.seed, k, 3));
      sum += policy.loss(b.obs, b.actions, g).item<double>();
    }
    return sum / static_cast<double>(val_batches.size());
  };

  torch::Generator gen = at::detail::createCPUGenerator(o.seed);
  policy.train(true);
  double window_s = 0, window_wait = 0;
  int64_t window_steps = 0;
  for (int64_t step = step0; step < recipe.steps; ++step) {
    const auto t0 = Clock::now();
    TrainBatch batch = loader.get(step);
    const double wait = seconds_since(t0);
    const double lr = recipe.schedule.at(step);
    set_learning_rate(*optimizer, lr);
    // Every draw of this step (flow time and noise, dropout) from (seed, step): resume-exact.
    torch::manual_seed(dp.rank_seed(mix(o.seed, static_cast<uint64_t>(step), 4)));
    gen.set_current_seed(dp.rank_seed(mix(o.seed, static_cast<uint64_t>(step), 5)));
    optimizer->zero_grad();
    torch::Tensor loss = policy.loss(batch.obs, batch.actions, gen);
    const double loss_value = dp.mean(loss.item<double>(), step);  // the global batch's loss
    if (!std::isfinite(loss_value))
      throw Error("vtla train", "the loss is " + std::to_string(loss_value) + " at step " + std::to_string(step) +
                                    " (checkpoints up to the last one are kept; lower the learning rate?)");
    loss.backward();
    dp.average_gradients(groups.trainable(), step);  // clipping sees the global batch's gradient
    const double grad_norm = clip_grad_norm(groups.trainable(), recipe.clip_grad_norm);
    if (!std::isfinite(grad_norm))
      throw Error("vtla train", "a gradient is not finite at step " + std::to_string(step) + " (loss " + std::to_string(loss_value) + ")");
    optimizer->step();
    if (ema) ema->update(step);
    const int64_t done = step + 1;
    window_s += seconds_since(t0), window_wait += wait, ++window_steps;
    result.steps = done;
    result.last_loss = loss_value;

    TrainProgress pr;
    pr.step = done, pr.steps = recipe.steps, pr.loss = loss_value, pr.lr = lr;
    pr.samples_per_s = window_s > 0 ? static_cast<double>(window_steps * recipe.batch) / window_s : 0;
    double val_loss = -1;
    const bool validating = !val_batches.empty() && done % recipe.val_every == 0;
    const bool evaluating = o.evaluate && o.eval_every > 0 && (done % o.eval_every == 0 || done == recipe.steps);
    const bool checkpointing = done % recipe.checkpoint_every == 0 || done == recipe.steps || evaluating;
    if (validating && dp.rank0()) {
      policy.train(false);
      val_loss = validate();
      policy.train(true);
    }
    // A checkpoint at its interval, at the end, and wherever an evaluation rolls it out (rank 0).
    double success = -1;
    if (checkpointing && dp.rank0()) {
      result.last_checkpoint = write_checkpoint(o.out, done, policy, ema.get(), *optimizer, recipe.keep_checkpoints);
      pr.event = "checkpoint " + result.last_checkpoint;
      if (evaluating) {
        success = o.evaluate(result.last_checkpoint, done);
        char buf[64];
        std::snprintf(buf, sizeof buf, ", success rate %.3f", success);
        pr.event += buf;
      }
    }
    if (dp.rank0() && (done % recipe.log_every == 0 || done == recipe.steps || val_loss >= 0 || success >= 0)) {
      MetricsRow row;
      row.step = done, row.epoch = step / per_epoch, row.loss = loss_value, row.val_loss = val_loss, row.lr = lr;
      row.grad_norm = grad_norm, row.samples_per_s = pr.samples_per_s;
      row.data_wait_fraction = window_s > 0 ? window_wait / window_s : 0;
      row.eval_success_rate = success;
      log.append(row);
      log.plot((fs::path(o.out) / "loss.png").string());
      window_s = window_wait = 0, window_steps = 0;
    }
    if (validating || checkpointing) dp.rank0_done(validating ? "validation" : "a checkpoint", done);
    if (on_progress && dp.rank0()) on_progress(pr);
  }
  result.wall_s = seconds_since(t_start);
  return result;
}

}  // namespace vtla::train
