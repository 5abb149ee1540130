// Composing a config: deep merge, `base:` inheritance, `--set` overrides, and resolving the paths
// a config names. The rules are documented in docs/configs.md.
#include <filesystem>

#include "config_detail.hpp"
#include "vtla/core/error.hpp"

namespace vtla {
namespace fs = std::filesystem;

ConfigNode merge(const ConfigNode& base, const ConfigNode& over) {
  if (!base.is_map() || !over.is_map()) return over;
  ConfigNode out = base;
  out.set_loc(over.loc());  // the most derived file is where a block is "written"
  for (const auto& [key, value] : over.items()) {
    const ConfigNode* existing = out.find(key);
    out.set(key, existing ? merge(*existing, value) : value, over.key_loc(key));
  }
  return out;
}

// ---- --set overrides ----

namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    parts.push_back(dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// Index `part` into a list, or explain why it cannot.
size_t list_index(const ConfigNode& list, const std::string& part, const std::string& where, const std::string& walked) {
  int64_t i = -1;
  const bool digits = part.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || detail::parse_int(part, i) != detail::IntParse::Ok || static_cast<size_t>(i) >= list.size())
    throw Error(where + ": '" + walked + "' is a list of " + std::to_string(list.size()) + ", and '" + part +
                "' is not an index in it");
  return static_cast<size_t>(i);
}

}  // namespace

void apply_override(ConfigNode& root, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw Error(where + ": expected KEY.PATH=VALUE, e.g. policy.chunk=16");
  const std::string key = trim(assignment.substr(0, eq));
  const std::vector<std::string> parts = split_path(key);
  for (const auto& p : parts)
    if (p.empty()) throw Error(where + ": malformed key path '" + key + "' (empty part); expected KEY.PATH=VALUE");
  const SourceLoc loc{where, 0, 0};
  ConfigNode value = detail::parse_yaml_value(assignment.substr(eq + 1), loc);

  if (root.is_null()) root = ConfigNode::map(root.loc());
  ConfigNode* cur = &root;
  std::string walked;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (cur->is_sequence()) {
      const size_t idx = list_index(*cur, part, where, walked);
      if (last) {
        ConfigNodeBuilder::set_element(*cur, idx, std::move(value));
        return;
      }
      cur = &(*cur)[idx];
    } else if (cur->is_map()) {
      if (last) {
        cur->set(part, std::move(value), loc);
        return;
      }
      ConfigNode* child = cur->find(part);
      cur = (child && !child->is_null()) ? child : &cur->set(part, ConfigNode::map(loc), loc);
    }
    walked += (walked.empty() ? "" : ".") + part;
    if (cur->is_scalar())
      throw Error(where + ": cannot set '" + key + "': '" + walked + "' is the scalar " + detail::describe(*cur) +
                  " (from " + cur->loc().str() + ")");
  }
}

// ---- base: inheritance ----

namespace {

struct Chain {
  std::string scale;                  // requested scale ("" = as written)
  bool scale_found = false;
  std::vector<std::string> shown;     // paths as opened, for the message
  std::vector<fs::path> canonical;    // for the comparison
  std::string render(const std::string& closing) const {
    std::string out;
    for (const auto& s : shown) out += s + " -> ";
    return out + closing;
  }
};

ConfigNode load_with_bases(const std::string& path, Chain& chain) {
  ConfigNode node = parse_yaml_file(path);
  if (node.is_null()) node = ConfigNode::map(SourceLoc{path, 0, 0});
  const ConfigNode* base = node.find("base");
  if (!base) return node;

  std::vector<ConfigNode> entries;
  if (base->is_scalar()) entries.push_back(*base);
  else if (base->is_sequence()) entries = base->elements();
  else throw Error(detail::where(*base) + "expected a path or a list of paths, got " + detail::describe(*base));

  chain.shown.push_back(path);
  chain.canonical.push_back(fs::weakly_canonical(path));
  const fs::path dir = fs::path(path).parent_path();
  ConfigNode merged = ConfigNode::map(node.loc());
  for (const ConfigNode& entry : entries) {
    const std::string& rel = entry.as_string();
    fs::path tried = (fs::path(rel).is_absolute() ? fs::path(rel) : dir / rel).lexically_normal();
    std::error_code ec;
    // --scale: a base `.../scales/<name>.yaml` becomes `.../scales/<scale>.yaml`.
    if (!chain.scale.empty() && tried.parent_path().filename() == "scales") {
      chain.scale_found = true;
      const fs::path swapped = tried.parent_path() / (chain.scale + ".yaml");
      if (!fs::is_regular_file(swapped, ec)) {
        std::string known;
        for (const auto& e : fs::directory_iterator(tried.parent_path(), ec))
          if (e.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + e.path().stem().string();
        throw Error(entry.loc().str() + ": scale '" + chain.scale + "' not found (tried " + swapped.string() +
                    "; scales there: " + known + ")");
      }
      tried = swapped;
    }
    if (!fs::is_regular_file(tried, ec))
      throw Error(entry.loc().str() + ": base file '" + rel + "' not found (tried " + tried.string() + ")");
    const fs::path canonical = fs::weakly_canonical(tried);
    for (const auto& seen : chain.canonical)
      if (seen == canonical) throw Error(entry.loc().str() + ": base cycle: " + chain.render(tried.string()));
    ConfigNode loaded = load_with_bases(tried.string(), chain);
    if (!loaded.is_map())
      throw Error(entry.loc().str() + ": base file '" + tried.string() + "' must hold a map, got " +
                  detail::describe(loaded));
    merged = merge(merged, loaded);
  }
  chain.shown.pop_back();
  chain.canonical.pop_back();

  node.erase("base");
  return merge(merged, node);
}

}  // namespace

ConfigNode load_config(const std::string& path, const std::vector<std::string>& overrides, const std::string& scale) {
  Chain chain;
  chain.scale = scale;
  ConfigNode root = load_with_bases(path, chain);
  if (!scale.empty() && !chain.scale_found)
    throw Error(path + ": --scale " + scale + " given, but the config does not sit on a scale file (no base: .../scales/<name>.yaml)");
  for (const auto& o : overrides) apply_override(root, o);
  return root;
}

// ---- Paths named by a config ----

std::string resolve_config_path(const ConfigNode& value, const std::vector<std::string>& search_dirs) {
  if (!value.is_scalar() || value.as_string().empty())
    throw Error(detail::where(value) + "expected a path, got " + detail::describe(value));
  const fs::path p(value.as_string());
  if (p.is_absolute()) return p.string();

  // A value from a file is relative to that file; one from --set or a default, to the working dir.
  std::vector<fs::path> candidates;
  const SourceLoc& loc = value.loc();
  candidates.push_back(detail::is_file_source(loc) ? fs::path(loc.file).parent_path() / p : p);
  for (const auto& d : search_dirs) candidates.push_back(fs::path(d) / p);

  std::string tried;
  for (const auto& c : candidates) {
    const fs::path n = c.lexically_normal();
    std::error_code ec;
    if (fs::exists(n, ec)) return n.string();
    tried += (tried.empty() ? "" : ", ") + n.string();
  }
  throw Error(detail::where(value) + "path '" + p.string() + "' not found; tried " + tried);
}

}  // namespace vtla
