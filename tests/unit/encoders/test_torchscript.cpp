// encoder.torchscript against PyTorch: torchvision models traced/scripted by
// tests/fixtures/torchscript/make_torchscript_encoder.py (run here with /usr/bin/python3 into a temp
// dir) must give PyTorch's outputs within 1e-5, alone and inside a composed variant; their
// parameters must train, save and load with the policy; bad files and widths are clear Errors.
// Skips (with the reason) when /usr/bin/python3 or its torchvision is missing.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <unistd.h>

#include <ATen/CPUGeneratorImpl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "build_registry.hpp"
#include "encoder_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/policy/flops.hpp"
#include "vtla/policy/policy.hpp"

namespace fs = std::filesystem;
using namespace vtla;
using vtla::test::error_of;
using vtla::test::max_abs;

namespace {

constexpr double kTol = 1e-5;

// The generated modules and references, made once per process; `skip` says why there are none.
struct Generated {
  fs::path dir;
  std::string skip;
  TensorMap ref;
};

const Generated& generated() {
  static const Generated g = [] {
    Generated out;
    if (!fs::exists("/usr/bin/python3")) {
      out.skip = "/usr/bin/python3 not found (Debian's python3-torch + python3-torchvision make the modules)";
      return out;
    }
    if (std::system("/usr/bin/python3 -c 'import torch, torchvision' >/dev/null 2>&1") != 0) {
      out.skip = "/usr/bin/python3 cannot import torch and torchvision (apt install python3-torchvision)";
      return out;
    }
    out.dir = fs::temp_directory_path() / ("vtla_torchscript_test_" + std::to_string(::getpid()));
    fs::create_directories(out.dir);
    const std::string cmd = "/usr/bin/python3 " + std::string(VTLA_SOURCE_DIR) +
                            "/tests/fixtures/torchscript/make_torchscript_encoder.py " + out.dir.string() + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) {
      ADD_FAILURE() << "generator failed: " << cmd;
      out.skip = "the generator failed";
      return out;
    }
    out.ref = load_tensors((out.dir / "reference.safetensors").string());
    return out;
  }();
  return g;
}

struct Cleanup : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    if (!generated().dir.empty()) fs::remove_all(generated().dir, ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new Cleanup);

#define REQUIRE_GENERATED()                                            \
  do {                                                                 \
    if (!generated().skip.empty()) GTEST_SKIP() << generated().skip; \
  } while (0)

std::string pt(const char* name) { return (generated().dir / name).string(); }
const torch::Tensor& ref(const std::string& name) { return generated().ref.at(name); }

std::string resnet_block(const std::string& extra = "") {
  return "type: encoder.torchscript\nmodule: " + pt("resnet18.pt") +
         "\ninput_keys: [images/base, tactile/gripper]\noutput_width: 512\n" + extra;
}
std::string mobilenet_block(const std::string& extra = "") {
  return "type: encoder.torchscript\nmodule: " + pt("mobilenet.pt") +
         "\ninput_keys: [images/base]\noutput_width: 576\npixel_range: unit\n"
         "mean: [0.485, 0.456, 0.406]\nstd: [0.229, 0.224, 0.225]\n" + extra;
}

Observation resnet_obs() {
  Observation obs;
  obs.images["images/base"] = ref("resnet.base_u8");
  obs.tactile["tactile/gripper"] = ref("resnet.tactile");
  return obs;
}

// [B,D,h,w] -> [B,h*w,D], the encoder's feature-map tokens.
torch::Tensor as_tokens(const torch::Tensor& map) { return map.flatten(2).transpose(1, 2); }

}  // namespace

TEST(TorchScriptEncoder, TracedResNetMatchesPyTorchOnACameraAndATactileImage) {
  REQUIRE_GENERATED();
  auto enc = test::make<Encoder>(resnet_block());
  EXPECT_EQ(enc->output_width(), 512);
  EXPECT_EQ(enc->input_keys(), (std::vector<std::string>{"images/base", "tactile/gripper"}));
  EXPECT_EQ(enc->tactile_form("tactile/gripper"), TactileForm::Image);
  enc->eval();
  torch::NoGradGuard no_grad;
  Tokens t = enc->encode(resnet_obs());
  t.check();
  ASSERT_EQ(shape_of(t.x), (std::vector<int64_t>{2, 2, 512}));  // one token per key, in input_keys order
  EXPECT_TRUE(t.valid.all().item<bool>());
  EXPECT_EQ(t.ar.sum().item<int64_t>(), 0);
  const double camera = max_abs(t.x.select(1, 0), ref("resnet.base_out"));
  const double tactile = max_abs(t.x.select(1, 1), ref("resnet.tactile_out"));
  std::cout << "[ parity ] resnet18 traced: camera (uint8 -> [-1,1]) max abs " << camera << ", tactile image " << tactile
            << "\n";
  EXPECT_LE(camera, kTol);
  EXPECT_LE(tactile, kTol);
  // The float form of the camera ([B,3,H,W] in [-1,1]) is handed over unchanged.
  Observation f = resnet_obs();
  f.images["images/base"] = ref("resnet.base_u8").permute({0, 3, 1, 2}).to(torch::kFloat) / 255.0 * 2.0 - 1.0;
  EXPECT_LE(max_abs(enc->encode(f).x.select(1, 0), ref("resnet.base_out")), kTol);
}

TEST(TorchScriptEncoder, ScriptedFeatureMapMatchesPyTorchInEvalAndTrainMode) {
  REQUIRE_GENERATED();
  auto enc = test::make<Encoder>(mobilenet_block());
  Observation obs;
  obs.images["images/base"] = ref("mnet.input");
  torch::NoGradGuard no_grad;
  enc->eval();
  Tokens t = enc->encode(obs);
  ASSERT_EQ(shape_of(t.x), (std::vector<int64_t>{2, 4, 576}));  // a 2x2 map -> 4 tokens of width 576
  const double eval_diff = max_abs(t.x, as_tokens(ref("mnet.eval_out")));
  // train() reaches the scripted module's BatchNorms: batch statistics, as PyTorch's train mode.
  enc->train(true);
  const double train_diff = max_abs(enc->encode(obs).x, as_tokens(ref("mnet.train_out")));
  std::cout << "[ parity ] mobilenet_v3_small features scripted (unit range, mean/std): eval max abs " << eval_diff
            << ", train mode " << train_diff << "\n";
  EXPECT_LE(eval_diff, kTol);
  EXPECT_LE(train_diff, kTol);
  EXPECT_GT(max_abs(as_tokens(ref("mnet.train_out")), as_tokens(ref("mnet.eval_out"))), 1e-2);  // the modes differ
  // output: mean -> one token, the mean of the map's tokens.
  auto pooled = test::make<Encoder>(mobilenet_block("output: mean\n"));
  pooled->eval();
  Tokens p = pooled->encode(obs);
  ASSERT_EQ(shape_of(p.x), (std::vector<int64_t>{2, 1, 576}));
  EXPECT_LE(max_abs(p.x.squeeze(1), as_tokens(ref("mnet.eval_out")).mean(1)), kTol);
}

TEST(TorchScriptEncoder, ParametersAreRegisteredSharedAndTrain) {
  REQUIRE_GENERATED();
  auto enc = test::make<Encoder>(resnet_block());
  const TensorMap sd = enc->state_dict();
  ASSERT_TRUE(sd.count("module.conv1.weight"));
  EXPECT_EQ(shape_of(sd.at("module.conv1.weight")), (std::vector<int64_t>{64, 3, 7, 7}));
  EXPECT_TRUE(sd.count("module.layer4.1.bn2.running_var"));  // buffers too
  EXPECT_TRUE(sd.count("module.bn1.num_batches_tracked"));
  EXPECT_EQ(enc->parameter_count(), 11176512);  // torchvision resnet18 without fc
  EXPECT_EQ(enc->parameter_count(/*trainable_only=*/true), 11176512);
  // The same count on the meta device (vtla inspect), nothing allocated.
  auto meta = test::make<Encoder>(resnet_block(), test::cpu_build(0, /*meta=*/true));
  EXPECT_EQ(meta->parameter_count(), 11176512);
  EXPECT_TRUE(meta->state_dict().at("module.conv1.weight").is_meta());
  EXPECT_NE(error_of([&] { meta->encode(resnet_obs()); }).find("meta"), std::string::npos);

  // One SGD step on the registered parameters changes what the jit module computes.
  enc->eval();
  torch::Tensor before;
  {
    torch::NoGradGuard no_grad;
    before = enc->encode(resnet_obs()).x.clone();
  }
  torch::optim::SGD opt(enc->parameters(), torch::optim::SGDOptions(0.1));
  opt.zero_grad();
  enc->encode(resnet_obs()).x.square().mean().backward();
  ASSERT_TRUE(sd.at("module.conv1.weight").grad().defined()) << "no gradient reached the registered parameter";
  EXPECT_GT(sd.at("module.conv1.weight").grad().abs().sum().item<double>(), 0.0);
  opt.step();
  torch::NoGradGuard no_grad;
  EXPECT_GT(max_abs(enc->encode(resnet_obs()).x, before), 1e-4);

  // freeze: no parameter requires grad.
  auto frozen = test::make<Encoder>(resnet_block("freeze: true\n"));
  EXPECT_EQ(frozen->parameter_count(/*trainable_only=*/true), 0);
}

TEST(TorchScriptEncoder, LoadStateDictCopiesIntoTheJitModule) {
  REQUIRE_GENERATED();
  auto a = test::make<Encoder>(resnet_block()), b = test::make<Encoder>(resnet_block());
  a->eval();
  b->eval();
  torch::NoGradGuard no_grad;
  for (auto& p : a->parameters()) p.mul_(0.9);  // a differs from the file
  b->load_state_dict(a->state_dict());
  EXPECT_TRUE(torch::equal(a->encode(resnet_obs()).x, b->encode(resnet_obs()).x));
  EXPECT_GT(max_abs(b->encode(resnet_obs()).x.select(1, 0), ref("resnet.base_out")), 1e-3);
}

TEST(TorchScriptEncoder, BadFilesAndWidthsAreErrorsNamingThem) {
  REQUIRE_GENERATED();
  const std::string missing = (generated().dir / "no_such.pt").string();
  std::string e = error_of([&] {
    test::make<Encoder>("type: encoder.torchscript\nmodule: " + missing + "\noutput_width: 8\n");
  });
  EXPECT_NE(e.find("no_such.pt"), std::string::npos) << e;

  const std::string corrupt = (generated().dir / "corrupt.pt").string();
  std::ofstream(corrupt) << "this is not a TorchScript zip archive";
  e = error_of([&] { test::make<Encoder>("type: encoder.torchscript\nmodule: " + corrupt + "\noutput_width: 8\n"); });
  EXPECT_NE(e.find("corrupt.pt"), std::string::npos) << e;
  EXPECT_NE(e.find("TorchScript"), std::string::npos) << e;

  auto wrong = test::make<Encoder>(resnet_block().replace(resnet_block().find("output_width: 512"), 17, "output_width: 256"));
  EXPECT_EQ(wrong->output_width(), 256);
  torch::NoGradGuard no_grad;
  e = error_of([&] { wrong->encode(resnet_obs()); });
  for (const char* part : {"resnet18.pt", "images/base", "[2, 512]", "256"}) EXPECT_NE(e.find(part), std::string::npos) << part << ": " << e;

  auto enc = test::make<Encoder>(resnet_block());
  Observation hwc = resnet_obs();
  hwc.tactile["tactile/gripper"] = torch::zeros({2, 32, 32, 3});  // float HWC is not an image form
  e = error_of([&] { enc->encode(hwc); });
  EXPECT_NE(e.find("tactile/gripper"), std::string::npos) << e;
  EXPECT_NE(e.find("[2, 32, 32, 3]"), std::string::npos) << e;
  Observation no_tactile;
  no_tactile.images["images/base"] = ref("resnet.base_u8");
  EXPECT_NE(error_of([&] { enc->encode(no_tactile); }).find("tactile/gripper"), std::string::npos);

  // A module that fails on its input: the interpreter's message, with the file, key and input shape.
  auto state = test::make<Encoder>("type: encoder.torchscript\nmodule: " + pt("resnet18.pt") +
                                   "\ninput_keys: [state]\noutput_width: 512\n");
  Observation s;
  s.state = torch::zeros({2, 10});
  e = error_of([&] { state->encode(s); });
  for (const char* part : {"resnet18.pt", "'state'", "[2, 10]", "forward() failed"})
    EXPECT_NE(e.find(part), std::string::npos) << part << ": " << e;

  // Schema: unknown and mistyped keys are refused naming them.
  EXPECT_NE(error_of([&] { test::make<Encoder>(resnet_block("output_widht: 3\n")); }).find("output_widht"), std::string::npos);
  EXPECT_NE(error_of([&] { test::make<Encoder>(resnet_block("pixel_range: byte\n")); }).find("pixel_range"), std::string::npos);
  EXPECT_NE(error_of([&] { test::make<Encoder>(resnet_block("mean: [0.5]\nstd: [0.5]\n")); }).find("3 values"), std::string::npos);
  EXPECT_NE(error_of([&] {
              test::make<Encoder>("type: encoder.torchscript\nmodule: " + pt("resnet18.pt") +
                                  "\ninput_keys: [prompt]\noutput_width: 512\n");
            }).find("prompt"),
            std::string::npos);
}

// The encoder inside Diffusion Policy's variant (fusion.concat + diffusion head) with the cameras
// swapped: same tokens as PyTorch, the policy trains through it, and save/load round-trips.
TEST(TorchScriptEncoder, InAVariantMatchesPyTorchTrainsAndRoundTrips) {
  REQUIRE_GENERATED();
  const fs::path variant = generated().dir / "dp_torchscript.yaml";
  const std::string configs = std::string(VTLA_SOURCE_DIR) + "/configs";
  std::ofstream(variant) << "base: [" << configs << "/scales/tiny.yaml, " << configs << "/variants/families/dp_gripper.yaml]\n"
                         << "name: dp_torchscript\n"
                            "policy:\n"
                            "  encoders:\n"
                            "    - type: encoder.torchscript\n"
                            "      module: resnet18.pt          # next to this file\n"
                            "      input_keys: [images/base, images/wrist]\n"
                            "      output_width: 512\n"
                            "    - {preset: dp_state}\n"
                            "  fusion: {preset: dp_fusion, widths: [512, 10]}\n"
                            "  action_head: {preset: dp_head, global_cond_dim: 2068}   # (2 x 512 + 10) x 2 steps\n";
  PolicyOptions o;
  o.random_init = true;
  Policy p = Policy::from_config(variant.string(), test::registry(), o);
  p.train(false);
  auto& enc = *p.composition().encoders().at(0);
  Observation cams;
  cams.images["images/base"] = ref("resnet.base_u8");
  cams.images["images/wrist"] = ref("resnet.base_u8").flip(2);  // a different frame for the second key
  {
    torch::NoGradGuard no_grad;
    Tokens t = enc.encode(cams);
    ASSERT_EQ(shape_of(t.x), (std::vector<int64_t>{2, 2, 512}));
    const double d = max_abs(t.x.select(1, 0), ref("resnet.base_out"));
    std::cout << "[ parity ] resnet18 inside the dp variant: max abs " << d << "\n";
    EXPECT_LE(d, kTol);
  }
  EXPECT_TRUE(p.state_dict().count("encoders.0.module.layer1.0.conv1.weight"));

  // vtla inspect: the meta build counts the module, analytic FLOPs list the type as unmodelled.
  ComposeOptions meta;
  meta.meta = true;
  Composition c = Composition::compose(load_variant(variant.string()), test::registry(), meta);
  EXPECT_EQ(c.encoders().at(0)->parameter_count(), 11176512);
  FlopReport fr = analytic_flops(c);
  EXPECT_EQ(fr.unmodelled, (std::vector<std::string>{"encoder.torchscript"}));

  // One AdamW step through the whole policy moves the encoder's (jit) weights.
  Observation obs = p.example_observation(2, 3);
  const torch::Tensor w0 = p.state_dict().at("encoders.0.module.conv1.weight").clone();
  p.train(true);
  torch::optim::AdamW opt(p.parameters(), torch::optim::AdamWOptions(1e-3));
  torch::Generator rng = at::detail::createCPUGenerator(7);
  const torch::Tensor actions = torch::randn({2, p.horizon(), p.action_dim()});
  opt.zero_grad();
  p.loss(obs, actions, rng).backward();
  opt.step();
  EXPECT_GT(max_abs(p.state_dict().at("encoders.0.module.conv1.weight"), w0), 0.0);

  // Save (the .pt is copied into assets/), load (structure from it, weights from the state dict).
  p.train(false);
  const fs::path ckpt = generated().dir / "ckpt";
  p.save(ckpt.string());
  EXPECT_TRUE(fs::exists(ckpt / "assets" / "resnet18.pt"));
  Policy q = Policy::load(ckpt.string(), test::registry());
  q.train(false);
  ActOptions a;
  a.seed = 5;
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(p.predict(obs, a), q.predict(obs, a)));
  EXPECT_TRUE(torch::equal(p.composition().encoders()[0]->encode(cams).x, q.composition().encoders()[0]->encode(cams).x));
  // ... and the loaded weights are the trained ones, not the file's.
  EXPECT_GT(max_abs(q.composition().encoders()[0]->encode(cams).x.select(1, 0), ref("resnet.base_out")), 1e-4);
}
