#pragma once
// Exact direct solver for the symmetric positive definite 5-point pressure-correction matrix on an nx x ny
// grid (cell c = i + nx j; A(c, c) = diag[c], A(c, c+1) = east[c], 0 on the last column, A(c, c+nx) =
// north[c], 0 on the top row) whose cost per cell does not grow with nx: one level of nested dissection with
// vertical separators. A single band factor of bandwidth nx costs ~n nx^2 / 2 to factor and ~2 n nx per
// solve; this one costs ~n W per solve and ~3 n ny W to factor, W the strip width, whatever nx is.
//
// Ordering: the columns are split into m strips of at most W columns (near-equal widths) separated by single
// columns, the separators (ny cells each, m - 1 of them). Strips first (each row by row, bandwidth = its
// width), separators last:
//     A = [A_II  A_IS]     A_II = diag(A_11, ..., A_mm), one band matrix per strip;
//         [A_SI  A_SS]     A_IS: strip s couples only to separators s-1 (its first column) and s (its last).
// The Schur complement S = A_SS - A_SI A_II^{-1} A_IS is block tridiagonal with dense ny x ny blocks:
//     S(k, k)   = A(k, k) - a_w(k) Z_s=k(right, right) a_w(k) - a_e(k) Z_s=k+1(left, left) a_e(k)
//     S(k+1, k) = - a_w(k+1) Z_s=k+1(right, left) a_e(k),
// Z_s = A_ss^{-1} restricted to the strip's first (left) and last (right) columns, a_w(k), a_e(k) the diagonal
// couplings of separator k to the strips on its west and east. Z_s comes from 2 ny solves with the strip's
// band factor (unit right-hand sides, 8 at a time, in double); S is factored by block Cholesky:
//     L(k, k) L(k, k)^T = S(k, k) - L(k, k-1) L(k, k-1)^T,   L(k+1, k) = S(k+1, k) L(k, k)^{-T}.
// Solve (r -> z):  y_I = A_II^{-1} r_I;  x_S = S^{-1} (r_S - A_SI y_I);  z_I = A_II^{-1} (r_I - A_IS x_S).
// Four band sweeps per strip cell (two per strip solve) and ~3 ny^2 multiply-adds per separator.
// The sweeps of a narrow band are latency-bound (each row waits for the one before), so they run on
// kLanes = 4 strips at once, one per SIMD lane (the number of strips is rounded up to a multiple of 4 where
// the grid is wide enough): ~W vector operations per grid row of 4 strips, without horizontal sums.
// With nx <= W there is one strip and no separator: a plain band factor (two sweeps, BandCholesky's).
//
// The strips are factored and solved in parallel (OpenMP, `threads`); each strip's and each separator's
// arithmetic is the same for any number of threads, so the results are bit-identical. The factor is
// computed in double; the application (solve) is in single precision (strips: BandCholesky's panels,
// separators: float copies of the blocks), the preconditioner of the pressure correction. solve_double()
// applies the double factor (for checks). No allocation after resize().
#include <vector>

#include "hotbed/gas/band_cholesky.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class StripCholesky {
  public:
    // Sizes everything for an nx x ny grid with strips of at most max_width columns (allocates).
    void resize(int nx, int ny, int max_width = 16, int threads = 1);
    void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }

    int nx() const { return nx_; }
    int ny() const { return ny_; }
    int strips() const { return int(width_.size()); }
    int separators() const { return strips() - 1; }
    int strip_begin(int s) const { return x0_[s]; }  // first grid column of strip s
    int strip_width(int s) const { return width_[s]; }

    // Factors A (see the top of the file). Throws hotbed::Error if A is not positive definite.
    void factor(const double* diag, const double* east, const double* north);
    // z = A^{-1} r (single-precision application; r and z may not overlap), nx * ny values each.
    void solve(const double* r, double* z);
    // z = A^{-1} r with the double-precision factor (slower; for checks).
    void solve_double(const double* r, double* z);

    void save_state(StateWriter& w) const;  // the factor as solve() applies it
    void load_state(StateReader& r);

  private:
    static constexpr int kRhs = 8;    // unit right-hand sides per pass in the Schur complement
    static constexpr int kLanes = 4;  // strips side by side in the single-precision application
    void factor_strip(int s, const double* diag, const double* east, const double* north);
    void factor_separators();
    void build_group(int g);
    void group_sweeps(int g);  // the group's y := A^{-1} y, forward then backward
    float* group_y(int g) { return group_y_.data() + std::size_t(g) * (group_rows_ + wmax_ + 1) * kLanes; }
    int cell(int s, int l) const { return x0_[s] + l % width_[s] + nx_ * (l / width_[s]); }

    int nx_ = 0, ny_ = 0, threads_ = 1;
    std::vector<int> x0_, width_, offset_;  // per strip: first column, width, first unknown (strip order)
    std::vector<BandCholesky> band_;        // per strip
    std::vector<double> s_diag_, s_east_, s_north_;  // the strips' matrices in strip order
    std::vector<double> rhs_;                        // per strip: n_s x kRhs block of the unit solves
    std::vector<double> z_left_, z_right_, z_cross_;  // per strip, ny x ny: Z(left, left), (right, right),
                                                      // (right row, left column)
    std::vector<double> a_w_, a_e_;                   // per separator, ny: couplings to the west, east strip
    std::vector<double> l_diag_, l_sub_;  // per separator, ny x ny row-major: L(k, k) (lower), L(k, k-1)
    std::vector<float> l_diag_f_, l_sub_f_, sep_f_;  // the same in float; the separator vector (solve)
    std::vector<double> sep_d_, work_d_;             // solve_double: separator vector, strip unknowns
    std::vector<char> failed_;                       // per strip: its band factor failed
    // Application (more than one strip): groups of kLanes strips padded to the widest one (wmax_; the
    // narrower ones get a last dummy column, decoupled, 0 in y), unknown l = i + wmax_ j, one strip per
    // lane. group_l_[((g rows + l) (wmax_ + 1) + d) lanes + lane] = L(l + d, l) for d = 1..wmax_, 1/L(l, l)
    // at d = 0; group_y_: rows + wmax_ + 1 values per lane (the padding stays 0).
    int wmax_ = 0, group_rows_ = 0;
    std::vector<float> group_l_, group_y_;
};

}  // namespace hotbed
