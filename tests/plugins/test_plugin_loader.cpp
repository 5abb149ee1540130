// The plugin loader against one good and several deliberately broken libraries: every refusal
// names the library and both versions, and objects keep their library alive.
#include <dlfcn.h>
#include <stdlib.h>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include <torch/torch.h>

#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/version.hpp"

namespace {

const std::string kGood = std::string(VTLA_TEST_GOOD_DIR) + "/libvtla_test_good.so";
std::string broken(const std::string& name) { return std::string(VTLA_TEST_BROKEN_DIR) + "/libvtla_broken_" + name + ".so"; }

using vtla::test::error_of;

vtla::ConfigNode block(const std::string& yaml) { return vtla::parse_yaml(yaml, "test.yaml"); }

TEST(PluginLoader, LoadsGoodPluginAndListsItsType) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  auto types = reg.types("encoder");
  ASSERT_EQ(types.size(), 1u);
  EXPECT_EQ(types[0].type, "encoder.test_constant");
  EXPECT_EQ(types[0].version, "1.2.3");
  EXPECT_EQ(types[0].library_name, "test_good");
  EXPECT_NE(types[0].library_path.find("libvtla_test_good.so"), std::string::npos);
  EXPECT_EQ(types[0].schema.n_params, 4u);
  EXPECT_TRUE(reg.types("fusion").empty());
}

TEST(PluginLoader, LoadingTheSameLibraryTwiceIsANoOp) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  reg.load_library(kGood);
  EXPECT_EQ(reg.types().size(), 1u);
}

TEST(PluginLoader, CreatesObjectsWithDefaultsFilledAndTheyCompute) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  auto enc = reg.create_encoder(block("type: encoder.test_constant\nwidth: 3\n"), {});
  ASSERT_TRUE(enc);
  EXPECT_EQ(enc->output_width(), 3);
  EXPECT_EQ(enc->parameter_count(), 3);
  vtla::Observation obs;
  obs.state = torch::zeros({2, 5});
  vtla::Tokens t = enc->encode(obs);
  EXPECT_EQ(vtla::shape_of(t.x), (std::vector<int64_t>{2, 2, 3}));  // length defaults to 2
  EXPECT_FLOAT_EQ(t.x[1][1][2].item<float>(), 0.5f);                 // value defaults to 0.5
}

TEST(PluginLoader, ConstructorErrorsComeBackAsVtlaErrorWithLocation) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  std::string msg = error_of([&] { reg.create_encoder(block("type: encoder.test_constant\nfail: true\n"), {}); });
  EXPECT_NE(msg.find("test.yaml:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("creating encoder.test_constant"), std::string::npos) << msg;
  EXPECT_NE(msg.find("asked to fail"), std::string::npos) << msg;
}

TEST(PluginLoader, SchemaViolationsAreCaughtBeforeTheFactoryRuns) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  std::string msg = error_of([&] { reg.create_encoder(block("type: encoder.test_constant\nwidht: 3\n"), {}); });
  EXPECT_NE(msg.find("widht"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.yaml:2"), std::string::npos) << msg;
  msg = error_of([&] { reg.create_encoder(block("type: encoder.test_constant\nwidth: 0\n"), {}); });
  EXPECT_NE(msg.find("width"), std::string::npos) << msg;
}

TEST(PluginLoader, UnknownTypeListsEveryKnownTypeAndItsLibrary) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  std::string msg = error_of([&] { reg.create_encoder(block("type: encoder.vitt\n"), {}); });
  EXPECT_NE(msg.find("unknown encoder type 'encoder.vitt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("encoder.test_constant (from "), std::string::npos) << msg;
  EXPECT_NE(msg.find("libvtla_test_good.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.yaml:1"), std::string::npos) << msg;
}

TEST(PluginLoader, WrongKindIsNamed) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  std::string msg = error_of([&] { reg.create_fusion(block("type: encoder.test_constant\n"), {}); });
  EXPECT_NE(msg.find("is a encoder plugin, but a fusion is expected"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesWrongAbiVersionNamingBothVersions) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("abi_version")); });
  EXPECT_NE(msg.find("libvtla_broken_abi_version.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plugin ABI version 99"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plugin ABI version " + std::to_string(VTLA_PLUGIN_ABI_VERSION) + ";"), std::string::npos) << msg;
  EXPECT_TRUE(reg.types().empty());
}

TEST(PluginLoader, RefusesLibraryWithoutEntrySymbol) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("no_entry")); });
  EXPECT_NE(msg.find("libvtla_broken_no_entry.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no entry symbol 'vtla_plugin_init'"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesDuplicateTypeNamingBothLibraries) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  std::string msg = error_of([&] { reg.load_library(broken("duplicate")); });
  EXPECT_NE(msg.find("libvtla_broken_duplicate.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("duplicate type 'encoder.test_constant'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("libvtla_test_good.so"), std::string::npos) << msg;
  EXPECT_EQ(reg.types().size(), 1u);
}

TEST(PluginLoader, RefusesWrongTorchVersionNamingBoth) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("torch_version")); });
  EXPECT_NE(msg.find("libvtla_broken_torch_version.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("LibTorch '0.4.1'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("LibTorch ") + VTLA_TORCH_VERSION), std::string::npos) << msg;
}

TEST(PluginLoader, CatchesAnEntryThatThrows) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("throws")); });
  EXPECT_NE(msg.find("libvtla_broken_throws.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("threw: plugin initialisation exploded"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesCxx11AbiAndSdkMajorMismatch) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("cxx11_abi")); });
  EXPECT_NE(msg.find("_GLIBCXX_USE_CXX11_ABI=" + std::to_string(1 - VTLA_CXX11_ABI)), std::string::npos) << msg;
  msg = error_of([&] { reg.load_library(broken("sdk_major")); });
  EXPECT_NE(msg.find("SDK version '7.0.0', this SDK is " VTLA_SDK_VERSION), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesADescriptorClaimingAMillionFactories) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("factory_count")); });
  EXPECT_NE(msg.find("libvtla_broken_factory_count.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("descriptor claims 1000000 factories, over the limit of 256 per library"), std::string::npos) << msg;
  EXPECT_TRUE(reg.types().empty());
}

TEST(PluginLoader, RefusesATypeNameWithControlCharactersAndEscapesIt) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("type_name")); });
  EXPECT_NE(msg.find("libvtla_broken_type_name.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("type name 'encoder.test\\x1b[2J\\x0abroken' must be 'encoder.<name>'"), std::string::npos) << msg;
  EXPECT_EQ(msg.find_first_of("\x1b\n"), std::string::npos) << "raw control characters in: " << msg;
  EXPECT_TRUE(reg.types().empty());
}

TEST(PluginLoader, RefusesADefaultThatDoesNotParseNamingPluginParamAndDefault) {
  vtla::PluginRegistry reg;
  std::string msg = error_of([&] { reg.load_library(broken("bad_default")); });
  EXPECT_NE(msg.find("libvtla_broken_bad_default.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("encoder.test_broken: parameter 'width' (int): default \"four\" does not parse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected int, got \"four\""), std::string::npos) << msg;
  EXPECT_TRUE(reg.types().empty());
}

TEST(PluginLoader, ScanKeepsGoingAndCollectsDiagnostics) {
  vtla::PluginRegistry reg;
  reg.load_library(kGood);
  EXPECT_EQ(reg.scan_directory(VTLA_TEST_BROKEN_DIR), 0);  // every broken library refused
  EXPECT_EQ(reg.diagnostics().size(), 10u);
  EXPECT_EQ(reg.types().size(), 1u);
}

TEST(PluginLoader, ObjectOutlivesItsRegistry) {
  using LiveFn = int (*)();
  std::shared_ptr<vtla::Encoder> enc;
  {
    vtla::PluginRegistry reg;
    reg.load_library(kGood);
    enc = reg.create_encoder(block("type: encoder.test_constant\nvalue: 2.0\n"), {});
  }  // registry gone; the object holds its library
  void* h = dlopen(kGood.c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(h, nullptr) << "library was unloaded";
  auto live = reinterpret_cast<LiveFn>(dlsym(h, "vtla_test_live_objects"));
  ASSERT_NE(live, nullptr);
  EXPECT_EQ(live(), 1);
  vtla::Observation obs;
  obs.state = torch::zeros({1, 2});
  EXPECT_FLOAT_EQ(enc->encode(obs).x[0][0][0].item<float>(), 2.0f);  // virtual call into the plugin
  enc.reset();  // destroy() runs in the plugin
  EXPECT_EQ(live(), 0);
}

TEST(PluginLoader, SearchOrderStartsWithTheEnvironment) {
  ::setenv("VTLA_PLUGIN_PATH", (std::string(VTLA_TEST_GOOD_DIR) + ":/nonexistent/dir").c_str(), 1);
  auto dirs = vtla::PluginRegistry::default_search_dirs();
  ::unsetenv("VTLA_PLUGIN_PATH");
  ASSERT_GE(dirs.size(), 3u);
  EXPECT_NE(dirs[0].find("tests/plugins/good"), std::string::npos);
  EXPECT_EQ(dirs[1], "/nonexistent/dir");
  // Next: the plugin directory beside libvtla_core (the build tree here).
  EXPECT_NE(dirs[2].find("lib/vtla/plugins"), std::string::npos);
}

TEST(PluginLoader, LoadDefaultFindsPluginsThroughTheEnvironment) {
  ::setenv("VTLA_PLUGIN_PATH", VTLA_TEST_GOOD_DIR, 1);
  vtla::PluginRegistry reg;
  reg.load_default();
  ::unsetenv("VTLA_PLUGIN_PATH");
  EXPECT_NO_THROW(reg.find("encoder", "encoder.test_constant"));
}

}  // namespace
