#pragma once
// A run directory's record of what it trains (docs/training.md, "Run directory"): config.yaml (the
// resolved variant with the recipe's defaults filled in) and run.yaml (data files, seed,
// random_init). A new run refuses a directory that already holds one; --resume refuses one whose
// record differs from the command's, naming the differing keys. Only train.steps may change on
// resume (to extend a run).
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/export.hpp"
#include "vtla/train/trainer.hpp"

namespace vtla::train {

struct VTLA_API RunConfig {
  ConfigNode config;  // config.yaml
  ConfigNode run;     // run.yaml
};

VTLA_API RunConfig make_run_config(const ConfigNode& variant, const ConfigNode& train_block, const TrainOptions& options);

// Creates `dir` (or checks it, resuming). Errors name the directory: not creatable or writable,
// already holding another run, a differing record. Writes nothing into it.
VTLA_API void prepare_run_dir(const std::string& dir, const RunConfig& record, bool resume);
// Writes config.yaml and run.yaml atomically: once the data has been checked, so that a command
// refused for its data leaves no run behind.
VTLA_API void write_run_record(const std::string& dir, const RunConfig& record);

// Dotted paths where two configs differ ("train.schedule.peak_lr", "policy.encoders.2").
VTLA_API std::vector<std::string> differing_keys(const ConfigNode& a, const ConfigNode& b, const std::string& prefix = "");

}  // namespace vtla::train
