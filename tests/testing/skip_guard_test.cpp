// SPDX-License-Identifier: MIT
// Registered with WILL_FAIL on top of the rules every test binary gets (tests/CMakeLists.txt):
// it passes in CTest only while a skipped test counts as a failure there. If a change to those
// rules lets a GTEST_SKIP pass (or count as skipped), this test turns red.
#include <gtest/gtest.h>

namespace {

TEST(SkipGuard, ASkippedTestIsAFailure) { GTEST_SKIP() << "a test that skips itself must fail"; }

}  // namespace
