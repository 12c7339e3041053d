// Voidage deposition, Appendix B. See voidage.hpp for the geometry and the conventions.
#include "hotbed/coupling/voidage.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hotbed/core/constants.hpp"

namespace hotbed {

namespace {

// clamp(v, lo, hi) without a branch: |s| >= 1 for ~3/4 of the particles, in no predictable pattern, and GCC
// compiles std::clamp / std::min / std::max on doubles to conditional jumps.
inline double clamp_branchless(double v, double lo, double hi) {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_min_sd(_mm_set_sd(v), _mm_set_sd(hi)), _mm_set_sd(lo)));
#else
    return std::clamp(v, lo, hi);
#endif
}

inline double fraction_below(double s) {
    s = clamp_branchless(s, -1.0, 1.0);
    return 0.5 + 0.25 * s * (3.0 - s * s);
}

// atan(x) to 1 ulp: Cephes' atan (range reduction to |x| <= 0.66 by -1/x or (x-1)/(x+1), then a (4, 5)
// rational function), about 3x cheaper than glibc's atan2 here. Within 2.2e-16 of std::atan on [-1e5, 1e5];
// the tests compare the corner function with a std::atan2 evaluation of the same closed form to 1e-14.
// (A branch-free version of the range reduction measured slower.)
inline double fast_atan(double x) {
    constexpr double p0 = -8.750608600031904122785e-1, p1 = -1.615753718733365076637e1,
                     p2 = -7.500855792314704667340e1, p3 = -1.228866684490136173410e2,
                     p4 = -6.485021904942025371773e1;
    constexpr double q0 = 2.485846490142306297962e1, q1 = 1.650270098316988542046e2,
                     q2 = 4.328810604912902668951e2, q3 = 4.853903996359136964868e2,
                     q4 = 1.945506571482613964425e2;
    constexpr double tan_3pi_8 = 2.41421356237309504880, more_bits = 6.123233995736765886130e-17;
    const double sign = x < 0.0 ? -1.0 : 1.0;
    x = std::abs(x);
    double base = 0.0, extra = 0.0;
    if (x > tan_3pi_8) {
        base = 0.5 * kPi;
        extra = more_bits;
        x = -1.0 / x;
    } else if (x > 0.66) {
        base = 0.25 * kPi;
        extra = 0.5 * more_bits;
        x = (x - 1.0) / (x + 1.0);
    }
    const double z = x * x;
    const double p = (((p0 * z + p1) * z + p2) * z + p3) * z + p4;
    const double q = ((((z + q0) * z + q1) * z + q2) * z + q3) * z + q4;
    return sign * (base + (x * (z * p / q) + x + extra));
}

// Fraction of the unit sphere in {x > a, y > b} for a corner (a, b) inside the unit disc (a^2 + b^2 < 1), any
// signs. Derived by integrating the chord 2 sqrt(1 - x^2 - y^2) over the quadrant (inner integral: circular
// segment; outer: by parts, then x = s sin(theta) with s = sqrt(1 - b^2)), with t = sqrt(1 - a^2 - b^2):
//   V(a, b) = pi/3 + (2/3) a b t - (2/3) atan(a b / t) - (a - a^3/3) atan2(t, b) - (b - b^3/3) atan2(t, a),
// which gives pi/3 (a quarter) at a = b = 0 and half of the cap at b = 0; divided here by 4 pi / 3.
// With t > 0, atan2(t, b) = pi/2 - atan(b / t). Cost: one sqrt, three divisions, three rational atans.
inline double corner_fraction_above(double a, double b, double t2) {
    constexpr double inv_2pi = 1.0 / (2.0 * kPi);
    constexpr double three_over_4pi = 3.0 / (4.0 * kPi);
    const double t = std::sqrt(t2);
    const double inv_t = 1.0 / t;
    const double ab = a * b;
    return 0.25 + inv_2pi * (ab * t - fast_atan(ab * inv_t)) -
           three_over_4pi * (a * (1.0 - a * a * (1.0 / 3.0)) * (0.5 * kPi - fast_atan(b * inv_t)) +
                             b * (1.0 - b * b * (1.0 / 3.0)) * (0.5 * kPi - fast_atan(a * inv_t)));
}

// C(u, w) of voidage.hpp given lu = L(u), lw = L(w), for |u|, |w| < 1.
[[gnu::noinline]] double quadrant_fraction(double u, double w, double lu, double lw) {  // the rare path
    const double t2 = 1.0 - u * u - w * w;
    if (t2 > 0.0) return corner_fraction_above(-u, -w, t2);  // {x < u, y < w} mirrored to {x > -u, y > -w}
    // Corner outside the equatorial disc: the planes cut disjoint or nested caps.
    if (u <= 0.0 && w <= 0.0) return 0.0;
    if (u <= 0.0) return lu;  // {x < u} lies wholly inside {y < w}
    if (w <= 0.0) return lw;
    return lu + lw - 1.0;  // the two removed caps are disjoint
}

// One axis of the split: the sphere's block is the cells lo = f - 1 and hi = f on either side of the face f
// nearest to the centre; s is that face's position relative to the centre in units of r, so L(s) is the
// fraction in cell lo (exactly 0 or 1 when the sphere does not reach the face). At the grid's edge the face
// is a wall (or the top/bottom) and lo = hi: the outside part goes into the edge cell. No branches.
struct AxisSplit {
    int lo, hi;
    double s;
};

inline AxisSplit split_axis(double x, double h, double inv_h, double inv_r, int n) {
    // The nearest face, clamped into the grid; the argument of int() is >= 0, so int() floors.
    const int f = int(clamp_branchless(x * inv_h + 0.5, 0.0, double(n)));
    return AxisSplit{std::max(f - 1, 0), std::min(f, n - 1), (f * h - x) * inv_r};
}

// The corner fraction C of the (lo, lo) cell, with lu = L(s_x), lw = L(s_y): lu * lw (exact) unless both
// faces cut the sphere, then the corner function, clamped so that all four pieces are >= 0 against round-off.
inline double low_low_fraction(double s_x, double s_y, double lu, double lw) {
    return std::clamp(quadrant_fraction(s_x, s_y, lu, lw), std::max(0.0, lu + lw - 1.0), std::min(lu, lw));
}
inline bool needs_corner(double s_x, double s_y) {
    return std::max(std::abs(s_x), std::abs(s_y)) < 1.0;
}

// The four pieces (C, L(w) - C, L(u) - C, 1 - L(u) - L(w) + C) times V_p of the cells c0, c0 + step_x,
// c0 + step_y, c0 + step_x + step_y.
[[gnu::always_inline]] inline CellShare make_share(int c0, int step_x, int step_y, double lu, double lw,
                                                   double c, double particle_volume) {
    // clamp: (1 - lu - lw) + c can round to -1e-17 when the true piece is 0
    return CellShare{{c0, c0 + step_x, c0 + step_y, c0 + step_x + step_y},
                     {particle_volume * c, particle_volume * (lw - c), particle_volume * (lu - c),
                      particle_volume * clamp_branchless((1.0 - lu - lw) + c, 0.0, 1.0)}};
}

}  // namespace

double sphere_fraction_below(double s) {
    return fraction_below(s);
}

double sphere_quadrant_fraction(double u, double w) {
    const double lu = fraction_below(u), lw = fraction_below(w);
    if (u >= 1.0 || w >= 1.0 || u <= -1.0 || w <= -1.0) return lu * lw;
    return quadrant_fraction(u, w, lu, lw);
}

CellShare sphere_cell_shares(double x, double y, double r, const StaggeredGrid& g) {
    assert(g.dx >= 2.0 * r && g.dy >= 2.0 * r);
    const AxisSplit ax = split_axis(x, g.dx, 1.0 / g.dx, 1.0 / r, g.nx);
    const AxisSplit ay = split_axis(y, g.dy, 1.0 / g.dy, 1.0 / r, g.ny);
    const double lu = fraction_below(ax.s), lw = fraction_below(ay.s);
    const double c = needs_corner(ax.s, ay.s) ? low_low_fraction(ax.s, ay.s, lu, lw) : lu * lw;
    return make_share(ax.lo + g.nx * ay.lo, ax.hi - ax.lo, g.nx * (ay.hi - ay.lo), lu, lw, c, sphere_volume_of_radius(r));
}

void add_sphere_volume(double x, double y, double r, double sign, const StaggeredGrid& g,
                       std::span<double> solid_volume) {
    const CellShare s = sphere_cell_shares(x, y, r, g);
    for (int q = 0; q < 4; ++q) solid_volume[std::size_t(s.cell[q])] += sign * s.volume[q];
}

namespace {

// The particles [begin, end) in blocks, in three passes per block, so that no pass has an unpredictable
// branch and the long but independent arithmetic chains of many particles overlap:
//   1. the axis splits, the cap fractions, and the list of the particles that need the corner function;
//   2. the corner function for those (~7 % of the particles on the paper's grid);
//   3. the four pieces, handed to sink(p, share) (which does the scattered read-modify-writes).
// Equal: every radius is radius[0] (1/r and the volume once); else each particle's own (a division each).
template <bool Equal, class Sink>
void split_particles(const double* x, const double* y, const double* radius, std::size_t begin, std::size_t end,
                     const StaggeredGrid& g, Sink&& sink) {
    const double r0 = radius[0];
    const double volume0 = sphere_volume_of_radius(r0), inv_r0 = 1.0 / r0;
    const double inv_dx = 1.0 / g.dx, inv_dy = 1.0 / g.dy;
    constexpr int block = 128;
    int cell0[block], step_x[block], step_y[block], corner_list[block];
    double face_x[block], face_y[block], below_x[block], below_y[block], low_low[block], volume[block];
    const int nx = g.nx;
    for (std::size_t start = begin; start < end; start += block) {
        const int m = int(std::min<std::size_t>(block, end - start));
        const double* const xb = x + start;
        const double* const yb = y + start;
        const double* const rb = radius + start;
        for (int k = 0; k < m; ++k) {
            const double inv_r = Equal ? inv_r0 : 1.0 / rb[k];
            const AxisSplit ax = split_axis(xb[k], g.dx, inv_dx, inv_r, g.nx);
            const AxisSplit ay = split_axis(yb[k], g.dy, inv_dy, inv_r, g.ny);
            cell0[k] = ax.lo + nx * ay.lo;
            step_x[k] = ax.hi - ax.lo;
            step_y[k] = nx * (ay.hi - ay.lo);
            face_x[k] = ax.s;
            face_y[k] = ay.s;
            below_x[k] = fraction_below(ax.s);
            below_y[k] = fraction_below(ay.s);
            low_low[k] = below_x[k] * below_y[k];  // exact unless both faces cut the sphere
            if constexpr (!Equal) volume[k] = sphere_volume_of_radius(rb[k]);
        }
        int corners = 0;
        for (int k = 0; k < m; ++k) {
            corner_list[corners] = k;
            corners += int(needs_corner(face_x[k], face_y[k]));
        }
        for (int q = 0; q < corners; ++q) {
            const int k = corner_list[q];
            low_low[k] = low_low_fraction(face_x[k], face_y[k], below_x[k], below_y[k]);
        }
        for (int k = 0; k < m; ++k)
            sink(start + std::size_t(k), make_share(cell0[k], step_x[k], step_y[k], below_x[k], below_y[k],
                                                    low_low[k], Equal ? volume0 : volume[k]));
    }
}

// split_particles with the radii's case chosen once.
template <class Sink>
void split_particles(const double* x, const double* y, std::span<const double> radius, std::size_t begin,
                     std::size_t end, const StaggeredGrid& g, Sink&& sink) {
    if (radius.empty()) return;
    if (all_equal_to(radius, radius[0]))
        split_particles<true>(x, y, radius.data(), begin, end, g, sink);
    else
        split_particles<false>(x, y, radius.data(), begin, end, g, sink);
}

[[maybe_unused]] bool cells_hold_the_largest(std::span<const double> r, const StaggeredGrid& g) {
    const double r_max = r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
    return g.dx >= 2.0 * r_max && g.dy >= 2.0 * r_max;
}

// Volume and volume-weighted velocity of one share into cell arrays laid out [3 c + 0..2] or as 3 arrays.
inline void add_share(const CellShare& s, double u, double v, double* volume, double* momentum_x,
                      double* momentum_y, int stride, std::size_t first_cell = 0) {
    // Cells repeat only at the walls, so the read-modify-writes do not chain on each other.
    for (int q = 0; q < 4; ++q) {
        const std::size_t c = (std::size_t(s.cell[q]) - first_cell) * stride;
        const double w = s.volume[q];
        volume[c] += w;
        momentum_x[c] += w * u;
        momentum_y[c] += w * v;
    }
}

void mean_velocities(std::span<const double> solid_volume, std::span<double> solid_vx,
                     std::span<double> solid_vy) {
    for (std::size_t c = 0; c < solid_volume.size(); ++c) {
        if (solid_volume[c] > 0.0) {
            const double inv = 1.0 / solid_volume[c];
            solid_vx[c] *= inv;
            solid_vy[c] *= inv;
        } else {
            solid_vx[c] = 0.0;
            solid_vy[c] = 0.0;
        }
    }
}

}  // namespace

void deposit_solids(std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                    std::span<const double> vy, std::span<const double> r, const StaggeredGrid& g,
                    std::span<double> solid_volume, std::span<double> solid_vx, std::span<double> solid_vy,
                    std::span<CellShare> shares) {
    const std::size_t n = x.size();
    assert(y.size() == n && vx.size() == n && vy.size() == n && r.size() == n);
    assert(shares.empty() || shares.size() == n);
    assert(solid_volume.size() == g.cell_count() && solid_vx.size() == g.cell_count() &&
           solid_vy.size() == g.cell_count());
    assert(cells_hold_the_largest(r, g));
    std::fill(solid_volume.begin(), solid_volume.end(), 0.0);
    std::fill(solid_vx.begin(), solid_vx.end(), 0.0);
    std::fill(solid_vy.begin(), solid_vy.end(), 0.0);
    const bool keep = !shares.empty();
    double* const volume = solid_volume.data();
    double* const momentum_x = solid_vx.data();  // sum of V v per cell until the division below
    double* const momentum_y = solid_vy.data();
    split_particles(x.data(), y.data(), r, 0, n, g, [&](std::size_t p, const CellShare& s) {
        if (keep) shares[p] = s;
        add_share(s, vx[p], vy[p], volume, momentum_x, momentum_y, 1);
    });
    mean_velocities(solid_volume, solid_vx, solid_vy);
}

ChunkedCellSums::ChunkedCellSums(std::size_t particles, const StaggeredGrid& g)
    : nx_(g.nx), ny_(g.ny) {
    const std::size_t k = (particles + kChunk - 1) / kChunk;
    sums_.assign(k * 3 * std::size_t(nx_) * std::size_t(std::min(ny_, 8)), 0.0);  // 8 rows a chunk to start
    offset_.assign(k + 1, 0);
    window_lo_.assign(k, 0);
    window_hi_.assign(k, -1);
}

void ChunkedCellSums::prepare(std::span<const double> y, const StaggeredGrid& g, int threads) {
    const std::size_t n = y.size(), nk = chunks();
    const double inv_dy = 1.0 / g.dy;
    const int ny = ny_;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t k = 0; k < nk; ++k) {
        const std::size_t begin = k * kChunk, end = std::min(n, begin + kChunk);
        double lo = 1e300, hi = -1e300;
        for (std::size_t p = begin; p < end; ++p) {
            lo = std::min(lo, y[p]);
            hi = std::max(hi, y[p]);
        }
        // split_axis puts a share at most one row beyond the particle's own
        window_lo_[k] = begin < end ? std::max(0, std::clamp(int(lo * inv_dy), 0, ny - 1) - 1) : 0;
        window_hi_[k] = begin < end ? std::min(ny - 1, std::clamp(int(hi * inv_dy), 0, ny - 1) + 1) : -1;
    }
    for (std::size_t k = 0; k < nk; ++k)
        offset_[k + 1] = offset_[k] + 3 * std::size_t(nx_) * std::size_t(window_hi_[k] - window_lo_[k] + 1);
    if (offset_[nk] > sums_.size()) sums_.resize(offset_[nk], 0.0);  // zeros; the rest stays zero
}

void ChunkedCellSums::reduce(double* out0, double* out1, double* out2, int threads) {
    const int nk = int(chunks());
    const int nx = nx_;
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static)
        for (int j = 0; j < ny_; ++j) {
            // the row's three sums interleaved as in the chunks, the chunks that reach it in chunk order
            double row[3 * kMaxRow];
            const int width = 3 * nx;
            for (int i0 = 0; i0 < width; i0 += 3 * kMaxRow) {  // rows wider than kMaxRow cells in pieces
                const int len = std::min(3 * kMaxRow, width - i0);
                std::fill(row, row + len, 0.0);
                for (int k = 0; k < nk; ++k) {
                    if (j < window_lo_[k] || j > window_hi_[k]) continue;
                    const double* b = sums_.data() + offset_[k] + 3 * std::size_t(nx) * (j - window_lo_[k]) + i0;
#pragma omp simd
                    for (int q = 0; q < len; ++q) row[q] += b[q];
                }
                for (int q = 0; q < len; q += 3) {
                    const std::size_t c = std::size_t(nx) * j + (i0 + q) / 3;
                    out0[c] = row[q];
                    out1[c] = row[q + 1];
                    out2[c] = row[q + 2];
                }
            }
        }
#pragma omp for schedule(static)
        for (int k = 0; k < nk; ++k)  // zero the chunk's window
            std::fill(sums_.data() + offset_[k], sums_.data() + offset_[k + 1], 0.0);
    }
}

bool deposit_solids(std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                    std::span<const double> vy, std::span<const double> r, const StaggeredGrid& g,
                    std::span<double> solid_volume, std::span<double> solid_vx, std::span<double> solid_vy,
                    std::span<CellShare> shares, ChunkedCellSums& sums, int threads) {
    const std::size_t n = x.size();
    assert(y.size() == n && vx.size() == n && vy.size() == n && shares.size() == n && r.size() == n);
    assert(sums.chunks() * ChunkedCellSums::kChunk >= n);
    assert(cells_hold_the_largest(r, g));
    const int nk = int((n + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk);
    sums.prepare(y, g, threads);
    // Each chunk takes the equal-radii path when all its radii are r[0]: the two paths give the same bits
    // for equal radii (the same operations on the same values), so the choice per chunk changes nothing but
    // the cost, and the test is spread over the threads.
    bool all_equal = true;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(&& : all_equal)
    for (int k = 0; k < nk; ++k) {
        const std::size_t begin = std::size_t(k) * ChunkedCellSums::kChunk;
        const std::size_t end = std::min(n, begin + ChunkedCellSums::kChunk);
        const bool equal = all_equal_to(r.subspan(begin, end - begin), r[0]);
        all_equal = all_equal && equal;
        double* b = sums.chunk(std::size_t(k));
        const std::size_t first = sums.first_cell(std::size_t(k));
        auto sink = [&](std::size_t p, const CellShare& s) {
            shares[p] = s;
            add_share(s, vx[p], vy[p], b, b + 1, b + 2, 3, first);
        };
        if (equal)
            split_particles<true>(x.data(), y.data(), r.data(), begin, end, g, sink);
        else
            split_particles<false>(x.data(), y.data(), r.data(), begin, end, g, sink);
    }
    sums.reduce(solid_volume.data(), solid_vx.data(), solid_vy.data(), threads);
    mean_velocities(solid_volume, solid_vx, solid_vy);
    return all_equal;
}

void deposit_volume_over_diameter(std::span<const CellShare> shares, std::span<const double> r,
                                  const StaggeredGrid& g, std::span<double> volume_over_diameter,
                                  std::span<double> scratch_a, std::span<double> scratch_b, ChunkedCellSums& sums,
                                  int threads) {
    const std::size_t n = shares.size();
    assert(r.size() == n && sums.chunks() * ChunkedCellSums::kChunk >= n);
    assert(volume_over_diameter.size() == g.cell_count() && scratch_a.size() == g.cell_count() &&
           scratch_b.size() == g.cell_count());
    (void)g;
    const int nk = int((n + ChunkedCellSums::kChunk - 1) / ChunkedCellSums::kChunk);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int k = 0; k < nk; ++k) {
        const std::size_t begin = std::size_t(k) * ChunkedCellSums::kChunk;
        const std::size_t end = std::min(n, begin + ChunkedCellSums::kChunk);
        double* b = sums.chunk(std::size_t(k));
        const std::size_t first = sums.first_cell(std::size_t(k));
        for (std::size_t p = begin; p < end; ++p) {
            const double inv_d = 0.5 / r[p];
            for (int q = 0; q < 4; ++q) b[3 * (std::size_t(shares[p].cell[q]) - first)] += shares[p].volume[q] * inv_d;
        }
    }
    sums.reduce(volume_over_diameter.data(), scratch_a.data(), scratch_b.data(), threads);
}

int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid& g) {
    const double inv_cell_volume = 1.0 / g.cell_volume();
    for (std::size_t c = 0; c < solid_volume.size(); ++c) {
        const double eps = 1.0 - solid_volume[c] * inv_cell_volume;
        if (!(eps > 0.0 && eps <= 1.0)) return int(c);
    }
    return -1;
}

void voidage_from_solids(std::span<const double> solid_volume, const StaggeredGrid& g,
                         std::span<double> voidage, double min_voidage) {
    assert(solid_volume.size() == voidage.size());
    const double inv_cell_volume = 1.0 / g.cell_volume();
    for (std::size_t c = 0; c < voidage.size(); ++c) {
        voidage[c] = voidage_of_solid(solid_volume[c], inv_cell_volume, min_voidage);
    }
}

}  // namespace hotbed
