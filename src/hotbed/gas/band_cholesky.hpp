#pragma once
// Exact Cholesky factor A = L L^T of a symmetric positive definite 5-point matrix on an nx-wide grid ordered
// row by row (bandwidth b = nx), kept in single precision as the frozen preconditioner of the pressure
// correction applies it (gas/simple_solver.hpp).
//
// Factorization: right-looking in double, column band storage (column c holds L(c + d, c), d = 0..b), two
// columns at a time: each pair updates the b + 1 columns after it in one contiguous pass per column (no
// reductions, so it vectorises; half the loads and stores of column-by-column updates). Cost ~n b^2 / 2
// multiply-adds (~1 ms for 4305 cells, b = 41, on the project's VM).
// Application: forward L y = r and backward L^T x = y on 4-row panels scaled by 1/L(r, r): the part of the
// 4 rows' sums that reaches back before the block as 4-wide multiply-adds (they do not wait for the block),
// then the 4 x 4 triangle in scalars, so that the chain from row to row is one multiply and one subtraction.
#include <cstddef>
#include <vector>

namespace hotbed {

class StateReader;
class StateWriter;

class BandCholesky {
  public:
    // Sizes the storage for n unknowns with bandwidth b (allocates; factor() and the solves do not).
    void resize(int n, int b);
    int size() const { return n_; }
    int bandwidth() const { return b_; }

    // A(c, c) = diag[c], A(c, c+1) = east[c] (0 where c+1 starts a new grid row), A(c, c+b) = north[c]
    // (0 on the last grid row). Throws hotbed::Error if A is not positive definite.
    void factor(const double* diag, const double* east, const double* north);
    // L(r, k) in double for k <= r, r - k <= b, after factor() (until the next one).
    double lower(int r, int k) const { return col_[std::size_t(k) * (b_ + 1) + std::size_t(r - k)]; }
    // Column k of L in double, L(k + d, k) at [d] for d = 0..b (zero past the matrix), after factor().
    const double* column(int k) const { return col_.data() + std::size_t(k) * (b_ + 1); }

    // The work vector of the solves: y(k) for k = 0..n-1 (its padding stays zero).
    float* work() { return work_.data() + pad_; }
    void forward();   // work := L^{-1} work
    void backward();  // work := L^{-T} work

    void save_state(StateWriter& w) const;  // the factor as applied (single precision panels)
    void load_state(StateReader& r);

  private:
    int n_ = 0, b_ = 0, wp_ = 0, pad_ = 0;  // wp_: b rounded up to 4
    std::vector<double> col_, inv_;         // the factorization's column storage, 1/L(c, c)
    std::vector<float> fwd_, bwd_, inv_f_;  // 4-row panels, (wp_ + 4) floats per row; 1/L(r, r)
    std::vector<float> work_;
};

}  // namespace hotbed
