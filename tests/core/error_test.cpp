#include "tessera/core/error.h"

#include <gtest/gtest.h>

namespace tessera {
namespace {

Expected<int> parsePositive(int v) {
  if (v <= 0) return Status::errorf("value {} is not positive", v);
  return v;
}
Status twice(int v, int& out) {
  auto r = parsePositive(v);
  if (!r) return r.status().withContext("while doubling");
  out = 2 * *r;
  return Status::ok();
}

TEST(Expected, CarriesValueOrMessage) {
  auto ok = parsePositive(3);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 3);
  EXPECT_TRUE(ok.status().isOk());
  auto bad = parsePositive(-2);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), "value -2 is not positive");
}

TEST(Status, ContextIsPrefixed) {
  int out = 0;
  Status s = twice(-1, out);
  EXPECT_FALSE(s);
  EXPECT_EQ(s.message(), "while doubling: value -1 is not positive");
  EXPECT_TRUE(twice(4, out));
  EXPECT_EQ(out, 8);
}

Status chain(int v) {
  TESSERA_TRY(v > 0 ? Status::ok() : Status::error("first failed"));
  TESSERA_TRY(v > 10 ? Status::ok() : Status::error("second failed"));
  return Status::ok();
}

TEST(Status, TryReturnsTheFirstFailure) {
  EXPECT_EQ(chain(-1).message(), "first failed");
  EXPECT_EQ(chain(5).message(), "second failed");
  EXPECT_TRUE(chain(50));
}

TEST(AssertDeathTest, FailedAssertAbortsWithMessage) {
  EXPECT_DEATH(TESSERA_ASSERT(1 + 1 == 3, "arithmetic broke: 2 != 3"), "arithmetic broke");
}

}  // namespace
}  // namespace tessera
