// The shared run machinery of the representation-learning stages (stage_run.hpp).
#include "vtla/pretrain/stage_run.hpp"
#include "train/data_parallel.hpp"

#include <torch/serialize.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/train/batch_sampler.hpp"
#include "vtla/train/checkpoint.hpp"
#include "vtla/train/optimizer.hpp"
#include "vtla/train/run_config.hpp"

namespace fs = std::filesystem;

namespace vtla::pretrain {

namespace {

const std::vector<std::string> kStageCheckpointFiles = {"stage_state.yaml", "weights.safetensors", "optimizer.pt"};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

ConfigNode scalar(const std::string& v) { return ConfigNode::scalar(v); }

// Rank r's contiguous part [r n / w, (r + 1) n / w) of a global batch.
template <typename T>
std::vector<T> slice_of(const std::vector<T>& global, int rank, int world) {
  const size_t n = global.size(), w = static_cast<size_t>(world), r = static_cast<size_t>(rank);
  return {global.begin() + static_cast<std::ptrdiff_t>(r * n / w), global.begin() + static_cast<std::ptrdiff_t>((r + 1) * n / w)};
}

}  // namespace

StageRun::StageRun(const StageOptions& options, std::string stage, std::vector<std::string> extra_columns,
                   StageProgressFn progress)
    : options_(options), stage_(std::move(stage)), progress_(std::move(progress)), extra_columns_(std::move(extra_columns)) {
  if (options_.out.empty()) throw Error("vtla " + stage_, "needs --out (the weights directory)");
  config_path_ = options_.config;
  std::vector<std::string> overrides = options_.overrides;
  if (options_.steps > 0) overrides.push_back("train.steps=" + std::to_string(options_.steps));
  if (options_.batch > 0) overrides.push_back("train.batch=" + std::to_string(options_.batch));
  config_ = load_variant(config_path_, options_.scale, overrides);
  const ConfigNode* train = config_.find("train");
  if (!train) throw Error(config_path_, "has no 'train:' block (the stage's recipe)");
  recipe_ = train::TrainRecipe::from_config(*train);
  config_.set("train", train::TrainRecipe::checked(*train));
  if (!config_.find("pretrain")) throw Error(config_path_, "has no 'pretrain:' block (the stage's encoders)");
  int threads = options_.threads;
  if (threads <= 0)
    if (const ConfigNode* rt = config_.find("runtime"))
      if (const ConfigNode* t = rt->find("threads")) threads = static_cast<int>(t->as_int());
  set_threads(threads > 0 ? threads : 1);
  run_dir_ = options_.run_dir.empty() ? (fs::path(options_.out) / "runs" / stage_).string() : options_.run_dir;
  train::BatchSampler::check_world(recipe_.batch, world());
  dp_ = std::make_unique<train::DataParallel>(options_.distributed);
  if (!rank0()) progress_ = {};  // rank 0 reports for the job
}

StageRun::~StageRun() = default;

const ConfigNode& StageRun::block(const std::string& key) const {
  const ConfigNode* b = config_.at("pretrain").find(key);
  if (!b || b->is_null()) throw Error(config_path_, "pretrain." + key + " is missing (the " + stage_ + " stage needs it)");
  return *b;
}

void StageRun::add_module(const std::string& name, std::shared_ptr<torch::nn::Module> module, bool trainable) {
  modules_.push_back({name, std::move(module), trainable});
}

void StageRun::add_parameter(const std::string& name, torch::Tensor parameter) {
  free_params_.emplace_back(name, parameter.requires_grad_(true));
}

TensorMap StageRun::state(const std::string& module) const {
  TensorMap out;
  torch::NoGradGuard no_grad;
  for (const auto& e : modules_) {
    if (!module.empty() && e.name != module) continue;
    const std::string prefix = module.empty() ? e.name + "." : "";
    for (const auto& p : e.module->named_parameters(true)) out[prefix + p.key()] = p.value().detach().clone();
    for (const auto& b : e.module->named_buffers(true)) out[prefix + b.key()] = b.value().detach().clone();
  }
  if (module.empty())
    for (const auto& [n, p] : free_params_) out[n] = p.detach().clone();
  return out;
}

int64_t StageRun::begin() {
  train::RunConfig record;
  record.config = config_;
  record.run = ConfigNode::map();
  ConfigNode data = ConfigNode::sequence();
  for (const auto& d : options_.data) data.push_back(scalar(d));
  record.run.set("stage", scalar(stage_));
  record.run.set("data", data);
  if (!options_.demos.empty()) {
    ConfigNode demos = ConfigNode::sequence();
    for (const auto& d : options_.demos) demos.push_back(scalar(d));
    record.run.set("demos", demos);
  }
  record.run.set("init", scalar(options_.init.empty() ? "default" : options_.init));
  record.run.set("seed", scalar(std::to_string(options_.seed)));
  if (rank0()) {  // the other ranks read the run directory rank 0 prepared (a shared file system)
    train::prepare_run_dir(run_dir_, record, options_.resume);
    train::write_run_record(run_dir_, record);
  }

  // AdamW: no weight decay on 1-D parameters (norms, biases, embeddings rows are 2-D and decay, as
  // open_clip), the free temperatures, and names the recipe lists.
  train::ParamGroups groups;
  for (const auto& e : modules_) {
    if (!e.trainable) {
      for (auto& p : e.module->parameters(true)) p.requires_grad_(false);
      continue;
    }
    for (const auto& p : e.module->named_parameters(true)) {
      if (!p.value().requires_grad()) continue;
      bool no_decay = p.value().dim() <= 1;
      for (const auto& frag : recipe_.optimizer.no_decay) no_decay = no_decay || p.key().find(frag) != std::string::npos;
      (no_decay ? groups.no_decay : groups.decay).emplace_back(e.name + "." + p.key(), p.value());
    }
  }
  for (const auto& [n, p] : free_params_) groups.no_decay.emplace_back(n, p);
  trainable_ = groups.trainable();
  if (trainable_.empty()) throw Error("vtla " + stage_, "nothing to train (every module is frozen)");
  optimizer_ = train::make_optimizer(groups, recipe_.optimizer, recipe_.schedule.at(0));

  if (rank0()) train::remove_stale_temporaries(run_dir_);
  // Joining waits for every rank, so rank 0 has prepared the run directory when the others read it;
  // every rank takes rank 0's initial weights, then a resumed run's checkpoint.
  {
    torch::NoGradGuard no_grad;
    dp_->connect(all_tensors());
  }
  int64_t step0 = 0;
  if (options_.resume)
    if (const auto last = train::latest_step_dir(run_dir_, kStageCheckpointFiles)) {
      const fs::path d(*last);
      const ConfigNode st = load_config((d / "stage_state.yaml").string());
      step0 = st.at("step").as_int();
      const std::string w = (d / "weights.safetensors").string();
      const TensorMap saved = load_tensors(w);
      torch::NoGradGuard no_grad;
      auto restore = [&](const std::string& name, torch::Tensor& t) {
        auto it = saved.find(name);
        if (it == saved.end() || it->second.sizes() != t.sizes())
          throw Error(w, "checkpoint tensor '" + name + "' is missing or has another shape (resuming " + run_dir_ + ")");
        t.copy_(it->second);
      };
      for (auto& e : modules_) {
        for (auto& p : e.module->named_parameters(true)) restore(e.name + "." + p.key(), p.value());
        for (auto& b : e.module->named_buffers(true)) restore(e.name + "." + b.key(), b.value());
      }
      for (auto& [n, p] : free_params_) restore(n, p);
      const std::string opt = (d / "optimizer.pt").string();
      try {
        torch::serialize::InputArchive archive;
        archive.load_from(opt);
        optimizer_->load(archive);
      } catch (const c10::Error& e) {
        throw Error(opt, std::string("cannot restore the optimiser state: ") + e.what_without_backtrace());
      }
    }
  dp_->check_same_step(step0);
  if (rank0())
    log_ = std::make_unique<train::MetricsLog>((fs::path(run_dir_) / "metrics.csv").string(), options_.resume ? step0 : -1,
                                               extra_columns_);
  for (auto& e : modules_) e.module->train(e.trainable);
  step_started_ = std::chrono::steady_clock::now();
  return step0;
}

double StageRun::step(int64_t step, const torch::Tensor& loss, const std::function<void()>& after) {
  const double lr = recipe_.schedule.at(step);
  last_lr_ = lr;
  train::set_learning_rate(*optimizer_, lr);
  const double value = loss.item<double>();
  if (!std::isfinite(value))
    throw Error("vtla " + stage_, "the loss is " + std::to_string(value) + " at step " + std::to_string(step) +
                                      " (checkpoints up to the last one are kept; lower the learning rate?)");
  optimizer_->zero_grad();
  loss.backward();
  dp_->average_gradients(trainable_, step);  // every gradient becomes its mean over the ranks, before clipping sees it
  const double norm = train::clip_grad_norm(trainable_, recipe_.clip_grad_norm);
  if (!std::isfinite(norm))
    throw Error("vtla " + stage_, "a gradient is not finite at step " + std::to_string(step));
  optimizer_->step();
  if (after) {
    torch::NoGradGuard no_grad;
    after();
  }
  return norm;
}

bool StageRun::validating(int64_t step) const {
  const int64_t done = step + 1;
  return done == recipe_.steps || (recipe_.val_every > 0 && done % recipe_.val_every == 0);
}

void StageRun::write_checkpoint(int64_t done) {
  const TensorMap weights = state();
  const std::string dir = train::write_step_dir(run_dir_, done, [&](const std::string& tmp) {
    save_tensors((fs::path(tmp) / "weights.safetensors").string(), weights, {{"format", "vtla-stage"}, {"stage", stage_}});
    torch::serialize::OutputArchive archive;
    optimizer_->save(archive);
    archive.save_to((fs::path(tmp) / "optimizer.pt").string());
    eval::write_text_atomic((fs::path(tmp) / "stage_state.yaml").string(),
                            "# Written by vtla " + stage_ + ": --resume continues after this step.\nstep: " + std::to_string(done) + "\n");
  }, recipe_.keep_checkpoints);
  if (progress_) {
    StageProgress p;
    p.step = done, p.steps = recipe_.steps, p.event = "checkpoint " + dir;
    progress_(p);
  }
}

void StageRun::end_step(int64_t step, double loss, double grad_norm, int64_t samples, double val_loss,
                        const std::vector<double>& extra) {
  const int64_t done = step + 1;
  window_s_ += seconds_since(step_started_);
  window_samples_ += samples;
  const double rate = window_s_ > 0 ? static_cast<double>(window_samples_) / window_s_ : 0;
  if (rank0() && (done % recipe_.log_every == 0 || done == recipe_.steps || val_loss >= 0)) {
    train::MetricsRow row;
    row.step = done, row.loss = loss, row.val_loss = val_loss, row.lr = last_lr_, row.grad_norm = grad_norm;
    row.samples_per_s = rate, row.extra = extra;
    log_->append(row);
    log_->plot((fs::path(run_dir_) / "loss.png").string());
    window_s_ = 0, window_samples_ = 0;
  }
  if (done % recipe_.checkpoint_every == 0 || done == recipe_.steps) {
    if (rank0()) write_checkpoint(done);
    rank0_done("the checkpoint", step);
  }
  if (progress_) {
    StageProgress p;
    p.step = done, p.steps = recipe_.steps, p.loss = loss, p.lr = last_lr_, p.samples_per_s = rate;
    progress_(p);
  }
  step_started_ = std::chrono::steady_clock::now();
}

std::vector<torch::Tensor> StageRun::all_tensors() {
  std::vector<torch::Tensor> out;
  for (auto& e : modules_) {
    for (auto& p : e.module->named_parameters(true)) out.push_back(p.value());
    for (auto& b : e.module->named_buffers(true)) out.push_back(b.value());
  }
  for (auto& [n, p] : free_params_) out.push_back(p);
  return out;
}

std::vector<int64_t> StageRun::local(const std::vector<int64_t>& global) const { return slice_of(global, rank(), world()); }

std::vector<std::string> StageRun::local(const std::vector<std::string>& global) const {
  return slice_of(global, rank(), world());
}

train::ProcessGroup* StageRun::group() const noexcept { return dp_->group(); }

double StageRun::mean(double local_value, int64_t step) { return dp_->mean(local_value, step); }

void StageRun::rank0_done(const std::string& what, int64_t step) { dp_->rank0_done(what, step); }

}  // namespace vtla::pretrain
