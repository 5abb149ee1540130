// ConfigNode: the config tree with provenance, its accessors and typed conversions. Every failed
// conversion is a vtla::Error "file:line:col: key 'k': expected T, got X" (see config_detail.hpp
// for how the prefix and the "got" part are worded).
#include <algorithm>

#include "config_detail.hpp"
#include "vtla/core/error.hpp"

namespace vtla {

using detail::describe;
using detail::where;

std::string SourceLoc::str() const {
  if (line <= 0) return file;
  std::string out = file + ":" + std::to_string(line);
  if (column > 0) out += ":" + std::to_string(column);
  return out;
}

namespace {

const std::vector<std::pair<std::string, ConfigNode>> kNoItems;
const std::vector<ConfigNode> kNoElements;

[[noreturn]] void fail_expected(const ConfigNode& node, const std::string& expected, const std::string& detail = "") {
  throw Error(where(node) + "expected " + expected + ", got " + describe(node) + detail);
}

}  // namespace

ConfigNode::ConfigNode() = default;

ConfigNode ConfigNode::scalar(std::string value, SourceLoc loc, bool quoted) {
  ConfigNode n;
  n.kind_ = Kind::Scalar;
  n.scalar_ = std::move(value);
  n.quoted_ = quoted;
  n.loc_ = std::move(loc);
  return n;
}

ConfigNode ConfigNode::sequence(SourceLoc loc) {
  ConfigNode n;
  n.kind_ = Kind::Sequence;
  n.loc_ = std::move(loc);
  return n;
}

ConfigNode ConfigNode::map(SourceLoc loc) {
  ConfigNode n;
  n.kind_ = Kind::Map;
  n.loc_ = std::move(loc);
  return n;
}

ConfigNode ConfigNode::null(SourceLoc loc) {
  ConfigNode n;
  n.loc_ = std::move(loc);
  return n;
}

// ---- Map access ----

bool ConfigNode::has(const std::string& key) const { return find(key) != nullptr; }

const ConfigNode* ConfigNode::find(const std::string& key) const {
  if (kind_ != Kind::Map) return nullptr;
  for (const auto& [k, v] : map_)
    if (k == key) return &v;
  return nullptr;
}

ConfigNode* ConfigNode::find(const std::string& key) {
  return const_cast<ConfigNode*>(static_cast<const ConfigNode*>(this)->find(key));
}

const ConfigNode& ConfigNode::at(const std::string& key) const {
  if (kind_ != Kind::Map) fail_expected(*this, "a map with key '" + key + "'");
  if (const ConfigNode* v = find(key)) return *v;
  const std::string loc = loc_.str();
  throw Error((loc.empty() ? "" : loc + ": ") + "missing key '" + key + "'" + (key_.empty() ? "" : " in '" + key_ + "'"));
}

ConfigNode& ConfigNode::at(const std::string& key) {
  return const_cast<ConfigNode&>(static_cast<const ConfigNode*>(this)->at(key));
}

ConfigNode& ConfigNode::set(const std::string& key, ConfigNode value) {
  SourceLoc key_loc = value.loc();
  return set(key, std::move(value), std::move(key_loc));
}

ConfigNode& ConfigNode::set(const std::string& key, ConfigNode value, SourceLoc key_loc) {
  if (kind_ == Kind::Null) kind_ = Kind::Map;  // a Null node grows into a map on first set
  if (kind_ != Kind::Map) fail_expected(*this, "a map to set key '" + key + "' in");
  ConfigNodeBuilder::relabel(value, key);
  for (size_t i = 0; i < map_.size(); ++i) {
    if (map_[i].first == key) {
      map_[i].second = std::move(value);
      key_locs_[i] = std::move(key_loc);
      return map_[i].second;
    }
  }
  map_.emplace_back(key, std::move(value));
  key_locs_.push_back(std::move(key_loc));
  return map_.back().second;
}

bool ConfigNode::erase(const std::string& key) {
  for (size_t i = 0; i < map_.size(); ++i) {
    if (map_[i].first == key) {
      map_.erase(map_.begin() + static_cast<std::ptrdiff_t>(i));
      key_locs_.erase(key_locs_.begin() + static_cast<std::ptrdiff_t>(i));
      return true;
    }
  }
  return false;
}

const std::vector<std::pair<std::string, ConfigNode>>& ConfigNode::items() const {
  return kind_ == Kind::Map ? map_ : kNoItems;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : items()) out.push_back(kv.first);
  return out;
}

SourceLoc ConfigNode::key_loc(const std::string& key) const {
  for (size_t i = 0; i < map_.size() && kind_ == Kind::Map; ++i)
    if (map_[i].first == key) return key_locs_[i].file.empty() ? map_[i].second.loc() : key_locs_[i];
  return loc_;
}

// ---- Sequence access ----

size_t ConfigNode::size() const noexcept {
  if (kind_ == Kind::Map) return map_.size();
  if (kind_ == Kind::Sequence) return seq_.size();
  return 0;
}

const ConfigNode& ConfigNode::operator[](size_t i) const {
  if (kind_ != Kind::Sequence) fail_expected(*this, "a list");
  if (i >= seq_.size())
    throw Error(where(*this) + "index " + std::to_string(i) + " out of range for a list of " +
                std::to_string(seq_.size()));
  return seq_[i];
}

ConfigNode& ConfigNode::operator[](size_t i) {
  return const_cast<ConfigNode&>(static_cast<const ConfigNode&>(*this)[i]);
}

ConfigNode& ConfigNode::push_back(ConfigNode value) {
  if (kind_ == Kind::Null) kind_ = Kind::Sequence;  // a Null node grows into a list on first push
  if (kind_ != Kind::Sequence) fail_expected(*this, "a list to append to");
  ConfigNodeBuilder::relabel(value, key_ + "[" + std::to_string(seq_.size()) + "]");
  seq_.push_back(std::move(value));
  return seq_.back();
}

const std::vector<ConfigNode>& ConfigNode::elements() const {
  return kind_ == Kind::Sequence ? seq_ : kNoElements;
}

// ---- Scalar conversions ----

const std::string& ConfigNode::as_string() const {
  if (kind_ != Kind::Scalar) fail_expected(*this, "a string");
  return scalar_;
}

int64_t ConfigNode::as_int() const {
  if (kind_ != Kind::Scalar || quoted_) fail_expected(*this, "int");
  int64_t v = 0;
  switch (detail::parse_int(scalar_, v)) {
    case detail::IntParse::Ok: return v;
    case detail::IntParse::Overflow: fail_expected(*this, "int", " (out of the 64-bit range)");
    case detail::IntParse::NotInt: break;
  }
  fail_expected(*this, "int");
}

double ConfigNode::as_float() const {
  if (kind_ != Kind::Scalar || quoted_) fail_expected(*this, "float");
  double v = 0;
  if (!detail::parse_float(scalar_, v)) fail_expected(*this, "float");
  return v;
}

bool ConfigNode::as_bool() const {
  if (kind_ != Kind::Scalar || quoted_) fail_expected(*this, "bool (true/false/yes/no/on/off)");
  bool v = false;
  if (!detail::parse_bool(scalar_, v)) fail_expected(*this, "bool (true/false/yes/no/on/off)");
  return v;
}

std::vector<int64_t> ConfigNode::as_int_list() const {
  if (kind_ != Kind::Sequence) fail_expected(*this, "a list of ints");
  std::vector<int64_t> out;
  for (const auto& e : seq_) out.push_back(e.as_int());
  return out;
}

std::vector<double> ConfigNode::as_float_list() const {
  if (kind_ != Kind::Sequence) fail_expected(*this, "a list of floats");
  std::vector<double> out;
  for (const auto& e : seq_) out.push_back(e.as_float());
  return out;
}

std::vector<std::string> ConfigNode::as_string_list() const {
  if (kind_ != Kind::Sequence) fail_expected(*this, "a list of strings");
  std::vector<std::string> out;
  for (const auto& e : seq_) out.push_back(e.as_string());
  return out;
}

// ---- Typed lookups: a Null node reads as an empty map, a null value as absent ----

namespace {
const ConfigNode* lookup_for_get(const ConfigNode& node, const std::string& key) {
  if (node.is_null()) return nullptr;
  if (!node.is_map()) fail_expected(node, "a map with key '" + key + "'");
  const ConfigNode* v = node.find(key);
  return (v && !v->is_null()) ? v : nullptr;
}
}  // namespace

int64_t ConfigNode::get_int(const std::string& key, int64_t fallback) const {
  const ConfigNode* v = lookup_for_get(*this, key);
  return v ? v->as_int() : fallback;
}

double ConfigNode::get_float(const std::string& key, double fallback) const {
  const ConfigNode* v = lookup_for_get(*this, key);
  return v ? v->as_float() : fallback;
}

bool ConfigNode::get_bool(const std::string& key, bool fallback) const {
  const ConfigNode* v = lookup_for_get(*this, key);
  return v ? v->as_bool() : fallback;
}

std::string ConfigNode::get_string(const std::string& key, const std::string& fallback) const {
  const ConfigNode* v = lookup_for_get(*this, key);
  return v ? v->as_string() : fallback;
}

const ConfigNode* ConfigNode::find_path(const std::string& dotted) const {
  const ConfigNode* cur = this;
  size_t start = 0;
  while (cur && start <= dotted.size() && !dotted.empty()) {
    const size_t dot = std::min(dotted.find('.', start), dotted.size());
    const std::string part = dotted.substr(start, dot - start);
    if (cur->is_map()) {
      cur = cur->find(part);
    } else if (cur->is_sequence()) {
      int64_t i = 0;
      const bool is_index = detail::parse_int(part, i) == detail::IntParse::Ok && i >= 0 &&
                            part.find_first_of("+-") == std::string::npos;
      cur = (is_index && static_cast<size_t>(i) < cur->seq_.size()) ? &cur->seq_[static_cast<size_t>(i)] : nullptr;
    } else {
      cur = nullptr;
    }
    start = dot + 1;
  }
  return cur;
}

// ---- Equality ----

bool operator==(const ConfigNode& a, const ConfigNode& b) {
  const bool a_container = a.is_map() || a.is_sequence();
  const bool b_container = b.is_map() || b.is_sequence();
  if (a_container || b_container) {
    if (a.kind() != b.kind() || a.size() != b.size()) return false;
    if (a.is_sequence()) return std::equal(a.seq_.begin(), a.seq_.end(), b.seq_.begin());
    for (const auto& [k, v] : a.map_) {
      const ConfigNode* other = b.find(k);
      if (!other || *other != v) return false;
    }
    return true;
  }
  const detail::ScalarType ta = detail::value_type(a);
  if (ta != detail::value_type(b)) return false;
  return ta == detail::ScalarType::Null || a.scalar_ == b.scalar_;
}

// ---- Privileged edits ----

void ConfigNodeBuilder::relabel(ConfigNode& node, const std::string& label) {
  node.key_ = label;
  for (size_t i = 0; i < node.seq_.size(); ++i) relabel(node.seq_[i], label + "[" + std::to_string(i) + "]");
}

void ConfigNodeBuilder::set_element(ConfigNode& seq, size_t i, ConfigNode value) {
  ConfigNode& slot = seq[i];  // throws when out of range or not a list
  slot = std::move(value);
  relabel(slot, seq.key_ + "[" + std::to_string(i) + "]");
}

void ConfigNodeBuilder::relocate(ConfigNode& node, const SourceLoc& loc) {
  node.loc_ = loc;
  for (auto& kl : node.key_locs_) kl = loc;
  for (auto& kv : node.map_) relocate(kv.second, loc);
  for (auto& e : node.seq_) relocate(e, loc);
}

}  // namespace vtla
