// Tactile input forms (vtla::TactileForm): one policy whose encoders read one tactile group as raw
// forces and as the rendered tactile image; what each encoder receives (the probe plugin keeps a
// copy), the checks on forces, the rule that a forces-reading encoder needs its group declared,
// and encoder.dual forwarding its children's form.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "error_of.hpp"
#include "tactile_probe.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/tactile/tactile.hpp"

namespace fs = std::filesystem;
using namespace vtla;
using vtla::test::error_of;

namespace {

const std::string kSrc = VTLA_SOURCE_DIR;
const std::string kLayout = kSrc + "/configs/sensors/paxini_gripper.yaml";
const std::string kKey = "tactile/gripper";

PluginRegistry& registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();
    r->scan_directory(VTLA_PLUGIN_DIR);
    r->scan_directory(test::probe_plugin_dir());
    return r;
  }();
  return *reg;
}

int taxels() { return tactile::TactileLayout::load(kLayout).total_taxels(); }

torch::Tensor seen(const std::string& name) { return test::probe_seen(registry(), name); }

// A tiny pi0-family policy (prompt + the given encoder blocks, flow matching, parallel gripper)
// over the gripper family's observation block (tactile/gripper rendered at 32 px).
Policy policy_with(const std::string& encoder_blocks, const std::vector<std::string>& overrides = {}) {
  const fs::path file = fs::temp_directory_path() / ("vtla_tactile_forms_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "base: [" << kSrc << "/configs/scales/tiny.yaml, " << kSrc
                      << "/configs/variants/families/pi0_gripper.yaml]\n"
                         "name: tactile_forms\n"
                         "policy:\n"
                         "  encoders:\n"
                         "    - {preset: prompt}\n"
                      << encoder_blocks;
  struct Remove {
    fs::path f;
    ~Remove() { fs::remove(f); }
  } remove{file};
  PolicyOptions o;
  o.random_init = true;
  o.overrides = overrides;
  Policy p = Policy::from_config(file.string(), registry(), o);
  p.train(false);
  return p;
}

std::string forces_probe(const std::string& name) {
  return "{type: encoder.test_tactile_probe, probe: " + name + ", form: forces, taxels: " + std::to_string(taxels()) + "}";
}
std::string image_probe(const std::string& name) {
  return "{type: encoder.test_tactile_probe, probe: " + name + ", form: image, image_size: 32}";
}

ObservationKey key_of(const std::vector<ObservationKey>& keys, const std::string& k) {
  for (const auto& key : keys)
    if (key.key == k) return key;
  throw Error("no observation key " + k);
}

}  // namespace

TEST(TactileForms, ForcesAndImageEncodersEachGetTheirFormAndAct) {
  // A third-party-style raw-force encoder, an image probe and the SDK's tactile ViT on one group.
  Policy p = policy_with("    - " + forces_probe("mixed_forces") + "\n    - " + image_probe("mixed_image") +
                         "\n    - {preset: tactile_siglip}\n");
  const int n = taxels();
  // Users feed raw forces [n,3] for the group, whatever form the encoders read.
  const ObservationKey k = key_of(p.observation_keys(), kKey);
  EXPECT_EQ(k.shape, (std::vector<int64_t>{n, 3}));
  EXPECT_NE(k.doc.find("read as forces and rendered into a 32x32 tactile image"), std::string::npos) << k.doc;

  Observation obs = p.example_observation(2, 3);
  ASSERT_EQ(obs.tactile.at(kKey).sizes(), (torch::IntArrayRef{2, n, 3}));
  ActionChunk chunk = p.act(obs);
  EXPECT_TRUE(torch::isfinite(chunk.actions).all().item<bool>());
  ASSERT_EQ(chunk.commands.size(), 2u);

  // The force encoder got exactly the forces fed; the image encoder the rendered image.
  const torch::Tensor f = seen("mixed_forces"), img = seen("mixed_image");
  ASSERT_TRUE(f.defined() && img.defined());
  EXPECT_TRUE(torch::equal(f, obs.tactile.at(kKey)));
  ASSERT_EQ(img.sizes(), (torch::IntArrayRef{2, 3, 32, 32}));
  EXPECT_EQ(img.scalar_type(), torch::kFloat32);
  EXPECT_LE(img.abs().max().item<double>(), 1.0);
  EXPECT_GT((img - img.mean()).abs().max().item<double>(), 0.0);  // a picture, not a constant
  // prepare(obs, i) is what encoder i sees; prepare(obs) holds the image of a group read both ways.
  EXPECT_TRUE(torch::equal(p.prepare(obs, 1).tactile.at(kKey), f));
  EXPECT_TRUE(torch::equal(p.prepare(obs, 2).tactile.at(kKey), img));
  EXPECT_TRUE(torch::equal(p.prepare(obs, 3).tactile.at(kKey), img));
  EXPECT_TRUE(torch::equal(p.prepare(obs).tactile.at(kKey), img));
  EXPECT_NE(error_of([&] { p.prepare(obs, 4); }).find("4 out of range"), std::string::npos);

  // Other forces: the force encoder sees them as given, and the chunk changes with them.
  Observation pressed = obs;
  pressed.tactile[kKey] = obs.tactile.at(kKey) * 2.0 + 0.25;
  ActionChunk other = p.act(pressed);
  EXPECT_TRUE(torch::equal(seen("mixed_forces"), pressed.tactile.at(kKey)));
  EXPECT_GT((other.actions - chunk.actions).abs().max().item<double>(), 1e-6);
}

TEST(TactileForms, AGroupOnlyForceEncodersReadIsNotRendered) {
  Policy p = policy_with("    - " + forces_probe("only_forces") + "\n");
  const ObservationKey k = key_of(p.observation_keys(), kKey);
  EXPECT_NE(k.doc.find("(read as forces)"), std::string::npos) << k.doc;
  Observation obs = p.example_observation(1, 0);
  const Observation seen_by_all = p.prepare(obs);
  EXPECT_EQ(seen_by_all.tactile.at(kKey).dim(), 3);
  EXPECT_TRUE(torch::equal(seen_by_all.tactile.at(kKey), obs.tactile.at(kKey)));
  // float64 forces reach the encoder as float32.
  obs.tactile[kKey] = obs.tactile.at(kKey).to(torch::kFloat64);
  p.act(obs);
  EXPECT_EQ(seen("only_forces").scalar_type(), torch::kFloat32);
  EXPECT_TRUE(torch::allclose(seen("only_forces").to(torch::kFloat64), obs.tactile.at(kKey)));
}

TEST(TactileForms, ForcesAreCheckedAgainstTheLayout) {
  Policy p = policy_with("    - " + forces_probe("checked") + "\n");
  const Observation good = p.example_observation(1, 0);
  const int n = taxels();

  Observation few = good;
  few.tactile[kKey] = torch::zeros({1, n - 1, 3});
  std::string msg = error_of([&] { p.act(few); });
  EXPECT_NE(msg.find(kKey), std::string::npos) << msg;
  EXPECT_NE(msg.find("[B," + std::to_string(n) + ",3]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("paxini_gripper.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1, " + std::to_string(n - 1) + ", 3]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("as raw forces"), std::string::npos) << msg;

  // A rendered image is no substitute for the forces a force encoder reads.
  Observation image = good;
  image.tactile[kKey] = torch::zeros({1, 3, 32, 32});
  msg = error_of([&] { p.act(image); });
  EXPECT_NE(msg.find("[1, 3, 32, 32]"), std::string::npos) << msg;

  Observation nan = good;
  nan.tactile[kKey] = good.tactile.at(kKey).clone();
  nan.tactile[kKey][0][7][2] = std::numeric_limits<float>::infinity();
  msg = error_of([&] { p.act(nan); });
  EXPECT_NE(msg.find("[0,7,2] is not finite"), std::string::npos) << msg;
}

TEST(TactileForms, AForceEncoderNeedsItsGroupDeclared) {
  // The forces' taxel count and pad order come from the declared group's layout.
  const std::string msg = error_of([&] { policy_with("    - " + forces_probe("undeclared") + "\n", {"policy.observation.tactile=[]"}); });
  EXPECT_NE(msg.find("policy.encoders.1 (encoder.test_tactile_probe)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'tactile/gripper' as raw forces"), std::string::npos) << msg;
  EXPECT_NE(msg.find("policy.observation.tactile"), std::string::npos) << msg;
  // An image encoder on an undeclared key is fed whatever the caller gives (unchanged behaviour).
  EXPECT_NO_THROW(policy_with("    - " + image_probe("undeclared_image") + "\n", {"policy.observation.tactile=[]"}));
}

TEST(TactileForms, DualForwardsItsChildrensForm) {
  Policy p = policy_with("    - type: encoder.dual\n      encoders: [" + forces_probe("dual_a") + ", " + forces_probe("dual_b") + "]\n");
  EXPECT_EQ(p.composition().encoders()[1]->tactile_form(kKey), TactileForm::Forces);
  Observation obs = p.example_observation(1, 4);
  p.act(obs);
  EXPECT_TRUE(torch::equal(seen("dual_a"), obs.tactile.at(kKey)));
  EXPECT_TRUE(torch::equal(seen("dual_b"), obs.tactile.at(kKey)));
  // Children share one observation: one key in two forms is refused, naming both.
  const std::string msg = error_of([&] {
    policy_with("    - type: encoder.dual\n      encoders: [" + forces_probe("x") + ", " + image_probe("y") + "]\n");
  });
  EXPECT_NE(msg.find("encoders.1 (encoder.test_tactile_probe) reads 'tactile/gripper' as image"), std::string::npos) << msg;
  EXPECT_NE(msg.find("encoders.0 (encoder.test_tactile_probe) reads it as forces"), std::string::npos) << msg;
}
