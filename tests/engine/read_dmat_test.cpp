// DMAT reading: libigl's ASCII layout and every rejection rule of read_dmat.h.
#include "kinema/offline/read_dmat.h"

#include <gtest/gtest.h>

#include <string>

#include "kinema/runtime/error.h"
#include "test_assets.h"

namespace {

std::string error_of(const std::string& bytes) {
  Eigen::MatrixXd W;
  try {
    kinema::parse_dmat("w.dmat", bytes, W);
  } catch (const kinema::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ReadDmat, ReadsValuesColumnByColumn) {
  Eigen::MatrixXd W;
  kinema::parse_dmat("w.dmat", "2 3\n0.1\n0.2\n0.3\n0.9\n0.8\n0.7\n", W);
  ASSERT_EQ(W.rows(), 3);
  ASSERT_EQ(W.cols(), 2);
  EXPECT_EQ(W(0, 0), 0.1);
  EXPECT_EQ(W(2, 0), 0.3);
  EXPECT_EQ(W(0, 1), 0.9);
  EXPECT_EQ(W(2, 1), 0.7);
}

TEST(ReadDmat, AcceptsAnyWhitespaceAndNoFinalNewline) {
  Eigen::MatrixXd W;
  kinema::parse_dmat("w.dmat", "1 2\r\n1e-3\t 0", W);
  EXPECT_EQ(W(0, 0), 1e-3);
  EXPECT_EQ(W(1, 0), 0.0);
}

TEST(ReadDmat, RejectsAHeaderThatIsNotTwoCounts) {
  EXPECT_NE(error_of("2 x\n1 2\n").find("w.dmat: header: the row count \"x\" is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(error_of("-2 1\n1 2\n").find("header: the column count \"-2\""), std::string::npos);
  EXPECT_NE(error_of("3").find("header: missing the row count"), std::string::npos);
}

TEST(ReadDmat, RejectsASizeTheFileCannotHoldBeforeAllocating) {
  EXPECT_NE(error_of("100000 100000\n0 0 0\n").find("header: 100000 columns × 100000 rows is more values"),
            std::string::npos);
  EXPECT_NE(error_of("18446744073709551615 18446744073709551615\n0\n").find("is more values"), std::string::npos);
}

TEST(ReadDmat, RejectsTooFewValues) {
  EXPECT_NE(error_of("2 2\n0.5 0.5 0.5 \n").find("row 1, column 1: the file ends after 3 of 4 values"),
            std::string::npos);
}

TEST(ReadDmat, RejectsTooManyValues) {
  EXPECT_NE(error_of("1 2\n0.5 0.5 0.5\n").find("more values than the header's 1 columns × 2 rows"),
            std::string::npos);
}

TEST(ReadDmat, RejectsNonNumericTokens) {
  EXPECT_NE(error_of("1 2\n0.5 half\n").find("row 1, column 0: \"half\" is not a number"), std::string::npos);
}

TEST(ReadDmat, RejectsNaN) {
  EXPECT_NE(error_of("1 2\nnan 0.5\n").find("row 0, column 0: weight is not a finite number"), std::string::npos);
}

TEST(ReadDmat, RejectsInfinity) {
  EXPECT_NE(error_of("2 1\n0.5 inf\n").find("row 0, column 1: weight is not a finite number"), std::string::npos);
}

TEST(ReadDmat, ReadsSmallNegativeWeightsAsTheyAre) {
  // Bounded biharmonic weights leave values such as -6.49e-08 (SPEC §1).
  Eigen::MatrixXd W;
  kinema::parse_dmat("w.dmat", "2 1\n1.0000000649 -6.49e-08\n", W);
  ASSERT_EQ(W.rows(), 1);
  EXPECT_EQ(W(0, 1), -6.49e-08);
  EXPECT_EQ(W(0, 0), 1.0000000649);
}

TEST(ReadDmat, ReadsTheRobotArmWeightsWithRowsSummingToOne) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.dmat");
  Eigen::MatrixXd W;
  kinema::read_dmat(path, W);
  ASSERT_EQ(W.rows(), 4646);
  ASSERT_EQ(W.cols(), 6);
  EXPECT_LT((W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-6);
}

}  // namespace
