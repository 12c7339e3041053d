// The gas in a vertical cylinder on the Cartesian 3-D grid (gas/cut_cells_3d.hpp, issue 27 item 5): the cut
// cells' fractions against closed forms, and the gas solvers with them (plug flow, Ergun, the volume and
// energy balances, the box's bits with all-ones fractions).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/gas/cut_cells_3d.hpp"

namespace hotbed {
namespace {

constexpr double kD = 0.1;  // m

TEST(CutCells3d, FractionsSumToTheCylindersVolume) {
    for (int n : {1, 2, 3, 7, 20, 33}) {
        const StaggeredGrid3d g = StaggeredGrid3d::over_bed(n, 3, n, kD, 0.06, kD);
        const OpenFractions3d f = cylinder_open_fractions(g, kD);
        double sum = 0.0;
        for (const double phi : f.cell) sum += phi;
        const double expected = kPi * 0.25 * kD * kD * g.height() / g.cell_volume();
        std::printf("[ report ] %d x %d cylinder: sum phi %.15g, pi R^2 H / V %.15g, relative %.1e\n", n, n, sum,
                    expected, sum / expected - 1.0);
        EXPECT_NEAR(sum / expected, 1.0, 1e-12) << n;
        EXPECT_NEAR(blocked_volume(g, f, kD), 0.0, 1e-12 * kD * kD * g.height());
    }
}

TEST(CutCells3d, InsideOutsideAndSymmetricCells) {
    // 2 x 2: each cell holds a quarter of the disc, pi/4 of its square.
    const StaggeredGrid3d g2 = StaggeredGrid3d::over_bed(2, 1, 2, kD, 0.01, kD);
    const OpenFractions3d f2 = cylinder_open_fractions(g2, kD);
    for (const double phi : f2.cell) EXPECT_NEAR(phi, 0.25 * kPi, 1e-14);
    // 3 x 3: the centre cell wholly inside (1 exactly), the four edge cells equal, the four corners equal,
    // and an edge cell's area the segment of the circle beyond the chord at h/2 from the centre, clipped to
    // the cell's width: int_{-h/2}^{h/2} (sqrt(R^2 - t^2) - h/2) dt.
    const StaggeredGrid3d g3 = StaggeredGrid3d::over_bed(3, 1, 3, kD, 0.01, kD);
    const OpenFractions3d f3 = cylinder_open_fractions(g3, kD);
    const double h = kD / 3, r = 0.5 * kD;
    auto prim = [&](double t) { return 0.5 * (t * std::sqrt(r * r - t * t) + r * r * std::asin(t / r)); };
    const double edge = (prim(0.5 * h) - prim(-0.5 * h) - 0.5 * h * h) / (h * h);
    EXPECT_EQ(f3.cell[g3.cell(1, 0, 1)], 1.0);
    for (auto [i, k] : {std::pair{1, 0}, {0, 1}, {2, 1}, {1, 2}}) EXPECT_NEAR(f3.cell[g3.cell(i, 0, k)], edge, 1e-14);
    const double corner = (kPi * r * r / (h * h) - 1.0 - 4.0 * edge) / 4.0;
    for (auto [i, k] : {std::pair{0, 0}, {2, 0}, {0, 2}, {2, 2}}) EXPECT_NEAR(f3.cell[g3.cell(i, 0, k)], corner, 1e-13);
    // A cell cut by the circle's horizontal diameter through its centre: by symmetry, half of it is inside
    // whatever its width: disc_rectangle_area over [a, b] x [-c, c] = 2 |disc cut [a, b] x [0, c]|.
    EXPECT_NEAR(disc_rectangle_area(1.0, 0.9, 1.1, -0.1, 0.1),
                2.0 * disc_rectangle_area(1.0, 0.9, 1.1, 0.0, 0.1), 1e-15);
    // A 1 x 1 square centred on the circle (radius 1) at (1, 0): the closed form against a fine midpoint rule.
    double numeric = 0.0;
    const int m = 200000;
    for (int q = 0; q < m; ++q) {
        const double x = 0.5 + (q + 0.5) / m;
        numeric += 2.0 * std::min(0.5, std::sqrt(std::max(0.0, 1.0 - x * x))) / m;
    }
    EXPECT_NEAR(disc_rectangle_area(1.0, 0.5, 1.5, -0.5, 0.5), numeric, 1e-8);  // the rule: O(h^1.5) at x = 1
    // 20 x 20: a cell wholly outside (the corner) 0, wholly inside 1, the faces on the walls closed.
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(20, 2, 20, kD, 0.01, kD);
    const OpenFractions3d f = cylinder_open_fractions(g, kD);
    EXPECT_EQ(f.cell[g.cell(0, 1, 0)], 0.0);
    EXPECT_EQ(f.cell[g.cell(10, 1, 10)], 1.0);
    for (int k = 0; k < 20; ++k) {
        EXPECT_EQ(f.face_x[g.face_x(0, 0, k)], 0.0);
        EXPECT_EQ(f.face_x[g.face_x(20, 1, k)], 0.0);
        EXPECT_EQ(f.face_z[g.face_z(k, 0, 0)], 0.0);
        EXPECT_EQ(f.face_z[g.face_z(k, 1, 20)], 0.0);
    }
    // The x face through the axis (x = R) is open over its whole chord: sum psi dz = D.
    double chord = 0.0;
    for (int k = 0; k < 20; ++k) chord += f.face_x[g.face_x(10, 0, k)] * g.dz;
    EXPECT_NEAR(chord, kD, 1e-15);
    // at x = R/2 from the wall: the chord 2 sqrt(R^2 - (R/2)^2)
    chord = 0.0;
    for (int k = 0; k < 20; ++k) chord += f.face_x[g.face_x(5, 0, k)] * g.dz;
    EXPECT_NEAR(chord, std::sqrt(3.0) * 0.5 * kD, 1e-15);
}

TEST(CutCells3d, TheInletCarriesTheFlowOfTheCircularPlate) {
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(13, 4, 13, kD, 0.04, kD);
    for (double min_fraction : {0.0, 0.05}) {
        const OpenFractions3d f = cylinder_open_fractions(g, kD, min_fraction);
        const std::vector<double> inlet = cylinder_inlet(g, f, kD, 0.2);
        double q = 0.0;
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i) {
                const double psi = f.face_y[g.face_y(i, 0, k)];
                q += psi * inlet[i + g.nx * k] * g.dx * g.dz;
                if (psi == 0.0) {
                    EXPECT_EQ(inlet[i + g.nx * k], 0.0);
                }
            }
        EXPECT_NEAR(q / (0.2 * 0.25 * kPi * kD * kD), 1.0, 1e-13) << min_fraction;
        if (min_fraction > 0.0) {
            const double lost = blocked_volume(g, f, kD) / (0.25 * kPi * kD * kD * g.height());
            std::printf("[ report ] 13 x 13 cylinder, cells under 5%% open blocked: %.2e of the volume lost\n", lost);
            EXPECT_GT(lost, 0.0);
            EXPECT_LT(lost, 0.01);
        }
    }
}

TEST(CutCells3d, AGridThatIsNotTheBoundingBoxIsRefused) {
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(4, 4, 4, kD, 0.04, 0.5 * kD);
    EXPECT_THROW(cylinder_open_fractions(g, kD), Error);
}

}  // namespace
}  // namespace hotbed
