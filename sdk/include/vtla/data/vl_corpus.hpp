#pragma once
// The vision-language corpus (docs/data.md, "Vision-language corpus"): rendered images, each with
// several captions, and a held-out split of whole images for zero-shot image-text retrieval. It
// stands in for the web-scale image-text pretraining of the vision towers. Written by
// `vtla datagen vl-corpus` (vtla/synth/vl_corpus.hpp, with the simulator); read here in plain C++:
//
//   DIR/meta.yaml                  format, version, count, seed, image sizes, held-out count, vocabulary
//   DIR/images_<S>.safetensors     images U8 [N, S, S, 3] RGB, one file per rendered size S
//   DIR/captions.tsv               index <TAB> held_out <TAB> caption, one row per caption, by image
//
//   VlCorpus c = read_vl_corpus("out/vl_corpus", 64);
//   c.images.row(i);  c.captions[i];  c.held_out[i];
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/data/arrays.hpp"
#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API VlCorpus {
  std::string dir;
  int64_t image_size = 0;                         // S of the images loaded
  ByteArray images;                               // [N, S, S, 3] RGB (vtla/data/arrays.hpp)
  std::vector<std::vector<std::string>> captions; // per image, >= 1
  std::vector<uint8_t> held_out;                  // per image: 1 = held-out (zero-shot retrieval), 0 = train
  int64_t size() const;
};
// Reads DIR at image size S. Every problem is a vtla::Error naming the file (and line for the text
// file): missing files, a size that was not rendered (list the sizes there are), counts that differ
// between the files, an image without captions, a truncated/corrupt safetensors, non-UTF-8 text.
VTLA_API VlCorpus read_vl_corpus(const std::string& dir, int64_t image_size);

}  // namespace vtla
