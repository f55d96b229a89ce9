// small_lu_solve must be Eigen's PartialPivLU bit for bit (it replaced it in
// the wheel-rail creep solve without changing any output): random systems
// of every size it serves, of the creep system's kind (identity plus a
// positive mobility term) and general ones, with pivoting, ties, zero
// right-hand entries and a singular column.
#include <cstring>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "../../core/src/small_lu.hpp"

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 16, 16>;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 16, 1>;

// Number of entries of the two solutions that differ in any bit.
int bit_differences(const Mat& a, const Vec& b) {
  const int m = int(a.rows());
  const Vec eigen = Eigen::PartialPivLU<Mat>(a).solve(b);
  double lu[64], x[8];
  std::memcpy(lu, a.data(), sizeof(double) * size_t(m * m));
  std::memcpy(x, b.data(), sizeof(double) * size_t(m));
  derail::small_lu_solve(lu, m, m, x);
  int differ = 0;
  for (int i = 0; i < m; ++i) differ += std::memcmp(&x[i], &eigen(i), sizeof(double)) != 0;
  return differ;
}

TEST(SmallLu, IsEigensPartialPivLuBitForBit) {
  std::mt19937_64 rng(20261221);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> coin(0, 3);
  int systems = 0, pivoted = 0;
  for (int m = 1; m <= derail::kSmallLuMax; ++m) {
    for (int trial = 0; trial < 2000; ++trial) {
      Mat a(m, m);
      Vec b(m);
      for (int i = 0; i < m; ++i) {
        b(i) = coin(rng) == 0 ? 0.0 : normal(rng);  // zero entries take Eigen's skip
        for (int j = 0; j < m; ++j) a(i, j) = normal(rng);
      }
      const int kind = trial % 4;
      if (kind == 1) a += Mat::Identity(m, m) * 3.0;         // like the creep system
      if (kind == 2 && m > 1) a.row(m - 1) = a.row(0);         // a tie for the pivot
      if (kind == 3 && m > 1) a.col(trial % m).setZero();      // a singular column
      Eigen::PartialPivLU<Mat> lu(a);
      pivoted += lu.permutationP().indices() != Eigen::VectorXi::LinSpaced(m, 0, m - 1);
      EXPECT_EQ(bit_differences(a, b), 0) << "m = " << m << ", trial " << trial << "\n" << a;
      ++systems;
    }
  }
  EXPECT_EQ(systems, 8 * 2000);
  EXPECT_GT(pivoted, 8000);  // the row exchanges were exercised
}

}  // namespace
