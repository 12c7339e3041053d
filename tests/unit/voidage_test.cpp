// Voidage deposition (Appendix B): exact, conserving, continuous split of each sphere over the cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/coupling/voidage.hpp"

namespace hotbed {
namespace {

// The paper's short bed: 41 x 105 cells over 0.154 m x 0.3825 m, one diameter (1 mm) deep.
constexpr double kRadius = 0.5e-3;
const StaggeredGrid kGrid = StaggeredGrid::over_bed(41, 105, 0.154, 0.3825, 2.0 * kRadius);
const double kParticleVolume = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;

double share_sum(const CellShare& s) {
    return s.volume[0] + s.volume[1] + s.volume[2] + s.volume[3];
}

// Volume of the share that lands in cell c (slots may repeat a cell).
double volume_in(const CellShare& s, int c) {
    double v = 0.0;
    for (int k = 0; k < 4; ++k) v += s.cell[k] == c ? s.volume[k] : 0.0;
    return v;
}

// Fraction of the unit sphere in {x < u, y < w} by numerical integration over x of the exact cross-section
// area (a disc of radius sqrt(1 - x^2) cut by y < w): composite 5-point Gauss-Legendre, split at the kinks.
double quadrant_fraction_by_quadrature(double u, double w) {
    auto area_below = [w](double x) {
        const double c2 = std::max(0.0, 1.0 - x * x), c = std::sqrt(c2);
        if (w >= c) return kPi * c2;
        if (w <= -c) return 0.0;
        return kPi * c2 - (c2 * std::acos(w / c) - w * std::sqrt(c2 - w * w));
    };
    static const double nodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                    0.9061798459386640};
    static const double weights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                      0.4786286704993665, 0.2369268850561891};
    const double upper = std::clamp(u, -1.0, 1.0);
    std::vector<double> breaks = {-1.0, upper};
    if (std::abs(w) < 1.0) {
        const double k = std::sqrt(1.0 - w * w);
        for (double b : {-k, k}) {
            if (b > -1.0 && b < upper) breaks.push_back(b);
        }
    }
    std::sort(breaks.begin(), breaks.end());
    double total = 0.0;
    const int pieces = 4000;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
        // substitution x = a + (b - a) (1 - cos(theta)) / 2 clusters nodes at the kinks/ends (sqrt-like)
        const double a = breaks[s], b = breaks[s + 1];
        const double h = kPi / pieces;
        for (int p = 0; p < pieces; ++p) {
            for (int q = 0; q < 5; ++q) {
                const double theta = (p + 0.5 + 0.5 * nodes[q]) * h;
                const double x = a + (b - a) * 0.5 * (1.0 - std::cos(theta));
                const double jacobian = (b - a) * 0.5 * std::sin(theta);
                total += 0.5 * h * weights[q] * area_below(x) * jacobian;
            }
        }
    }
    return total / (4.0 / 3.0 * kPi);
}

// Cruder, fully independent: midpoint rule of the chord 2 sqrt(1 - x^2 - y^2) on an n x n grid.
double quadrant_fraction_brute_force(double u, double w, int n) {
    const double h = 2.0 / n;
    double total = 0.0;
    for (int a = 0; a < n; ++a) {
        const double x = -1.0 + (a + 0.5) * h;
        if (x >= u) break;
        for (int b = 0; b < n; ++b) {
            const double y = -1.0 + (b + 0.5) * h;
            if (y >= w) break;
            const double z2 = 1.0 - x * x - y * y;
            if (z2 > 0.0) total += 2.0 * std::sqrt(z2);
        }
    }
    return total * h * h / (4.0 / 3.0 * kPi);
}

TEST(SphereFractions, CapPolynomial) {
    EXPECT_EQ(sphere_fraction_below(-1.0), 0.0);
    EXPECT_EQ(sphere_fraction_below(-3.0), 0.0);
    EXPECT_EQ(sphere_fraction_below(1.0), 1.0);
    EXPECT_EQ(sphere_fraction_below(2.0), 1.0);
    EXPECT_DOUBLE_EQ(sphere_fraction_below(0.0), 0.5);
    // cap of height h = 1 - s: pi h^2 (3 - h) / 3 over 4 pi / 3
    for (double s : {-0.9, -0.3, 0.2, 0.75}) {
        const double h = 1.0 - s;
        EXPECT_NEAR(sphere_fraction_below(s), 1.0 - h * h * (3.0 - h) / 4.0, 1e-15);
    }
}

TEST(SphereFractions, QuadrantClosedFormMatchesQuadrature) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> coord(-1.1, 1.1);
    double worst = 0.0;
    std::vector<std::pair<double, double>> points = {{0.0, 0.0},    {0.3, 0.4},    {-0.3, 0.4}, {-0.5, -0.2},
                                                     {0.6, 0.79},   {-0.6, -0.79}, {0.7, -0.7}, {0.999, 0.01},
                                                     {-0.05, 0.99}, {0.5, 1.0},    {1.0, -0.3}};
    for (int k = 0; k < 200; ++k) points.emplace_back(coord(rng), coord(rng));
    for (const auto& [u, w] : points) {
        const double closed = sphere_quadrant_fraction(u, w);
        const double numeric = quadrant_fraction_by_quadrature(u, w);
        worst = std::max(worst, std::abs(closed - numeric));
        EXPECT_NEAR(closed, numeric, 1e-9) << "u = " << u << ", w = " << w;
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_NEAR(sphere_quadrant_fraction(0.0, 0.0), 0.25, 1e-15);
}

// The closed form of voidage.cpp evaluated with std::atan2, for {x < u, y < w}, u^2 + w^2 < 1.
double quadrant_fraction_with_std_atan2(double u, double w) {
    const double a = -u, b = -w, t = std::sqrt(1.0 - a * a - b * b);
    const double volume = kPi / 3.0 + 2.0 / 3.0 * a * b * t - 2.0 / 3.0 * std::atan2(a * b, t) -
                          (a - a * a * a / 3.0) * std::atan2(t, b) - (b - b * b * b / 3.0) * std::atan2(t, a);
    return volume / (4.0 / 3.0 * kPi);
}

TEST(SphereFractions, QuadrantFastAtanMatchesStdAtan2) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi), radius(0.0, 1.0);
    for (int k = 0; k < 100000; ++k) {
        const double rho = std::sqrt(radius(rng)) * (1.0 - 1e-12), phi = angle(rng);
        const double u = rho * std::cos(phi), w = rho * std::sin(phi);
        ASSERT_NEAR(sphere_quadrant_fraction(u, w), quadrant_fraction_with_std_atan2(u, w), 1e-14)
            << "u = " << u << ", w = " << w;
    }
}

TEST(SphereFractions, QuadrantMatchesBruteForceChordIntegration) {
    for (const auto& [u, w] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {0.3, 0.4}, {-0.3, 0.4}, {-0.5, -0.2}, {0.8, -0.5}}) {
        EXPECT_NEAR(sphere_quadrant_fraction(u, w), quadrant_fraction_brute_force(u, w, 2000), 2e-5)
            << "u = " << u << ", w = " << w;
    }
}

TEST(SphereCellShares, CentredInCellIsAllInThatCell) {
    const int i = 17, j = 40;
    const double x = (i + 0.5) * kGrid.dx, y = (j + 0.5) * kGrid.dy;
    const CellShare s = sphere_cell_shares(x, y, kRadius, kGrid);
    EXPECT_EQ(volume_in(s, kGrid.cell(i, j)), kParticleVolume);
}

TEST(SphereCellShares, CentredOnFaceIsHalfHalf) {
    const int i = 17, j = 40;
    {  // vertical face between columns i - 1 and i
        const CellShare s = sphere_cell_shares(i * kGrid.dx, (j + 0.5) * kGrid.dy, kRadius, kGrid);
        EXPECT_NEAR(volume_in(s, kGrid.cell(i - 1, j)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
        EXPECT_NEAR(volume_in(s, kGrid.cell(i, j)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
    }
    {  // horizontal face between rows j - 1 and j
        const CellShare s = sphere_cell_shares((i + 0.5) * kGrid.dx, j * kGrid.dy, kRadius, kGrid);
        EXPECT_NEAR(volume_in(s, kGrid.cell(i, j - 1)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
        EXPECT_NEAR(volume_in(s, kGrid.cell(i, j)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
    }
}

TEST(SphereCellShares, CentredOnCornerIsQuarterEach) {
    const int i = 17, j = 40;
    const CellShare s = sphere_cell_shares(i * kGrid.dx, j * kGrid.dy, kRadius, kGrid);
    for (int c : {kGrid.cell(i - 1, j - 1), kGrid.cell(i, j - 1), kGrid.cell(i - 1, j), kGrid.cell(i, j)}) {
        EXPECT_NEAR(volume_in(s, c), 0.25 * kParticleVolume, 1e-15 * kParticleVolume);
    }
}

TEST(SphereCellShares, OffCentreCornerAgainstQuadrature) {
    // Corner at (i dx, j dy), centre offset (0.3 r, -0.4 r): the low-low cell holds {x < -0.3 r, y < 0.4 r}.
    const int i = 5, j = 60;
    const double x = i * kGrid.dx + 0.3 * kRadius, y = j * kGrid.dy - 0.4 * kRadius;
    const CellShare s = sphere_cell_shares(x, y, kRadius, kGrid);
    const double ll = quadrant_fraction_by_quadrature(-0.3, 0.4);
    const double below = sphere_fraction_below(0.4), left = sphere_fraction_below(-0.3);
    EXPECT_NEAR(volume_in(s, kGrid.cell(i - 1, j - 1)) / kParticleVolume, ll, 1e-9);
    EXPECT_NEAR(volume_in(s, kGrid.cell(i, j - 1)) / kParticleVolume, below - ll, 1e-9);
    EXPECT_NEAR(volume_in(s, kGrid.cell(i - 1, j)) / kParticleVolume, left - ll, 1e-9);
    EXPECT_NEAR(volume_in(s, kGrid.cell(i, j)) / kParticleVolume, 1.0 - left - below + ll, 1e-9);
}

TEST(SphereCellShares, ContinuousAcrossFacesAndCorners) {
    // Walk the centre through a face, a corner and a diagonal in tiny steps; compare all cells' volumes.
    const int i = 20, j = 50;
    struct Path {
        double x0, y0, x1, y1;
    };
    const double cx = i * kGrid.dx, cy = j * kGrid.dy;
    const std::vector<Path> paths = {
        {cx - 2.0 * kRadius, cy + 0.9 * kRadius, cx + 2.0 * kRadius, cy + 0.9 * kRadius},  // horizontal walk
        {cx - 0.2 * kRadius, cy - 2.0 * kRadius, cx - 0.2 * kRadius, cy + 2.0 * kRadius},  // vertical walk
        {cx - 1.5 * kRadius, cy - 1.5 * kRadius, cx + 1.5 * kRadius,
         cy + 1.5 * kRadius},  // through the corner
        {cx - 1.2 * kRadius, cy + 0.1 * kRadius, cx + 0.7 * kRadius, cy - 1.3 * kRadius},
    };
    // Volumes in the 5 x 5 block of cells around the corner (i, j).
    auto local_volumes = [&](const CellShare& s) {
        std::vector<double> v(25, 0.0);
        for (int q = 0; q < 4; ++q) {
            const int di = s.cell[q] % kGrid.nx - i, dj = s.cell[q] / kGrid.nx - j;
            v[(di + 2) + 5 * (dj + 2)] += s.volume[q];
        }
        return v;
    };
    auto largest_jump = [&](const Path& path, int steps) {
        std::vector<double> previous;
        double largest = 0.0;
        for (int k = 0; k <= steps; ++k) {
            const double f = double(k) / steps;
            const CellShare s = sphere_cell_shares(path.x0 + f * (path.x1 - path.x0),
                                                   path.y0 + f * (path.y1 - path.y0), kRadius, kGrid);
            const std::vector<double> current = local_volumes(s);
            for (std::size_t c = 0; k > 0 && c < current.size(); ++c) {
                largest = std::max(largest, std::abs(current[c] - previous[c]));
            }
            previous = current;
        }
        return largest;
    };
    for (const Path& path : paths) {
        // Path length <= 4.25 r: 20,000 steps of <= 2.2e-4 r; each piece changes at most ~1.1 V_p per unit of
        // normalized length (|dL/ds| <= 3/4), so a step moves <= 2.4e-4 V_p. Continuity: ten times finer
        // steps give ten times smaller jumps (a jump, however small, would not shrink).
        const double coarse = largest_jump(path, 20000);
        const double fine = largest_jump(path, 200000);
        EXPECT_LT(coarse, 3e-4 * kParticleVolume);
        EXPECT_GT(coarse, 0.0);
        EXPECT_LT(fine, 0.12 * coarse);
    }
}

TEST(DepositSolids, ConservesVolumeAndKeepsSharesNonNegative) {
    std::mt19937_64 rng(42);
    const std::size_t n = 20000;
    std::uniform_real_distribution<double> ux(kRadius, kGrid.width() - kRadius);
    std::uniform_real_distribution<double> uy(kRadius, kGrid.height() + 3.0 * kRadius);  // some above the top
    std::normal_distribution<double> uv(0.0, 0.3);
    std::vector<double> x(n), y(n), vx(n), vy(n);
    for (std::size_t p = 0; p < n; ++p) {
        x[p] = ux(rng);
        y[p] = uy(rng);
        vx[p] = uv(rng);
        vy[p] = uv(rng);
    }
    // Some on exact faces, corners and walls.
    for (std::size_t p = 0; p < 200; ++p) {
        x[p] = (p % 42) * kGrid.dx;
        y[p] = (p % 106) * kGrid.dy;
        x[p] = std::clamp(x[p], kRadius, kGrid.width() - kRadius);
        y[p] = std::max(y[p], kRadius);
    }
    std::vector<double> volume(kGrid.cell_count()), svx(kGrid.cell_count()), svy(kGrid.cell_count());
    std::vector<CellShare> shares(n);
    deposit_solids(x, y, vx, vy, std::vector<double>(n, kRadius), kGrid, volume, svx, svy, shares);
    double total = 0.0;
    for (double v : volume) total += v;
    EXPECT_NEAR(total, n * kParticleVolume, 1e-12 * n * kParticleVolume);
    for (std::size_t p = 0; p < n; ++p) {
        EXPECT_NEAR(share_sum(shares[p]), kParticleVolume, 1e-14 * kParticleVolume);
        for (int k = 0; k < 4; ++k) {
            EXPECT_GE(shares[p].volume[k], 0.0);
            EXPECT_GE(shares[p].cell[k], 0);
            EXPECT_LT(shares[p].cell[k], int(kGrid.cell_count()));
        }
        const CellShare direct = sphere_cell_shares(x[p], y[p], kRadius, kGrid);
        for (int k = 0; k < 4; ++k) {
            EXPECT_EQ(direct.cell[k], shares[p].cell[k]);
            EXPECT_EQ(direct.volume[k], shares[p].volume[k]);
        }
    }
    // Momentum: sum V_c v_c = sum V_p v_p.
    double px = 0.0, py = 0.0, qx = 0.0, qy = 0.0;
    for (std::size_t c = 0; c < volume.size(); ++c) {
        px += volume[c] * svx[c];
        py += volume[c] * svy[c];
    }
    for (std::size_t p = 0; p < n; ++p) {
        qx += kParticleVolume * vx[p];
        qy += kParticleVolume * vy[p];
    }
    EXPECT_NEAR(px, qx, 1e-12 * n * kParticleVolume);
    EXPECT_NEAR(py, qy, 1e-12 * n * kParticleVolume);
}

TEST(DepositSolids, ChunkedMatchesSerialAndIsTheSameOnOneAndTwoThreads) {
    // The coupling's deposit: particles in fixed chunks, per-cell sums in chunk order. Particles sorted by
    // row as the DEM leaves them, and a few out of order (moved since the sort), so chunks overlap in rows.
    std::mt19937_64 rng(7);
    const std::size_t n = 9000;
    std::uniform_real_distribution<double> ux(kRadius, kGrid.width() - kRadius);
    std::uniform_real_distribution<double> uy(kRadius, 0.15);
    std::normal_distribution<double> uv(0.0, 0.3);
    std::vector<double> y(n);
    for (double& v : y) v = uy(rng);
    std::sort(y.begin(), y.end());
    for (std::size_t p = 0; p < n; p += 97) y[p] = uy(rng);
    std::vector<double> x(n), vx(n), vy(n);
    for (std::size_t p = 0; p < n; ++p) {
        x[p] = ux(rng);
        vx[p] = uv(rng);
        vy[p] = uv(rng);
    }
    const std::size_t nc = kGrid.cell_count();
    std::vector<double> volume(nc), svx(nc), svy(nc);
    std::vector<CellShare> shares(n);
    deposit_solids(x, y, vx, vy, std::vector<double>(n, kRadius), kGrid, volume, svx, svy, shares);
    ChunkedCellSums sums(n, kGrid);
    std::vector<double> volume1(nc), svx1(nc), svy1(nc), volume2(nc), svx2(nc), svy2(nc);
    std::vector<CellShare> shares1(n), shares2(n);
    for (int pass = 0; pass < 2; ++pass) {  // twice: the chunk arrays must be left zero
        deposit_solids(x, y, vx, vy, std::vector<double>(n, kRadius), kGrid, volume1, svx1, svy1, shares1, sums, 1);
        deposit_solids(x, y, vx, vy, std::vector<double>(n, kRadius), kGrid, volume2, svx2, svy2, shares2, sums, 2);
        EXPECT_TRUE(volume1 == volume2 && svx1 == svx2 && svy1 == svy2);
        for (std::size_t c = 0; c < nc; ++c) {
            EXPECT_NEAR(volume1[c], volume[c], 1e-14 * kParticleVolume);
            EXPECT_NEAR(svx1[c], svx[c], 1e-12);
            EXPECT_NEAR(svy1[c], svy[c], 1e-12);
        }
        for (std::size_t p = 0; p < n; ++p)
            for (int k = 0; k < 4; ++k) {
                EXPECT_EQ(shares1[p].cell[k], shares[p].cell[k]);
                EXPECT_EQ(shares1[p].volume[k], shares[p].volume[k]);
                EXPECT_EQ(shares2[p].volume[k], shares[p].volume[k]);
            }
    }
}

TEST(DepositSolids, UniformVelocityIsTheCellMean) {
    std::mt19937_64 rng(3);
    const std::size_t n = 5000;
    std::uniform_real_distribution<double> ux(kRadius, kGrid.width() - kRadius);
    std::uniform_real_distribution<double> uy(kRadius, 0.1);
    std::vector<double> x(n), y(n), vx(n, 0.37), vy(n, -1.25);
    for (std::size_t p = 0; p < n; ++p) {
        x[p] = ux(rng);
        y[p] = uy(rng);
    }
    std::vector<double> volume(kGrid.cell_count()), svx(kGrid.cell_count()), svy(kGrid.cell_count());
    deposit_solids(x, y, vx, vy, std::vector<double>(n, kRadius), kGrid, volume, svx, svy);
    int occupied = 0;
    for (std::size_t c = 0; c < volume.size(); ++c) {
        if (volume[c] > 0.0) {
            ++occupied;
            EXPECT_NEAR(svx[c], 0.37, 1e-14);
            EXPECT_NEAR(svy[c], -1.25, 1e-14);
        } else {
            EXPECT_EQ(svx[c], 0.0);
            EXPECT_EQ(svy[c], 0.0);
        }
    }
    EXPECT_GT(occupied, 1000);
}

TEST(DepositSolids, OutsideThePartsGoToTheNearestCell) {
    // Centre above the top, half out: everything lands in the top row.
    const double x = 10.5 * kGrid.dx, y = kGrid.height() + 0.2 * kRadius;
    const CellShare s = sphere_cell_shares(x, y, kRadius, kGrid);
    EXPECT_NEAR(volume_in(s, kGrid.cell(10, kGrid.ny - 1)), kParticleVolume, 1e-15 * kParticleVolume);
    // Touching the left wall and the bottom, on no interior face: all in cell (0, 0).
    const CellShare w = sphere_cell_shares(kRadius, kRadius, kRadius, kGrid);
    EXPECT_EQ(volume_in(w, kGrid.cell(0, 0)), kParticleVolume);
    // Far out of the box at the right, straddling row faces: split only between rows of the last column.
    const CellShare r = sphere_cell_shares(kGrid.width() + 5.0 * kRadius, 30 * kGrid.dy, kRadius, kGrid);
    EXPECT_NEAR(volume_in(r, kGrid.cell(kGrid.nx - 1, 29)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
    EXPECT_NEAR(volume_in(r, kGrid.cell(kGrid.nx - 1, 30)), 0.5 * kParticleVolume, 1e-15 * kParticleVolume);
}

TEST(DepositSolids, GatherUsesTheSameWeights) {
    std::vector<double> field(kGrid.cell_count());
    for (std::size_t c = 0; c < field.size(); ++c) field[c] = 2.5;
    const CellShare s =
        sphere_cell_shares(7 * kGrid.dx + 0.1 * kRadius, 9 * kGrid.dy - 0.3 * kRadius, kRadius, kGrid);
    EXPECT_NEAR(gather_from_cells(s, field), 2.5, 1e-15);
    // A field linear in the column index: centred on a vertical face, the gather is the mean of the two
    // sides.
    for (int j = 0; j < kGrid.ny; ++j) {
        for (int i = 0; i < kGrid.nx; ++i) field[kGrid.cell(i, j)] = double(i);
    }
    const CellShare f = sphere_cell_shares(7 * kGrid.dx, 9.5 * kGrid.dy, kRadius, kGrid);
    EXPECT_NEAR(gather_from_cells(f, field), 6.5, 1e-14);
}

TEST(VoidageFromSolids, EmptyPackedAndClamped) {
    std::vector<double> solid(kGrid.cell_count(), 0.0), eps(kGrid.cell_count());
    const double cell = kGrid.cell_volume();
    solid[0] = 0.4 * cell;
    solid[1] = 0.95 * cell;  // unphysical (overlaps): clamped
    voidage_from_solids(solid, kGrid, eps, 0.2);
    EXPECT_DOUBLE_EQ(eps[0], 0.6);
    EXPECT_DOUBLE_EQ(eps[1], 0.2);
    EXPECT_EQ(eps[2], 1.0);
}

TEST(DepositSolids, MixedRadiiEachParticleItsOwnVolume) {
    // Two sizes (1 mm and 0.6 mm), shuffled: the deposit splits each sphere by its own radius, conserves the
    // volume, the chunked form equals the serial one, and the cell sums of V / d give the Sauter mean.
    std::mt19937_64 rng(11);
    const std::size_t n = 6000;
    const double r_small = 0.3e-3;
    std::uniform_real_distribution<double> ux(kRadius, kGrid.width() - kRadius);
    std::uniform_real_distribution<double> uy(kRadius, 0.12);
    std::vector<double> y(n);
    for (double& v : y) v = uy(rng);
    std::sort(y.begin(), y.end());
    std::vector<double> x(n), vx(n), vy(n), r(n);
    double expected = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        x[p] = ux(rng);
        vx[p] = 0.1;
        vy[p] = -0.2;
        r[p] = p % 3 == 0 ? r_small : kRadius;
        expected += sphere_volume_of_radius(r[p]);
    }
    const std::size_t nc = kGrid.cell_count();
    std::vector<double> volume(nc), svx(nc), svy(nc), volume2(nc), svx2(nc), svy2(nc);
    std::vector<CellShare> shares(n), shares2(n);
    deposit_solids(x, y, vx, vy, r, kGrid, volume, svx, svy, shares);
    double total = 0.0;
    for (double v : volume) total += v;
    EXPECT_NEAR(total, expected, 1e-12 * expected);
    for (std::size_t p = 0; p < n; ++p) {
        const CellShare direct = sphere_cell_shares(x[p], y[p], r[p], kGrid);
        EXPECT_NEAR(share_sum(shares[p]), sphere_volume_of_radius(r[p]), 1e-14 * sphere_volume_of_radius(r[p]));
        for (int k = 0; k < 4; ++k) EXPECT_EQ(direct.volume[k], shares[p].volume[k]);
    }
    ChunkedCellSums sums(n, kGrid);
    deposit_solids(x, y, vx, vy, r, kGrid, volume2, svx2, svy2, shares2, sums, 2);
    for (std::size_t c = 0; c < nc; ++c) {
        EXPECT_NEAR(volume2[c], volume[c], 1e-14 * kParticleVolume);
        if (volume[c] > 0) {
            EXPECT_NEAR(svx2[c], 0.1, 1e-14);
        }
    }
    // Sum V / d per cell against a direct sum over the shares.
    std::vector<double> over_d(nc), scratch_a(nc), scratch_b(nc), direct(nc, 0.0);
    deposit_volume_over_diameter(shares2, r, kGrid, over_d, scratch_a, scratch_b, sums, 2);
    for (std::size_t p = 0; p < n; ++p)
        for (int k = 0; k < 4; ++k) direct[shares2[p].cell[k]] += shares2[p].volume[k] / (2.0 * r[p]);
    double d32_min = 1.0, d32_max = 0.0;
    for (std::size_t c = 0; c < nc; ++c) {
        EXPECT_NEAR(over_d[c], direct[c], 1e-13 * (direct[c] + 1e-300));
        if (volume2[c] > 0.5 * kParticleVolume) {
            const double d32 = volume2[c] / over_d[c];
            d32_min = std::min(d32_min, d32);
            d32_max = std::max(d32_max, d32);
        }
    }
    EXPECT_GE(d32_min, 2.0 * r_small * (1 - 1e-12));  // between the two diameters
    EXPECT_LE(d32_max, 2.0 * kRadius * (1 + 1e-12));
    EXPECT_LT(d32_min, d32_max);
}

TEST(VoidageFromSolids, FirstCellWithoutVoidageIsWhereSolidFillsTheCell) {
    std::vector<double> solid(kGrid.cell_count(), 0.0);
    const double cell = kGrid.cell_volume();
    solid[5] = 0.99 * cell;  // eps 0.01: clamped for the gas, but a voidage
    EXPECT_EQ(first_cell_without_voidage(solid, kGrid), -1);
    solid[7] = cell;  // eps 0
    solid[9] = 1.3 * cell;
    EXPECT_EQ(first_cell_without_voidage(solid, kGrid), 7);
    solid[7] = 0.5 * cell;
    solid[3] = std::nan("");
    EXPECT_EQ(first_cell_without_voidage(solid, kGrid), 3);
}

}  // namespace
}  // namespace hotbed
