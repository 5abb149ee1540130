// Hostile plugin libraries (built by tests/plugins/), each loaded in a child: refused with the
// count, the escaped name or the bad default in the message, no crash and no large allocation.
#include <gtest/gtest.h>

#include "hostile_case.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::test {
namespace {

std::string broken(const std::string& name) { return std::string(VTLA_TEST_BROKEN_DIR) + "/libvtla_broken_" + name + ".so"; }

TEST(PluginLimits, HostileDescriptorsAreRefusedAtLoad) {
  expect_refused({"plugin descriptor claiming 10^6 factories (the array holds 1)", "256 factories per library",
                  {"libvtla_broken_factory_count.so", "claims 1000000 factories, over the limit of 256"}},
                 [] { PluginRegistry().load_library(broken("factory_count")); });
  expect_refused({"plugin type name with a terminal escape and a newline", "ASCII letters, digits, _ - .",
                  {"libvtla_broken_type_name.so", "'encoder.test\\x1b[2J\\x0abroken'"}},
                 [] { PluginRegistry().load_library(broken("type_name")); });
  expect_refused({"plugin int parameter whose default is \"four\"", "defaults parse as their type",
                  {"libvtla_broken_bad_default.so", "parameter 'width' (int): default \"four\" does not parse"}},
                 [] { PluginRegistry().load_library(broken("bad_default")); });
}

}  // namespace
}  // namespace vtla::test
