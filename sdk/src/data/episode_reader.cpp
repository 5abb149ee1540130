// EpisodeReader: read-only access to an episode file, tolerant of h5py-written files.
#include <hdf5.h>

#include <algorithm>
#include <filesystem>

#include "data/h5_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace vtla {

using data::h5::Hid;

struct EpisodeReader::Impl {
  std::string path;
  Hid file;
  Hid data_group;

  Hid open_demo(const std::string& demo) const {
    if (!data::h5::exists(data_group.get(), demo)) throw Error(path + ":/data/" + demo, "no such demo");
    Hid g(H5Gopen2(data_group.get(), demo.c_str(), H5P_DEFAULT));
    if (!g.valid()) data::h5::fail(path, "/data/" + demo, "cannot open group");
    return g;
  }
};

EpisodeReader::EpisodeReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  data::h5::quiet();
  impl_->path = path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path, "no such file");
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 <= 0) {
    data::h5::last_error();  // clear
    throw Error(path, "not an HDF5 file");
  }
  impl_->file = Hid(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!impl_->file.valid()) data::h5::fail(path, "/", "cannot open HDF5 file (truncated or corrupt?)");
  if (!data::h5::exists(impl_->file.get(), "data")) throw Error(path + ":/data", "missing group (not an episode file)");
  impl_->data_group = Hid(H5Gopen2(impl_->file.get(), "data", H5P_DEFAULT));
  if (!impl_->data_group.valid()) data::h5::fail(path, "/data", "cannot open group");
}

EpisodeReader::~EpisodeReader() = default;
EpisodeReader::EpisodeReader(EpisodeReader&&) noexcept = default;
EpisodeReader& EpisodeReader::operator=(EpisodeReader&&) noexcept = default;

const std::string& EpisodeReader::path() const noexcept { return impl_->path; }

std::vector<std::string> EpisodeReader::demos() const {
  std::vector<std::string> names = data::h5::children(impl_->data_group.get(), impl_->path, "/data");
  // Numeric order on the suffix of "demo_<N>"; anything else sorts after, by name.
  auto key = [](const std::string& n) -> std::pair<int64_t, std::string> {
    if (n.rfind("demo_", 0) == 0 && n.size() > 5 &&
        std::all_of(n.begin() + 5, n.end(), [](char c) { return c >= '0' && c <= '9'; }) && n.size() < 24)
      return {std::stoll(n.substr(5)), n};
    return {INT64_MAX, n};
  };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) { return key(a) < key(b); });
  return names;
}

int64_t EpisodeReader::total() const {
  return data::h5::read_attr_int(impl_->data_group.get(), "total", impl_->path, "/data");
}

std::string EpisodeReader::env() const {
  if (!data::h5::has_attr(impl_->data_group.get(), "env")) return "";
  return data::h5::read_attr_string(impl_->data_group.get(), "env", impl_->path, "/data");
}

int64_t EpisodeReader::format_version() const {
  if (!data::h5::has_attr(impl_->data_group.get(), "format_version")) return 0;
  return data::h5::read_attr_int(impl_->data_group.get(), "format_version", impl_->path, "/data");
}

EpisodeAttrs EpisodeReader::attrs(const std::string& demo) const {
  Hid g = impl_->open_demo(demo);
  const std::string& f = impl_->path;
  const std::string where = "/data/" + demo;
  auto opt_string = [&](const char* name) {
    return data::h5::has_attr(g.get(), name) ? data::h5::read_attr_string(g.get(), name, f, where) : std::string();
  };
  EpisodeAttrs a;
  a.prompt = opt_string("prompt");
  a.task = opt_string("task");
  a.object = opt_string("object");
  // success and fps are part of the format: required.
  a.success = data::h5::read_attr_int(g.get(), "success", f, where) != 0;
  a.fps = data::h5::read_attr_double(g.get(), "fps", f, where);
  return a;
}

int64_t EpisodeReader::length(const std::string& demo) const {
  Hid g = impl_->open_demo(demo);
  const auto shape = data::h5::dataset_shape(g.get(), "actions", impl_->path, "/data/" + demo);
  if (shape.size() != 2) throw Error(impl_->path + ":/data/" + demo + "/actions", "expected [T, A], got " + shape_string(shape));
  return shape[0];
}

Episode EpisodeReader::read(const std::string& demo, bool load_images) const {
  Hid g = impl_->open_demo(demo);
  const std::string& f = impl_->path;
  const std::string where = "/data/" + demo;
  Episode ep;
  ep.attrs = attrs(demo);
  ep.actions.shape = data::h5::read_float(g.get(), "actions", ep.actions.data, f, where);
  if (!data::h5::exists(g.get(), "obs")) throw Error(f + ":" + where + "/obs", "missing group");
  Hid obs(H5Gopen2(g.get(), "obs", H5P_DEFAULT));
  if (!obs.valid()) data::h5::fail(f, where + "/obs", "cannot open group");
  const std::string owhere = where + "/obs";
  ep.state.shape = data::h5::read_float(obs.get(), "state", ep.state.data, f, owhere);
  if (data::h5::exists(obs.get(), "robot_q"))
    ep.robot_q.shape = data::h5::read_float(obs.get(), "robot_q", ep.robot_q.data, f, owhere);
  if (load_images) {
    if (data::h5::exists(obs.get(), "base_rgb"))
      ep.base_rgb.shape = data::h5::read_u8(obs.get(), "base_rgb", ep.base_rgb.data, f, owhere);
    if (data::h5::exists(obs.get(), "wrist_rgb"))
      ep.wrist_rgb.shape = data::h5::read_u8(obs.get(), "wrist_rgb", ep.wrist_rgb.data, f, owhere);
  }
  if (data::h5::exists(obs.get(), "tactile")) {
    Hid tac(H5Gopen2(obs.get(), "tactile", H5P_DEFAULT));
    if (!tac.valid()) data::h5::fail(f, owhere + "/tactile", "cannot open group");
    for (const std::string& group : data::h5::children(tac.get(), f, owhere + "/tactile")) {
      FloatArray& a = ep.tactile[group];
      a.shape = data::h5::read_float(tac.get(), group, a.data, f, owhere + "/tactile");
    }
  }
  // The same shape rules as the writer, now naming the file and demo.
  validate_episode(ep, f + ":" + where);
  return ep;
}

}  // namespace vtla
