#include "policy/observation_spec.hpp"

#include <cstring>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/param_schema.hpp"

namespace vtla::detail {

namespace {

constexpr VtlaParamSpec kObservation[] = {
    Param("cameras", "string_list").def("[]").doc("image keys, e.g. [images/base, images/wrist]"),
    Param("image_size", "int").def("224").min(8).doc("camera images are S x S"),
    Param("tactile", "any").def("[]").doc("tactile groups: {key, layout, size, mode}"),
    Param("prompt", "string").def("\"\"").doc("the prompt example observations carry"),
    Param("history", "int").def("1").min(1).max(16)
        .doc("observation steps per sample (Diffusion Policy: 2): > 1 feeds [B,T,...] tensors, oldest first"),
};

constexpr VtlaParamSpec kTactileGroup[] = {
    Param("key", "string").required().doc("observation key, e.g. tactile/gripper"),
    Param("layout", "path").required().doc("sensor layout (configs/sensors/*.yaml)"),
    Param("size", "int").def("224").min(4).doc("tactile image size fed to the encoder"),
    Param("mode", "choice").choices("fixed|per_frame").def("fixed").doc("normalisation ranges"),
    Param("interpolation", "choice").choices("area|linear").def("area").doc("resize interpolation"),
};

template <size_t N>
ParamSchema schema(const char* owner, const VtlaParamSpec (&p)[N]) {
  return ParamSchema{owner, p, N};
}

std::string shape_str(const torch::Tensor& t) { return shape_string(shape_of(t)); }

}  // namespace

ObservationSpec ObservationSpec::from_config(const ConfigNode& block) {
  ObservationSpec s;
  ConfigNode c = check_params(block.is_null() ? ConfigNode::map() : block, schema("policy.observation", kObservation));
  s.cameras_ = c.at("cameras").as_string_list();
  s.image_size_ = c.at("image_size").as_int();
  s.prompt_ = c.at("prompt").as_string();
  s.history_ = c.at("history").as_int();
  const ConfigNode& groups = c.at("tactile");
  s.tactile_block_ = groups;
  if (!groups.is_sequence() && !groups.is_null())
    throw Error(groups.loc().str() + ": policy.observation.tactile must be a list of {key, layout, size, mode}");
  for (size_t i = 0; i < groups.size(); ++i) {
    ConfigNode g = check_params(groups[i], schema("policy.observation.tactile", kTactileGroup));
    TactileGroup t;
    t.key = g.at("key").as_string();
    if (t.key.rfind("tactile/", 0) != 0)
      throw Error(g.at("key").loc().str() + ": a tactile key starts with 'tactile/', got '" + t.key + "'");
    t.layout_path = resolve_config_path(g.at("layout"), default_config_dirs());
    t.layout = tactile::TactileLayout::load(t.layout_path);
    t.image.size = static_cast<int>(g.at("size").as_int());
    t.image.mode = tactile::parse_norm_mode(g.at("mode").as_string());
    t.image.interpolation = tactile::parse_interp(g.at("interpolation").as_string());
    s.tactile_.push_back(std::move(t));
  }
  return s;
}

void ObservationSpec::restrict_to(const std::vector<KeyRead>& reads) {
  auto read = [&](const std::string& k, const TactileForm* form) {
    return std::any_of(reads.begin(), reads.end(), [&](const KeyRead& r) { return r.key == k && (!form || r.form == *form); });
  };
  cameras_.erase(std::remove_if(cameras_.begin(), cameras_.end(), [&](const std::string& c) { return !read(c, nullptr); }),
                 cameras_.end());
  tactile_.erase(std::remove_if(tactile_.begin(), tactile_.end(), [&](const TactileGroup& g) { return !read(g.key, nullptr); }),
                 tactile_.end());
  const TactileForm image = TactileForm::Image, forces = TactileForm::Forces;
  for (auto& g : tactile_) {
    g.as_image = read(g.key, &image);
    g.as_forces = read(g.key, &forces);
  }
}

const TactileGroup* ObservationSpec::find_tactile(const std::string& key) const {
  for (const auto& g : tactile_)
    if (g.key == key) return &g;
  return nullptr;
}

void check_forces(const TactileGroup& group, const torch::Tensor& forces) {
  const int n = group.layout.total_taxels();
  if (forces.dim() != 3 || forces.size(1) != n || forces.size(2) != 3)
    throw Error(group.key, "expected raw taxel forces [B," + std::to_string(n) + ",3] (layout " + group.layout_path +
                               "), got " + shape_str(forces));
  torch::Tensor finite = torch::isfinite(forces);
  if (!finite.all().item<bool>()) {
    auto bad = torch::nonzero(finite.logical_not())[0];
    throw Error(group.key, "force at [" + std::to_string(bad[0].item<int64_t>()) + "," + std::to_string(bad[1].item<int64_t>()) +
                               "," + std::to_string(bad[2].item<int64_t>()) + "] is not finite");
  }
}

torch::Tensor render_tactile(const TactileGroup& group, const torch::Tensor& forces) {
  const int n = group.layout.total_taxels();
  check_forces(group, forces);
  torch::Tensor f = forces.to(torch::kFloat64).contiguous().cpu();
  const int64_t B = f.size(0), S = group.image.size;
  torch::Tensor out = torch::empty({B, S, S, 3}, torch::kUInt8);
  const double* p = f.data_ptr<double>();
  for (int64_t b = 0; b < B; ++b) {
    tactile::TactileFrame frame;
    const double* row = p + b * n * 3;
    for (const auto& pad : group.layout.pads) {
      std::vector<tactile::Force3> taxels(pad.taxels());
      for (auto& t : taxels) {
        t = tactile::Force3{row[0], row[1], row[2]};
        row += 3;
      }
      frame.pads.push_back(std::move(taxels));
    }
    tactile::Image img;
    try {
      img = tactile::tactile_image(group.layout, frame, group.image);
    } catch (const Error& e) {
      throw e.with_context(group.key + "[" + std::to_string(b) + "]");
    }
    std::memcpy(out[b].data_ptr<uint8_t>(), img.data.data(), img.data.size());
  }
  return out.permute({0, 3, 1, 2}).to(torch::kFloat32).div_(255.0).mul_(2.0).sub_(1.0).contiguous();
}

Observation PreparedObservation::view(const std::vector<std::string>& forces_keys) const {
  Observation out = obs;  // tensors are shared, not copied
  for (const auto& k : forces_keys) out.tactile[k] = forces.at(k);
  return out;
}

PreparedObservation ObservationSpec::prepare(const Observation& obs) const {
  PreparedObservation out;
  out.obs = obs;
  int64_t batch = -1;
  auto check_batch = [&](const std::string& key, const torch::Tensor& t) {
    if (batch < 0) batch = t.size(0);
    else if (t.dim() == 0 || t.size(0) != batch)
      throw Error("observation", "'" + key + "' has batch " + (t.dim() ? std::to_string(t.size(0)) : "none") +
                                     ", other keys have " + std::to_string(batch));
  };
  for (const auto& cam : cameras_) {
    if (!obs.has(cam)) obs.tensor(cam);  // throws listing the keys present
    check_batch(cam, obs.tensor(cam));
  }
  for (const auto& g : tactile_) {
    const torch::Tensor& t = obs.tensor(g.key);
    check_batch(g.key, t);
    if (g.as_forces) {
      try {
        check_forces(g, t);
      } catch (const Error& e) {
        throw e.with_context("an encoder reads '" + g.key + "' as raw forces");
      }
      out.forces[g.key] = t.to(torch::kFloat32);
      out.obs.tactile[g.key] = out.forces[g.key];
    }
    if (g.as_image && t.dim() == 3) out.obs.tactile[g.key] = render_tactile(g, t);  // checks the forces
  }
  return out;
}

std::vector<ObservationKey> ObservationSpec::keys(int64_t state_dim) const {
  std::vector<ObservationKey> k;
  for (const auto& cam : cameras_)
    k.push_back({cam, {image_size_, image_size_, 3}, "uint8", "RGB camera image (or float [3,S,S] in [-1,1])"});
  for (const auto& g : tactile_) {
    const std::string image = "rendered into a " + std::to_string(g.image.size) + "x" + std::to_string(g.image.size) +
                              " tactile image";
    const std::string read = g.as_forces && g.as_image ? "read as forces and " + image
                             : g.as_forces            ? "read as forces"
                                                      : image;
    k.push_back({g.key, {g.layout.total_taxels(), 3}, "float32",
                 "raw taxel forces fx,fy,fz [N], pads in the order of " + g.layout_path + " (" + read + ")"});
  }
  if (state_dim > 0) k.push_back({"state", {state_dim}, "float32", "proprioception (the end-effector's encode_state)"});
  return k;
}

Observation ObservationSpec::example(int64_t batch, uint64_t seed) const {
  torch::Generator gen = at::detail::createCPUGenerator(seed);
  Observation o;
  for (const auto& cam : cameras_)
    o.images[cam] = torch::randint(0, 256, {batch, image_size_, image_size_, 3}, gen, torch::kLong).to(torch::kUInt8);
  for (const auto& g : tactile_) {
    const int n = g.layout.total_taxels();
    const auto& s = g.layout.sensor;
    torch::Tensor shear = torch::rand({batch, n, 2}, gen) * 2.0 - 1.0;  // within +-1 N
    torch::Tensor fz = torch::rand({batch, n, 1}, gen) * (0.5 * s.max(2));
    o.tactile[g.key] = torch::cat({shear * std::min(1.0, s.max(0)), fz}, -1).to(torch::kFloat32);
  }
  return o;
}

}  // namespace vtla::detail
