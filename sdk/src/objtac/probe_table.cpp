// The linear-probe table: probe.csv rows, the probe.md table, merging encoders into one folder
// (vtla/objtac/probe_table.hpp).
#include "vtla/objtac/probe_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "vtla/core/error.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/eval/t_interval.hpp"

namespace vtla {

namespace fs = std::filesystem;

namespace {

const char* const kHeader = "encoder,target,split,seed,accuracy,chance,n_train,n_test";

std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// One CSV line into fields (RFC 4180 quoting; no newlines inside fields).
std::vector<std::string> split_csv(const std::string& line, const std::string& where) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  if (quoted) throw Error(where, "unterminated quote");
  return out;
}

double number(const std::string& s, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || errno != 0 || *end != '\0' || !std::isfinite(v)) throw Error(where, "'" + s + "' is not a number");
  return v;
}

uint64_t count(const std::string& s, const std::string& where) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    throw Error(where, "'" + s + "' is not a non-negative integer");
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno != 0) throw Error(where, "'" + s + "' is out of range");
  return v;
}

std::string format(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}

std::string cell(const std::vector<double>& values) {
  if (values.empty()) return "—";
  const eval::TInterval t = eval::mean_t_interval(values);
  char b[64];
  std::snprintf(b, sizeof b, "%.1f ± %.1f", 100 * t.mean, 100 * t.half_width);
  return b;
}

const char* const kTargets[] = {"material", "roughness", "hardness"};

}  // namespace

std::string encoder_probe_csv(const std::vector<EncoderProbeRow>& rows) {
  std::ostringstream os;
  os << kHeader << "\n";
  for (const EncoderProbeRow& r : rows)
    os << field(r.encoder) << ',' << field(r.target) << ',' << r.split << ',' << r.seed << ',' << format(r.accuracy) << ','
       << format(r.chance) << ',' << r.n_train << ',' << r.n_test << "\n";
  return os.str();
}

std::vector<EncoderProbeRow> parse_encoder_probe_csv(const std::string& text, const std::string& where) {
  std::istringstream is(text);
  std::string line;
  std::vector<EncoderProbeRow> out;
  int n = 0;
  while (std::getline(is, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = where + ":" + std::to_string(n);
    if (n == 1) {
      if (line != kHeader) throw Error(at, "expected the header '" + std::string(kHeader) + "'");
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv(line, at);
    if (f.size() != 8) throw Error(at, "expected 8 fields, got " + std::to_string(f.size()));
    EncoderProbeRow r;
    r.encoder = f[0];
    r.target = f[1];
    if (r.encoder.empty() || r.target.empty()) throw Error(at, "empty encoder or target");
    r.split = static_cast<int>(count(f[2], at + " (split)"));
    r.seed = count(f[3], at + " (seed)");
    r.accuracy = number(f[4], at + " (accuracy)");
    r.chance = number(f[5], at + " (chance)");
    r.n_train = count(f[6], at + " (n_train)");
    r.n_test = count(f[7], at + " (n_test)");
    out.push_back(std::move(r));
  }
  if (n == 0) throw Error(where, "empty file (expected the header '" + std::string(kHeader) + "')");
  return out;
}

std::string encoder_probe_markdown(const std::vector<EncoderProbeRow>& rows) {
  std::vector<std::string> encoders;  // first-seen order
  std::map<std::string, std::map<std::string, std::vector<double>>> acc;  // encoder -> target -> per split
  std::map<std::string, std::map<uint64_t, double>> chance;             // target -> seed -> chance
  std::set<size_t> splits;
  for (const EncoderProbeRow& r : rows) {
    if (!acc.count(r.encoder)) encoders.push_back(r.encoder);
    acc[r.encoder][r.target].push_back(r.accuracy);
    chance[r.target].emplace(r.seed, r.chance);
  }
  for (const auto& [e, by_target] : acc)
    for (const auto& [t, v] : by_target) splits.insert(v.size());
  std::ostringstream os;
  os << "# Linear probe: frozen tactile encoders on ObjTac\n\n";
  os << "Accuracy per sample (%) of a linear layer on each encoder's frozen pooled features, mean ± 95% "
        "confidence interval (Student's t) over ";
  if (splits.size() == 1) os << *splits.begin() << " splits";
  else os << "the splits (counts differ per encoder; see probe.csv)";
  os << ". Chance: each split's train majority class scored on its test side. Raw rows: probe.csv.\n\n";
  os << "| Encoder | Material | Roughness | Hardness |\n|---|---|---|---|\n";
  for (const std::string& e : encoders) {
    os << "| " << e;
    for (const char* t : kTargets) os << " | " << cell(acc[e].count(t) ? acc[e][t] : std::vector<double>{});
    os << " |\n";
  }
  os << "| chance (majority)";
  for (const char* t : kTargets) {
    std::vector<double> v;
    for (const auto& [seed, c] : chance[t]) v.push_back(c);
    os << " | " << cell(v);
  }
  os << " |\n";
  return os.str();
}

std::vector<EncoderProbeRow> merge_encoder_probe_rows(const std::vector<EncoderProbeRow>& existing,
                                                     const std::vector<EncoderProbeRow>& rows) {
  std::set<std::string> replaced;
  for (const EncoderProbeRow& r : rows) replaced.insert(r.encoder);
  std::vector<EncoderProbeRow> out;
  bool placed = false;
  auto place = [&] {
    if (!placed) out.insert(out.end(), rows.begin(), rows.end());
    placed = true;
  };
  for (const EncoderProbeRow& r : existing) {
    if (replaced.count(r.encoder)) place();  // the new rows take the old ones' place
    else out.push_back(r);
  }
  place();
  return out;
}

std::vector<EncoderProbeRow> write_encoder_probe(const std::string& dir, const std::vector<EncoderProbeRow>& rows) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw Error(dir, "cannot create the output folder");
  const std::string csv = (fs::path(dir) / "probe.csv").string();
  std::vector<EncoderProbeRow> existing;
  if (fs::exists(csv, ec)) {
    std::ifstream is(csv, std::ios::binary);
    if (!is) throw Error(csv, "cannot read");
    std::ostringstream text;
    text << is.rdbuf();
    existing = parse_encoder_probe_csv(text.str(), csv);
  }
  const std::vector<EncoderProbeRow> all = merge_encoder_probe_rows(existing, rows);
  eval::write_text_atomic(csv, encoder_probe_csv(all));
  eval::write_text_atomic((fs::path(dir) / "probe.md").string(), encoder_probe_markdown(all));
  return all;
}

}  // namespace vtla
