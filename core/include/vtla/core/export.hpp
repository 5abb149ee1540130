#pragma once
// Symbol export for libvtla_core. Everything is built with -fvisibility=hidden; only what carries
// VTLA_CORE_API is visible, so the interfaces keep one vtable/typeinfo, in libvtla_core. (ELF
// needs the same attribute when building and when using the library, hence one definition.)
#define VTLA_CORE_API __attribute__((visibility("default")))
// The one symbol a plugin library exports: its extern "C" entry point.
#define VTLA_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
