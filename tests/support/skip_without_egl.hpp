#pragma once
// SKIP_WITHOUT_EGL(task): skips the current test when this machine has no EGL for the task's
// cameras (the only reason rendering tests skip); any other error fails the test.
#include <gtest/gtest.h>

#include "build_registry.hpp"
#include "vtla/sim/sim.hpp"
#include "vtla/tasks/task.hpp"

#define SKIP_WITHOUT_EGL(task)                                                                               \
  do {                                                                                                       \
    try {                                                                                                    \
      auto probe = ::vtla::tasks::make_env(task, ::vtla::tasks::make_effector(task, ::vtla::test::registry()), true); \
      probe->reset("can", 1, 0);                                                                             \
    } catch (const ::vtla::sim::EglError& e) {                                                               \
      if (e.unavailable()) GTEST_SKIP() << "EGL unavailable on this machine: " << e.what();                  \
      throw;                                                                                                 \
    }                                                                                                        \
  } while (0)
