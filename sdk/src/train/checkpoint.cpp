// Atomic training checkpoints, `last`, pruning and resume (checkpoint.hpp).
#include "vtla/train/checkpoint.hpp"

#include <torch/serialize.h>

#include <algorithm>
#include <functional>
#include <vector>
#include <filesystem>
#include <fcntl.h>
#include <unistd.h>

#include "data/atomic_dir.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/eval/metrics.hpp"

namespace fs = std::filesystem;

namespace vtla::train {

namespace {

bool is_step_name(const std::string& s) { return !s.empty() && std::all_of(s.begin(), s.end(), ::isdigit); }

const std::vector<std::string> kPolicyCheckpointFiles = {"trainer_state.yaml", "weights.safetensors", "config.yaml",
                                                          "raw_weights.safetensors", "optimizer.pt"};

bool complete(const fs::path& dir, const std::vector<std::string>& files) {
  std::error_code ec;
  for (const auto& f : files)
    if (!fs::is_regular_file(dir / f, ec)) return false;
  return true;
}

void fsync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// The policy's state dict with its trainable weights replaced by the EMA's averages.
TensorMap ema_state(const Policy& policy, const Ema& ema) {
  TensorMap s = policy.state_dict();
  for (const auto& [name, t] : ema.shadows()) s[name] = t;
  return s;
}

}  // namespace

std::string write_step_dir(const std::string& run_dir, int64_t step, const std::function<void(const std::string&)>& fill,
                           int64_t keep) {
  const fs::path root = fs::path(run_dir) / "checkpoints";
  const fs::path final_dir = root / std::to_string(step);
  const fs::path tmp = root / (".tmp-" + std::to_string(step) + "-" + std::to_string(::getpid()));
  std::error_code ec;
  try {
    fs::create_directories(root);
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp);
    fill(tmp.string());
    // Into place in one step, also over an existing folder of the same step (data/atomic_dir.hpp).
    data::replace_dir(tmp, final_dir);
    // `last` -> <step>, replaced atomically (a new link renamed over the old).
    const fs::path link_tmp = root / (".last-" + std::to_string(::getpid()));
    fs::remove(link_tmp, ec);
    fs::create_directory_symlink(std::to_string(step), link_tmp);
    fs::rename(link_tmp, root / "last");
    fsync_dir(root);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw Error("writing checkpoint " + final_dir.string(), e.what());
  } catch (const Error& e) {
    fs::remove_all(tmp, ec);
    throw e.with_context("writing checkpoint " + final_dir.string());
  } catch (const c10::Error& e) {
    fs::remove_all(tmp, ec);
    throw Error("writing checkpoint " + final_dir.string(), e.what_without_backtrace());
  }
  // Keep the newest `keep` complete step directories.
  std::vector<int64_t> steps;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string n = entry.path().filename().string();
    if (is_step_name(n) && entry.is_directory()) steps.push_back(std::stoll(n));
  }
  std::sort(steps.rbegin(), steps.rend());
  // Each pruned folder is first renamed to a temp name, so a kill mid-removal leaves no step
  // folder with only some of its files (remove_stale_temporaries finishes the removal).
  for (size_t i = static_cast<size_t>(std::max<int64_t>(keep, 1)); i < steps.size(); ++i) {
    const fs::path doomed = root / (".tmp-" + std::to_string(steps[i]) + "-" + std::to_string(::getpid()) + "-pruned");
    fs::rename(root / std::to_string(steps[i]), doomed, ec);
    if (!ec) fs::remove_all(doomed, ec);
  }
  return final_dir.string();
}

std::optional<std::string> latest_step_dir(const std::string& run_dir, const std::vector<std::string>& required_files) {
  // The highest complete step directory, not `last`: a writer killed between renaming its step
  // into place and re-pointing `last` leaves `last` one checkpoint behind a complete newer one.
  const fs::path root = fs::path(run_dir) / "checkpoints";
  std::error_code ec;
  std::vector<int64_t> steps;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string n = entry.path().filename().string();
    if (is_step_name(n) && complete(entry.path(), required_files)) steps.push_back(std::stoll(n));
  }
  if (steps.empty()) return std::nullopt;
  return (root / std::to_string(*std::max_element(steps.begin(), steps.end()))).string();
}

std::string write_checkpoint(const std::string& run_dir, int64_t step, Policy& policy, const Ema* ema,
                             torch::optim::Optimizer& optimizer, int64_t keep) {
  return write_step_dir(run_dir, step, [&](const std::string& dir) {
    const fs::path tmp(dir);
    fs::remove(tmp);  // Policy::save creates the folder itself
    if (ema) {
      // The saved policy is the EMA: swap the averages in for the save, then the raw weights back.
      const TensorMap raw = policy.state_dict();
      TensorMap raw_copy;
      {
        torch::NoGradGuard no_grad;
        for (const auto& [k, v] : raw) raw_copy[k] = v.detach().clone();
      }
      policy.load_state_dict(ema_state(policy, *ema), true);
      try {
        policy.save(tmp.string());
      } catch (...) {
        policy.load_state_dict(raw_copy, true);
        throw;
      }
      policy.load_state_dict(raw_copy, true);
    } else {
      policy.save(tmp.string());
    }
    save_tensors((tmp / "raw_weights.safetensors").string(), policy.state_dict(), {{"format", "vtla-train-raw"}, {"step", std::to_string(step)}});
    {
      torch::serialize::OutputArchive archive;
      optimizer.save(archive);
      archive.save_to((tmp / "optimizer.pt").string());
    }
    eval::write_text_atomic((tmp / "trainer_state.yaml").string(),
                            "# Written by vtla train: resume continues after this step.\nstep: " + std::to_string(step) + "\n");
  }, keep);
}

std::optional<std::string> latest_checkpoint(const std::string& run_dir) {
  return latest_step_dir(run_dir, kPolicyCheckpointFiles);
}

int remove_stale_temporaries(const std::string& run_dir) {
  const fs::path root = fs::path(run_dir) / "checkpoints";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string n = entry.path().filename().string();
    // ".tmp-<step>-<pid>" folders, "..tmp-<step>-<pid>.tmp-..." (Policy::save's own temp inside a
    // checkpoint write) and ".last-<pid>" links.
    if (n.rfind(".tmp-", 0) == 0 || n.rfind("..tmp-", 0) == 0 || n.rfind(".last-", 0) == 0) stale.push_back(entry.path());
  }
  int removed = 0;
  for (const fs::path& p : stale) removed += fs::remove_all(p, ec) > 0 ? 1 : 0;
  return removed;
}

int64_t read_checkpoint(const std::string& dir, Policy& policy, Ema* ema, torch::optim::Optimizer& optimizer) {
  const fs::path d(dir);
  if (!complete(d, kPolicyCheckpointFiles)) throw Error(dir, "not a complete training checkpoint (needs trainer_state.yaml, weights.safetensors, "
                                     "raw_weights.safetensors, optimizer.pt)");
  const ConfigNode state = load_config((d / "trainer_state.yaml").string());
  const int64_t step = state.at("step").as_int();
  const std::string raw = (d / "raw_weights.safetensors").string();
  try {
    policy.load_state_dict(load_tensors(raw), true);
  } catch (const Error& e) {
    throw e.with_context(raw);
  }
  if (ema) {
    const std::string w = (d / "weights.safetensors").string();
    try {
      ema->load(load_tensors(w));
    } catch (const Error& e) {
      throw e.with_context(w);
    }
  }
  const std::string opt = (d / "optimizer.pt").string();
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(opt);
    optimizer.load(archive);
  } catch (const c10::Error& e) {
    throw Error(opt, std::string("cannot restore the optimiser state: ") + e.what_without_backtrace());
  }
  return step;
}

}  // namespace vtla::train
