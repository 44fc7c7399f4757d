#include <gtest/gtest.h>

#include "shading/program.h"

namespace morpho {
namespace {

TEST(ShaderProgram, Placeholder) { EXPECT_NE(find_shader_op("math"), nullptr); }

}  // namespace
}  // namespace morpho
