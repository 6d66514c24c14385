#include "tessera/core/vec.h"

#include <gtest/gtest.h>

namespace tessera {
TEST(Vec, CrossIsOrthogonal) {
  Vec3d a{1, 2, 3}, b{-2, 0.5, 4};
  Vec3d c = cross(a, b);
  EXPECT_DOUBLE_EQ(dot(a, c), 0);
  EXPECT_DOUBLE_EQ(dot(b, c), 0);
  EXPECT_EQ((Vec3d{8 - 1.5, -6 - 4, 0.5 + 4}), c);
}
}  // namespace tessera
