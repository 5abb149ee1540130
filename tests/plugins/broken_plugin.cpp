// Deliberately broken plugins, one library per BROKEN_* definition (see CMakeLists.txt). Each
// hand-writes its descriptor so it can lie about exactly one thing. No LibTorch needed.
#include <stdexcept>

#include "vtla/core/export.hpp"
#include "vtla/core/plugin_abi.h"
#include "vtla/core/version.hpp"

namespace {
void* never_create(const VtlaCreateArgs*, VtlaErrorBuf*) { return nullptr; }
void never_destroy(void*) {}

#if defined(BROKEN_DUPLICATE)
const char* kType = "encoder.test_constant";  // also declared by libvtla_test_good.so
#elif defined(BROKEN_TYPE_NAME)
const char* kType = "encoder.test\x1b[2J\nbroken";  // a terminal escape (clear screen) and a newline
#else
const char* kType = "encoder.test_broken";
#endif

#if defined(BROKEN_DEFAULT)
// An int whose default is not an int: every block using the type would fail on it later.
const VtlaParamSpec kParams[] = {{"width", "int", "four", "token width", 0u, 0.0, 0.0, nullptr}};
constexpr uint32_t kParamCount = 1;
#else
const VtlaParamSpec* const kParams = nullptr;
constexpr uint32_t kParamCount = 0;
#endif

const VtlaFactory kFactories[] = {
    {sizeof(VtlaFactory), "encoder", kType, "0.0.1", "broken on purpose", kParams, kParamCount, &never_create, &never_destroy},
};

#if defined(BROKEN_FACTORY_COUNT)
constexpr uint32_t kFactoryCount = 1000000;  // the array holds one
#else
constexpr uint32_t kFactoryCount = 1;
#endif

#if defined(BROKEN_ABI)
constexpr uint32_t kAbi = 99;
#else
constexpr uint32_t kAbi = VTLA_PLUGIN_ABI_VERSION;
#endif
#if defined(BROKEN_TORCH)
constexpr const char* kTorch = "0.4.1";
#else
constexpr const char* kTorch = VTLA_TORCH_VERSION;
#endif
#if defined(BROKEN_CXX11_ABI)
constexpr int32_t kCxx11 = 1 - VTLA_CXX11_ABI;
#else
constexpr int32_t kCxx11 = VTLA_CXX11_ABI;
#endif
#if defined(BROKEN_SDK)
constexpr const char* kSdk = "7.0.0";
#else
constexpr const char* kSdk = VTLA_SDK_VERSION;
#endif

const VtlaPluginDescriptor kDescriptor = {sizeof(VtlaPluginDescriptor), kAbi, VTLA_PLUGIN_API_VERSION, kSdk, kTorch,
                                          kCxx11, "broken", kFactories, kFactoryCount};
}  // namespace

#if defined(BROKEN_NO_ENTRY)
// Exports something, but not vtla_plugin_init.
VTLA_PLUGIN_EXPORT int not_the_entry() { return 1; }
#elif defined(BROKEN_THROWS)
// Not noexcept, and throws: the loader must catch this at the C boundary.
VTLA_PLUGIN_EXPORT const VtlaPluginDescriptor* vtla_plugin_init(uint32_t) {
  throw std::runtime_error("plugin initialisation exploded");
}
#else
VTLA_PLUGIN_EXPORT const VtlaPluginDescriptor* vtla_plugin_init(uint32_t) noexcept { return &kDescriptor; }
#endif
