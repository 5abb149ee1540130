// Stored-chunk validation for chunked HDF5 datasets (h5_chunk_check.hpp).
#include "data/h5_chunk_check.hpp"

#include <zlib.h>

#include <vector>

#include "data/h5_util.hpp"
#include "vtla/core/error.hpp"

namespace vtla::data::h5 {

namespace {

constexpr int kMaxRank = 32;  // H5S_MAX_RANK

// The filters whose output size this check can undo.
struct Pipeline {
  int deflate = -1, fletcher32 = -1;  // filter index in the pipeline, -1 when absent
};

Pipeline supported_pipeline(hid_t dcpl, const std::string& where) {
  Pipeline p;
  const int n = H5Pget_nfilters(dcpl);
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0, config = 0;
    size_t cd_count = 0;
    char name[64] = {0};
    const H5Z_filter_t id = H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &cd_count, nullptr, sizeof name, name, &config);
    if (id == H5Z_FILTER_DEFLATE) p.deflate = i;
    else if (id == H5Z_FILTER_FLETCHER32) p.fletcher32 = i;
    else if (id != H5Z_FILTER_SHUFFLE)
      throw Error(where, "filter " + std::to_string(id) + " ('" + std::string(name) +
                             "') is not supported; episode arrays may use deflate (gzip), shuffle and fletcher32");
  }
  return p;
}

// Bytes a zlib stream inflates to, reading at most `cap` + 1 of them; -1 when it is not a
// complete stream.
int64_t inflated_size(const std::vector<uint8_t>& in, size_t in_size, uint64_t cap) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return -1;
  std::vector<uint8_t> scratch(64 * 1024);
  z.next_in = const_cast<Bytef*>(in.data());
  z.avail_in = static_cast<uInt>(in_size);
  int status = Z_OK;
  while (status == Z_OK && z.total_out <= cap) {
    z.next_out = scratch.data();
    z.avail_out = static_cast<uInt>(scratch.size());
    status = inflate(&z, Z_NO_FLUSH);
    if (status == Z_BUF_ERROR && z.avail_in == 0) break;  // truncated stream
  }
  const int64_t out = status == Z_STREAM_END || z.total_out > cap ? static_cast<int64_t>(z.total_out) : -1;
  inflateEnd(&z);
  return out;
}

}  // namespace

void check_chunks(hid_t ds, hid_t dcpl, uint64_t elements, size_t file_elem_size, const std::string& file,
                  const std::string& path) {
  const std::string where = file + ":" + path;
  if (H5Pget_layout(dcpl) != H5D_CHUNKED || elements == 0) return;
  const Pipeline pipeline = supported_pipeline(dcpl, where);

  Hid space(H5Dget_space(ds));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[kMaxRank] = {0}, chunk[kMaxRank] = {0};
  if (rank <= 0 || rank > kMaxRank || H5Sget_simple_extent_dims(space.get(), dims, nullptr) != rank ||
      H5Pget_chunk(dcpl, rank, chunk) != rank)
    fail(file, path, "cannot read the chunk shape");
  uint64_t chunk_bytes = file_elem_size, grid = 1, along[kMaxRank] = {0};  // along[d]: chunks along dimension d
  for (int d = 0; d < rank; ++d) {
    if (chunk[d] == 0) throw Error(where, "refused: chunk dimension " + std::to_string(d) + " is 0 (corrupt)");
    along[d] = (dims[d] + chunk[d] - 1) / chunk[d];
    if (__builtin_mul_overflow(chunk_bytes, chunk[d], &chunk_bytes) || __builtin_mul_overflow(grid, along[d], &grid))
      throw Error(where, "refused: the chunk shape overflows (corrupt)");
  }
  hsize_t stored = 0;
  if (H5Dget_num_chunks(ds, space.get(), &stored) < 0) fail(file, path, "cannot count the stored chunks");
  if (stored != grid)
    throw Error(where, "refused: " + std::to_string(stored) + " of its " + std::to_string(grid) +
                           " chunks are stored (a partly written dataset reads as fill values)");

  Hid fid(H5Iget_file_id(ds));
  hsize_t file_size = 0;
  if (!fid.valid() || H5Fget_filesize(fid.get(), &file_size) < 0) fail(file, path, "cannot read the file size");

  // Every chunk, by its grid coordinates (a B-tree lookup each; by index would be quadratic).
  hsize_t offset[kMaxRank] = {0};
  std::vector<uint8_t> raw;
  for (uint64_t c = 0; c < grid; ++c) {
    uint64_t rest = c;
    for (int d = rank - 1; d >= 0; --d) {
      offset[d] = (rest % along[d]) * chunk[d];
      rest /= along[d];
    }
    unsigned mask = 0;
    haddr_t addr = HADDR_UNDEF;
    hsize_t size = 0;
    const std::string which = "chunk " + std::to_string(c) + " of " + std::to_string(grid);
    if (H5Dget_chunk_info_by_coord(ds, offset, &mask, &addr, &size) < 0 || addr == HADDR_UNDEF)
      fail(file, path, "cannot locate " + which);
    uint64_t end = 0;
    if (size == 0 || __builtin_add_overflow(static_cast<uint64_t>(addr), static_cast<uint64_t>(size), &end) || end > file_size)
      throw Error(where, "refused: " + which + " (" + std::to_string(size) + " bytes at offset " + std::to_string(addr) +
                             ") lies past the end of the " + std::to_string(file_size) + "-byte file (truncated or corrupt)");
    // Undo the pipeline's effect on the size, last filter first (shuffle keeps it).
    const bool applied_fletcher = pipeline.fletcher32 >= 0 && !(mask & (1u << pipeline.fletcher32));
    const bool applied_deflate = pipeline.deflate >= 0 && !(mask & (1u << pipeline.deflate));
    const bool checksum_outside = applied_fletcher && (!applied_deflate || pipeline.fletcher32 > pipeline.deflate);
    uint64_t unfiltered = size;
    auto strip_checksum = [&] {
      if (unfiltered < 4) throw Error(where, "refused: " + which + " is shorter than its fletcher32 checksum (corrupt)");
      unfiltered -= 4;
    };
    if (checksum_outside) strip_checksum();
    if (applied_deflate) {
      raw.resize(static_cast<size_t>(size));
      uint32_t read_mask = 0;
      if (H5Dread_chunk(ds, H5P_DEFAULT, offset, &read_mask, raw.data()) < 0) fail(file, path, "cannot read " + which);
      const int64_t inflated = inflated_size(raw, static_cast<size_t>(unfiltered), chunk_bytes + 4);
      if (inflated < 0) throw Error(where, "refused: " + which + " is not a complete deflate stream (corrupt)");
      unfiltered = static_cast<uint64_t>(inflated);
      if (applied_fletcher && !checksum_outside) strip_checksum();
    }
    if (unfiltered != chunk_bytes)
      throw Error(where, "refused: " + which + " holds " + std::to_string(unfiltered) + " bytes unfiltered, its chunk shape needs " +
                             std::to_string(chunk_bytes) + " (corrupt)");
  }
}

}  // namespace vtla::data::h5
