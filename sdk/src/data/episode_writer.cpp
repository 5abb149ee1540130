// EpisodeWriter: builds the whole file under a temp name, renames it into place on finish().
#include <hdf5.h>

#include "data/atomic_file.hpp"
#include "data/h5_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace vtla {

using data::h5::Hid;

struct EpisodeWriter::Impl {
  std::string path;
  EpisodeWriterOptions options;
  data::AtomicFile temp;
  Hid file;
  Hid data_group;
  int64_t count = 0;
  int64_t total = 0;
  bool poisoned = false;
  bool finished = false;

  Impl(std::string p, EpisodeWriterOptions o) : path(std::move(p)), options(std::move(o)), temp(path) {}
};

EpisodeWriter::EpisodeWriter(std::string path, EpisodeWriterOptions options) {
  data::h5::quiet();
  if (options.gzip_level < 0 || options.gzip_level > 9) throw Error(path, "gzip_level must be in 0..9");
  impl_ = std::make_unique<Impl>(std::move(path), std::move(options));
  const std::string& tmp = impl_->temp.temp_path();
  impl_->file = Hid(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!impl_->file.valid()) data::h5::fail(impl_->path, "/", "cannot create HDF5 file '" + tmp + "'");
  impl_->data_group = Hid(H5Gcreate2(impl_->file.get(), "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!impl_->data_group.valid()) data::h5::fail(impl_->path, "/data", "cannot create group");
}

EpisodeWriter::~EpisodeWriter() {
  // Close HDF5 handles before AtomicFile's destructor unlinks the unfinished temp file.
  if (impl_) {
    impl_->data_group.reset();
    impl_->file.reset();
  }
}

int64_t EpisodeWriter::count() const noexcept { return impl_->count; }

std::string EpisodeWriter::append(const Episode& ep) {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path, "append() after finish()");
  if (m.poisoned) throw Error(m.path, "an earlier append() failed; this writer cannot be used");
  const std::string name = "demo_" + std::to_string(m.count);
  validate_episode(ep, m.path + ": " + name);  // before anything is written: a bad episode leaves no trace

  const std::string& f = m.path;
  const std::string where = "/data/" + name;
  try {
    Hid demo(H5Gcreate2(m.data_group.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!demo.valid()) data::h5::fail(f, where, "cannot create group");
    const int gz = m.options.gzip_level;
    data::h5::write_dataset(demo.get(), "actions", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, ep.actions.shape,
                            ep.actions.data.data(), gz, f, where);
    Hid obs(H5Gcreate2(demo.get(), "obs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!obs.valid()) data::h5::fail(f, where + "/obs", "cannot create group");
    const std::string owhere = where + "/obs";
    data::h5::write_dataset(obs.get(), "state", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, ep.state.shape,
                            ep.state.data.data(), gz, f, owhere);
    if (!ep.robot_q.empty())
      data::h5::write_dataset(obs.get(), "robot_q", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, ep.robot_q.shape,
                              ep.robot_q.data.data(), gz, f, owhere);
    if (!ep.base_rgb.empty())
      data::h5::write_dataset(obs.get(), "base_rgb", H5T_STD_U8LE, H5T_NATIVE_UINT8, ep.base_rgb.shape,
                              ep.base_rgb.data.data(), gz, f, owhere);
    if (!ep.wrist_rgb.empty())
      data::h5::write_dataset(obs.get(), "wrist_rgb", H5T_STD_U8LE, H5T_NATIVE_UINT8, ep.wrist_rgb.shape,
                              ep.wrist_rgb.data.data(), gz, f, owhere);
    if (!ep.tactile.empty()) {
      Hid tac(H5Gcreate2(obs.get(), "tactile", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      if (!tac.valid()) data::h5::fail(f, owhere + "/tactile", "cannot create group");
      for (const auto& [group, forces] : ep.tactile)
        data::h5::write_dataset(tac.get(), group, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, forces.shape,
                                forces.data.data(), gz, f, owhere + "/tactile");
    }
    data::h5::write_attr_string(demo.get(), "prompt", ep.attrs.prompt, f, where);
    data::h5::write_attr_string(demo.get(), "task", ep.attrs.task, f, where);
    data::h5::write_attr_string(demo.get(), "object", ep.attrs.object, f, where);
    data::h5::write_attr_int(demo.get(), "success", ep.attrs.success ? 1 : 0, f, where);
    data::h5::write_attr_double(demo.get(), "fps", ep.attrs.fps, f, where);
    data::h5::write_attr_int(demo.get(), "num_samples", ep.length(), f, where);
  } catch (...) {
    m.poisoned = true;  // a half-written group is in the temp file; it will never be renamed
    throw;
  }
  ++m.count;
  m.total += ep.length();
  return name;
}

void EpisodeWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path, "finish() called twice");
  if (m.poisoned) throw Error(m.path, "an earlier append() failed; not replacing the file");
  const std::string& f = m.path;
  data::h5::write_attr_int(m.data_group.get(), "total", m.total, f, "/data");
  data::h5::write_attr_string(m.data_group.get(), "env", m.options.env, f, "/data");
  data::h5::write_attr_string(m.data_group.get(), "format", "vtla-episodes", f, "/data");
  data::h5::write_attr_int(m.data_group.get(), "format_version", kEpisodeFormatVersion, f, "/data");
  m.data_group.reset();
  if (H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL) < 0) data::h5::fail(f, "/", "cannot flush");
  // Close explicitly so the status is checked (Hid::reset ignores it): HDF5 writes its metadata here.
  if (H5Fclose(m.file.release()) < 0) data::h5::fail(f, "/", "cannot close");
  m.temp.commit();
  m.finished = true;
}

}  // namespace vtla
