// vtla datagen vl-corpus: the vision-language corpus (docs/data.md, "Vision-language corpus") —
// MuJoCo scenes of 1-4 objects rendered offscreen with 3-5 template captions each, a held-out
// split of whole images for zero-shot retrieval, written atomically through the SDK's generator
// (vtla/synth/vl_corpus.hpp); optionally the tokenizer's training text beside it.
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla::cli {

namespace {

struct VlCorpusArgs {
  std::string out, sizes = "64", tokenizer_text;
  int64_t n = 0;
  uint64_t seed = 0;
  double held_out = 0.1;
  int workers = 0;
  bool quiet = false;
};

std::string counts(const std::map<std::string, int64_t>& m) {
  std::string s;
  int used = 0;
  for (const auto& [k, v] : m) {
    s += (s.empty() ? "" : ", ") + k + " " + std::to_string(v);
    used += v > 0;
  }
  return std::to_string(used) + "/" + std::to_string(m.size()) + " (" + s + ")";
}

void vl_corpus(const VlCorpusArgs& a) {
  // llvmpipe rasterises on the rendering thread itself (no raster threads) unless the caller chose:
  // on this corpus' 64-224 px frames that is 5-15 % faster than one raster thread, with the same
  // pixels. Read when Mesa first initialises, so set before any renderer exists.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  synth::VlCorpusOptions opt;
  opt.n = a.n;
  opt.seed = a.seed;
  opt.held_out_fraction = a.held_out;
  opt.workers = a.workers;
  opt.tokenizer_text = a.tokenizer_text;
  opt.sizes.clear();
  for (const double s : parse_number_list(a.sizes, "--sizes")) {
    if (s != static_cast<int>(s) || s < 8 || s > 2048) throw Error("vtla datagen vl-corpus", "--sizes: each size must be an integer in 8..2048");
    opt.sizes.push_back(static_cast<int>(s));
  }
  ProgressBar bar("images");
  synth::VlCorpusReport rep;
  try {
    rep = synth::generate_vl_corpus(a.out, opt, [&](int64_t done, int64_t total) {
      if (!a.quiet) bar.update(static_cast<size_t>(done), static_cast<size_t>(total), "");
    });
  } catch (const sim::EglError& e) {
    throw Error("vtla datagen vl-corpus", std::string("needs headless EGL rendering (") + e.what() +
                                               "); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri)");
  }
  std::cout << "vl-corpus: " << rep.images << " images (" << rep.held_out << " held out), " << rep.captions << " captions, "
            << rep.objects << " objects, sizes " << a.sizes << " px, " << std::fixed << std::setprecision(1) << rep.seconds << " s ("
            << std::setprecision(1) << static_cast<double>(rep.images) / std::max(rep.seconds, 1e-9) << " images/s) -> " << a.out << "\n";
  std::cout << "  shapes " << counts(rep.shapes) << "\n  colours " << counts(rep.colours) << "\n  materials " << counts(rep.materials)
            << "\n";
  if (!a.tokenizer_text.empty()) std::cout << "  tokenizer text: " << rep.tokenizer_lines << " lines -> " << a.tokenizer_text << "\n";
}

}  // namespace

void add_datagen_vl_corpus(CLI::App& datagen) {
  auto a = std::make_shared<VlCorpusArgs>();
  auto* c = datagen.add_subcommand("vl-corpus", "Vision-language corpus: rendered scenes of 1-4 objects with template captions");
  c->add_option("--n", a->n, "Images")->required()->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  c->add_option("--out", a->out, "Output folder (must not exist, be empty or hold a corpus, which is replaced)")->required();
  c->add_option("--seed", a->seed, "Seed: image i depends only on (seed, i)");
  c->add_option("--sizes", a->sizes, "Image sizes, comma-separated, each rendered directly (64 = tiny scale, 224 = paper scale)");
  c->add_option("--held-out-fraction", a->held_out, "Share of images held out for zero-shot retrieval (a seeded draw per image)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--workers", a->workers, "Render threads (default: one per core, at most 8)")->check(CLI::Range(0, 8));
  c->add_option("--tokenizer-text", a->tokenizer_text,
                "Also write the tokenizer's training text: every train caption once, then ObjTac texts");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { vl_corpus(*a); });
}

}  // namespace vtla::cli
