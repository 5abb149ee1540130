// The run directory's record and its checks (run_config.hpp).
#include "vtla/train/run_config.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "vtla/core/error.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/train/recipe.hpp"

namespace fs = std::filesystem;

namespace vtla::train {

std::vector<std::string> differing_keys(const ConfigNode& a, const ConfigNode& b, const std::string& prefix) {
  if (a.is_map() && b.is_map()) {
    std::vector<std::string> out;
    for (const auto& k : a.keys()) {
      const std::string path = prefix.empty() ? k : prefix + "." + k;
      if (!b.has(k)) out.push_back(path);
      else {
        auto sub = differing_keys(a.at(k), b.at(k), path);
        out.insert(out.end(), sub.begin(), sub.end());
      }
    }
    for (const auto& k : b.keys())
      if (!a.has(k)) out.push_back(prefix.empty() ? k : prefix + "." + k);
    return out;
  }
  if (a.is_sequence() && b.is_sequence() && a.size() == b.size()) {
    std::vector<std::string> out;
    for (size_t i = 0; i < a.size(); ++i) {
      auto sub = differing_keys(a[i], b[i], prefix + "." + std::to_string(i));
      out.insert(out.end(), sub.begin(), sub.end());
    }
    return out;
  }
  if (a == b) return {};
  return {prefix.empty() ? "(the whole config)" : prefix};
}

RunConfig make_run_config(const ConfigNode& variant, const ConfigNode& train_block, const TrainOptions& o) {
  RunConfig r;
  r.config = variant;
  r.config.set("train", TrainRecipe::checked(train_block));
  r.run = ConfigNode::map();
  ConfigNode data = ConfigNode::sequence();
  for (const std::string& d : o.data) data.push_back(ConfigNode::scalar(fs::absolute(d).lexically_normal().string()));
  r.run.set("data", data);
  r.run.set("seed", ConfigNode::scalar(std::to_string(o.seed)));
  r.run.set("random_init", ConfigNode::scalar(o.random_init ? "true" : "false"));
  return r;
}

void prepare_run_dir(const std::string& dir, const RunConfig& record, bool resume) {
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec || !fs::is_directory(root)) throw Error(dir, "cannot create the run directory (" + ec.message() + ")");
  if (::access(root.c_str(), W_OK) != 0) throw Error(dir, "the run directory is not writable");
  const fs::path config = root / "config.yaml", run = root / "run.yaml";
  if (fs::exists(config, ec)) {
    if (!resume)
      throw Error(dir, "already holds a training run (config.yaml): continue it with --resume, or give another --out");
    std::vector<std::string> diff;
    bool steps_changed = false;
    for (const auto& [file, mine] : {std::pair{config, &record.config}, std::pair{run, &record.run}}) {
      ConfigNode stored;
      try {
        stored = parse_yaml([&] {
          std::ifstream in(file);
          return std::string(std::istreambuf_iterator<char>(in), {});
        }(), file.string());
      } catch (const Error& e) {
        throw e.with_context("resuming " + dir);
      }
      for (const auto& k : differing_keys(stored, parse_yaml(to_yaml(*mine), file.string())))
        if (k == "train.steps") steps_changed = true;
        else diff.push_back(k);
    }
    if (!diff.empty()) {
      std::string list;
      for (size_t i = 0; i < diff.size() && i < 12; ++i) list += (i ? ", " : "") + diff[i];
      if (diff.size() > 12) list += ", ... (" + std::to_string(diff.size()) + " in all)";
      throw Error(dir, "--resume: this command's config differs from the run's at " + list +
                           " (only train.steps may change; start a new run with another --out)");
    }
    // A cosine decay that follows train.steps would change under the steps already taken.
    const ConfigNode* train = record.config.find("train");
    const ConfigNode* schedule = train ? train->find("schedule") : nullptr;
    const ConfigNode* decay = schedule ? schedule->find("decay_steps") : nullptr;
    const ConfigNode* type = schedule ? schedule->find("type") : nullptr;
    if (steps_changed && (!type || type->as_string() == "cosine") && (!decay || decay->as_int() == 0))
      throw Error(dir, "--resume with another train.steps: the run's train.schedule.decay_steps is 0, so its cosine decay "
                       "follows train.steps and the schedule of the steps already taken would change (start a new run "
                       "with an explicit decay_steps to extend runs later)");
  }
}

void write_run_record(const std::string& dir, const RunConfig& record) {
  const fs::path root(dir);
  eval::write_text_atomic((root / "config.yaml").string(), "# Written by vtla train: the resolved variant this run trains.\n" + to_yaml(record.config));
  eval::write_text_atomic((root / "run.yaml").string(), "# Written by vtla train: the run's data and seed.\n" + to_yaml(record.run));
}

}  // namespace vtla::train
