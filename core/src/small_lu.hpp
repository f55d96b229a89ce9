// core/src: a small dense solve A x = b by LU with partial pivoting, in
// exactly the floating-point operations of Eigen 3.4's PartialPivLU for
// sizes up to 8, without its dynamic-size machinery (a running wheelset's
// 4 x 4 creep system cost 2 000 instructions through Eigen, most of it
// overhead). Bit for bit Eigen's, so replacing it changes no output; the
// test (tests/core/test_small_lu.cpp) holds it to that.
//
// The order that makes it Eigen's:
//  - the pivot is the first entry of largest |a| in the column (strict >);
//  - a zero pivot column is left unscaled and the elimination goes on;
//  - the column under the pivot is divided by the pivot (not multiplied by
//    its reciprocal), then a(i, j) -= a(i, k) * a(k, j);
//  - both triangular solves go column by column (Eigen's column-major
//    solve within one panel of 8): x(i) is final, then subtracted from the
//    entries still to solve, skipped when it is exactly zero.
#pragma once

#include <cmath>
#include <utility>

namespace derail {

constexpr int kSmallLuMax = 8;

// Solves in place: `a` is m x m, column-major with leading dimension `lda`
// (overwritten by its factors), `b` holds the right-hand side and returns
// the solution. 1 <= m <= kSmallLuMax.
inline void small_lu_solve(double* a, int lda, int m, double* b) {
  auto at = [a, lda](int i, int j) -> double& { return a[i + j * lda]; };
  int pivot_row[kSmallLuMax];
  for (int k = 0; k < m; ++k) {
    int p = k;
    double biggest = std::abs(at(k, k));
    for (int i = k + 1; i < m; ++i)
      if (std::abs(at(i, k)) > biggest) biggest = std::abs(at(i, k)), p = i;
    pivot_row[k] = p;
    if (biggest != 0) {
      if (p != k)
        for (int j = 0; j < m; ++j) std::swap(at(k, j), at(p, j));
      for (int i = k + 1; i < m; ++i) at(i, k) /= at(k, k);
    }
    for (int j = k + 1; j < m; ++j)
      for (int i = k + 1; i < m; ++i) at(i, j) -= at(i, k) * at(k, j);
  }
  for (int k = 0; k < m; ++k) std::swap(b[k], b[pivot_row[k]]);
  for (int i = 0; i < m; ++i)  // unit lower
    if (b[i] != 0)
      for (int r = i + 1; r < m; ++r) b[r] -= b[i] * at(r, i);
  for (int i = m - 1; i >= 0; --i) {  // upper
    if (b[i] == 0) continue;
    b[i] /= at(i, i);
    for (int r = 0; r < i; ++r) b[r] -= b[i] * at(r, i);
  }
}

}  // namespace derail
