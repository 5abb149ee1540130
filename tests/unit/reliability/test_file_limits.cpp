// Hostile robot files, each refused by a limit before its parser allocates what the file claims:
// a URDF of 10^6 links, a forces CSV of 10^8 rows, an HDF5 dataset of 2^40 elements, a
// safetensors header of 100 MB. The large files are sparse or a few MB, never GBs on disk.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <zlib.h>

#include <unistd.h>

#include <cstring>
#include <fstream>

#include "hostile_case.hpp"
#include "vtla/core/kinematics.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::test {
namespace {

std::string path_of(const std::string& name) { return scratch_dir() + "/" + name; }

std::string write(const std::string& name, const std::string& text) {
  const std::string path = path_of(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void grow_sparse(const std::string& path, off_t size) { ASSERT_EQ(::truncate(path.c_str(), size), 0) << path; }

TEST(FileLimits, AUrdfOfAMillionLinksIsRefusedBeforeParsing) {
  // 10^6 links in 16.0 MB, just under the file-size limit: the link count refuses it.
  std::string urdf = "<robot name=\"r\">\n";
  urdf.reserve(17u << 20);
  for (int i = 0; i < 1000000; ++i) urdf += "<link name=\"l\"/>";
  urdf += "</robot>\n";
  const std::string links = write("links.urdf", urdf);
  urdf.clear();
  urdf.shrink_to_fit();
  expect_refused({"URDF with 10^6 links (16 MB)", "10,000 links per robot", {"links.urdf", "more than 10000 <link> elements"}},
                 [&] { RobotModel::from_file(links); });
  // The same robot spelled longer is refused on its size, before a byte is read.
  const std::string big = write("big.urdf", "<robot name=\"r\"><link name=\"base\"/></robot>\n");
  grow_sparse(big, 1ll << 30);
  expect_refused({"URDF file of 1 GiB (sparse)", "16 MiB per URDF", {"big.urdf", "over the 16777216-byte limit"}},
                 [&] { RobotModel::from_file(big); });
}

TEST(FileLimits, AForcesCsvOfAHundredMillionRowsIsRefused) {
  const tactile::TactileLayout layout =
      tactile::TactileLayout::load(std::string(VTLA_SOURCE_DIR) + "/configs/sensors/paxini_gripper.yaml");
  // 10^8 rows of ~40 bytes: a valid header, then a sparse tail (4 GB on paper).
  const std::string huge = write("huge.csv", "pad,taxel,fx,fy,fz\n");
  grow_sparse(huge, 40ll * 100000000);
  expect_refused({"forces CSV of 10^8 rows (4 GB, sparse)", "16 MiB per forces CSV", {"huge.csv", "over the 16777216-byte limit"}},
                 [&] { tactile::read_forces_csv(huge, layout); });
  // Under the size limit, the line count refuses: 2 x 10^6 blank lines.
  const std::string blank = write("blank.csv", "pad,taxel,fx,fy,fz\n" + std::string(2000000, '\n'));
  expect_refused({"forces CSV of 2 x 10^6 lines (2 MB)", "10^6 lines per forces CSV", {"blank.csv", "more than 1000000 lines"}},
                 [&] { tactile::read_forces_csv(blank, layout); });
}

// An episode file whose demo_0/actions claims [rows, 8] float32, chunked and never written: the
// file is a few KB whatever it claims.
std::string claiming_episode(const std::string& name, hsize_t rows) {
  const std::string path = path_of(name);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t data = H5Gcreate2(f, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t demo = H5Gcreate2(data, "demo_0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  auto attr = [](hid_t obj, const char* name, hid_t type, const void* value) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value);
    H5Aclose(a);
    H5Sclose(space);
  };
  const int64_t one = 1, success = 1;
  const double fps = 10;
  attr(data, "total", H5T_NATIVE_INT64, &one);
  attr(demo, "success", H5T_NATIVE_INT64, &success);
  attr(demo, "fps", H5T_NATIVE_DOUBLE, &fps);
  const hsize_t dims[2] = {rows, 8}, chunk[2] = {1024, 8};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 2, chunk);
  const hid_t ds = H5Dcreate2(demo, "actions", H5T_IEEE_F32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  EXPECT_GE(ds, 0);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Gclose(demo);
  H5Gclose(data);
  EXPECT_GE(H5Fclose(f), 0);
  return path;
}

TEST(FileLimits, AnHdf5DatasetClaiming2To40ElementsIsRefusedBeforeAllocating) {
  const std::string path = claiming_episode("claims.h5", 1ull << 37);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  EXPECT_LT(static_cast<long>(in.tellg()), 64 * 1024) << "the claim must cost the file nothing";
  expect_refused({"HDF5 episode claiming 2^40 float32 elements (file of a few KB)", "4 GiB per array read whole",
                  {"claims.h5:/data/demo_0/actions", "1099511627776 elements", "over the 4294967296-byte limit"}},
                 [&] { EpisodeReader(path).read("demo_0", false); });
}

TEST(FileLimits, AnHdf5DatasetUnderTheArrayLimitIsRefusedWhenTheFileDoesNotStoreIt) {
  // [2^25, 8] float32 is 1 GiB, under the 4 GiB limit: the reader allocates only what the file
  // stores (here nothing; a libFuzzer input found the allocation).
  const std::string path = claiming_episode("claims_1gib.h5", 1ull << 25);
  expect_refused({"HDF5 episode claiming 1 GiB it does not store (file of a few KB)", "stored bytes cover the shape",
                  {"claims_1gib.h5:/data/demo_0/actions", "stores 0 bytes", "need 1073741824"}},
                 [&] { EpisodeReader(path).read("demo_0", false); });
}

// A two-step episode written gzip-chunked (one time step per chunk: demo_0/actions is [2, 10]
// float32 in two 40-byte chunks), then opened for writing so a test can replace its chunks.
hid_t gzip_episode_for_editing(const std::string& path) {
  Episode ep;
  for (auto* a : {&ep.state, &ep.actions}) a->shape = {2, a == &ep.state ? 7 : 10};
  ep.state.data.assign(14, 0.5f);
  ep.actions.data.assign(20, 0.25f);
  ep.attrs.fps = 10;
  EpisodeWriter w(path, {"unit-test", 4});
  w.append(ep);
  w.finish();
  EXPECT_EQ(EpisodeReader(path).read("demo_0", false).actions.data, ep.actions.data) << "the unedited file reads";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
}

std::string deflated(size_t bytes) {
  std::vector<uint8_t> plain(bytes, 7);
  uLongf size = compressBound(bytes);
  std::string out(size, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size, plain.data(), bytes), Z_OK);
  out.resize(size);
  return out;
}

TEST(FileLimits, AnHdf5ChunkThatInflatesShortIsRefusedBeforeLibhdf5ReadsPastIt) {
  // libhdf5 1.10 copies a whole chunk out of whatever deflate returned; a libFuzzer input made it
  // read 2560 bytes from a 46-byte buffer. Here chunk 0 inflates to 12 of its 40 bytes.
  const std::string path = path_of("short_chunk.hdf5");
  const hid_t f = gzip_episode_for_editing(path);
  ASSERT_GE(f, 0);
  const hid_t ds = H5Dopen2(f, "data/demo_0/actions", H5P_DEFAULT);
  const std::string chunk = deflated(12);
  const hsize_t origin[2] = {0, 0};
  EXPECT_GE(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, origin, chunk.size(), chunk.data()), 0);
  H5Dclose(ds);
  EXPECT_GE(H5Fclose(f), 0);
  expect_refused({"HDF5 chunk inflating to 12 of its 40 bytes", "each chunk unfilters to its size",
                  {"short_chunk.hdf5:/data/demo_0/actions", "chunk 0 of 2 holds 12 bytes unfiltered", "needs 40"}},
                 [&] { EpisodeReader(path).read("demo_0", false); });
}

TEST(FileLimits, AnHdf5DatasetWithUnwrittenChunksIsRefused) {
  // The same actions recreated with only their first chunk stored: the rest would read as fill.
  const std::string path = path_of("partial_chunks.hdf5");
  const hid_t f = gzip_episode_for_editing(path);
  ASSERT_GE(f, 0);
  const hid_t demo = H5Gopen2(f, "data/demo_0", H5P_DEFAULT);
  EXPECT_GE(H5Ldelete(demo, "actions", H5P_DEFAULT), 0);
  const hsize_t dims[2] = {2, 10}, chunk_dims[2] = {1, 10}, origin[2] = {0, 0};
  const hid_t space = H5Screate_simple(2, dims, nullptr), dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 2, chunk_dims);
  H5Pset_deflate(dcpl, 4);
  const hid_t ds = H5Dcreate2(demo, "actions", H5T_IEEE_F32LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  const std::string chunk = deflated(40);
  EXPECT_GE(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, origin, chunk.size(), chunk.data()), 0);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Gclose(demo);
  EXPECT_GE(H5Fclose(f), 0);
  expect_refused({"HDF5 dataset with 1 of its 2 chunks stored", "every chunk stored",
                  {"partial_chunks.hdf5:/data/demo_0/actions", "1 of its 2 chunks are stored"}},
                 [&] { EpisodeReader(path).read("demo_0", false); });
}

TEST(FileLimits, AnEpisodeFileThatCrashesLibhdf5IsRefusedByTheVerificationChild) {
  // A fuzzed file whose local heap makes libhdf5 1.10 copy into NULL (SIGSEGV in any process
  // that reads it); verify_in_child turns that into an Error and this process goes on.
  const std::string crash = std::string(VTLA_FUZZ_UPSTREAM_DIR) + "/episode/libhdf5_local_heap_null_copy.hdf5";
  try {
    EpisodeReader::verify_in_child(crash, 60);
    FAIL() << "the crashing file was not refused";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("libhdf5_local_heap_null_copy.hdf5"), std::string::npos) << m;
    EXPECT_NE(m.find("verification child"), std::string::npos) << m;
    EXPECT_NE(m.find("corrupt or hostile file"), std::string::npos) << m;
  }
  // A good file passes; a refused one gives the reader's own message.
  const std::string good = path_of("verify_good.hdf5");
  H5Fclose(gzip_episode_for_editing(good));
  EXPECT_NO_THROW(EpisodeReader::verify_in_child(good, 60));
  try {
    EpisodeReader::verify_in_child(claiming_episode("verify_claims.h5", 1ull << 25), 60);
    FAIL() << "the claiming file was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stores 0 bytes"), std::string::npos) << e.what();
  }
}

std::string u64le(uint64_t v) {
  std::string out(8, '\0');
  std::memcpy(out.data(), &v, 8);
  return out;
}

TEST(FileLimits, ASafetensorsHeaderOf100MBIsRefusedWithoutReadingIt) {
  // The length field says 100,000,000; the header is there on paper (sparse), never read.
  const std::string path = write("header.safetensors", u64le(100000000) + "{\"a\": ");
  grow_sparse(path, 8 + 100000000 + 64);
  expect_refused({"safetensors header of 100 MB (sparse)", "16 MiB per header",
                  {"header.safetensors", "header length 100000000 exceeds the 16777216-byte limit"}},
                 [&] { SafetensorsFile::open(path); });
}

// A header of `size` bytes: `element` repeated in one JSON array, padded with spaces.
std::string junk_header(size_t size, const std::string& element) {
  std::string json = "[" + element;
  json.reserve(size);
  while (json.size() + element.size() + 2 <= size) json += "," + element;
  json += "]";
  json.resize(size, ' ');
  return u64le(json.size()) + json;
}

TEST(FileLimits, TheCostliestSafetensorsHeadersUnderTheSizeLimitAreRefusedOnTheirValueCount) {
  // 16 MiB of "[{},{},...]" or "[0,0,...]": the JSON that costs the most memory per byte (a map
  // per 3 bytes) and the most values per byte; the value count refuses both within the first MBs.
  const std::string objects = write("objects.safetensors", junk_header(16u << 20, "{}"));
  expect_refused({"safetensors header of 16 MiB of empty objects", "10^6 JSON values per header",
                  {"objects.safetensors", "more than 1000000 JSON values"}},
                 [&] { SafetensorsFile::open(objects); });
  const std::string zeros = write("zeros.safetensors", junk_header(16u << 20, "0"));
  expect_refused({"safetensors header of 16 MiB of zeros", "10^6 JSON values per header",
                  {"zeros.safetensors", "more than 1000000 JSON values"}},
                 [&] { SafetensorsFile::open(zeros); });
}

}  // namespace
}  // namespace vtla::test
