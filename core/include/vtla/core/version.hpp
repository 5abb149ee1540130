#pragma once
// Versions compiled into whoever includes this (the SDK and each plugin): the loader compares a
// plugin's values with its own.
#include <cstddef>  // defines _GLIBCXX_USE_CXX11_ABI

#include <torch/version.h>

#define VTLA_SDK_VERSION_MAJOR 0
#define VTLA_SDK_VERSION_MINOR 1
#define VTLA_SDK_VERSION_PATCH 0
#define VTLA_SDK_VERSION "0.1.0"

#define VTLA_TORCH_VERSION TORCH_VERSION

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define VTLA_CXX11_ABI _GLIBCXX_USE_CXX11_ABI
#else
#define VTLA_CXX11_ABI 0
#endif
