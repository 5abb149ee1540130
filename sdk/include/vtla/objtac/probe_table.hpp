#pragma once
// The linear-probe table (`vtla probe`, docs/representations.md "Linear probe"): raw rows, one per
// encoder, target and split, kept in probe.csv; probe.md is rebuilt from all of them, so probing
// one encoder after another into the same folder builds the paper's Table 2. Plain C++.
//
//   probe.csv: encoder,target,split,seed,accuracy,chance,n_train,n_test
//   probe.md:  | Encoder | Material | Roughness | Hardness |  (mean ± 95% CI in %, Student's t over
//              the splits), one row per encoder in first-probed order, then the chance row.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API EncoderProbeRow {
  std::string encoder;   // "scratch", "clip", ... or a weights file's stem
  std::string target;    // material | roughness | hardness
  int split = 0;         // 0 .. splits-1
  uint64_t seed = 0;     // the split's (and the probe's shuffle) seed: seed + split
  double accuracy = 0.0; // per sample on the test side, in [0, 1]
  double chance = 0.0;   // the train side's majority class scored on the test side
  size_t n_train = 0, n_test = 0;  // samples
};

// The CSV text (header line, then the rows; a field with a comma or quote is quoted).
VTLA_API std::string encoder_probe_csv(const std::vector<EncoderProbeRow>& rows);
// Parses what encoder_probe_csv writes; errors name `where` and the line.
VTLA_API std::vector<EncoderProbeRow> parse_encoder_probe_csv(const std::string& text, const std::string& where);
// The markdown table. The chance row pools each target's chance over the distinct split seeds.
VTLA_API std::string encoder_probe_markdown(const std::vector<EncoderProbeRow>& rows);
// `existing` with every row of the encoders in `rows` replaced by `rows` (an encoder probed again
// keeps its place in the order; a new one is appended).
VTLA_API std::vector<EncoderProbeRow> merge_encoder_probe_rows(const std::vector<EncoderProbeRow>& existing,
                                                              const std::vector<EncoderProbeRow>& rows);
// Creates `dir` if needed, merges `rows` into <dir>/probe.csv (read when present) and writes it and
// <dir>/probe.md atomically. Returns all rows.
VTLA_API std::vector<EncoderProbeRow> write_encoder_probe(const std::string& dir, const std::vector<EncoderProbeRow>& rows);

}  // namespace vtla
