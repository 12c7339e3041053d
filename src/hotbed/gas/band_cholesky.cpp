// Banded Cholesky of the pressure-correction matrix; see band_cholesky.hpp.
#include "hotbed/gas/band_cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

namespace {

// (sum a, sum b, sum c, sum d) of four 4-wide vectors.
inline Float4 sum4(Float4 a, Float4 b, Float4 c, Float4 d) {
    const Float4 ab = __builtin_shufflevector(a, b, 0, 4, 1, 5) + __builtin_shufflevector(a, b, 2, 6, 3, 7);
    const Float4 cd = __builtin_shufflevector(c, d, 0, 4, 1, 5) + __builtin_shufflevector(c, d, 2, 6, 3, 7);
    return __builtin_shufflevector(ab, cd, 0, 1, 4, 5) + __builtin_shufflevector(ab, cd, 2, 3, 6, 7);
}

}  // namespace

void BandCholesky::resize(int n, int b) {
    n_ = n;
    b_ = b;
    wp_ = (b + 3) / 4 * 4;
    pad_ = wp_;
    const std::size_t rows = std::size_t(n + 3) / 4 * 4, panel = rows * std::size_t(wp_ + 4);
    // b + 2 zero columns past the matrix, so that no loop of the factorization needs a bound at its end:
    // rows past n stay exactly 0 (they only ever receive products with zeros).
    col_.assign((std::size_t(n) + std::size_t(b) + 2) * std::size_t(b + 1), 0.0);
    inv_.assign(std::size_t(n), 0.0);
    fwd_.assign(panel, 0.0f);
    bwd_.assign(panel, 0.0f);
    inv_f_.assign(rows, 0.0f);
    work_.assign(rows + 2 * std::size_t(wp_) + 4, 0.0f);
}

void BandCholesky::factor(const double* diag, const double* east, const double* north) {
    const int b = b_, n = n_, w = b + 1;
    double* col = col_.data();
    std::fill(col_.begin(), col_.end(), 0.0);
    for (int c = 0; c < n; ++c) {
        col[std::size_t(c) * w] = diag[c];
        if (b > 1) col[std::size_t(c) * w + 1] = east[c];
        col[std::size_t(c) * w + b] += north[c];  // b == 1: east is 0 (every cell starts a row)
    }
    auto finish = [&](int c) {  // column c has received all its updates: L(c, c) and the scaled column
        double* lc = col + std::size_t(c) * w;
        const double s = lc[0];
        if (!(s > 0.0)) throw Error("SimpleSolver: the pressure-correction matrix is not positive definite");
        const double l = std::sqrt(s), inv = 1.0 / l;
        lc[0] = l;
        inv_[c] = inv;
#pragma omp simd
        for (int d = 1; d <= b; ++d) lc[d] *= inv;
    };
    int c = 0;
    for (; c + 1 < n; c += 2) {
        double* l0 = col + std::size_t(c) * w;
        double* l1 = l0 + w;
        finish(c);
        {  // column c+1 from column c
            const double f = l0[1];
#pragma omp simd
            for (int k = 0; k < b; ++k) l1[k] -= f * l0[1 + k];
        }
        finish(c + 1);
        // column c+j, j = 2..b: rows c+j+k get L(c+j+k, c) L(c+j, c) + L(c+j+k, c+1) L(c+j, c+1)
        for (int j = 2; j <= b; ++j) {
            double* lj = col + std::size_t(c + j) * w;
            const double f0 = l0[j], f1 = l1[j - 1];
            const double* s0 = l0 + j;
            const double* s1 = l1 + j - 1;
            const int len = b - j + 1;
#pragma omp simd
            for (int k = 0; k < len; ++k) lj[k] -= f0 * s0[k] + f1 * s1[k];
            lj[len] -= f1 * s1[len];  // row c+1+b: only column c+1 reaches it
        }
        col[std::size_t(c + b + 1) * w] -= l1[b] * l1[b];  // column c+b+1, its diagonal
    }
    if (c < n) finish(c);  // the last column (n odd): nothing after it
    // Panels of 4 rows r0..r0+3, W + 4 floats per row (W = b rounded up to 4), scaled by 1/L(r, r):
    //   forward  fwd[i][m] = L(r0+i, r0-W+m) / L(r0+i, r0+i)  (m < W + i, else 0)
    //   backward bwd[i][m] = L(r0+m, r0+i) / L(r0+i, r0+i)    (m > i, else 0)
    const int wp = wp_, pw = wp + 4;
    std::fill(fwd_.begin(), fwd_.end(), 0.0f);
    std::fill(bwd_.begin(), bwd_.end(), 0.0f);
    std::fill(inv_f_.begin(), inv_f_.end(), 0.0f);
    for (int r = 0; r < n; ++r) {
        const int r0 = r / 4 * 4;  // the first row of r's block
        const double inv = inv_[r];
        inv_f_[r] = float(inv);
        float* fr = fwd_.data() + std::size_t(r) * pw;  // the panels are stored row after row
        float* br = bwd_.data() + std::size_t(r) * pw;
        for (int k = std::max(0, r - b); k < r; ++k)  // L(r, k), k = r0 - W + m
            fr[k - r0 + wp] = float(lower(r, k) * inv);
        const double* lr = col + std::size_t(r) * w;  // L(r + d, r) = lr[d]
        const int k_end = std::min({n - 1, r + b, r0 + pw - 1});
        for (int k = r + 1; k <= k_end; ++k) br[k - r0] = float(lr[k - r] * inv);  // m = k - r0 > r - r0
    }
}

void BandCholesky::forward() {
    const int wp = wp_, pw = wp + 4, blocks = (n_ + 3) / 4;
    const float* inv = inv_f_.data();
    float* y = work();                       // y[-wp .. -1] = 0; rows past n stay 0 (inv = 0 there)
    Float4 last = {0.0f, 0.0f, 0.0f, 0.0f};  // y of the previous block
    for (int q = 0; q < blocks; ++q) {
        const int r0 = 4 * q;
        const float* p0 = fwd_.data() + std::size_t(q) * 4 * pw;
        const float* p1 = p0 + pw;
        const float* p2 = p1 + pw;
        const float* p3 = p2 + pw;
        const float* yk = y + r0 - wp;
        Float4 a0 = {0.0f, 0.0f, 0.0f, 0.0f}, a1 = a0, a2 = a0, a3 = a0;
        for (int m = 0; m < wp - 4; m += 4) {
            const Float4 v = load4(yk + m);
            a0 += load4(p0 + m) * v;
            a1 += load4(p1 + m) * v;
            a2 += load4(p2 + m) * v;
            a3 += load4(p3 + m) * v;
        }
        // the previous block's values from the register (a load would wait for the stores to drain)
        const int m = wp - 4;
        a0 += load4(p0 + m) * last;
        a1 += load4(p1 + m) * last;
        a2 += load4(p2 + m) * last;
        a3 += load4(p3 + m) * last;
        const Float4 t = load4(y + r0) * load4(inv + r0) - sum4(a0, a1, a2, a3);
        const float y0 = t[0];
        const float y1 = t[1] - p1[wp] * y0;
        const float y2 = t[2] - p2[wp] * y0 - p2[wp + 1] * y1;
        const float y3 = t[3] - p3[wp] * y0 - p3[wp + 1] * y1 - p3[wp + 2] * y2;
        last = Float4{y0, y1, y2, y3};
        store4(y + r0, last);
    }
}

void BandCholesky::backward() {
    const int wp = wp_, pw = wp + 4, blocks = (n_ + 3) / 4;
    const float* inv = inv_f_.data();
    float* y = work();                       // y[k] for k >= n: 0 (the padding past the last block too)
    Float4 last = {0.0f, 0.0f, 0.0f, 0.0f};  // x of the next block
    for (int q = blocks - 1; q >= 0; --q) {
        const int r0 = 4 * q;
        const float* p0 = bwd_.data() + std::size_t(q) * 4 * pw;
        const float* p1 = p0 + pw;
        const float* p2 = p1 + pw;
        const float* p3 = p2 + pw;
        const float* xk = y + r0;  // xk[m] = x_{r0 + m}, m >= 4
        Float4 a0 = {0.0f, 0.0f, 0.0f, 0.0f}, a1 = a0, a2 = a0, a3 = a0;
        for (int m = pw - 4; m > 4; m -= 4) {  // the oldest first
            const Float4 v = load4(xk + m);
            a0 += load4(p0 + m) * v;
            a1 += load4(p1 + m) * v;
            a2 += load4(p2 + m) * v;
            a3 += load4(p3 + m) * v;
        }
        a0 += load4(p0 + 4) * last;  // the next block's values, from the register
        a1 += load4(p1 + 4) * last;
        a2 += load4(p2 + 4) * last;
        a3 += load4(p3 + 4) * last;
        const Float4 t = load4(y + r0) * load4(inv + r0) - sum4(a0, a1, a2, a3);
        const float x3 = t[3];
        const float x2 = t[2] - p2[3] * x3;
        const float x1 = t[1] - p1[2] * x2 - p1[3] * x3;
        const float x0 = t[0] - p0[1] * x1 - p0[2] * x2 - p0[3] * x3;
        last = Float4{x0, x1, x2, x3};
        store4(y + r0, last);
    }
}

void BandCholesky::save_state(StateWriter& w) const {
    w.vec(fwd_);
    w.vec(bwd_);
    w.vec(inv_f_);
}

void BandCholesky::load_state(StateReader& r) {
    r.vec_exact(fwd_, fwd_.size(), "the pressure factor");
    r.vec_exact(bwd_, bwd_.size(), "the pressure factor");
    r.vec_exact(inv_f_, inv_f_.size(), "the pressure factor");
}

}  // namespace hotbed
