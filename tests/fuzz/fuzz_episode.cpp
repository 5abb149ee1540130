// Fuzz target: an HDF5 episode file as EpisodeReader opens it and `vtla inspect` / the dataset
// loader read it: file attributes, every demo's attributes, length and arrays (images included),
// each read demo then checked by validate_episode. libhdf5 itself is not instrumented: the SDK's
// own reading and checking code is.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      vtla::fuzz::write_scratch("episode.hdf5", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const vtla::EpisodeReader reader(path);
    (void)reader.total();
    (void)reader.env();
    (void)reader.format_version();
    int demos = 0;
    for (const std::string& demo : reader.demos()) {
      if (++demos > 4) break;
      try {
        (void)reader.attrs(demo);
        (void)reader.length(demo);
        const vtla::Episode ep = reader.read(demo, true);
        vtla::validate_episode(ep, demo);
      } catch (const vtla::Error&) {
        // One bad demo; the next may still read.
      }
    }
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}
