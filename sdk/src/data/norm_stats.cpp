// Normalisation statistics: accumulation (Welford, double precision) and the safetensors file.
#include "vtla/data/norm_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"

namespace vtla {

StatsAccumulator::StatsAccumulator(size_t dims)
    : dims_(dims), mean_(dims, 0.0), m2_(dims, 0.0),
      min_(dims, std::numeric_limits<double>::infinity()), max_(dims, -std::numeric_limits<double>::infinity()) {}

void StatsAccumulator::add(const float* row) {
  ++n_;
  const double n = static_cast<double>(n_);
  for (size_t d = 0; d < dims_; ++d) {
    const double x = row[d];
    const double delta = x - mean_[d];
    mean_[d] += delta / n;
    m2_[d] += delta * (x - mean_[d]);
    min_[d] = std::min(min_[d], x);
    max_[d] = std::max(max_[d], x);
  }
}

DimStats StatsAccumulator::finish() const {
  if (n_ == 0) throw Error("normalisation statistics", "no samples were added");
  DimStats s;
  for (size_t d = 0; d < dims_; ++d) {
    s.mean.push_back(static_cast<float>(mean_[d]));
    s.std.push_back(static_cast<float>(std::sqrt(m2_[d] / static_cast<double>(n_))));  // population std
    s.min.push_back(static_cast<float>(min_[d]));
    s.max.push_back(static_cast<float>(max_[d]));
  }
  return s;
}

namespace {

constexpr const char* kFormat = "vtla-norm-stats";

void add_views(std::vector<SafetensorsTensorView>& out, const std::string& group, const DimStats& s) {
  const int64_t D = static_cast<int64_t>(s.dims());
  const std::pair<const char*, const std::vector<float>*> parts[] = {
      {"mean", &s.mean}, {"std", &s.std}, {"min", &s.min}, {"max", &s.max}};
  for (const auto& [name, vec] : parts) {
    if (static_cast<int64_t>(vec->size()) != D)
      throw Error(group, std::string(name) + " has " + std::to_string(vec->size()) + " entries, mean has " + std::to_string(D));
    out.push_back({group + "." + name, StDtype::F32, {D}, vec->data(), vec->size() * sizeof(float)});
  }
}

DimStats read_group(const SafetensorsFile& file, const std::string& group) {
  DimStats s;
  std::pair<const char*, std::vector<float>*> parts[] = {{"mean", &s.mean}, {"std", &s.std}, {"min", &s.min}, {"max", &s.max}};
  int64_t dims = -1;
  for (auto& [name, vec] : parts) {
    const std::string full = group + "." + name;
    const SafetensorsEntry& e = file.at(full);
    if (e.dtype != StDtype::F32) throw Error(file.path(), full + ": expected F32, got " + dtype_name(e.dtype));
    if (e.shape.size() != 1) throw Error(file.path(), full + ": expected shape [D], got " + shape_string(e.shape));
    if (dims >= 0 && e.shape[0] != dims)
      throw Error(file.path(), full + ": has " + std::to_string(e.shape[0]) + " dims, " + group + ".mean has " + std::to_string(dims));
    dims = e.shape[0];
    vec->resize(static_cast<size_t>(dims));
    if (dims > 0) std::memcpy(vec->data(), e.data, e.nbytes());
  }
  return s;
}

}  // namespace

void NormStats::save(const std::string& path) const {
  std::vector<SafetensorsTensorView> views;
  try {
    add_views(views, "state", state);
    add_views(views, "actions", actions);
  } catch (const Error& e) {
    throw e.with_context(path);
  }
  write_safetensors(path, views, {{"format", kFormat}, {"version", "1"}, {"count", std::to_string(count)}});
}

NormStats NormStats::load(const std::string& path) {
  SafetensorsFile file = SafetensorsFile::open(path);
  const auto& meta = file.metadata();
  auto it = meta.find("format");
  if (it == meta.end() || it->second != kFormat)
    throw Error(path, std::string("not a normalisation statistics file (metadata format != '") + kFormat + "')");
  NormStats s;
  s.state = read_group(file, "state");
  s.actions = read_group(file, "actions");
  auto c = meta.find("count");
  if (c != meta.end()) {
    try {
      s.count = std::stoll(c->second);
    } catch (const std::exception&) {
      throw Error(path, "metadata count '" + c->second + "' is not an integer");
    }
  }
  return s;
}

}  // namespace vtla
