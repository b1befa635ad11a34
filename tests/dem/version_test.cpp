#include "furrow/dem/version.h"

#include <gtest/gtest.h>

TEST(Version, StartsWithFurrow) { EXPECT_EQ(furrow::dem::model_version().substr(0, 7), "furrow-"); }
