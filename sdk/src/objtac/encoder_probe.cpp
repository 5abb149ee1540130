// The encoder probe: an encoder from a scale preset and a weights file, its pooled features of an
// ObjTac sensor's samples, and the per-split linear probes (vtla/objtac/encoder_probe.hpp).
#include "vtla/objtac/encoder_probe.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/policy/pretrained_weights.hpp"

namespace vtla {

namespace fs = std::filesystem;

namespace {

struct NamedEncoder {
  const char* name;
  const char* preset;
  const char* file;  // "" = random init
};
constexpr NamedEncoder kEncoders[] = {
    {"scratch", "tactile_tac", ""},
    {"clip", "tactile_clip", "clip_vision.safetensors"},
    {"siglip", "tactile_siglip", "siglip_vision.safetensors"},
    {"tac-vit", "tactile_tac", "tac_vit_mae.safetensors"},
    {"sa-vit", "tactile_tac", "sa_vit.safetensors"},
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::string find_scale_file(const std::string& scale) {
  std::set<std::string> known;
  for (const std::string& dir : default_config_dirs()) {
    const fs::path p = fs::path(dir) / "scales" / (scale + ".yaml");
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "scales", ec))
      if (e.path().extension() == ".yaml") known.insert(e.path().stem().string());
  }
  throw Error("--scale " + scale, "no scales/" + scale + ".yaml in the config directories (known scales: " +
                                      join({known.begin(), known.end()}) + "; set $VTLA_CONFIG_PATH)");
}

ConfigNode scalar(const std::string& v) { return ConfigNode::scalar(v, SourceLoc{"vtla probe"}); }

}  // namespace

const std::vector<std::string>& probe_encoder_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : kEncoders) n.push_back(e.name);
    return n;
  }();
  return names;
}

ProbeEncoderPlan plan_probe_encoder(const ProbeEncoderSpec& spec) {
  ProbeEncoderPlan plan;
  std::string file;  // a named file, looked up below
  const NamedEncoder* named = nullptr;
  for (const auto& e : kEncoders)
    if (spec.encoder == e.name) named = &e;
  if (named) {
    plan.label = named->name;
    plan.preset = named->preset;
    file = named->file;
  } else if (ends_with(spec.encoder, ".safetensors")) {
    std::error_code ec;
    if (!fs::is_regular_file(spec.encoder, ec)) throw Error(spec.encoder, "no such weights file");
    plan.label = fs::path(spec.encoder).stem().string();
    plan.preset = "tactile_tac";
    plan.weights = spec.encoder;
  } else {
    throw Error("--encoder " + spec.encoder,
                "unknown encoder; known: " + join(probe_encoder_names()) + ", or a .safetensors path");
  }
  if (!spec.preset.empty()) plan.preset = spec.preset;

  // The preset block, expanded as a variant would name it (`preset: tactile_tac` under policy).
  plan.scale_file = find_scale_file(spec.scale);
  ConfigNode config = load_config(plan.scale_file);
  ConfigNode ref = ConfigNode::map(SourceLoc{"vtla probe --preset"});
  ref.set("preset", ConfigNode::scalar(plan.preset, SourceLoc{"--preset " + plan.preset}));
  ConfigNode policy = ConfigNode::map();
  policy.set("probe", ref);
  config.set("policy", policy);
  ConfigNode block = expand_presets(config).at("policy").at("probe");
  const std::string type = block.get_string("type", "");
  if (type != "encoder.vit")
    throw Error(plan.scale_file, "preset '" + plan.preset + "' is " + (type.empty() ? "not a plugin block" : "a " + type) +
                                     "; the probe needs an encoder.vit preset");
  // Frozen and pooled: one input, one vector per image, no projection (the probe reads the trunk).
  for (const char* k : {"init", "weight_map", "freeze"}) block.erase(k);
  const ConfigNode* inputs = block.find("inputs");
  if (!inputs || !inputs->is_sequence() || inputs->size() == 0)
    throw Error(plan.scale_file, "preset '" + plan.preset + "' has no inputs");
  ConfigNode one = ConfigNode::sequence();
  one.push_back((*inputs)[0]);
  block.set("inputs", one);
  const std::string flavour = block.get_string("flavour", "clip");
  block.set("pooling", scalar(flavour == "siglip" ? "map" : "cls"));  // SigLIP has no class token: its MAP head pools
  block.set("projection", scalar("0"));
  if (flavour == "tac") block.set("sensor", scalar(spec.sensor));
  plan.block = block;

  if (!file.empty()) {
    try {
      plan.weights = find_named_weights(file, spec.weights_dir);
    } catch (const Error& e) {
      throw e.with_context("--encoder " + spec.encoder);
    }
  }
  return plan;
}

ProbeEncoder build_probe_encoder(const ProbeEncoderPlan& plan, PluginRegistry& registry, uint64_t seed) {
  ProbeEncoder out;
  out.plan = plan;
  const ConfigNode checked = registry.check_block("encoder", plan.block);
  out.image_size = static_cast<int>(checked.at("image_size").as_int());
  BuildOptions build;
  build.seed = seed;
  out.encoder = registry.create_encoder(plan.block, build);
  if (!plan.weights.empty()) {
    TensorMap tensors;
    try {
      tensors = load_tensors(plan.weights);
    } catch (const Error& e) {
      throw std::string(e.what()).find(plan.weights) == std::string::npos ? e.with_context(plan.weights) : e;
    }
    const PretrainedLoad r = load_pretrained_encoder(
        *out.encoder, std::move(tensors), plan.weights + " (as preset " + plan.preset + " of " + plan.scale_file + ")");
    out.fresh_adapters = r.fresh_adapters;
    out.left_out = r.left_out;
  }
  out.encoder->eval();
  for (auto& p : out.encoder->parameters()) p.set_requires_grad(false);
  out.width = out.encoder->output_width();
  return out;
}

ObjTacFeatures objtac_encoder_features(const ObjTacDataset& data, Encoder& encoder, const ObjTacFeatureOptions& o) {
  const ObjTacSensor& sensor = objtac_sensor(o.sensor, "ObjTac encoder features");
  const std::vector<TrialRef> trials = data.trials_of(sensor.name);
  if (trials.empty()) {
    const std::vector<std::string> present = data.sensors();
    throw Error(data.root(), "has no trials of sensor '" + sensor.name + "' (sensors present: " +
                                 (present.empty() ? std::string("none, no objects") : join(present)) + ")");
  }
  const std::vector<std::string> keys = encoder.input_keys();
  if (keys.empty()) throw Error("ObjTac encoder features", "the encoder reads no observation keys");
  const std::string& key = keys.front();
  if (key.rfind("tactile/", 0) != 0 || encoder.tactile_form(key) != TactileForm::Image)
    throw Error("ObjTac encoder features", "the encoder's input '" + key + "' is not a tactile image");
  if (o.image_size < 1 || o.batch < 1) throw Error("ObjTac encoder features", "image_size and batch must be >= 1");

  ObjTacFeatures f;
  f.sensor = sensor.name;
  f.trials = trials.size();
  f.targets = {{"material", static_cast<int>(objtac_materials().size()), {}}, {"roughness", 2, {}}, {"hardness", 2, {}}};
  const int64_t s = o.image_size;
  const int64_t pixels = s * s * 3;
  std::vector<uint8_t> pending;  // [b, S, S, 3] images not yet encoded
  std::vector<float> features;
  int64_t width = -1;
  torch::NoGradGuard no_grad;
  auto flush = [&] {
    if (pending.empty()) return;
    const int64_t b = static_cast<int64_t>(pending.size()) / pixels;
    Observation obs;
    obs.tactile[key] = torch::from_blob(pending.data(), {b, s, s, 3}, torch::kUInt8);
    const Tokens t = encoder.encode(obs);
    if (t.x.dim() != 3 || t.x.size(0) != b || t.x.size(1) != 1)
      throw Error("ObjTac encoder features", "expected one pooled token per image [" + std::to_string(b) +
                                                 ", 1, D], the encoder gave " + shape_string(t.x.sizes().vec()));
    const torch::Tensor x = t.x.reshape({b, t.x.size(2)}).to(torch::kFloat).contiguous();
    width = x.size(1);
    features.insert(features.end(), x.data_ptr<float>(), x.data_ptr<float>() + x.numel());
    pending.clear();
  };
  const auto& materials = objtac_materials();
  for (size_t i = 0; i < trials.size(); ++i) {
    const TrialRef& ref = trials[i];
    const std::string dir = data.trial_dir(ref.object, ref.trial);
    const ObjectMeta& meta = data.objects()[ref.object].meta;
    const int material = static_cast<int>(std::find(materials.begin(), materials.end(), meta.material) - materials.begin());
    const TactileStream tac = read_objtac_tactile(dir);
    const std::vector<int64_t> idx = sync_indices(read_objtac_video_timestamps(dir), tac.timestamps, o.sync);
    const int64_t taxels = tac.forces.shape.size() == 3 ? tac.forces.shape[1] : 0;
    for (int64_t j : idx) {
      if (j < 0) continue;
      tactile::Image img;
      try {
        img = objtac_tactile_image(sensor.name, tac.forces.row(j), taxels, o.image_size);
      } catch (const Error& e) {
        throw e.with_context(dir + " sample " + std::to_string(j));
      }
      pending.insert(pending.end(), img.data.begin(), img.data.end());
      f.rows.push_back(ref);
      f.targets[0].labels.push_back(material);
      f.targets[1].labels.push_back(meta.roughness == "rough" ? 1 : 0);
      f.targets[2].labels.push_back(meta.hardness == "soft" ? 1 : 0);
      if (static_cast<int64_t>(pending.size()) >= o.batch * pixels) flush();
    }
    if (o.progress) o.progress(i + 1, trials.size(), f.rows.size());
  }
  flush();
  if (f.rows.empty()) throw Error(data.root(), "the trials of sensor '" + sensor.name + "' have no synchronised samples");
  f.x = FloatArray({static_cast<int64_t>(f.rows.size()), width}, std::move(features));
  return f;
}

std::vector<EncoderProbeRow> run_encoder_probe(const ObjTacDataset& data, const ObjTacFeatures& f,
                                               const std::string& encoder, const EncoderProbeOptions& o) {
  if (o.splits < 1) throw Error("encoder probe", "splits must be >= 1, got " + std::to_string(o.splits));
  if (!(o.test_fraction > 0 && o.test_fraction < 1))
    throw Error("encoder probe", "the test fraction must be in (0, 1), got " + std::to_string(o.test_fraction));
  const char* unit = o.by == SplitBy::Object ? "object" : "trial";
  std::vector<EncoderProbeRow> out;
  for (int k = 0; k < o.splits; ++k) {
    const uint64_t seed = o.seed + static_cast<uint64_t>(k);
    const ObjTacSplit split = data.split(o.by, 0.0, o.test_fraction, seed);
    const std::set<TrialRef> test_set(split.test.begin(), split.test.end());
    std::vector<size_t> train, test;
    for (size_t r = 0; r < f.rows.size(); ++r) (test_set.count(f.rows[r]) ? test : train).push_back(r);
    if (train.empty() || test.empty()) {
      std::set<size_t> objects;
      const std::set<TrialRef> trials(f.rows.begin(), f.rows.end());
      for (const TrialRef& t : trials) objects.insert(t.object);
      auto many = [](size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
      char fraction[32];
      std::snprintf(fraction, sizeof fraction, "%g", o.test_fraction);
      throw Error(data.root(), "split " + std::to_string(k) + " (seed " + std::to_string(seed) + ") by " + unit +
                                   " leaves the " + (test.empty() ? "test" : "train") + " side without samples of " +
                                   f.sensor + ": " + many(objects.size(), "object") + " and " +
                                   many(trials.size(), "trial") + " with samples are too few for a test fraction of " +
                                   fraction + " (each side needs at least one " + unit + ")");
    }
    LinearProbeOptions po = o.probe;
    po.seed = seed;
    const std::vector<LinearProbeResult> res = linear_probe(f.x, f.targets, train, test, po);
    for (const LinearProbeResult& r : res)
      out.push_back({encoder, r.target, k, seed, r.accuracy, r.chance, train.size(), test.size()});
    if (o.progress) o.progress(k + 1, o.splits);
  }
  return out;
}

}  // namespace vtla
