// The voidage of a 3-D cell: the closed-form volume of a sphere in a box against an independent nested
// quadrature, and one sphere's pieces over a 3-D grid adding up to its volume.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/coupling/sphere_box_volume.hpp"
#include "hotbed/coupling/voidage.hpp"

namespace hotbed {
namespace {

using Vec = std::array<double, 3>;
const double kUnitVolume = 4.0 / 3.0 * kPi;

std::string scientific(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2e", v);
    return b;
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guesses).
struct GaussLegendre {
    static constexpr int n = 16;
    double x[n], w[n];
    GaussLegendre() {
        for (int i = 0; i < n; ++i) {
            double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0.0;
            for (int it = 0; it < 100; ++it) {
                double p0 = 1.0, p1 = z;
                for (int k = 2; k <= n; ++k) {
                    const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n * (z * p1 - p0) / (z * z - 1.0);
                const double dz = p1 / dp;
                z -= dz;
                if (std::abs(dz) < 1e-16) break;
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
    }
};
const GaussLegendre kGauss;

// integral of f over [a, b] split at the breaks inside it; on each piece x = a + (b - a) (1 - cos t) / 2
// (nodes clustered at the piece's ends, where the integrands have square-root kinks), 8 panels of 16 nodes.
template <class F>
double integrate(F&& f, double a, double b, std::vector<double> breaks) {
    if (!(b > a)) return 0.0;
    breaks.push_back(a);
    breaks.push_back(b);
    std::sort(breaks.begin(), breaks.end());
    double total = 0.0;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
        const double lo = std::max(a, breaks[s]), hi = std::min(b, breaks[s + 1]);
        if (!(hi > lo)) continue;
        constexpr int panels = 8;
        const double h = kPi / panels;
        for (int p = 0; p < panels; ++p) {
            for (int q = 0; q < GaussLegendre::n; ++q) {
                const double t = (p + 0.5 + 0.5 * kGauss.x[q]) * h;
                const double x = lo + (hi - lo) * 0.5 * (1.0 - std::cos(t));
                total += 0.5 * h * kGauss.w[q] * f(x) * (hi - lo) * 0.5 * std::sin(t);
            }
        }
    }
    return total;
}

// The unit sphere in [lo, hi] (centre 0) as the double integral over z and x of the chord's length in y,
// |[y0, y1] n (-w, w)| with w = sqrt(1 - x^2 - z^2): nothing of the closed form is used.
double unit_box_volume_by_quadrature(const Vec& lo, const Vec& hi) {
    auto inner = [&](double z) {
        const double rho2 = 1.0 - z * z;
        if (rho2 <= 0.0) return 0.0;
        const double rho = std::sqrt(rho2);
        std::vector<double> breaks;
        for (double y : {lo[1], hi[1]}) {
            if (y * y < rho2) breaks.push_back(std::sqrt(rho2 - y * y)), breaks.push_back(-std::sqrt(rho2 - y * y));
        }
        auto chord = [&](double x) {
            const double w = std::sqrt(std::max(0.0, rho2 - x * x));
            return std::max(0.0, std::min(hi[1], w) - std::max(lo[1], -w));
        };
        return integrate(chord, std::max(lo[0], -rho), std::min(hi[0], rho), breaks);
    };
    std::vector<double> breaks;  // heights where the disc's radius meets a face or an edge of the box's x-y
    for (double x : {lo[0], hi[0], 0.0}) {
        for (double y : {lo[1], hi[1], 0.0}) {
            const double d2 = x * x + y * y;
            if (d2 < 1.0 && d2 > 0.0) breaks.push_back(std::sqrt(1.0 - d2)), breaks.push_back(-std::sqrt(1.0 - d2));
        }
    }
    return integrate(inner, std::max(lo[2], -1.0), std::min(hi[2], 1.0), breaks);
}

TEST(SphereBoxVolume, OctantAtTheCentreIsAnEighth) {
    EXPECT_NEAR(unit_sphere_octant_volume(0.0, 0.0, 0.0), kPi / 6.0, 1e-15);
    EXPECT_NEAR(unit_sphere_octant_volume(-1.0, -1.0, -1.0), kUnitVolume, 1e-15);
    EXPECT_EQ(unit_sphere_octant_volume(0.6, 0.6, 0.6), 0.0);  // the corner outside the sphere
    EXPECT_EQ(unit_sphere_octant_volume(1.0, -1.0, -1.0), 0.0);
}

// The quadrature itself against the cap pi (1 - a)^2 (2 + a) / 3 (a closed form it does not use).
TEST(SphereBoxVolume, QuadratureReproducesTheCap) {
    for (double a : {-0.7, -0.2, 0.0, 0.35, 0.9}) {
        const double cap = kPi * (1.0 - a) * (1.0 - a) * (2.0 + a) / 3.0;
        EXPECT_NEAR(unit_box_volume_by_quadrature({a, -2, -2}, {2, 2, 2}), cap, 1e-13 * cap) << a;
    }
}

TEST(SphereBoxVolume, CutByOnePlaneIsTheCap) {
    for (double a : {-0.95, -0.5, -0.1, 0.0, 0.2, 0.6, 0.97}) {
        const double cap = kPi * (1.0 - a) * (1.0 - a) * (2.0 + a) / 3.0;
        for (int axis = 0; axis < 3; ++axis) {
            Vec lo{-3, -3, -3}, hi{3, 3, 3};
            lo[axis] = a;
            EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, lo, hi), cap, 1e-13 * cap) << a << " axis " << axis;
            // the same cap of a sphere of radius 2 centred at (1, 1, 1): the face at 1 + 2 a
            Vec lo2{-9, -9, -9}, hi2{9, 9, 9};
            lo2[axis] = 1.0 + 2.0 * a;
            EXPECT_NEAR(sphere_box_volume({1, 1, 1}, 2.0, lo2, hi2), 8.0 * cap, 1e-13 * 8.0 * cap) << a;
        }
    }
}

// Two planes: the quadrature, and Appendix B's 2-D quadrant function (voidage.cpp) of the same wedge.
TEST(SphereBoxVolume, CutByTwoPlanesMatchesQuadratureAndTheTwoDimensionalSplit) {
    const double offsets[] = {-0.8, -0.3, 0.0, 0.25, 0.55, 0.7};
    for (double a : offsets) {
        for (double b : offsets) {
            const double closed = sphere_box_volume({0, 0, 0}, 1.0, {a, b, -2}, {2, 2, 2});
            const double numeric = unit_box_volume_by_quadrature({a, b, -2}, {2, 2, 2});
            EXPECT_NEAR(closed, numeric, 1e-10 * std::max(numeric, 1e-3)) << a << " " << b;
            // {x > a, y > b} mirrored is {x < -a, y < -b}: C(-a, -b) of voidage.hpp
            EXPECT_NEAR(closed, kUnitVolume * sphere_quadrant_fraction(-a, -b), 1e-13) << a << " " << b;
        }
    }
}

TEST(SphereBoxVolume, CutByThreePlanesMatchesQuadrature) {
    const double offsets[] = {-0.75, -0.2, 0.0, 0.3, 0.5};
    double worst = 0.0;
    for (double a : offsets) {
        for (double b : offsets) {
            for (double c : offsets) {
                const double closed = unit_sphere_octant_volume(a, b, c);
                const double numeric = unit_box_volume_by_quadrature({a, b, c}, {2, 2, 2});
                if (numeric == 0.0) {
                    EXPECT_EQ(closed, 0.0);
                    continue;
                }
                worst = std::max(worst, std::abs(closed - numeric) / numeric);
                EXPECT_NEAR(closed, numeric, 1e-10 * numeric) << a << " " << b << " " << c;
            }
        }
    }
    RecordProperty("worst_relative_error", scientific(worst));
}

// Boxes cut by up to six planes (a box smaller than the sphere, one around a corner, thin slabs).
TEST(SphereBoxVolume, BoxesCutBySixPlanesMatchQuadrature) {
    std::mt19937_64 rng(27);
    std::uniform_real_distribution<double> u(-1.1, 1.1);
    for (int t = 0; t < 60; ++t) {
        Vec lo, hi;
        for (int d = 0; d < 3; ++d) {
            const double p = u(rng), q = u(rng);
            lo[d] = std::min(p, q);
            hi[d] = std::max(p, q);
        }
        const double numeric = unit_box_volume_by_quadrature(lo, hi);
        const double closed = sphere_box_volume({0, 0, 0}, 1.0, lo, hi);
        if (numeric < 1e-6) {
            EXPECT_NEAR(closed, numeric, 1e-15);
            continue;
        }
        EXPECT_NEAR(closed, numeric, 1e-10 * numeric) << lo[0] << " " << hi[0] << ", " << lo[1] << " " << hi[1]
                                                      << ", " << lo[2] << " " << hi[2];
        // scaled and shifted: the same volume times r^3
        const double r = 3.7e-4;
        const Vec c{0.01, 0.02, 0.005};
        const double scaled = sphere_box_volume(c, r, {c[0] + r * lo[0], c[1] + r * lo[1], c[2] + r * lo[2]},
                                                {c[0] + r * hi[0], c[1] + r * hi[1], c[2] + r * hi[2]});
        EXPECT_NEAR(scaled, closed * r * r * r, 1e-11 * closed * r * r * r);
    }
}

TEST(SphereBoxVolume, WhollyInsideAndWhollyOutside) {
    const double r = 0.5e-3, v = kUnitVolume * r * r * r;
    EXPECT_EQ(sphere_box_volume({0.01, 0.01, 0.01}, r, {0, 0, 0}, {0.02, 0.02, 0.02}), v);
    EXPECT_EQ(sphere_box_volume({0.01, 0.01, 0.01}, r, {0.0106, 0, 0}, {0.02, 0.02, 0.02}), 0.0);
    EXPECT_EQ(sphere_box_volume({0.01, 0.01, 0.01}, r, {0, 0, 0}, {0.02, 0.0094, 0.02}), 0.0);
    EXPECT_EQ(sphere_box_volume({0.01, 0.01, 0.01}, r, {0, 0, 0.01}, {0.02, 0.02, 0.01}), 0.0);  // empty box
    // touching a face from outside, and the box's corner just at the sphere's surface
    EXPECT_EQ(sphere_box_volume({0, 0, 0}, 1.0, {1, -1, -1}, {2, 1, 1}), 0.0);
    const double k = 1.0 / std::sqrt(3.0);
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, {k, k, k}, {2, 2, 2}), 0.0, 1e-15);
}

TEST(SphereBoxVolume, SymmetricCases) {
    // the eight octants, the four quarters around an axis, the two halves: equal parts
    for (int s = 0; s < 8; ++s) {
        const Vec lo{s & 1 ? 0.0 : -2.0, s & 2 ? 0.0 : -2.0, s & 4 ? 0.0 : -2.0};
        const Vec hi{lo[0] + 2.0, lo[1] + 2.0, lo[2] + 2.0};
        EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, lo, hi), kUnitVolume / 8.0, 1e-15) << s;
    }
    // mirror images and permutations of a box give the same volume
    const Vec lo{-0.3, 0.1, -0.6}, hi{0.45, 0.8, 0.2};
    const double v = sphere_box_volume({0, 0, 0}, 1.0, lo, hi);
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, {-hi[0], lo[1], lo[2]}, {-lo[0], hi[1], hi[2]}), v, 1e-15);
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, {lo[2], lo[0], lo[1]}, {hi[2], hi[0], hi[1]}), v, 1e-15);
    EXPECT_NEAR(sphere_box_volume({0, 0, 0}, 1.0, {-hi[1], -hi[2], -hi[0]}, {-lo[1], -lo[2], -lo[0]}), v, 1e-15);
}

double pieces_sum(const SphereCellPieces& p) {
    double s = 0.0;
    for (int q = 0; q < p.count; ++q) s += p.volume[q];
    return s;
}

// A grid of unequal cells, 4 mm x 5 mm x 3 mm, 10 x 12 x 8 cells.
UniformGrid3d test_grid() {
    UniformGrid3d g;
    g.n = {10, 12, 8};
    g.h = {4e-3, 5e-3, 3e-3};
    g.origin = {-0.01, 0.002, 0.0};
    return g;
}

TEST(SphereCellPieces, PiecesAddUpToTheSphereAndAreEachCellsExactVolume) {
    const UniformGrid3d g = test_grid();
    std::mt19937_64 rng(2027);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double worst = 0.0;
    for (int t = 0; t < 20000; ++t) {
        const double r = 3e-3 * (0.02 + 0.98 * unit(rng));  // up to the smallest cell size
        Vec c;
        for (int d = 0; d < 3; ++d) c[d] = g.origin[d] + r + (g.n[d] * g.h[d] - 2.0 * r) * unit(rng);
        const SphereCellPieces p = sphere_cell_pieces(c, r, g);
        const double v = kUnitVolume * r * r * r;
        worst = std::max(worst, std::abs(pieces_sum(p) - v) / v);
        ASSERT_NEAR(pieces_sum(p), v, 1e-12 * v) << t;
        ASSERT_LE(p.count, 27);
        if (t % 50 != 0) continue;
        for (int q = 0; q < p.count; ++q) {  // each piece is the sphere's volume in that cell's box
            const int i = p.cell[q] % g.n[0], j = (p.cell[q] / g.n[0]) % g.n[1], k = p.cell[q] / (g.n[0] * g.n[1]);
            const Vec lo{g.origin[0] + i * g.h[0], g.origin[1] + j * g.h[1], g.origin[2] + k * g.h[2]};
            const Vec hi{lo[0] + g.h[0], lo[1] + g.h[1], lo[2] + g.h[2]};
            EXPECT_NEAR(p.volume[q], sphere_box_volume(c, r, lo, hi), 1e-13 * v);
            ASSERT_GE(p.volume[q], 0.0);
        }
    }
    RecordProperty("worst_relative_sum_error", scientific(worst));
}

TEST(SphereCellPieces, EachPieceMatchesQuadrature) {
    const UniformGrid3d g = test_grid();
    const double r = 2.9e-3;
    const Vec c{g.origin[0] + 4.45 * g.h[0], g.origin[1] + 5.47 * g.h[1], g.origin[2] + 3.6 * g.h[2]};
    const SphereCellPieces p = sphere_cell_pieces(c, r, g);
    EXPECT_EQ(p.count, 27);  // 2 r = 5.8 mm reaches three cells on every axis
    for (int q = 0; q < p.count; ++q) {
        const int i = p.cell[q] % g.n[0], j = (p.cell[q] / g.n[0]) % g.n[1], k = p.cell[q] / (g.n[0] * g.n[1]);
        const Vec lo{(g.origin[0] + i * g.h[0] - c[0]) / r, (g.origin[1] + j * g.h[1] - c[1]) / r,
                     (g.origin[2] + k * g.h[2] - c[2]) / r};
        const Vec hi{lo[0] + g.h[0] / r, lo[1] + g.h[1] / r, lo[2] + g.h[2] / r};
        const double numeric = unit_box_volume_by_quadrature(lo, hi) * r * r * r;
        EXPECT_NEAR(p.volume[q], numeric, 1e-10 * std::max(numeric, 1e-4 * kUnitVolume * r * r * r)) << q;
    }
}

TEST(SphereCellPieces, SymmetricPositions) {
    const UniformGrid3d g = test_grid();
    const double r = 1.4e-3, v = kUnitVolume * r * r * r;  // inside the 3 mm of a cell in z around a face
    const Vec node{g.origin[0] + 5 * g.h[0], g.origin[1] + 6 * g.h[1], g.origin[2] + 4 * g.h[2]};
    // on a grid node: eight cells of v / 8
    SphereCellPieces p = sphere_cell_pieces(node, r, g);
    ASSERT_EQ(p.count, 8);
    for (int q = 0; q < 8; ++q) EXPECT_NEAR(p.volume[q], v / 8.0, 1e-15 * v);
    // on an edge (a z-parallel line of nodes): four of v / 4; on a face: two of v / 2
    p = sphere_cell_pieces({node[0], node[1], node[2] + 0.5 * g.h[2]}, r, g);
    ASSERT_EQ(p.count, 4);
    for (int q = 0; q < 4; ++q) EXPECT_NEAR(p.volume[q], v / 4.0, 1e-15 * v);
    p = sphere_cell_pieces({node[0] + 0.5 * g.h[0], node[1], node[2] + 0.5 * g.h[2]}, r, g);
    ASSERT_EQ(p.count, 2);
    EXPECT_NEAR(p.volume[0], v / 2.0, 1e-15 * v);
    EXPECT_NEAR(p.volume[1], v / 2.0, 1e-15 * v);
    // mirror positions about a node give mirrored pieces
    const Vec off{0.4e-3, -0.7e-3, 0.2e-3};
    const SphereCellPieces a = sphere_cell_pieces({node[0] + off[0], node[1] + off[1], node[2] + off[2]}, r, g);
    const SphereCellPieces b = sphere_cell_pieces({node[0] - off[0], node[1] - off[1], node[2] - off[2]}, r, g);
    ASSERT_EQ(a.count, 8);
    ASSERT_EQ(b.count, 8);
    for (int q = 0; q < 8; ++q) EXPECT_NEAR(a.volume[q], b.volume[7 - q], 1e-15 * v) << q;
}

TEST(SphereCellPieces, WhollyInsideACellAndOutsideTheGrid) {
    const UniformGrid3d g = test_grid();
    const double r = 1e-3, v = kUnitVolume * r * r * r;
    const Vec centre{g.origin[0] + 3.5 * g.h[0], g.origin[1] + 2.5 * g.h[1], g.origin[2] + 6.5 * g.h[2]};
    SphereCellPieces p = sphere_cell_pieces(centre, r, g);
    ASSERT_EQ(p.count, 1);
    EXPECT_EQ(p.cell[0], g.cell(3, 2, 6));
    EXPECT_EQ(p.volume[0], v);
    // wholly outside the grid (beyond x = 0 and below the bottom): all of it in the nearest corner cell
    p = sphere_cell_pieces({g.origin[0] - 0.02, g.origin[1] + 2.5 * g.h[1], g.origin[2] - 0.01}, r, g);
    ASSERT_EQ(p.count, 1);
    EXPECT_EQ(p.cell[0], g.cell(0, 2, 0));
    EXPECT_EQ(p.volume[0], v);
    // partly outside: the outside part is in the edge cells, the total conserved
    p = sphere_cell_pieces({g.origin[0] + 0.2e-3, g.origin[1] + 1.0 * g.h[1], g.origin[2] + 7.9 * g.h[2]}, r, g);
    EXPECT_EQ(p.count, 2);
    EXPECT_NEAR(pieces_sum(p), v, 1e-15 * v);
    for (int q = 0; q < p.count; ++q) EXPECT_EQ(p.cell[q] % g.n[0], 0);
}

}  // namespace
}  // namespace hotbed
