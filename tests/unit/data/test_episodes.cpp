// Episode HDF5 format: round trip, attributes, atomic replacement, corrupt and incomplete files.
#include <hdf5.h>

#include <filesystem>
#include <cstring>
#include <fstream>
#include <functional>

#include "data_test_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace vtla {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

Episode make_episode(int64_t T, std::mt19937& rng, bool images = true) {
  Episode ep;
  if (images) {
    ep.base_rgb = test::random_bytes({T, 4, 5, 3}, rng);
    ep.wrist_rgb = test::random_bytes({T, 3, 2, 3}, rng);
  }
  ep.tactile["left"] = test::random_floats({T, 6, 3}, rng);
  ep.tactile["right"] = test::random_floats({T, 6, 3}, rng);
  ep.state = test::random_floats({T, 7}, rng);
  if (images) ep.robot_q = test::random_floats({T, 8}, rng);  // optional: the image-less demo has none
  ep.actions = test::random_floats({T, 10}, rng);
  ep.attrs.prompt = "pick up the metal cup";
  ep.attrs.task = "pick_place";
  ep.attrs.object = "metal_cup_" + std::to_string(T);
  ep.attrs.success = (T % 2) == 1;
  ep.attrs.fps = 10.0;
  return ep;
}

template <typename T>
void expect_same(const Array<T>& a, const Array<T>& b) {
  EXPECT_EQ(a.shape, b.shape);
  ASSERT_EQ(a.data.size(), b.data.size());
  if (!a.data.empty()) EXPECT_EQ(0, std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(T)));  // bit-exact
}

void write_file(const std::string& path, const std::vector<Episode>& eps, const std::string& env = "unit-test") {
  EpisodeWriter w(path, {env, 0});
  for (const auto& e : eps) w.append(e);
  w.finish();
}

class EpisodeFile : public TempDir {};

TEST_F(EpisodeFile, RoundTripIsBitExact) {
  std::mt19937 rng(1);
  const std::vector<Episode> eps = {make_episode(3, rng), make_episode(5, rng), make_episode(2, rng, false)};
  for (int gzip : {0, 4}) {
    const std::string p = path("ep" + std::to_string(gzip) + ".hdf5");
    EpisodeWriter w(p, {"sim:ur5", gzip});
    EXPECT_EQ(w.append(eps[0]), "demo_0");
    EXPECT_EQ(w.append(eps[1]), "demo_1");
    EXPECT_EQ(w.append(eps[2]), "demo_2");
    EXPECT_FALSE(fs::exists(p));  // nothing visible before finish()
    w.finish();

    EpisodeReader r(p);
    EXPECT_EQ(r.demos(), (std::vector<std::string>{"demo_0", "demo_1", "demo_2"}));
    EXPECT_EQ(r.total(), 10);
    EXPECT_EQ(r.env(), "sim:ur5");
    EXPECT_EQ(r.format_version(), kEpisodeFormatVersion);
    for (size_t i = 0; i < eps.size(); ++i) {
      const std::string demo = "demo_" + std::to_string(i);
      const Episode got = r.read(demo);
      EXPECT_EQ(r.length(demo), eps[i].length());
      expect_same(got.actions, eps[i].actions);
      expect_same(got.state, eps[i].state);
      expect_same(got.robot_q, eps[i].robot_q);
      EXPECT_EQ(got.robot_q.empty(), i == 2);
      expect_same(got.base_rgb, eps[i].base_rgb);
      expect_same(got.wrist_rgb, eps[i].wrist_rgb);
      ASSERT_EQ(got.tactile.size(), 2u);
      expect_same(got.tactile.at("left"), eps[i].tactile.at("left"));
      expect_same(got.tactile.at("right"), eps[i].tactile.at("right"));
      EXPECT_EQ(got.attrs.prompt, eps[i].attrs.prompt);
      EXPECT_EQ(got.attrs.task, eps[i].attrs.task);
      EXPECT_EQ(got.attrs.object, eps[i].attrs.object);
      EXPECT_EQ(got.attrs.success, eps[i].attrs.success);
      EXPECT_EQ(got.attrs.fps, 10.0);
      const Episode no_img = r.read(demo, false);
      EXPECT_TRUE(no_img.base_rgb.empty());
      expect_same(no_img.actions, eps[i].actions);
    }
  }
}

TEST_F(EpisodeFile, DemosSortNumerically) {
  std::mt19937 rng(2);
  std::vector<Episode> eps;
  for (int i = 0; i < 12; ++i) eps.push_back(make_episode(1, rng, false));
  write_file(path("many.hdf5"), eps);
  const auto demos = EpisodeReader(path("many.hdf5")).demos();
  ASSERT_EQ(demos.size(), 12u);
  EXPECT_EQ(demos[2], "demo_2");
  EXPECT_EQ(demos[10], "demo_10");
}

TEST_F(EpisodeFile, InvalidEpisodeIsRejectedBeforeWriting) {
  std::mt19937 rng(3);
  Episode bad = make_episode(3, rng);
  bad.state = test::random_floats({4, 7}, rng);  // T mismatch
  EpisodeWriter w(path("x.hdf5"));
  try {
    w.append(bad);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obs/state has 4 time steps"), std::string::npos) << e.what();
  }
  Episode bad_img = make_episode(3, rng);
  bad_img.base_rgb = test::random_bytes({3, 4, 5, 4}, rng);
  EXPECT_THROW(w.append(bad_img), Error);
  Episode bad_q = make_episode(3, rng);
  bad_q.robot_q = test::random_floats({2, 8}, rng);
  try {
    w.append(bad_q);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obs/robot_q"), std::string::npos) << e.what();
  }
  EXPECT_EQ(w.append(make_episode(2, rng)), "demo_0");  // still usable
  w.finish();
  EXPECT_EQ(EpisodeReader(path("x.hdf5")).demos().size(), 1u);
}

TEST_F(EpisodeFile, FailingWriteLeavesExistingFileUntouched) {
  std::mt19937 rng(4);
  const std::string p = path("keep.hdf5");
  write_file(p, {make_episode(3, rng)});
  std::ifstream in(p, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(in)), {});

  // A writer that dies by exception half-way (after one good episode) must not replace the file.
  try {
    EpisodeWriter w(p);
    w.append(make_episode(4, rng));
    throw std::runtime_error("simulated crash in the data generator");
  } catch (const std::runtime_error&) {
  }
  std::ifstream in2(p, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(in2)), {});
  EXPECT_EQ(before, after);
  EXPECT_EQ(EpisodeReader(p).demos().size(), 1u);
  // ... and no temp file is left behind.
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1u);

  // A successful write replaces it.
  write_file(p, {make_episode(2, rng), make_episode(2, rng)});
  EXPECT_EQ(EpisodeReader(p).demos().size(), 2u);
}

void expect_error(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST_F(EpisodeFile, MissingNonHdf5AndTruncatedFilesNameTheFile) {
  expect_error([&] { EpisodeReader r(path("nope.hdf5")); }, {path("nope.hdf5"), "no such file"});
  {
    std::ofstream(path("text.hdf5")) << "this is not HDF5\n";
  }
  expect_error([&] { EpisodeReader r(path("text.hdf5")); }, {path("text.hdf5"), "not an HDF5 file"});

  std::mt19937 rng(5);
  const std::string p = path("trunc.hdf5");
  write_file(p, {make_episode(5, rng), make_episode(5, rng)});
  fs::resize_file(p, fs::file_size(p) / 2);
  // Either the open or the read fails, always with a vtla::Error naming the file.
  expect_error(
      [&] {
        EpisodeReader r(p);
        for (const auto& d : r.demos()) r.read(d);
      },
      {p});
}

TEST_F(EpisodeFile, MissingDatasetAndAttributeNameTheHdf5Path) {
  std::mt19937 rng(6);
  const std::string p = path("edit.hdf5");
  write_file(p, {make_episode(3, rng), make_episode(3, rng)});
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/data/demo_1/obs/state", H5P_DEFAULT), 0);
    const hid_t g = H5Gopen2(f, "/data/demo_0", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(g, "success"), 0);
    H5Gclose(g);
    H5Fclose(f);
  }
  EpisodeReader r(p);
  expect_error([&] { r.read("demo_1"); }, {p, "/data/demo_1/obs/state", "missing dataset"});
  expect_error([&] { r.attrs("demo_0"); }, {p, "/data/demo_0", "missing attribute 'success'"});
  expect_error([&] { r.read("demo_7"); }, {p, "/data/demo_7", "no such demo"});
}

// Attributes with an array dataspace: the readers have room for one value, so H5Aread would
// write past it (and leak the extra variable-length strings). Refused, naming the attribute (the
// fuzz regression episode/attribute_array_*.hdf5).
TEST_F(EpisodeFile, AttributeHoldingSeveralValuesIsRefused) {
  std::mt19937 rng(7);
  const std::string p = path("array_attr.hdf5");
  write_file(p, {make_episode(2, rng, false)});
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t g = H5Gopen2(f, "/data/demo_0", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(g, "prompt"), 0);
    ASSERT_GE(H5Adelete(g, "fps"), 0);
    const hsize_t two = 2;
    const hid_t space = H5Screate_simple(1, &two, nullptr);
    const hid_t vstr = H5Tcopy(H5T_C_S1);
    H5Tset_size(vstr, H5T_VARIABLE);
    const char* prompts[2] = {"pick up the cup", "and the saucer"};
    const hid_t a = H5Acreate2(g, "prompt", vstr, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, vstr, prompts);
    H5Aclose(a);
    const double rates[2] = {10, 20};
    const hid_t b = H5Acreate2(g, "fps", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(b, H5T_NATIVE_DOUBLE, rates);
    H5Aclose(b);
    H5Tclose(vstr);
    H5Sclose(space);
    H5Gclose(g);
    H5Fclose(f);
  }
  EpisodeReader r(p);
  expect_error([&] { r.attrs("demo_0"); }, {p, "/data/demo_0", "attribute 'prompt' holds 2 values, expected one"});
}

// A file as h5py would write it from numpy: variable-length string attributes, success as numpy's
// bool (an int8 enum FALSE/TRUE), f64 state and actions, no format attributes.
TEST_F(EpisodeFile, ReadsH5pyStyleFiles) {
  const std::string p = path("h5py.hdf5");
  const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t data = H5Gcreate2(f, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t demo = H5Gcreate2(data, "demo_0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t obs = H5Gcreate2(demo, "obs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double values[6] = {0.5, 1.5, 2.5, 3.5, 4.5, 5.5};
  const hsize_t dims[2] = {3, 2};
  const hid_t space = H5Screate_simple(2, dims, nullptr);
  for (hid_t parent : {demo, obs}) {
    const hid_t ds = H5Dcreate2(parent, parent == demo ? "actions" : "state", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
    H5Dclose(ds);
  }
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t vstr = H5Tcopy(H5T_C_S1);
  H5Tset_size(vstr, H5T_VARIABLE);
  const char* prompt = "fold the towel";
  const hid_t a1 = H5Acreate2(demo, "prompt", vstr, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a1, vstr, &prompt);
  H5Aclose(a1);
  const hid_t boolean = H5Tenum_create(H5T_NATIVE_INT8);
  int8_t v = 0;
  H5Tenum_insert(boolean, "FALSE", &v);
  v = 1;
  H5Tenum_insert(boolean, "TRUE", &v);
  const hid_t a2 = H5Acreate2(demo, "success", boolean, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a2, boolean, &v);
  H5Aclose(a2);
  const double fps = 15;
  const hid_t a3 = H5Acreate2(demo, "fps", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a3, H5T_NATIVE_DOUBLE, &fps);
  H5Aclose(a3);
  H5Tclose(boolean);
  H5Tclose(vstr);
  H5Sclose(scalar);
  H5Sclose(space);
  H5Gclose(obs);
  H5Gclose(demo);
  H5Gclose(data);
  H5Fclose(f);

  EpisodeReader r(p);
  EXPECT_EQ(r.format_version(), 0);
  EXPECT_EQ(r.env(), "");
  const Episode ep = r.read("demo_0");
  EXPECT_EQ(ep.attrs.prompt, "fold the towel");
  EXPECT_TRUE(ep.attrs.success);
  EXPECT_EQ(ep.attrs.fps, 15.0);
  EXPECT_EQ(ep.attrs.task, "");
  EXPECT_EQ(ep.state.data, (std::vector<float>{0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f}));
  EXPECT_EQ(ep.actions.shape, (std::vector<int64_t>{3, 2}));
  EXPECT_TRUE(ep.tactile.empty());
}

TEST_F(EpisodeFile, FileWithoutDataGroupIsRejected) {
  const std::string p = path("empty.hdf5");
  const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  expect_error([&] { EpisodeReader r(p); }, {p, "/data", "missing group"});
}

}  // namespace
}  // namespace vtla
