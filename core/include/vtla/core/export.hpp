#pragma once
// Symbol export for libvtla_core. Everything is built with -fvisibility=hidden; only what carries
// VTLA_CORE_API is visible, so interfaces keep one vtable/typeinfo, in libvtla_core.
#if defined(VTLA_CORE_BUILDING)
#define VTLA_CORE_API __attribute__((visibility("default")))
#else
#define VTLA_CORE_API __attribute__((visibility("default")))
#endif
// The one symbol a plugin library exports: its extern "C" entry point.
#define VTLA_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
