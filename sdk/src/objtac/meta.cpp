// ObjTac meta.yaml: parsing with file:line validation, writing, and the text modality.
#include <fstream>

#include "data/atomic_file.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {

const std::vector<std::string>& objtac_materials() {
  static const std::vector<std::string> kMaterials = {"plastic", "glass",   "wood",    "brick", "metal",
                                                      "fabric",  "leather", "ceramic", "paper", "others"};
  return kMaterials;
}

namespace {

const std::vector<std::string> kKeys = {"name", "material", "roughness", "hardness", "description"};
const std::vector<std::string> kRoughness = {"rough", "smooth"};
const std::vector<std::string> kHardness = {"rigid", "soft"};

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

// One rule set for parsed and in-memory metadata; `where(key)` gives the location prefix.
template <typename Where>
void check_meta(const ObjectMeta& m, Where where) {
  if (m.name.empty()) throw Error(where("name"), "name must not be empty");
  if (m.description.empty()) throw Error(where("description"), "description must not be empty");
  if (!contains(objtac_materials(), m.material))
    throw Error(where("material"), "material '" + m.material + "' is not one of " + join(objtac_materials()));
  if (!contains(kRoughness, m.roughness))
    throw Error(where("roughness"), "roughness '" + m.roughness + "' is not one of " + join(kRoughness));
  if (!contains(kHardness, m.hardness))
    throw Error(where("hardness"), "hardness '" + m.hardness + "' is not one of " + join(kHardness));
}

}  // namespace

ObjectMeta parse_object_meta(const std::string& path) {
  const ConfigNode root = parse_yaml_file(path);
  if (!root.is_map()) throw Error(root.loc().str().empty() ? path : root.loc().str(), "meta.yaml must be a map of " + join(kKeys));
  for (const std::string& k : root.keys())
    if (!contains(kKeys, k)) throw Error(root.key_loc(k).str(), "unknown key '" + k + "' (expected " + join(kKeys) + ")");
  ObjectMeta m;
  auto get = [&](const std::string& key) {
    const ConfigNode& n = root.at(key);  // "file:line: missing key" when absent
    if (!n.is_scalar()) throw Error(n.loc().str(), key + " must be a string");
    return n.as_string();
  };
  m.name = get("name");
  m.material = get("material");
  m.roughness = get("roughness");
  m.hardness = get("hardness");
  m.description = get("description");
  check_meta(m, [&](const std::string& key) { return root.at(key).loc().str(); });
  return m;
}

void write_object_meta(const std::string& path, const ObjectMeta& meta) {
  check_meta(meta, [&](const std::string& key) { return path + ": " + key; });
  ConfigNode root = ConfigNode::map();
  root.set("name", ConfigNode::scalar(meta.name, {}, true));
  root.set("material", ConfigNode::scalar(meta.material, {}, true));
  root.set("roughness", ConfigNode::scalar(meta.roughness, {}, true));
  root.set("hardness", ConfigNode::scalar(meta.hardness, {}, true));
  root.set("description", ConfigNode::scalar(meta.description, {}, true));
  data::AtomicFile out(path);
  {
    std::ofstream os(out.temp_path(), std::ios::binary | std::ios::trunc);
    os << to_yaml(root);
    os.flush();
    if (!os) throw Error(path, "cannot write '" + out.temp_path() + "'");
  }
  out.commit();
}

std::string objtac_text(const ObjectMeta& meta) {
  return meta.description + " Material: " + meta.material + ". Roughness: " + meta.roughness +
         ". Hardness: " + meta.hardness + ".";
}

std::string objtac_slug(const std::string& name) {
  std::string out;
  bool sep = false;
  for (unsigned char c : name) {
    const char l = static_cast<char>((c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c);
    if ((l >= 'a' && l <= 'z') || (l >= '0' && l <= '9')) {
      if (sep && !out.empty()) out += '_';
      out += l;
      sep = false;
    } else {
      sep = true;
    }
  }
  if (out.empty()) throw Error("object name '" + name + "'", "has no letters or digits to make a folder name from");
  return out;
}

}  // namespace vtla
