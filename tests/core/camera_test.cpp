#include "core/geometry/camera.h"
#include <gtest/gtest.h>
TEST(Placeholder, Builds) { SUCCEED(); }
