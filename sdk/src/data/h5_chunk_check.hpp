#pragma once
// Validation of a chunked dataset's stored chunks before libhdf5 reads them. Internal header.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace vtla::data::h5 {

// For a chunked dataset of `elements` elements of `file_elem_size` bytes (`dcpl`: its creation
// property list, H5Dget_create_plist): refuses filters other
// than deflate, shuffle and fletcher32, a dataset with unwritten chunks, a chunk whose stored
// bytes lie past the end of the file, and a chunk that does not unfilter to exactly its chunk
// size. libhdf5 1.10 copies a full chunk out of whatever the filter returned, so a deflate stream
// that inflates short makes H5Dread read past its buffer. No-op for other layouts. Throws
// vtla::Error naming "<file>:<path>".
void check_chunks(hid_t ds, hid_t dcpl, uint64_t elements, size_t file_elem_size, const std::string& file,
                  const std::string& path);

}  // namespace vtla::data::h5
