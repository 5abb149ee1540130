#pragma once
// RUN_DIR/metrics.csv and its loss-curve picture (docs/training.md, "Logs"). One row per logged
// step: step, epoch, loss, val_loss (empty when not measured at that step), lr, grad_norm,
// samples_per_s, data_wait_fraction, eval_success_rate (empty unless --eval-task rolled out that step's
// checkpoint). The file is rewritten atomically at every append, so a
// killed run never leaves a torn row; a resumed run first drops the rows after its checkpoint.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::train {

struct VTLA_API MetricsRow {
  int64_t step = 0, epoch = 0;
  double loss = 0, val_loss = -1;  // val_loss < 0: not measured
  double lr = 0, grad_norm = 0, samples_per_s = 0, data_wait_fraction = 0;
  double eval_success_rate = -1;   // < 0: not evaluated
  std::vector<double> extra;       // the log's extra columns, in order; NaN (or absent): not measured
};

class VTLA_API MetricsLog {
 public:
  // Reads an existing file (a resume) keeping its rows up to `keep_through_step`; -1 starts empty.
  // `extra_columns` follow the fixed ones (the representation-learning stages log their loss
  // terms and retrieval accuracies there).
  MetricsLog(std::string csv_path, int64_t keep_through_step, std::vector<std::string> extra_columns = {});
  void append(const MetricsRow& row);
  const std::vector<MetricsRow>& rows() const noexcept { return rows_; }
  // Training and validation loss against the step, log-scaled, as a PNG (atomically).
  void plot(const std::string& png_path) const;

 private:
  void write() const;
  std::string header() const;
  std::string path_;
  std::vector<std::string> extra_columns_;
  std::vector<MetricsRow> rows_;
};

}  // namespace vtla::train
