// Tests that need a GL context skip with a reason when none can be made, except
// where GLP_REQUIRE_GL is set (.ci/run sets it: CI has Mesa, so there a missing
// context is a failure, never a silent skip).
#pragma once
#include <cstdlib>
#include <gtest/gtest.h>

#define GLP_SKIP_WITHOUT_GL(reason_stream)                                              \
  do {                                                                                  \
    if (std::getenv("GLP_REQUIRE_GL")) {                                                \
      GTEST_FAIL() << "GLP_REQUIRE_GL is set but: " << reason_stream;                   \
    }                                                                                   \
    GTEST_SKIP() << reason_stream;                                                      \
  } while (0)
