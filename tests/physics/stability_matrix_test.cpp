// The stability matrix (stability_matrix.hpp): every case is refused up front with a message
// naming what to change, or runs without a step error, finite, with every bead's kinetic
// energy under the bound and the largest overlap under output.max_overlap.  The paper's
// a/100 is reported by stability_table, not asserted: its own parameters exceed it.
#include <gtest/gtest.h>

#include "stability_matrix.hpp"

namespace magbeads::sim::test {
namespace {

class StabilityMatrix : public ::testing::TestWithParam<MatrixCase> {};

TEST_P(StabilityMatrix, RefusedOrStable) {
  const MatrixCase& c = GetParam();
  const MatrixResult r = run_case(c);
  if (c.refused_expected) {
    ASSERT_TRUE(r.refused) << c.name << " ran; expected a refusal";
    EXPECT_NE(r.message.find(": "), std::string::npos) << "names the key: " << r.message;
    EXPECT_GT(r.message.size(), 40u) << "says what is wrong: " << r.message;
    return;
  }
  ASSERT_FALSE(r.refused) << c.name << ": " << r.message;
  EXPECT_FALSE(r.failed) << c.name << ": " << r.message;
  EXPECT_TRUE(r.finite) << c.name;
  EXPECT_EQ(r.steps, c.steps) << c.name;
  EXPECT_LT(r.max_ke, r.ke_bound) << c.name;
  EXPECT_LT(r.max_overlap, 0.1) << c.name << " (output.max_overlap)";
}

std::string case_name(const ::testing::TestParamInfo<MatrixCase>& info) {
  // (appended piece by piece: "c" + std::string trips GCC 12's -Wrestrict false positive, PR 105651)
  std::string s = "c";
  s += std::to_string(info.index);
  s += '_';
  for (char ch : info.param.name) s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Cases, StabilityMatrix, ::testing::ValuesIn(matrix_cases()), case_name);

}  // namespace
}  // namespace magbeads::sim::test
