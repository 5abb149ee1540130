// generate_vl_corpus: every image composed (objects, a camera that sees them), captioned and
// rendered at each size, over worker threads that each own a slot scene and its renderers (image i
// depends only on vl_image_seed(seed, i), so the result does not depend on the worker count), then
// written as the corpus folder through data::AtomicDir: meta.yaml, images_<S>.safetensors (the
// project's safetensors writer), captions.tsv, preview.png and preview.md.
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
#include <set>
#include <sstream>
#include <thread>

#include "data/atomic_dir.hpp"
#include "data/atomic_file.hpp"
#include "synth/vl_tables.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/synth/objtac.hpp"
#include "vtla/synth/vl_corpus.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::synth {

namespace fs = std::filesystem;

namespace {

constexpr int kGeneratorVersion = 1;

std::string yaml_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
  return s + "]";
}

// An existing output folder is replaced only when it is empty or a corpus: anything else is refused
// (a mistyped --out must not remove someone's folder).
void check_output(const std::string& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw Error(out, "exists and is not a folder");
  if (fs::is_empty(out, ec)) return;
  const fs::path meta = fs::path(out) / "meta.yaml";
  bool corpus = false;
  try {
    corpus = fs::is_regular_file(meta, ec) && parse_yaml_file(meta.string()).get_string("format", "") == "vtla-vl-corpus";
  } catch (const Error&) {
    corpus = false;
  }
  if (!corpus) throw Error(out, "exists and is neither empty nor a vision-language corpus (remove it or choose another output)");
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw Error(path.string(), "cannot write the file");
}

// The first 16 images at the largest size, 4 per row, each scaled up (nearest) to >= 128 px.
void write_preview(const fs::path& dir, const std::vector<uint8_t>& images, int size, int64_t n,
                   const std::vector<std::vector<std::string>>& captions, const std::vector<uint8_t>& held) {
  const int count = static_cast<int>(std::min<int64_t>(16, n)), cols = std::min(4, count), rows = (count + 3) / 4;
  const int k = std::max(1, (128 + size - 1) / size), tile = size * k, gap = 4;
  tactile::Image sheet(cols * tile + (cols + 1) * gap, rows * tile + (rows + 1) * gap, 3, 255);
  for (int i = 0; i < count; ++i) {
    const int r0 = gap + (i / 4) * (tile + gap), c0 = gap + (i % 4) * (tile + gap);
    const uint8_t* src = images.data() + static_cast<size_t>(i) * size * size * 3;
    for (int r = 0; r < tile; ++r)
      for (int c = 0; c < tile; ++c)
        for (int ch = 0; ch < 3; ++ch) sheet.at(r0 + r, c0 + c, ch) = src[(static_cast<size_t>(r / k) * size + c / k) * 3 + ch];
  }
  tactile::write_png((dir / "preview.png").string(), sheet);
  std::string md = "# Vision-language corpus: the first " + std::to_string(count) + " images\n\n![preview](preview.png)\n\n" +
                   "Row by row, left to right (" + std::to_string(size) + " px each, shown at " + std::to_string(tile) +
                   " px); the first caption of each, `[held out]` for held-out images.\n\n";
  for (int i = 0; i < count; ++i)
    md += std::to_string(i + 1) + ". " + captions[static_cast<size_t>(i)][0] + (held[static_cast<size_t>(i)] ? " `[held out]`" : "") + "\n";
  write_text(dir / "preview.md", md);
}

}  // namespace

std::vector<std::string> objtac_texts_for_tokenizer(const std::string& table, int per_object) {
  const std::vector<ObjectSpec> objects = load_object_table(table);
  std::vector<std::string> out;
  for (int s = 0; s < per_object; ++s)
    for (size_t i = 0; i < objects.size(); ++i)
      out.push_back(objtac_text(object_meta(objects[i], derive_seed(static_cast<uint64_t>(s), i + 1))));
  return out;
}

VlCorpusReport generate_vl_corpus(const std::string& out, const VlCorpusOptions& options,
                                  const std::function<void(int64_t, int64_t)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string where = "vl-corpus " + out;
  const int64_t n = options.n;
  if (n < 1 || n > 100000000) throw Error(where, "image count must be in 1..100000000, got " + std::to_string(n));
  if (!(options.held_out_fraction >= 0.0 && options.held_out_fraction <= 1.0))
    throw Error(where, "held-out fraction must be in [0, 1]");
  std::vector<int> sizes = options.sizes;
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  if (sizes.empty()) throw Error(where, "no image sizes");
  for (int s : sizes)
    if (s < 8 || s > 2048) throw Error(where, "image size " + std::to_string(s) + " out of range 8..2048");
  check_output(out);
  const fs::path parent = fs::path(out).lexically_normal().has_parent_path() ? fs::path(out).lexically_normal().parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error(out, "cannot create the parent folder: " + ec.message());

  // Everything in memory, then written: N * S * S * 3 bytes per size (64 px: 12 KB an image).
  std::vector<std::vector<uint8_t>> images(sizes.size());
  double total_bytes = 0;
  for (int s : sizes) total_bytes += static_cast<double>(n) * s * s * 3;
  try {
    for (size_t k = 0; k < sizes.size(); ++k) images[k].resize(static_cast<size_t>(n) * sizes[k] * sizes[k] * 3);
  } catch (const std::bad_alloc&) {
    throw Error(where, "the images need " + std::to_string(static_cast<int64_t>(total_bytes / 1e6)) +
                           " MB of memory, which this machine cannot give (fewer images or smaller sizes)");
  }
  std::vector<std::vector<std::string>> captions(static_cast<size_t>(n));
  std::vector<std::vector<std::array<int, 3>>> objects(static_cast<size_t>(n));  // shape, colour, material
  std::vector<uint8_t> held(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) held[static_cast<size_t>(i)] = vl_held_out(options.seed, i, options.held_out_fraction) ? 1 : 0;

  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(std::min<int64_t>(n, std::min(8, options.workers > 0 ? options.workers : hw)));
  std::atomic<int64_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&]() {
    try {
      VlStudio studio(sizes);
      std::vector<VlView> views;
      for (int64_t i = next++; i < n && !stop; i = next++) {
        const uint64_t seed = vl_image_seed(options.seed, i);
        const VlScene scene = compose_vl_scene(seed, studio, views);
        captions[static_cast<size_t>(i)] = vl_captions(scene, views, seed);
        for (const VlObject& o : scene.objects) objects[static_cast<size_t>(i)].push_back({o.shape, o.colour, o.material});
        for (size_t k = 0; k < sizes.size(); ++k) {
          const std::vector<uint8_t> rgb = studio.render(sizes[k]);
          const size_t bytes = static_cast<size_t>(sizes[k]) * sizes[k] * 3;
          if (rgb.size() != bytes) throw Error(where, "renderer returned " + std::to_string(rgb.size()) + " bytes for a " + std::to_string(sizes[k]) + " px image");
          std::memcpy(images[k].data() + static_cast<size_t>(i) * bytes, rgb.data(), bytes);
        }
        ++done;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) threads.emplace_back(work);
  int64_t shown = -1;
  while (true) {
    const int64_t d = done.load();
    if (progress && d != shown && !stop) progress(d, n), shown = d;
    if (d >= n || stop) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (progress && shown != n) progress(n, n);

  VlCorpusReport rep;
  rep.images = n;
  for (const std::string& s : vl_shapes()) rep.shapes[s] = 0;
  for (const std::string& s : vl_colours()) rep.colours[s] = 0;
  for (const std::string& s : vl_materials()) rep.materials[s] = 0;
  for (int64_t i = 0; i < n; ++i) {
    rep.held_out += held[static_cast<size_t>(i)];
    rep.captions += static_cast<int64_t>(captions[static_cast<size_t>(i)].size());
    for (const auto& o : objects[static_cast<size_t>(i)]) {
      rep.objects++;
      rep.shapes[vl_shapes()[static_cast<size_t>(o[0])]]++;
      rep.colours[vl_colours()[static_cast<size_t>(o[1])]]++;
      rep.materials[vl_materials()[static_cast<size_t>(o[2])]]++;
    }
  }

  // The folder, built beside `out` and renamed into place.
  data::AtomicDir dir(out);
  const fs::path tmp = dir.temp_path();
  // mkdtemp makes the folder private (0700); a corpus is as readable as the files in it.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  fs::permissions(tmp, static_cast<fs::perms>(0777 & ~mask), ec);
  for (size_t k = 0; k < sizes.size(); ++k) {
    const int64_t S = sizes[k];
    write_safetensors((tmp / ("images_" + std::to_string(S) + ".safetensors")).string(),
                      {{"images", StDtype::U8, {n, S, S, 3}, images[k].data(), images[k].size()}},
                      {{"format", "vtla-vl-corpus"}, {"version", "1"}, {"layout", "NHWC RGB"}});
  }
  {
    std::string tsv = "index\theld_out\tcaption\n";
    for (int64_t i = 0; i < n; ++i)
      for (const std::string& c : captions[static_cast<size_t>(i)]) {
        if (c.find_first_of("\t\r\n") != std::string::npos) throw Error(where, "caption of image " + std::to_string(i) + " holds a tab or line break");
        tsv += std::to_string(i) + "\t" + (held[static_cast<size_t>(i)] ? "1" : "0") + "\t" + c + "\n";
      }
    write_text(tmp / "captions.tsv", tsv);
  }
  {
    std::vector<std::string> size_text;
    for (int s : sizes) size_text.push_back(std::to_string(s));
    std::string sizes_yaml = "[";
    for (size_t i = 0; i < size_text.size(); ++i) sizes_yaml += (i ? ", " : "") + size_text[i];
    sizes_yaml += "]";
    std::ostringstream held_fraction;
    held_fraction << options.held_out_fraction;
    const std::string meta =
        "# A vision-language corpus (docs/data.md, \"Vision-language corpus\").\n"
        "format: vtla-vl-corpus\n"
        "format_version: 1\n"
        "generator: vtla datagen vl-corpus\n"
        "generator_version: " + std::to_string(kGeneratorVersion) + "\n"
        "count: " + std::to_string(n) + "\n"
        "seed: " + std::to_string(options.seed) + "\n"
        "image_sizes: " + sizes_yaml + "\n"
        "held_out: " + std::to_string(rep.held_out) + "\n"
        "held_out_fraction: " + held_fraction.str() + "\n"
        "captions: " + std::to_string(rep.captions) + "\n"
        "colours: " + yaml_list(vl_colours()) + "\n"
        "shapes: " + yaml_list(vl_shapes()) + "\n"
        "materials: " + yaml_list(vl_materials()) + "\n"
        "surfaces: " + yaml_list(vl_surfaces()) + "\n";
    write_text(tmp / "meta.yaml", meta);
  }
  write_preview(tmp, images.back(), sizes.back(), n, captions, held);
  dir.commit();

  if (!options.tokenizer_text.empty()) {
    // Train captions once each, in image order, then ObjTac's texts: deterministic for a seed and n.
    std::set<std::string> seen;
    std::string text;
    for (int64_t i = 0; i < n; ++i) {
      if (held[static_cast<size_t>(i)]) continue;
      for (const std::string& c : captions[static_cast<size_t>(i)])
        if (seen.insert(c).second) text += c + "\n", rep.tokenizer_lines++;
    }
    for (const std::string& t : objtac_texts_for_tokenizer(find_config("datasets/objtac_objects.yaml"), 8))
      if (seen.insert(t).second) text += t + "\n", rep.tokenizer_lines++;
    data::AtomicFile f(options.tokenizer_text);
    write_text(f.temp_path(), text);
    f.commit();
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace vtla::synth
