// Nested dissection with vertical separators of the pressure-correction matrix; see strip_cholesky.hpp.
#include "hotbed/gas/strip_cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

namespace {

constexpr const char* kNotPositive = "SimpleSolver: the pressure-correction matrix is not positive definite";

// Y := L^{-1} Y for R right-hand sides (Y row-major n x R) from row `start` on (rows before it are 0).
// Column-oriented: each column of L is read once and applied to the R values of its row.
template <int R>
void band_forward(const BandCholesky& f, double* y, int start) {
    const int n = f.size(), b = f.bandwidth();
    for (int k = start; k < n; ++k) {
        const double* lk = f.column(k);
        double* yk = y + std::size_t(k) * R;
        const double inv = 1.0 / lk[0];
        for (int q = 0; q < R; ++q) yk[q] *= inv;
        const int dmax = std::min(b, n - 1 - k);
        for (int d = 1; d <= dmax; ++d) {
            const double l = lk[d];
            double* yd = yk + std::size_t(d) * R;
#pragma omp simd
            for (int q = 0; q < R; ++q) yd[q] -= l * yk[q];
        }
    }
}

// Y := L^{-T} Y for R right-hand sides.
template <int R>
void band_backward(const BandCholesky& f, double* y) {
    const int n = f.size(), b = f.bandwidth();
    for (int k = n - 1; k >= 0; --k) {
        const double* lk = f.column(k);
        double* yk = y + std::size_t(k) * R;
        double acc[R];
        for (int q = 0; q < R; ++q) acc[q] = yk[q];
        const int dmax = std::min(b, n - 1 - k);
        for (int d = 1; d <= dmax; ++d) {
            const double l = lk[d];
            const double* yd = yk + std::size_t(d) * R;
#pragma omp simd
            for (int q = 0; q < R; ++q) acc[q] -= l * yd[q];
        }
        const double inv = 1.0 / lk[0];
        for (int q = 0; q < R; ++q) yk[q] = acc[q] * inv;
    }
}


// The block-tridiagonal solve S x = t in place on the separators' vector (K blocks of ny):
// forward L u = t, then backward L^T x = u, L(k, k) lower row-major, L(k, k-1) full row-major.
template <class T>
void separator_solve(const T* ld, const T* ls, T* x, int count, int ny) {
    const std::size_t bs = std::size_t(ny) * ny;
    for (int k = 0; k < count; ++k) {
        T* xk = x + std::size_t(k) * ny;
        const T* lkk = ld + k * bs;
        if (k > 0) {
            const T* lsub = ls + k * bs;
            const T* xp = xk - ny;
            for (int i = 0; i < ny; ++i) xk[i] -= dot(lsub + std::size_t(i) * ny, xp, ny);
        }
        for (int i = 0; i < ny; ++i) {
            const T* li = lkk + std::size_t(i) * ny;
            xk[i] = (xk[i] - dot(li, xk, i)) / li[i];
        }
    }
    for (int k = count - 1; k >= 0; --k) {
        T* xk = x + std::size_t(k) * ny;
        const T* lkk = ld + k * bs;
        if (k + 1 < count) {  // x_k -= L(k+1, k)^T x_{k+1}
            const T* lsub = ls + (k + 1) * bs;
            const T* xn = xk + ny;
            for (int i = 0; i < ny; ++i) {
                const T v = xn[i];
                const T* li = lsub + std::size_t(i) * ny;
#pragma omp simd
                for (int j = 0; j < ny; ++j) xk[j] -= li[j] * v;
            }
        }
        for (int j = ny - 1; j >= 0; --j) {  // L(k, k)^T x = t, column j of L^T is row j of L
            const T* lj = lkk + std::size_t(j) * ny;
            const T v = xk[j] / lj[j];
            xk[j] = v;
#pragma omp simd
            for (int i = 0; i < j; ++i) xk[i] -= lj[i] * v;
        }
    }
}

}  // namespace

void StripCholesky::resize(int nx, int ny, int max_width, int threads) {
    if (nx < 1 || ny < 1 || max_width < 1) throw Error("StripCholesky: nx, ny and the strip width must be >= 1");
    nx_ = nx;
    ny_ = ny;
    set_threads(threads);
    // m strips and m - 1 separators: m W + m - 1 >= nx.
    int m = nx <= max_width ? 1 : (nx + 1 + max_width) / (max_width + 1);
    if (m > 1) {  // a multiple of the lanes where every strip keeps a column
        const int rounded = (m + kLanes - 1) / kLanes * kLanes;
        if (nx - (rounded - 1) >= rounded) m = rounded;
    }
    const int interior = nx - (m - 1), base = interior / m, extra = interior % m;
    x0_.assign(std::size_t(m), 0);
    width_.assign(std::size_t(m), 0);
    offset_.assign(std::size_t(m) + 1, 0);
    band_.assign(std::size_t(m), BandCholesky{});
    int x = 0;
    for (int s = 0; s < m; ++s) {
        width_[s] = base + (s < extra ? 1 : 0);
        x0_[s] = x;
        x += width_[s] + 1;
        offset_[s + 1] = offset_[s] + width_[s] * ny;
        band_[s].resize(width_[s] * ny, width_[s]);
    }
    const std::size_t n_i = std::size_t(offset_[m]), k = std::size_t(m - 1), bs = std::size_t(ny) * ny;
    for (auto* v : {&s_diag_, &s_east_, &s_north_}) v->assign(n_i, 0.0);
    rhs_.assign(m > 1 ? n_i * kRhs : 0, 0.0);
    for (auto* v : {&z_left_, &z_right_, &z_cross_}) v->assign(m > 1 ? std::size_t(m) * bs : 0, 0.0);
    a_w_.assign(k * ny, 0.0);
    a_e_.assign(k * ny, 0.0);
    l_diag_.assign(k * bs, 0.0);
    l_sub_.assign(k * bs, 0.0);
    l_diag_f_.assign(k * bs, 0.0f);
    l_sub_f_.assign(k * bs, 0.0f);
    sep_f_.assign(k * ny, 0.0f);
    sep_d_.assign(k * ny, 0.0);
    work_d_.assign(n_i, 0.0);
    failed_.assign(std::size_t(m), 0);
    wmax_ = *std::max_element(width_.begin(), width_.end());
    group_rows_ = wmax_ * ny;
    const std::size_t groups = m > 1 ? std::size_t(m + kLanes - 1) / kLanes : 0;
    group_l_.assign(groups * group_rows_ * std::size_t(wmax_ + 1) * kLanes, 0.0f);
    group_y_.assign(groups * std::size_t(group_rows_ + wmax_ + 1) * kLanes, 0.0f);
}

// Strip s: its band factor, then Z_s (the inverse on its boundary columns) from unit solves.
void StripCholesky::factor_strip(int s, const double* diag, const double* east, const double* north) {
    const int w = width_[s], ny = ny_, n = w * ny, m = strips();
    double* dg = s_diag_.data() + offset_[s];
    double* ea = s_east_.data() + offset_[s];
    double* no = s_north_.data() + offset_[s];
    for (int l = 0; l < n; ++l) {
        const int c = cell(s, l);
        dg[l] = diag[c];
        ea[l] = l % w + 1 < w ? east[c] : 0.0;
        no[l] = l + w < n ? north[c] : 0.0;
    }
    BandCholesky& f = band_[s];
    f.factor(dg, ea, no);
    if (m == 1) return;
    // Right-hand sides q = 2 i + side: e at (0, i) (side 0, left; only with a separator to the west) and at
    // (w - 1, i) (side 1, right; only with one to the east); ascending positions, so a block of kRhs
    // starts its forward sweep at its first one.
    const bool left = s > 0, right = s + 1 < m;
    const std::size_t bs = std::size_t(ny) * ny;
    double* zl = z_left_.data() + s * bs;
    double* zr = z_right_.data() + s * bs;
    double* zx = z_cross_.data() + s * bs;
    double* y = rhs_.data() + std::size_t(offset_[s]) * kRhs;
    int pos[kRhs], col[kRhs];
    bool is_left[kRhs];
    int q = 0;
    const int total = 2 * ny;
    while (q < total) {
        int used = 0;
        for (; q < total && used < kRhs; ++q) {
            const int i = q / 2, side = q % 2;
            if ((side == 0 && !left) || (side == 1 && !right)) continue;
            pos[used] = i * w + (side == 0 ? 0 : w - 1);
            col[used] = i;
            is_left[used] = side == 0;
            ++used;
        }
        if (used == 0) break;
        std::fill(y, y + std::size_t(n) * kRhs, 0.0);
        for (int u = 0; u < used; ++u) y[std::size_t(pos[u]) * kRhs + u] = 1.0;
        band_forward<kRhs>(f, y, pos[0]);
        band_backward<kRhs>(f, y);
        for (int u = 0; u < used; ++u) {
            const int j = col[u];
            if (is_left[u]) {
                for (int i = 0; i < ny; ++i) {
                    zl[std::size_t(i) * ny + j] = y[std::size_t(i * w) * kRhs + u];
                    zx[std::size_t(i) * ny + j] = y[std::size_t(i * w + w - 1) * kRhs + u];
                }
            } else {
                for (int i = 0; i < ny; ++i) zr[std::size_t(i) * ny + j] = y[std::size_t(i * w + w - 1) * kRhs + u];
            }
        }
    }
}

// S from the strips' Z and its block Cholesky factor, separator by separator (in order: each depends on the
// one before), on one thread.
void StripCholesky::factor_separators() {
    const int ny = ny_, count = separators();
    const std::size_t bs = std::size_t(ny) * ny;
    for (int k = 0; k < count; ++k) {
        double* d = l_diag_.data() + k * bs;
        const double* aw = a_w_.data() + std::size_t(k) * ny;
        const double* ae = a_e_.data() + std::size_t(k) * ny;
        const double* zr = z_right_.data() + k * bs;       // strip k, west of separator k
        const double* zl = z_left_.data() + (k + 1) * bs;  // strip k+1, east of it
        // S(k, k) less L(k, k-1) L(k, k-1)^T (lower triangle), on top of A(k, k) already in d.
        const double* xs = k > 0 ? l_sub_.data() + k * bs : nullptr;
        for (int i = 0; i < ny; ++i) {
            double* di = d + std::size_t(i) * ny;
            for (int j = 0; j <= i; ++j) {
                double v = di[j] - aw[i] * zr[std::size_t(i) * ny + j] * aw[j] -
                           ae[i] * zl[std::size_t(i) * ny + j] * ae[j];
                if (xs) v -= dot(xs + std::size_t(i) * ny, xs + std::size_t(j) * ny, ny);
                di[j] = v;
            }
        }
        for (int i = 0; i < ny; ++i) {  // Cholesky of the block, row by row
            double* li = d + std::size_t(i) * ny;
            for (int j = 0; j < i; ++j) {
                const double* lj = d + std::size_t(j) * ny;
                li[j] = (li[j] - dot(li, lj, j)) / lj[j];
            }
            const double s = li[i] - dot(li, li, i);
            if (!(s > 0.0)) throw Error(kNotPositive);
            li[i] = std::sqrt(s);
            std::fill(li + i + 1, li + ny, 0.0);
        }
        if (k + 1 < count) {
            // L(k+1, k) = S(k+1, k) L(k, k)^{-T}, S(k+1, k) = -a_w(k+1) Z_s=k+1(right, left) a_e(k).
            double* x = l_sub_.data() + (k + 1) * bs;
            const double* awn = a_w_.data() + std::size_t(k + 1) * ny;
            const double* zx = z_cross_.data() + (k + 1) * bs;
            for (int i = 0; i < ny; ++i) {
                double* xi = x + std::size_t(i) * ny;
                for (int j = 0; j < ny; ++j) {
                    const double* lj = d + std::size_t(j) * ny;
                    const double sij = -awn[i] * zx[std::size_t(i) * ny + j] * ae[j];
                    xi[j] = (sij - dot(xi, lj, j)) / lj[j];
                }
            }
        }
    }
    for (std::size_t e = 0; e < l_diag_.size(); ++e) {
        l_diag_f_[e] = float(l_diag_[e]);
        l_sub_f_[e] = float(l_sub_[e]);
    }
}

void StripCholesky::factor(const double* diag, const double* east, const double* north) {
    const int m = strips(), ny = ny_;
    std::fill(failed_.begin(), failed_.end(), 0);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int s = 0; s < m; ++s) {
        try {  // no exception may leave the parallel loop
            factor_strip(s, diag, east, north);
        } catch (const Error&) {
            failed_[s] = 1;
        }
    }
    if (std::find(failed_.begin(), failed_.end(), char(1)) != failed_.end()) throw Error(kNotPositive);
    if (m == 1) return;
    const int groups = (m + kLanes - 1) / kLanes;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int g = 0; g < groups; ++g) build_group(g);
    const std::size_t bs = std::size_t(ny) * ny;
    for (int k = 0; k < m - 1; ++k) {  // A(k, k) (tridiagonal, lower part) and the couplings
        const int xs = x0_[k] + width_[k];
        double* d = l_diag_.data() + k * bs;
        std::fill(d, d + bs, 0.0);
        for (int i = 0; i < ny; ++i) {
            const int c = xs + nx_ * i;
            d[std::size_t(i) * ny + i] = diag[c];
            if (i > 0) d[std::size_t(i) * ny + i - 1] = north[c - nx_];
            a_w_[std::size_t(k) * ny + i] = east[c - 1];
            a_e_[std::size_t(k) * ny + i] = east[c];
        }
    }
    factor_separators();
}

// The single-precision panels of group g from its strips' double factors (see the header).
void StripCholesky::build_group(int g) {
    const int b = wmax_, n = group_rows_, ny = ny_, m = strips();
    float* gl = group_l_.data() + std::size_t(g) * n * (b + 1) * kLanes;
    std::fill(gl, gl + std::size_t(n) * (b + 1) * kLanes, 0.0f);
    for (int ln = 0; ln < kLanes; ++ln) {
        const int s = g * kLanes + ln;
        if (s >= m) continue;
        const int w = width_[s];
        const BandCholesky& f = band_[s];
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < w; ++i) {
                const int l = i + b * j, k = i + w * j;  // padded and strip unknown
                float* row = gl + std::size_t(l) * (b + 1) * kLanes;
                row[ln] = float(1.0 / f.lower(k, k));
                // L(l + d, l): the unknowns of rows j and j + 1 within the band
                for (int d = 1; d <= b; ++d) {
                    const int lp = l + d, ip = lp % b, jp = lp / b;
                    if (ip >= w || jp >= ny) continue;  // a dummy column or past the strip
                    const int kp = ip + w * jp;
                    if (kp - k > w) continue;
                    row[std::size_t(d) * kLanes + ln] = float(f.lower(kp, k));
                }
            }
    }
}

// y := L^{-T} L^{-1} y on the group's kLanes strips at once, both sweeps as sums over the band in four
// partial sums with the newest term last (so that the chain from row to row is one multiply-subtract and
// the scaling; a column-oriented update would chain through stores and loads).
void StripCholesky::group_sweeps(int g) {
    const int b = wmax_, n = group_rows_, pitch = (b + 1) * kLanes;
    const float* gl = group_l_.data() + std::size_t(g) * n * pitch;
    float* y = group_y(g);
    // forward, row by row: y(l) = (y(l) - sum_d L(l, l - d) y(l - d)) / L(l, l), L(l, l - d) read down the
    // columns (stride pitch - kLanes); rows before 0 are skipped by starting d at the first one inside.
    const std::ptrdiff_t down = pitch - kLanes;
    for (int l = 0; l < n; ++l) {
        const float* cl = gl + std::size_t(l) * pitch;  // cl - d down = L(l, l - d)
        float* yl = y + std::size_t(l) * kLanes;
        Float4 a0 = load4(yl), a1 = {0.0f, 0.0f, 0.0f, 0.0f}, a2 = a1, a3 = a1;
        const int dmax = std::min(b, l);
        int d = dmax;
        for (; d - 3 >= 2; d -= 4) {  // the oldest first
            a0 -= load4(cl - d * down) * load4(yl - d * kLanes);
            a1 -= load4(cl - (d - 1) * down) * load4(yl - (d - 1) * kLanes);
            a2 -= load4(cl - (d - 2) * down) * load4(yl - (d - 2) * kLanes);
            a3 -= load4(cl - (d - 3) * down) * load4(yl - (d - 3) * kLanes);
        }
        for (; d >= 2; --d) a1 -= load4(cl - d * down) * load4(yl - d * kLanes);
        Float4 t = (a0 + a1) + (a2 + a3);
        if (dmax >= 1) t -= load4(cl - down) * load4(yl - kLanes);
        store4(yl, t * load4(cl));
    }
    for (int l = n - 1; l >= 0; --l) {
        const float* cl = gl + std::size_t(l) * pitch;
        float* yl = y + std::size_t(l) * kLanes;
        Float4 a0 = load4(yl), a1 = {0.0f, 0.0f, 0.0f, 0.0f}, a2 = a1, a3 = a1;
        int d = 2;
        for (; d + 3 <= b; d += 4) {
            a0 -= load4(cl + d * kLanes) * load4(yl + d * kLanes);
            a1 -= load4(cl + (d + 1) * kLanes) * load4(yl + (d + 1) * kLanes);
            a2 -= load4(cl + (d + 2) * kLanes) * load4(yl + (d + 2) * kLanes);
            a3 -= load4(cl + (d + 3) * kLanes) * load4(yl + (d + 3) * kLanes);
        }
        for (; d <= b; ++d) a1 -= load4(cl + d * kLanes) * load4(yl + d * kLanes);
        Float4 t = (a0 + a1) + (a2 + a3);
        if (b >= 1) t -= load4(cl + kLanes) * load4(yl + kLanes);
        store4(yl, t * load4(cl));
    }
}

void StripCholesky::solve(const double* r, double* z) {
    const int m = strips(), ny = ny_, nx = nx_, count = m - 1, b = wmax_;
    if (m == 1) {  // the plain band factor
        BandCholesky& f = band_[0];
        float* y = f.work();
        const int n = f.size();
        for (int c = 0; c < n; ++c) y[c] = float(r[c]);
        f.forward();
        f.backward();
        for (int c = 0; c < n; ++c) z[c] = y[c];
        return;
    }
    const int groups = (m + kLanes - 1) / kLanes;
    // strip s's unknown (i, j) in its group's vector
    auto at = [&](int s, int i, int j) -> float& { return group_y(s / kLanes)[(i + b * j) * kLanes + s % kLanes]; };
    // y_I = A_II^{-1} (r_I - A_IS x_S), x_S = 0 (first pass) or the separators' solution (second pass)
    auto strip_solves = [&](bool with_separators) {
#pragma omp parallel for schedule(static) num_threads(threads_)
        for (int g = 0; g < groups; ++g) {
            float* y = group_y(g);
            std::fill(y, y + std::size_t(group_rows_) * kLanes, 0.0f);
            for (int s = g * kLanes; s < std::min(m, (g + 1) * kLanes); ++s) {
                const int w = width_[s], x0 = x0_[s];
                for (int j = 0; j < ny; ++j) {
                    const double* rj = r + x0 + nx * j;
                    for (int i = 0; i < w; ++i) at(s, i, j) = float(rj[i]);
                    if (!with_separators) continue;
                    double v0 = rj[0], v1 = rj[w - 1];  // the same cell when w == 1
                    if (s > 0) {
                        const std::size_t e = std::size_t(s - 1) * ny + j;
                        v0 -= a_e_[e] * double(sep_f_[e]);
                        if (w == 1) v1 = v0;
                    }
                    if (s + 1 < m) {
                        const std::size_t e = std::size_t(s) * ny + j;
                        v1 -= a_w_[e] * double(sep_f_[e]);
                        if (w == 1) v0 = v1;
                    }
                    at(s, 0, j) = float(v0);
                    at(s, w - 1, j) = float(v1);
                }
            }
            group_sweeps(g);
        }
    };
    strip_solves(false);
    for (int k = 0; k < count; ++k) {  // r_S - A_SI y_I
        const int xs = x0_[k] + width_[k];
        for (int i = 0; i < ny; ++i) {
            const std::size_t e = std::size_t(k) * ny + i;
            sep_f_[e] = float(r[xs + nx * i] - a_w_[e] * double(at(k, width_[k] - 1, i)) -
                              a_e_[e] * double(at(k + 1, 0, i)));
        }
    }
    separator_solve(l_diag_f_.data(), l_sub_f_.data(), sep_f_.data(), count, ny);
    strip_solves(true);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int s = 0; s < m; ++s) {
        const int w = width_[s], x0 = x0_[s];
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < w; ++i) z[x0 + i + nx * j] = at(s, i, j);
    }
    for (int k = 0; k < count; ++k) {
        const int xs = x0_[k] + width_[k];
        for (int i = 0; i < ny; ++i) z[xs + nx * i] = sep_f_[std::size_t(k) * ny + i];
    }
}

void StripCholesky::solve_double(const double* r, double* z) {
    const int m = strips(), ny = ny_, count = m - 1;
    double* y = work_d_.data();
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int s = 0; s < m; ++s) {
        double* ys = y + offset_[s];
        for (int l = 0; l < band_[s].size(); ++l) ys[l] = r[cell(s, l)];
        band_forward<1>(band_[s], ys, 0);
        band_backward<1>(band_[s], ys);
        if (m == 1)
            for (int l = 0; l < band_[s].size(); ++l) z[cell(s, l)] = ys[l];
    }
    if (m == 1) return;
    for (int k = 0; k < count; ++k) {
        const int xs = x0_[k] + width_[k], wk = width_[k];
        const double* yw = y + offset_[k];
        const double* ye = y + offset_[k + 1];
        for (int i = 0; i < ny; ++i) {
            const std::size_t e = std::size_t(k) * ny + i;
            sep_d_[e] = r[xs + nx_ * i] - a_w_[e] * yw[i * wk + wk - 1] - a_e_[e] * ye[i * width_[k + 1]];
        }
    }
    separator_solve(l_diag_.data(), l_sub_.data(), sep_d_.data(), count, ny);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int s = 0; s < m; ++s) {
        const int w = width_[s];
        double* ys = y + offset_[s];
        for (int l = 0; l < band_[s].size(); ++l) ys[l] = r[cell(s, l)];
        for (int i = 0; i < ny; ++i) {
            if (s > 0) ys[i * w] -= a_e_[std::size_t(s - 1) * ny + i] * sep_d_[std::size_t(s - 1) * ny + i];
            if (s + 1 < m) ys[i * w + w - 1] -= a_w_[std::size_t(s) * ny + i] * sep_d_[std::size_t(s) * ny + i];
        }
        band_forward<1>(band_[s], ys, 0);
        band_backward<1>(band_[s], ys);
        for (int l = 0; l < band_[s].size(); ++l) z[cell(s, l)] = ys[l];
    }
    for (int k = 0; k < count; ++k) {
        const int xs = x0_[k] + width_[k];
        for (int i = 0; i < ny; ++i) z[xs + nx_ * i] = sep_d_[std::size_t(k) * ny + i];
    }
}

void StripCholesky::save_state(StateWriter& w) const {
    if (strips() == 1) band_[0].save_state(w);
    w.vec(group_l_);
    w.vec(a_w_);
    w.vec(a_e_);
    w.vec(l_diag_f_);
    w.vec(l_sub_f_);
}

void StripCholesky::load_state(StateReader& r) {
    if (strips() == 1) band_[0].load_state(r);
    r.vec_exact(group_l_, group_l_.size(), "the pressure factor");
    r.vec_exact(a_w_, a_w_.size(), "the pressure factor");
    r.vec_exact(a_e_, a_e_.size(), "the pressure factor");
    r.vec_exact(l_diag_f_, l_diag_f_.size(), "the pressure factor");
    r.vec_exact(l_sub_f_, l_sub_f_.size(), "the pressure factor");
}

}  // namespace hotbed
