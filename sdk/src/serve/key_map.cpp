// Key maps: loading (configs/serve/*.yaml) and lookups.
#include "vtla/serve/key_map.hpp"

#include <algorithm>
#include <filesystem>

#include "vtla/core/config.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"

namespace fs = std::filesystem;

namespace vtla::serve {

namespace {

bool is_policy_key_form(const std::string& k) {
  auto under = [&](const char* prefix) {
    const std::string p(prefix);
    return k.size() > p.size() && k.compare(0, p.size(), p) == 0;
  };
  return k == "state" || k == "prompt" || under("images/") || under("tactile/");
}

std::string find_map(const std::string& name) {
  if (fs::is_regular_file(name)) return name;
  std::string tried;
  for (const std::string& dir : default_config_dirs()) {
    const fs::path p = fs::path(dir) / "serve" / (name + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw Error("key map '" + name + "'", "not a file and not found as serve/" + name + ".yaml (tried " + tried +
                                            "; shipped maps: libero, aloha, vtla)");
}

}  // namespace

std::string KeyMap::policy_key(const std::string& client_path, const std::vector<std::string>& policy_keys) const {
  if (std::find(ignore.begin(), ignore.end(), client_path) != ignore.end()) return "-";
  for (const auto& [from, to] : keys)
    if (from == client_path) return to;
  if (passthrough && std::find(policy_keys.begin(), policy_keys.end(), client_path) != policy_keys.end()) return client_path;
  return "";
}

std::string KeyMap::client_key(const std::string& key) const {
  for (const auto& [from, to] : keys)
    if (to == key) return from;
  return key;
}

KeyMap KeyMap::identity() { return KeyMap{}; }

KeyMap KeyMap::load(const std::string& name_or_path) {
  const std::string path = find_map(name_or_path);
  const ConfigNode root = parse_yaml_file(path);
  KeyMap m;
  m.source = path;
  m.passthrough = false;
  if (!root.is_map()) throw Error(path, "a key map is a YAML map (format: vtla-key-map, keys: {...})");
  for (const std::string& k : root.keys())
    if (k != "format" && k != "keys" && k != "ignore" && k != "passthrough" && k != "resize_images")
      throw Error(root.key_loc(k).str(), "unknown key '" + k + "' (a key map has format, keys, ignore, passthrough, resize_images)");
  if (root.get_string("format", "") != "vtla-key-map")
    throw Error(path, "not a key map: `format: vtla-key-map` is missing");
  if (const ConfigNode* keys = root.find("keys")) {
    if (!keys->is_map() && !keys->is_null()) throw Error(keys->loc().str(), "'keys' must map client paths to policy keys");
    if (keys->is_map())
      for (const auto& [from, to] : keys->items()) {
        const std::string target = to.as_string();
        if (!is_policy_key_form(target))
          throw Error(to.loc().str(), "'" + from + "' maps to '" + target +
                                          "', which is not a policy key (images/<camera>, tactile/<group>, state or prompt)");
        for (const auto& [f, t] : m.keys)
          if (t == target)
            throw Error(to.loc().str(), "'" + from + "' and '" + f + "' both map to '" + target + "'");
        m.keys.emplace_back(from, target);
      }
  }
  if (const ConfigNode* ignore = root.find("ignore")) m.ignore = ignore->as_string_list();
  m.passthrough = root.get_bool("passthrough", false);
  const std::string resize = root.get_string("resize_images", "none");
  if (resize != "none" && resize != "pad")
    throw Error(root.at("resize_images").loc().str(), "resize_images is none or pad, not '" + resize + "'");
  m.resize_images = resize == "pad";
  return m;
}

}  // namespace vtla::serve
