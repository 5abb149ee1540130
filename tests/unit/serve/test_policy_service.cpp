// PolicyService over a tiny random-init OmniVTLA (cameras, tactile forces, state, prompt): a request
// in any of the shipped key conventions gives the chunk `Policy::predict` gives on the same
// observation and seed, in the robot's units; every malformed request names its key and what was
// expected.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "serve_requests.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/serve/policy_service.hpp"

using namespace vtla;
using namespace vtla::serve;
using vtla::test::error_of;

namespace {

std::string variant(const std::string& name) { return std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + name + ".yaml"; }
std::string key_map(const std::string& name) { return std::string(VTLA_SOURCE_DIR) + "/configs/serve/" + name + ".yaml"; }

std::shared_ptr<Policy> omnivtla() {
  static std::shared_ptr<Policy> p = [] {
    PolicyOptions o;
    o.random_init = true;
    auto policy = std::make_shared<Policy>(Policy::from_config(variant("omnivtla"), test::registry(), o));
    // Norm stats, so the reply's unnormalisation is exercised.
    NormStats s;
    const size_t A = static_cast<size_t>(policy->action_dim()), S = static_cast<size_t>(policy->state_dim());
    s.actions = {std::vector<float>(A, 0.5f), std::vector<float>(A, 2.0f), std::vector<float>(A, -9.0f), std::vector<float>(A, 9.0f)};
    s.state = {std::vector<float>(S, 0.1f), std::vector<float>(S, 1.5f), std::vector<float>(S, -9.0f), std::vector<float>(S, 9.0f)};
    s.count = 10;
    policy->set_norm_stats(s);
    policy->train(false);
    return policy;
  }();
  return p;
}

torch::Tensor reference(Policy& p, const Observation& obs, uint64_t seed) {
  ActOptions o;
  o.seed = seed;
  return p.raw_actions(p.predict(obs, o))[0].to(torch::kFloat32);
}

torch::Tensor reply_actions(const std::string& reply) {
  const WireValue v = decode_msgpack(reply.data(), reply.size());
  EXPECT_NE(v.find("server_timing"), nullptr);
  EXPECT_NE(v.find("server_timing")->find("infer_ms"), nullptr);
  return test::tensor(v.find("actions")->array);
}

}  // namespace

TEST(PolicyService, ARequestGivesThePoliciesChunkInRobotUnits) {
  auto policy = omnivtla();
  const Observation obs = policy->example_observation(1, 7);
  ServiceOptions so;
  so.seed = 3;
  PolicyService service(policy, KeyMap::identity(), so);
  const torch::Tensor want = reference(*policy, obs, 3);
  for (bool nested : {false, true}) {
    const std::string request = encode_msgpack(test::request_of(obs, nested));
    const torch::Tensor got = reply_actions(service.handle(request, {}));
    ASSERT_EQ(got.sizes(), (std::vector<int64_t>{policy->horizon(), policy->action_dim()}));
    EXPECT_TRUE(torch::equal(got, want)) << "nested=" << nested;
  }
  // Units: the reply is the normalised chunk times std (2) plus mean (0.5).
  ActOptions o;
  o.seed = 3;
  const torch::Tensor normalised = policy->predict(obs, o)[0];
  EXPECT_TRUE(torch::allclose(want, normalised * 2.0 + 0.5, 1e-5, 1e-5));
  // prev_total_ms travels when the server gives it.
  RequestTiming t;
  t.prev_total_ms = 12.5;
  const std::string reply = service.handle(encode_msgpack(test::request_of(obs)), t);
  EXPECT_DOUBLE_EQ(decode_msgpack(reply.data(), reply.size()).find("server_timing")->find("prev_total_ms")->real, 12.5);
}

TEST(PolicyService, OpenpiKeyConventionsMapOntoThePolicy) {
  auto policy = omnivtla();
  const Observation obs = policy->example_observation(1, 11);
  const torch::Tensor want = reference(*policy, obs, 0);
  // LIBERO: flat keys with "/" in them.
  WireValue libero = WireValue::new_map();
  libero.set("observation/image", WireValue::of(test::ndarray(obs.images.at("images/base")[0])));
  libero.set("observation/wrist_image", WireValue::of(test::ndarray(obs.images.at("images/wrist")[0])));
  libero.set("observation/state", WireValue::of(test::ndarray(obs.state[0])));
  libero.set("observation/tactile", WireValue::of(test::ndarray(obs.tactile.at("tactile/gripper")[0].to(torch::kFloat64))));
  libero.set("prompt", WireValue::of(obs.prompt[0]));
  PolicyService on_libero(policy, KeyMap::load(key_map("libero")));
  EXPECT_TRUE(torch::equal(reply_actions(on_libero.handle(encode_msgpack(libero), {})), want));
  // ALOHA: nested channel-first images, extra cameras dropped.
  WireValue images = WireValue::new_map();
  images.set("cam_high", WireValue::of(test::ndarray(obs.images.at("images/base")[0].permute({2, 0, 1}))));
  images.set("cam_left_wrist", WireValue::of(test::ndarray(obs.images.at("images/wrist")[0].permute({2, 0, 1}))));
  images.set("cam_low", WireValue::of(test::ndarray(obs.images.at("images/wrist")[0])));
  WireValue aloha = WireValue::new_map();
  aloha.set("images", images);
  aloha.set("state", WireValue::of(test::ndarray(obs.state[0])));
  aloha.set("tactile", WireValue::new_map().set("gripper", WireValue::of(test::ndarray(obs.tactile.at("tactile/gripper")[0]))));
  aloha.set("prompt", WireValue::of(obs.prompt[0]));
  PolicyService on_aloha(policy, KeyMap::load(key_map("aloha")));
  EXPECT_TRUE(torch::equal(reply_actions(on_aloha.handle(encode_msgpack(aloha), {})), want));
  // The metadata speaks the client's names.
  const WireValue meta = on_libero.metadata_value();
  const WireValue* image = meta.find("observation")->find("observation/image");
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->find("key")->text, "images/base");
  EXPECT_EQ(image->find("shape")->list.size(), 3u);
  EXPECT_EQ(meta.find("horizon")->integer, policy->horizon());
  EXPECT_EQ(meta.find("action_dim")->integer, policy->action_dim());
  EXPECT_TRUE(meta.find("normalised")->boolean);
}

TEST(PolicyService, OtherImageSizesAreResizedWithPaddingWhenTheMapSaysSo) {
  auto policy = omnivtla();
  Observation obs = policy->example_observation(1, 5);
  WireValue r = test::request_of(obs);
  // 128 x 64: scaled to 64 x 32, padded with black above and below.
  torch::Tensor wide = torch::full({64, 128, 3}, 200, torch::kUInt8);
  r.set("images/base", WireValue::of(test::ndarray(wide)));
  PolicyService strict(policy, KeyMap::identity());
  const std::string e = error_of([&] { strict.observation(r); });
  EXPECT_NE(e.find("expected a uint8 image [64, 64, 3], got uint8 [64, 128, 3]"), std::string::npos) << e;
  KeyMap resizing = KeyMap::identity();
  resizing.resize_images = true;
  PolicyService lenient(policy, resizing);
  const Observation o = lenient.observation(r);
  const torch::Tensor img = o.images.at("images/base")[0];
  ASSERT_EQ(img.sizes(), (std::vector<int64_t>{64, 64, 3}));
  EXPECT_EQ(img[0][0][0].item<int>(), 0);     // padding
  EXPECT_EQ(img[32][32][0].item<int>(), 200); // image
}

TEST(PolicyService, MalformedRequestsNameTheKeyAndWhatWasExpected) {
  auto policy = omnivtla();
  const Observation obs = policy->example_observation(1, 2);
  PolicyService s(policy, KeyMap::identity());
  auto with = [&](const std::string& key, WireValue v) {
    WireValue r = test::request_of(obs);
    r.set(key, std::move(v));
    return r;
  };
  auto without = [&](const std::string& key) {
    WireValue r = test::request_of(obs);
    for (size_t i = 0; i < r.map.size(); ++i)
      if (r.map[i].first == key) r.map.erase(r.map.begin() + static_cast<long>(i));
    return r;
  };
  std::string e = error_of([&] { s.observation(with("images/side", WireValue::of(int64_t{1}))); });
  EXPECT_NE(e.find("unexpected key 'images/side'"), std::string::npos) << e;
  EXPECT_NE(e.find("images/base uint8 [64, 64, 3]"), std::string::npos) << e;  // the expected list
  EXPECT_NE(e.find("tactile/gripper float32"), std::string::npos) << e;
  e = error_of([&] { s.observation(without("state")); });
  EXPECT_NE(e.find("missing 'state'"), std::string::npos) << e;
  e = error_of([&] { s.observation(with("images/base", WireValue::of(test::ndarray(torch::zeros({64, 64, 3}))))); });
  EXPECT_NE(e.find("'images/base': expected a uint8 image [64, 64, 3], got float32 [64, 64, 3]"), std::string::npos) << e;
  e = error_of([&] { s.observation(with("state", WireValue::of(test::ndarray(torch::zeros({3}))))); });
  EXPECT_NE(e.find("'state': expected float32 [" + std::to_string(policy->state_dim()) + "], got float32 [3]"), std::string::npos) << e;
  torch::Tensor forces = obs.tactile.at("tactile/gripper")[0].clone();
  forces[4][2] = std::numeric_limits<float>::quiet_NaN();
  e = error_of([&] { s.observation(with("tactile/gripper", WireValue::of(test::ndarray(forces)))); });
  EXPECT_NE(e.find("'tactile/gripper': value at [4,2] is nan (not finite)"), std::string::npos) << e;
  WireValue list = WireValue::new_list();
  list.list.push_back(WireValue::of(1.0));
  e = error_of([&] { s.observation(with("state", list)); });
  EXPECT_NE(e.find("got a list (send numpy arrays: msgpack-numpy)"), std::string::npos) << e;
  e = error_of([&] { s.observation(WireValue::of(std::string("hi"))); });
  EXPECT_NE(e.find("a request is a msgpack map of observations, got a str"), std::string::npos) << e;
  e = error_of([&] { s.handle(std::string("\x92\x01", 2), {}); });
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // A key map whose targets leave a policy key unfed is refused when the service is made.
  KeyMap partial;
  partial.source = "partial.yaml";
  partial.passthrough = false;
  partial.keys = {{"observation/image", "images/base"}};
  e = error_of([&] { PolicyService(policy, partial); });
  EXPECT_NE(e.find("partial.yaml: the policy reads 'images/wrist'"), std::string::npos) << e;
}

TEST(PolicyService, AHistoryPolicyTakesItsStepsFirst) {
  PolicyOptions o;
  o.random_init = true;
  auto dp = std::make_shared<Policy>(Policy::from_config(variant("dp"), test::registry(), o));
  ASSERT_EQ(dp->history(), 2);
  const Observation obs = dp->example_observation(1, 1);  // [1,2,...]
  PolicyService s(dp, KeyMap::identity());
  const torch::Tensor got = reply_actions(s.handle(encode_msgpack(test::request_of(obs)), {}));
  EXPECT_TRUE(torch::equal(got, reference(*dp, obs, 0)));
  WireValue one_step = test::request_of(obs);
  one_step.set("state", WireValue::of(test::ndarray(obs.state[0][1])));
  const std::string e = error_of([&] { s.observation(one_step); });
  EXPECT_NE(e.find("2 observation steps first, oldest first"), std::string::npos) << e;
  EXPECT_EQ(s.metadata_value().find("history")->integer, 2);
}

TEST(KeyMap, FilesAreCheckedAndShippedMapsFoundByName) {
  const KeyMap libero = KeyMap::load(key_map("libero"));
  EXPECT_EQ(libero.policy_key("observation/image", {}), "images/base");
  EXPECT_EQ(libero.client_key("state"), "observation/state");
  EXPECT_TRUE(libero.resize_images);
  EXPECT_EQ(KeyMap::load(key_map("aloha")).policy_key("images/cam_low", {}), "-");
  const std::string dir = testing::TempDir();
  auto write = [&](const std::string& text) {
    const std::string p = dir + "/map.yaml";
    FILE* f = std::fopen(p.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return p;
  };
  std::string e = error_of([&] { KeyMap::load(write("keys: {a: state}\n")); });
  EXPECT_NE(e.find("format: vtla-key-map"), std::string::npos) << e;
  e = error_of([&] { KeyMap::load(write("format: vtla-key-map\nkeys: {a: camera}\n")); });
  EXPECT_NE(e.find("'a' maps to 'camera', which is not a policy key"), std::string::npos) << e;
  e = error_of([&] { KeyMap::load(write("format: vtla-key-map\nkeys: {a: state, b: state}\n")); });
  EXPECT_NE(e.find("both map to 'state'"), std::string::npos) << e;
  e = error_of([&] { KeyMap::load(write("format: vtla-key-map\nkeyz: {}\n")); });
  EXPECT_NE(e.find("unknown key 'keyz'"), std::string::npos) << e;
  e = error_of([&] { KeyMap::load("no_such_map"); });
  EXPECT_NE(e.find("shipped maps: libero, aloha, vtla"), std::string::npos) << e;
}
