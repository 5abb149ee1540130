// read_vl_corpus: the vision-language corpus folder (docs/data.md, "Vision-language corpus"), with
// every file checked against the others. Hostile files cannot make it crash or allocate without
// bound: meta.yaml goes through the YAML reader's limits, the images through SafetensorsFile (the
// whole header validated, every tensor inside the file) and the image count is taken from the
// tensor, never from a number in a text file; captions.tsv is read under a size limit.
#include <algorithm>
#include <cstring>
#include <optional>
#include <filesystem>

#include "vtla/core/bounded_read.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/data/vl_corpus.hpp"

namespace vtla {

namespace fs = std::filesystem;

namespace {

constexpr uint64_t kMaxCaptionsBytes = 1ull << 30;  // 1 GiB: ~10 M captions of ~80 characters
constexpr size_t kMaxCaptionBytes = 4096;

// Offset of the first byte that is not valid UTF-8 (overlong forms, surrogates and code points
// above U+10FFFF count as invalid), or npos.
size_t invalid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    uint32_t cp = 0, min = 0;
    if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F, min = 0x80;
    else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F, min = 0x800;
    else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07, min = 0x10000;
    else return i;
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += len;
  }
  return std::string::npos;
}

std::string join_sizes(const std::vector<int64_t>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s.empty() ? "none" : s;
}

struct Meta {
  int64_t count = 0, held_out = 0;
  std::vector<int64_t> sizes;
};

Meta read_meta(const fs::path& path) {
  const std::string p = path.string();
  if (!fs::is_regular_file(path)) throw Error(p, "missing file (not a vision-language corpus folder?)");
  const ConfigNode root = parse_yaml_file(p);  // bounded, errors at file:line:col
  auto where = [&](const std::string& key) {
    const ConfigNode* n = root.find(key);
    return n && !n->loc().str().empty() ? n->loc().str() : p;
  };
  if (!root.is_map()) throw Error(p, "meta.yaml must be a map");
  if (root.get_string("format", "") != "vtla-vl-corpus")
    throw Error(where("format"), "format must be 'vtla-vl-corpus', got '" + root.get_string("format", "") + "'");
  const int64_t version = root.at("format_version").as_int();
  if (version != 1) throw Error(where("format_version"), "format_version " + std::to_string(version) + " is not supported (this reader reads 1)");
  Meta m;
  m.count = root.at("count").as_int();
  if (m.count < 1) throw Error(where("count"), "count must be >= 1");
  m.held_out = root.at("held_out").as_int();
  if (m.held_out < 0 || m.held_out > m.count) throw Error(where("held_out"), "held_out must be in 0..count");
  m.sizes = root.at("image_sizes").as_int_list();
  if (m.sizes.empty()) throw Error(where("image_sizes"), "image_sizes must list at least one size");
  for (int64_t s : m.sizes)
    if (s < 1 || s > 8192) throw Error(where("image_sizes"), "image size " + std::to_string(s) + " out of range 1..8192");
  return m;
}

void read_captions(const fs::path& path, VlCorpus& c, const Meta& meta) {
  const std::string p = path.string();
  const std::optional<std::string> text = read_file_bounded(p, kMaxCaptionsBytes, p, "a captions file");
  if (!text) throw Error(p, fs::exists(path) ? "cannot read the file" : "missing file");
  const size_t bad = invalid_utf8(*text);
  if (bad != std::string::npos) {
    const int64_t line = 1 + static_cast<int64_t>(std::count(text->begin(), text->begin() + static_cast<std::ptrdiff_t>(bad), '\n'));
    throw Error(p + ":" + std::to_string(line), "not valid UTF-8 (byte " + std::to_string(bad) + ")");
  }
  const int64_t n = c.size();
  c.captions.assign(static_cast<size_t>(n), {});
  c.held_out.assign(static_cast<size_t>(n), 0);
  size_t pos = 0;
  int64_t line = 0, last = -1, held = 0;
  bool header = true;
  while (pos < text->size()) {
    size_t end = text->find('\n', pos);
    if (end == std::string::npos) end = text->size();
    std::string row = text->substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    const std::string at = p + ":" + std::to_string(line);
    if (header) {
      if (row != "index\theld_out\tcaption") throw Error(at, "the header must be 'index<TAB>held_out<TAB>caption'");
      header = false;
      continue;
    }
    if (row.empty()) {
      if (pos >= text->size()) break;  // the final line break
      throw Error(at, "empty line");
    }
    const size_t t1 = row.find('\t'), t2 = t1 == std::string::npos ? t1 : row.find('\t', t1 + 1);
    if (t2 == std::string::npos || row.find('\t', t2 + 1) != std::string::npos)
      throw Error(at, "expected 3 tab-separated fields: index, held_out, caption");
    const std::string idx = row.substr(0, t1), h = row.substr(t1 + 1, t2 - t1 - 1), caption = row.substr(t2 + 1);
    if (idx.empty() || idx.size() > 12 || idx.find_first_not_of("0123456789") != std::string::npos)
      throw Error(at, "index '" + idx.substr(0, 20) + "' is not a non-negative integer");
    const int64_t i = std::stoll(idx);
    if (i >= n) throw Error(at, "image index " + std::to_string(i) + " out of range: the images file holds " + std::to_string(n) + " images");
    if (i < last) throw Error(at, "rows must be in image order (index " + std::to_string(i) + " after " + std::to_string(last) + ")");
    if (i > last + 1) throw Error(at, "image " + std::to_string(last + 1) + " has no captions");
    if (h != "0" && h != "1") throw Error(at, "held_out must be 0 or 1, got '" + h.substr(0, 20) + "'");
    const uint8_t hv = h == "1" ? 1 : 0;
    if (i == last && c.held_out[static_cast<size_t>(i)] != hv)
      throw Error(at, "held_out of image " + std::to_string(i) + " differs between its captions");
    if (caption.empty()) throw Error(at, "empty caption");
    if (caption.size() > kMaxCaptionBytes) throw Error(at, "caption longer than " + std::to_string(kMaxCaptionBytes) + " bytes");
    if (i > last) held += hv;
    c.held_out[static_cast<size_t>(i)] = hv;
    c.captions[static_cast<size_t>(i)].push_back(caption);
    last = i;
  }
  if (header) throw Error(p, "empty file (no header)");
  if (last + 1 < n)
    throw Error(p, "has captions for " + std::to_string(last + 1) + " images, the images file holds " + std::to_string(n) +
                       " (image " + std::to_string(last + 1) + " has no captions)");
  if (held != meta.held_out)
    throw Error(p, std::to_string(held) + " held-out images, meta.yaml says " + std::to_string(meta.held_out));
}

}  // namespace

int64_t VlCorpus::size() const { return images.shape.empty() ? 0 : images.shape[0]; }

VlCorpus read_vl_corpus(const std::string& dir, int64_t image_size) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw Error(dir, "no such folder");
  const fs::path meta_path = root / "meta.yaml";
  const Meta meta = read_meta(meta_path);
  if (std::find(meta.sizes.begin(), meta.sizes.end(), image_size) == meta.sizes.end())
    throw Error(meta_path.string(), "image size " + std::to_string(image_size) + " was not rendered; sizes there: " + join_sizes(meta.sizes));

  VlCorpus c;
  c.dir = dir;
  c.image_size = image_size;
  const fs::path images_path = root / ("images_" + std::to_string(image_size) + ".safetensors");
  if (!fs::is_regular_file(images_path))
    throw Error(images_path.string(), "missing file (meta.yaml lists size " + std::to_string(image_size) + ")");
  {
    const SafetensorsFile f = SafetensorsFile::open(images_path.string());  // truncated/corrupt: Error naming the file
    const SafetensorsEntry* e = f.find("images");
    if (!e) throw Error(f.path(), "no tensor 'images'");
    const int64_t S = image_size;
    if (e->dtype != StDtype::U8 || e->shape.size() != 4 || e->shape[1] != S || e->shape[2] != S || e->shape[3] != 3)
      throw Error(f.path(), "images: expected U8 [N, " + std::to_string(S) + ", " + std::to_string(S) + ", 3], got " +
                                dtype_name(e->dtype) + " " + shape_string(e->shape));
    if (e->shape[0] != meta.count)
      throw Error(f.path(), "holds " + std::to_string(e->shape[0]) + " images, meta.yaml says " + std::to_string(meta.count));
    c.images.shape = e->shape;
    c.images.data.resize(e->nbytes());
    if (e->nbytes() > 0) std::memcpy(c.images.data.data(), e->data, e->nbytes());
  }
  read_captions(root / "captions.tsv", c, meta);
  return c;
}

}  // namespace vtla
