// The gas in a vertical cylinder on the Cartesian 3-D grid (gas/cut_cells_3d.hpp, issue 27 item 5): the cut
// cells' fractions against closed forms, and the gas solvers with them (plug flow, Ergun, the volume and
// energy balances, the box's bits with all-ones fractions).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/coupling/gas_particle_coupling_3d.hpp"
#include "hotbed/gas/cut_cells_3d.hpp"
#include "hotbed/gas/distributor.hpp"
#include "hotbed/gas/gas_energy_3d.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"

namespace hotbed {
namespace {

constexpr double kD = 0.1;  // m

TEST(CutCells3d, FractionsSumToTheCylindersVolume) {
    for (int n : {1, 2, 3, 7, 20, 33}) {
        const StaggeredGrid3d g = StaggeredGrid3d::over_bed(n, 3, n, kD, 0.06, kD);
        const OpenFractions3d f = cylinder_open_fractions(g, kD, 0.0);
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
    const OpenFractions3d f2 = cylinder_open_fractions(g2, kD, 0.0);
    for (const double phi : f2.cell) EXPECT_NEAR(phi, 0.25 * kPi, 1e-14);
    // 3 x 3: the centre cell wholly inside (1 exactly), the four edge cells equal, the four corners equal,
    // and an edge cell's area the segment of the circle beyond the chord at h/2 from the centre, clipped to
    // the cell's width: int_{-h/2}^{h/2} (sqrt(R^2 - t^2) - h/2) dt.
    const StaggeredGrid3d g3 = StaggeredGrid3d::over_bed(3, 1, 3, kD, 0.01, kD);
    const OpenFractions3d f3 = cylinder_open_fractions(g3, kD, 0.0);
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
    const OpenFractions3d f = cylinder_open_fractions(g, kD, 0.0);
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

TEST(CutCells3d, TheCellAreaAgreesWithTheDistributorsHoleArea) {
    // two closed forms of the same area (the plate's holes, gas/distributor.hpp): over rectangles inside,
    // across and outside the unit circle, with sides within round-off of it
    double worst = 0.0;
    for (int q = 0; q < 2000; ++q) {
        const double x0 = -1.3 + 2.6 * std::fmod(0.618034 * q, 1.0), z0 = -1.3 + 2.6 * std::fmod(0.414214 * q, 1.0);
        const double w = 0.05 + 0.9 * std::fmod(0.7548777 * q, 1.0), h = 0.05 + 0.9 * std::fmod(0.5698403 * q, 1.0);
        worst = std::max(worst, std::fabs(disc_rectangle_area(1.0, x0, x0 + w, z0, z0 + h) -
                                          circle_rectangle_area(1.0, x0, x0 + w, z0, z0 + h)));
    }
    worst = std::max(worst, std::fabs(disc_rectangle_area(1.0, 0.0, 1.0 - 1e-16, -0.5, 0.5) -
                                      circle_rectangle_area(1.0, 0.0, 1.0 - 1e-16, -0.5, 0.5)));
    std::printf("[ report ] cut-cell area vs the distributor's hole area: max difference %.1e (unit circle)\n", worst);
    EXPECT_LT(worst, 1e-14);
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

TEST(CutCells3d, SliversAreBlockedAndTheirVolumeIsSmall) {
    // The default blocks the cells under 10 % open; with 0 only the round-off cells (touching at a corner:
    // the 20 x 20 grid's corner (6, 8) h lies on the circle) under kRoundOffFraction go.
    for (int n : {16, 20, 32, 50}) {
        const StaggeredGrid3d g = StaggeredGrid3d::over_bed(n, 2, n, kD, 0.01, kD);
        const OpenFractions3d exact = cylinder_open_fractions(g, kD, 0.0), run = cylinder_open_fractions(g, kD);
        const double cylinder = 0.25 * kPi * kD * kD * g.height();
        double smallest = 1.0;
        for (const double phi : exact.cell)
            if (phi > 0.0) smallest = std::min(smallest, phi);
        int blocked = 0;
        for (std::size_t c = 0; c < run.cell.size(); ++c) blocked += exact.cell[c] > 0.0 && run.cell[c] == 0.0;
        const double lost = blocked_volume(g, run, kD) / cylinder;
        std::printf("[ report ] %d x %d: smallest open fraction %.3g; the default blocks %d cells, %.2e of the "
                    "volume\n", n, n, smallest, blocked / g.ny, lost);
        EXPECT_GE(smallest, kRoundOffFraction);
        EXPECT_NEAR(blocked_volume(g, exact, kD) / cylinder, 0.0, 1e-12);
        EXPECT_LT(lost, 2e-3);
        for (const double phi : run.cell) EXPECT_TRUE(phi == 0.0 || phi >= kDefaultMinCellFraction);
    }
}

TEST(CutCells3d, AGridThatIsNotTheBoundingBoxIsRefused) {
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(4, 4, 4, kD, 0.04, 0.5 * kD);
    EXPECT_THROW(cylinder_open_fractions(g, kD), Error);
}

constexpr double kRho = 74.84, kMu = 1e-5, kDiameter = 1e-3;  // PP's gas at 3.1 MPa (Table 2), 1 mm particles

SimpleSettings3d tight() {
    SimpleSettings3d s;
    s.continuity_tolerance = 1e-13;
    s.pressure.tolerance = 1e-14;
    s.pressure.max_iterations = 500;
    return s;
}

// The gas in a cylinder of diameter kD on an n x ny x n grid of height h.
struct Cylinder {
    StaggeredGrid3d g;
    OpenFractions3d open;
    Cylinder(int n, int ny, double h, double min_fraction = 0.0)
        : g(StaggeredGrid3d::over_bed(n, ny, n, kD, h, kD)), open(cylinder_open_fractions(g, kD, min_fraction)) {}
    double phi(int i, int k) const { return open.cell[g.cell(i, 0, k)]; }
    // the outflow sum psi eps u_y A through the top faces, m^3/s
    double outflow(const GasFields3d& f) const {
        double q = 0.0;
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i) {
                const int fc = g.face_y(i, g.ny, k);
                q += open.face_y[fc] * f.voidage[g.cell(i, g.ny - 1, k)] * f.uy[fc] * g.dx * g.dz;
            }
        return q;
    }
};

TEST(CutCells3d, PlugFlowUpAnEmptyCylinder) {
    // eps = 1, no drag, the circular plate's inlet: u_y = U in every open column, no lateral flow, the
    // outflow U pi R^2 and the gas head p = rho_g g (H - y) in every open cell.
    Cylinder cyl(9, 6, 0.06);
    const StaggeredGrid3d& g = cyl.g;
    SimpleSolver3d solver(g, kRho, tight());
    solver.set_open_fractions(cyl.open);
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    constexpr double kU = 0.3;
    const std::vector<double> inlet = cylinder_inlet(g, cyl.open, kD, kU), zeros(g.cell_count(), 0.0);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 20; ++s) ASSERT_TRUE(solver.step(f, zeros, zeros, zeros, zeros, inlet, 1e-4).converged);
    double dp = 0.0, du = 0.0, lateral = 0.0;
    const double head = kRho * kGravity * g.height();
    int open_cells = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                if (cyl.phi(i, k) == 0.0) {
                    EXPECT_EQ(f.uy[g.face_y(i, j + 1, k)], 0.0);
                    continue;
                }
                ++open_cells;
                const double y = (j + 0.5) * g.dy;
                dp = std::max(dp, std::fabs(f.pressure[g.cell(i, j, k)] - kRho * kGravity * (g.height() - y)) / head);
                du = std::max(du, std::fabs(f.uy[g.face_y(i, j + 1, k)] - kU) / kU);
            }
    for (const double u : f.ux) lateral = std::max(lateral, std::fabs(u));
    for (const double u : f.uz) lateral = std::max(lateral, std::fabs(u));
    const double q_expected = kU * 0.25 * kPi * kD * kD, q = cyl.outflow(f);
    std::printf("[ report ] plug flow up a 9 x 9 cylinder (%d open cells): max rel. error p %.2e, u_y %.2e, outflow "
                "%.2e; max lateral |u| %.1e\n",
                open_cells, dp, du, q / q_expected - 1.0, lateral);
    EXPECT_LT(dp, 1e-12);
    EXPECT_LT(du, 1e-12);
    EXPECT_NEAR(q / q_expected, 1.0, 1e-12);
    EXPECT_LT(lateral, 1e-12 * kU);
}

double ergun_gradient(double eps, double d, double rho, double mu, double u) {
    return 150 * (1 - eps) * (1 - eps) * mu * u / (eps * eps * eps * d * d) +
           1.75 * (1 - eps) * rho * u * u / (eps * eps * eps * d);
}

TEST(CutCells3d, FixedPackedBedInACylinderGivesErgun) {
    // eps = 0.4 in the lower 10 of 20 rows, 0.1 m/s superficial over the plate, Ergun's beta per cell at its
    // own gas velocity: the pressure gradient in the bed less the gas head is Ergun's.
    constexpr int kRows = 10;
    constexpr double kEps = 0.4, kU = 0.1;
    Cylinder cyl(7, 20, 0.08);
    const StaggeredGrid3d& g = cyl.g;
    SimpleSolver3d solver(g, kRho, tight());
    solver.set_open_fractions(cyl.open);
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < kRows; ++j)
            for (int i = 0; i < g.nx; ++i) f.voidage[g.cell(i, j, k)] = kEps;
    const std::vector<double> inlet = cylinder_inlet(g, cyl.open, kD, kU);
    std::vector<double> beta(g.cell_count(), 0.0), zeros(g.cell_count(), 0.0);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 50; ++s) {
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < kRows; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const CellVelocity3d u = cell_gas_velocity(f, g, i, j, k);
                    beta[g.cell(i, j, k)] = ergun_beta(kEps, std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z), kRho, kMu, kDiameter);
                }
        ASSERT_TRUE(solver.step(f, beta, zeros, zeros, zeros, inlet, 1e-4).converged) << "step " << s;
    }
    auto layer_mean = [&](int j) {  // over the open area
        double sum = 0, area = 0;
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i) {
                sum += cyl.phi(i, k) * f.pressure[g.cell(i, j, k)];
                area += cyl.phi(i, k);
            }
        return sum / area;
    };
    const double measured = (layer_mean(1) - layer_mean(8)) / (7 * g.dy) - kRho * kGravity;
    const double expected = ergun_gradient(kEps, kDiameter, kRho, kMu, kU);
    std::printf("[ report ] packed bed in a 7 x 7 cylinder: gradient %.6f Pa/m, Ergun %.6f Pa/m, relative error %.2e\n",
                measured, expected, measured / expected - 1.0);
    EXPECT_NEAR(measured / expected, 1.0, 1e-6);
}

// A voidage varying in x, y, z and time in the cylinder (a dip moving up and to the front), moving solids.
struct BubblingCylinder : Cylinder {
    std::vector<double> beta, vx, vy, vz, inlet;
    explicit BubblingCylinder(double min_fraction = 0.0) : Cylinder(8, 10, 0.1, min_fraction) {
        const std::size_t n = g.cell_count();
        beta.assign(n, 0.0);
        vx.assign(n, 0.001);
        vy.assign(n, -0.002);
        vz.assign(n, 0.0015);
        inlet = cylinder_inlet(g, open, kD, 0.08);
    }
    void set_voidage(GasFields3d& f, int step) {
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const double x = (i + 0.5) / g.nx, y = (j + 0.5) / g.ny, z = (k + 0.5) / g.nz;
                    const double yc = 0.3 + 0.01 * step, zc = 0.4 + 0.005 * step;
                    const double r2 = (x - 0.5) * (x - 0.5) + (y - yc) * (y - yc) + (z - zc) * (z - zc);
                    const double e = y > 0.8 ? 1.0 : 0.45 + 0.5 * std::exp(-r2 / 0.03);
                    const int c = g.cell(i, j, k);
                    f.voidage[c] = open.cell[c] > 0.0 ? e : 1.0;
                    beta[c] = f.voidage[c] < 1.0 ? ergun_beta(e, 0.2, kRho, kMu, kDiameter) : 0.0;
                }
    }
};

TEST(CutCells3d, GasVolumeBalanceInACylinderClosesEveryStep) {
    for (double min_fraction : {0.0, 0.2}) {
        BubblingCylinder b(min_fraction);
        SimpleSolver3d solver(b.g, kRho, tight());
        solver.set_open_fractions(b.open);
        GasFields3d f = GasFields3d::for_grid(b.g, 1.0);
        b.set_voidage(f, 0);
        solver.initialise_hydrostatic(f, b.inlet, 900.0);
        double worst = 0.0, worst_storage = 0.0, max_w = 0.0;
        for (int s = 1; s <= 30; ++s) {
            const std::vector<double> eps_old = f.voidage;
            b.set_voidage(f, s);
            const GasStepReport3d r = solver.step(f, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
            ASSERT_TRUE(r.converged) << "step " << s;
            // independently of the report: the plate's flow in, the top's out, the open volume's storage
            // relative to the solver's flow scale Q_ref = Q_in + sum |phi V deps/dt| (its residual's)
            double storage = 0.0, storage_abs = 0.0;
            for (std::size_t c = 0; c < eps_old.size(); ++c) {
                const double d = b.open.cell[c] * b.g.cell_volume() * (f.voidage[c] - eps_old[c]) / 5e-5;
                storage += d;
                storage_abs += std::fabs(d);
            }
            const double q_in = 0.08 * 0.25 * kPi * kD * kD;
            const double imbalance = (q_in - b.outflow(f) - storage) / (q_in + storage_abs);
            worst = std::max(worst, std::fabs(imbalance));
            worst_storage = std::max(worst_storage, std::fabs(storage / q_in));
            EXPECT_LT(std::fabs(imbalance), 1e-12) << "step " << s;
            EXPECT_NEAR(r.mass_in / q_in, 1.0, 1e-13);
            for (const double w : f.uz) max_w = std::max(max_w, std::fabs(w));
        }
        const int open_columns = int(std::count_if(b.open.cell.begin(), b.open.cell.end(), [](double phi) { return phi > 0.0; })) / b.g.ny;
        std::printf("[ report ] gas volume balance in an 8 x 8 cylinder (%d open columns, slivers < %.2f blocked): worst |in - out - "
                    "storage| / Q_ref %.2e (storage up to %.2f of in), max |w| %.2e m/s\n",
                    open_columns, min_fraction, worst, worst_storage, max_w);
        EXPECT_GT(worst_storage, 0.01);
        EXPECT_GT(max_w, 1e-6);
    }
}

TEST(CutCells3d, AllOnesFractionsGiveTheBoxsBits) {
    BubblingCylinder b;  // its grid and problem, as a box
    OpenFractions3d ones{std::vector<double>(b.g.cell_count(), 1.0), std::vector<double>(b.g.face_x_count(), 1.0),
                         std::vector<double>(b.g.face_y_count(), 1.0), std::vector<double>(b.g.face_z_count(), 1.0)};
    SimpleSolver3d box(b.g, kRho), cut(b.g, kRho);
    cut.set_open_fractions(ones);
    GasFields3d f1 = GasFields3d::for_grid(b.g, 1.0), f2 = f1;
    std::vector<double> inlet(std::size_t(b.g.nx) * b.g.nz, 0.08);
    b.set_voidage(f1, 0);
    b.set_voidage(f2, 0);
    box.initialise_hydrostatic(f1, inlet, 900.0);
    cut.initialise_hydrostatic(f2, inlet, 900.0);
    for (int s = 1; s <= 10; ++s) {
        b.set_voidage(f1, s);
        b.set_voidage(f2, s);
        const GasStepReport3d r1 = box.step(f1, b.beta, b.vx, b.vy, b.vz, inlet, 5e-5);
        const GasStepReport3d r2 = cut.step(f2, b.beta, b.vx, b.vy, b.vz, inlet, 5e-5);
        EXPECT_EQ(r1.linear_iterations, r2.linear_iterations);
        EXPECT_EQ(r1.relative_mass_imbalance, r2.relative_mass_imbalance);
    }
    EXPECT_TRUE(f1.pressure == f2.pressure);
    EXPECT_TRUE(f1.ux == f2.ux);
    EXPECT_TRUE(f1.uy == f2.uy);
    EXPECT_TRUE(f1.uz == f2.uz);
}

// The bubbling cylinder's gas flow step by step (eps^n kept in eps_old) for the energy tests; `cut` false:
// the same problem run as a box without fractions.
struct BubblingFlow : BubblingCylinder {
    SimpleSolver3d gas;
    GasFields3d fields;
    std::vector<double> eps_old, a, b_exchange;
    explicit BubblingFlow(bool cut = true)
        : gas(g, kRho, tight()), fields(GasFields3d::for_grid(g, 1.0)), a(g.cell_count()), b_exchange(g.cell_count()) {
        if (cut) gas.set_open_fractions(open);
        set_voidage(fields, 0);
        gas.initialise_hydrostatic(fields, inlet, 900.0);
    }
    void advance(int step) {
        eps_old = fields.voidage;
        set_voidage(fields, step);
        ASSERT_TRUE(gas.step(fields, beta, vx, vy, vz, inlet, 5e-5).converged) << "step " << step;
        for (int k = 0; k < g.nz; ++k)  // (1 - eps) V / V_p particles per cell at T_p(x, y, z), 30 h S each
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const int c = g.cell(i, j, k);
                    const double particles = open.cell[c] * (1.0 - fields.voidage[c]) * g.cell_volume() /
                                             (kPi * kDiameter * kDiameter * kDiameter / 6);
                    b_exchange[c] = 30.0 * particles * 1.38e-3;
                    a[c] = b_exchange[c] * (350.0 + 150.0 * i * g.dx - 80.0 * k * g.dz);
                }
    }
};

TEST(CutCells3d, UniformGasTemperatureInACylinderStaysUniform) {
    constexpr double kT0 = 343.0;
    BubblingFlow bed;
    GasEnergySolver3d energy(bed.g, kRho, 1.67e3);
    energy.set_open_fractions(bed.open);
    const std::size_t n = bed.g.cell_count();
    std::vector<double> t(n, kT0), a(n), zero(n, 0.0);
    double worst = 0.0, residual = 0.0;
    for (int s = 1; s <= 30; ++s) {
        bed.advance(s);
        for (std::size_t c = 0; c < n; ++c) a[c] = bed.b_exchange[c] * kT0;
        const GasEnergyReport r = energy.step(bed.fields, bed.eps_old, t, a, bed.b_exchange, bed.inlet, kT0, 5e-5);
        residual = std::max(residual, r.continuity_residual);
        for (const double x : t) worst = std::max(worst, std::fabs(x - kT0));
    }
    std::printf("[ report ] uniform T in a cylinder: max |T - T0| %.3g K over 30 steps, continuity residual %.2e\n",
                worst, residual);
    EXPECT_EQ(worst, 0.0);
    EXPECT_LT(residual, 1e-12);
}

TEST(CutCells3d, GasEnergyBalanceInACylinderCloses) {
    constexpr double kT0 = 343.0, kTin = 330.0, kDt = 5e-5;
    for (ExchangeTreatment treatment : {ExchangeTreatment::explicit_gas, ExchangeTreatment::semi_implicit}) {
        BubblingFlow bed;
        const StaggeredGrid3d& g = bed.g;
        GasEnergySettings settings;
        settings.exchange = treatment;
        GasEnergySolver3d energy(g, kRho, 1.67e3, settings);
        energy.set_open_fractions(bed.open);
        std::vector<double> t(g.cell_count());
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i)
                    t[g.cell(i, j, k)] = (i > 1 && i < 6 && j > 2 && j < 7 && k > 0 && k < 5) ? 370.0 : kT0;
        auto content = [&] {  // J: rho c sum phi V eps T over the open cells
            double e = 0.0;
            for (std::size_t c = 0; c < t.size(); ++c)
                e += 1.67e3 * kRho * bed.open.cell[c] * g.cell_volume() * bed.fields.voidage[c] * t[c];
            return e;
        };
        const double e_start = content();
        double sum_in = 0, sum_out = 0, sum_ex = 0, sum_def = 0, sum_stored = 0, scale = 0, worst_rel = 0;
        for (int s = 1; s <= 30; ++s) {
            bed.advance(s);
            const GasEnergyReport r = energy.step(bed.fields, bed.eps_old, t, bed.a, bed.b_exchange, bed.inlet, kTin, kDt);
            const double step_scale = std::abs(r.energy_in) + std::abs(r.energy_out) + std::abs(r.exchange);
            worst_rel = std::max(worst_rel, std::abs(r.imbalance) / step_scale);
            // the inflow is the plate's: rho c U pi R^2 T_in
            EXPECT_NEAR(r.energy_in / (kRho * 1.67e3 * 0.08 * 0.25 * kPi * kD * kD * kTin), 1.0, 1e-12);
            sum_in += r.energy_in * kDt;
            sum_out += r.energy_out * kDt;
            sum_ex += r.exchange * kDt;
            sum_def += r.continuity_defect * kDt;
            sum_stored += r.stored_change * kDt;
            scale += step_scale * kDt;
        }
        for (std::size_t c = 0; c < t.size(); ++c)
            if (bed.open.cell[c] == 0.0) {
                EXPECT_EQ(t[c], kTin);
            }
        const double e_end = content();
        std::printf("[ report ] cylinder energy balance, %s: in %.6g J, out %.6g J, exchange %.6g J, stored %.6g J; "
                    "worst step |imbalance|/scale %.3g, (content change - stored)/scale %.3g\n",
                    treatment == ExchangeTreatment::explicit_gas ? "explicit" : "semi-implicit", sum_in, sum_out,
                    sum_ex, sum_stored, worst_rel, (e_end - e_start - sum_stored) / scale);
        EXPECT_LT(worst_rel, 1e-12);
        EXPECT_NEAR(sum_stored, sum_in - sum_out + sum_ex + sum_def, 1e-12 * scale);
        EXPECT_NEAR(e_end - e_start, sum_stored, 1e-9 * scale);
        EXPECT_GT(std::abs(sum_ex), 1e-3 * scale);
    }
}

TEST(CutCells3d, AllOnesFractionsGiveTheBoxsEnergyBits) {
    BubblingFlow bed(false);  // the cylinder's problem as a box: no fractions in the flow
    const StaggeredGrid3d& g = bed.g;
    OpenFractions3d ones{std::vector<double>(g.cell_count(), 1.0), std::vector<double>(g.face_x_count(), 1.0),
                         std::vector<double>(g.face_y_count(), 1.0), std::vector<double>(g.face_z_count(), 1.0)};
    GasEnergySolver3d box(g, kRho, 1.67e3), cut(g, kRho, 1.67e3);
    cut.set_open_fractions(ones);
    std::vector<double> t1(g.cell_count()), inlet(std::size_t(g.nx) * g.nz, 0.08);
    for (std::size_t c = 0; c < t1.size(); ++c) t1[c] = 330.0 + double(c % 17);
    std::vector<double> t2 = t1;
    bed.inlet = inlet;
    for (int s = 1; s <= 10; ++s) {
        bed.advance(s);
        const GasEnergyReport r1 = box.step(bed.fields, bed.eps_old, t1, bed.a, bed.b_exchange, inlet, 320.0, 5e-5);
        const GasEnergyReport r2 = cut.step(bed.fields, bed.eps_old, t2, bed.a, bed.b_exchange, inlet, 320.0, 5e-5);
        EXPECT_EQ(r1.imbalance, r2.imbalance);
        EXPECT_EQ(r1.outlet_temperature, r2.outlet_temperature);
    }
    EXPECT_TRUE(t1 == t2);
}

// Spheres along the cylinder's wall pressed 20 % of their radius past it (a soft contact) at 97 angles and
// 5 heights, and 300 inside; radius 2 mm on a 20 x 6 x 20 grid of 5 mm cells.
Particles wall_spheres(const StaggeredGrid3d& g, double r) {
    Particles p;
    p.dimension = 3;
    std::vector<std::array<double, 3>> at;
    for (int q = 0; q < 97; ++q)
        for (int h = 0; h < 5; ++h) {
            const double angle = 2.0 * kPi * q / 97.0, d = 0.5 * kD - 0.8 * r;
            at.push_back({0.5 * kD + d * std::cos(angle), (h + 0.5) * g.height() / 5, 0.5 * kD + d * std::sin(angle)});
        }
    for (int q = 0; q < 300; ++q) {  // inside, on a spiral
        const double rad = 0.4 * kD * std::sqrt((q + 0.5) / 300.0), angle = 2.4 * q;
        at.push_back({0.5 * kD + rad * std::cos(angle), g.height() * (q % 50 + 0.5) / 50.0, 0.5 * kD + rad * std::sin(angle)});
    }
    std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) { return a[1] < b[1]; });  // by height, as the DEM
    p.resize(at.size());
    for (std::size_t l = 0; l < at.size(); ++l) {
        p.x[l] = at[l][0];
        p.y[l] = at[l][1];
        p.z[l] = at[l][2];
        p.vx[l] = 0.01;
        p.vy[l] = -0.02 + 0.001 * double(l % 7);
        p.vz[l] = 0.005;
        p.set_sphere(l, r, 900.0);
    }
    return p;
}

TEST(CutCells3d, TheCouplingKeepsTheSolidVolumeOfSpheresReachingIntoBlockedCells) {
  for (double min_fraction : {0.0, 0.1}) {
    constexpr double kR = 2e-3;
    Cylinder cyl(20, 6, 0.03, min_fraction);
    const StaggeredGrid3d& g = cyl.g;
    const Particles p = wall_spheres(g, kR);
    const double v_p = 4.0 / 3.0 * kPi * kR * kR * kR, total = double(p.size()) * v_p;
    // the box's split puts some of their volume in blocked cells
    std::vector<double> plain(g.cell_count(), 0.0);
    for (std::size_t l = 0; l < p.size(); ++l) add_sphere_volume(p.x[l], p.y[l], p.z[l], kR, 1.0, g, plain);
    double in_blocked = 0.0;
    for (std::size_t c = 0; c < plain.size(); ++c)
        if (cyl.open.cell[c] == 0.0) in_blocked += plain[c];
    GasParticleCoupling3d coupling(g, CouplingProperties{kRho, kMu, 2 * kR, DragLaw::gidaspow, 0.2, 1}, p.size());
    coupling.set_open_fractions(cyl.open);
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    coupling.deposit(p, f);
    double sum = 0.0, worst_eps = 0.0;
    for (std::size_t c = 0; c < g.cell_count(); ++c) {
        const double vs = coupling.solid_volume()[c], phi = cyl.open.cell[c];
        sum += vs;
        if (phi == 0.0) {
            EXPECT_EQ(vs, 0.0);
            EXPECT_EQ(f.voidage[c], 1.0);
        } else {
            worst_eps = std::max(worst_eps, std::fabs(f.voidage[c] - std::max(0.2, 1.0 - vs / (phi * g.cell_volume()))));
        }
    }
    std::printf("[ report ] %zu spheres, %.2e of their volume in blocked cells moved: total solid / particles' "
                "volume - 1 = %.1e\n",
                p.size(), in_blocked / total, sum / total - 1.0);
    EXPECT_GT(in_blocked, 1e-4 * total);  // the case is exercised
    EXPECT_NEAR(sum / total, 1.0, 1e-12);
    EXPECT_LT(worst_eps, 1e-15);
    const int overfull = first_cell_without_voidage(coupling.solid_volume(), g, cyl.open);
    std::printf("[ report ] cells under %.2f open blocked: first cell with more solid than its open part: %d "
                "(phi %.3f)\n", min_fraction, overfull, overfull < 0 ? 0.0 : cyl.open.cell[overfull]);
    if (min_fraction > 0.0) {  // slivers under 10 % blocked: no cell overfull, even with 20 % overlaps at the wall
        EXPECT_EQ(overfull, -1);
    }
    // a sphere fed at the wall: add_exchanged_voidage moves its blocked pieces as the deposit does
    Particles more = p;
    more.resize(p.size() + 1);
    const std::size_t l = p.size();
    more.x[l] = 0.5 * kD + (0.5 * kD - 0.8 * kR) * std::cos(0.25 * kPi);
    more.y[l] = 0.5 * g.height();
    more.z[l] = 0.5 * kD + (0.5 * kD - 0.8 * kR) * std::sin(0.25 * kPi);
    more.set_sphere(l, kR, 900.0);
    std::vector<double> change(g.cell_count(), 0.0), eps = f.voidage;
    add_sphere_volume(more.x[l], more.y[l], more.z[l], kR, 1.0, g, change);
    coupling.add_exchanged_voidage(change, eps);
    GasParticleCoupling3d again(g, CouplingProperties{kRho, kMu, 2 * kR, DragLaw::gidaspow, 0.2, 1}, more.size());
    again.set_open_fractions(cyl.open);
    GasFields3d f2 = GasFields3d::for_grid(g, 1.0);
    again.deposit(more, f2);
    double worst = 0.0;
    for (std::size_t c = 0; c < eps.size(); ++c) worst = std::max(worst, std::fabs(eps[c] - f2.voidage[c]));
    EXPECT_LT(worst, 1e-14);
    // drag and forces: the gas at rest, the particles' drag is the gas's
    coupling.exchange_coefficients(p, f);
    for (std::size_t c = 0; c < g.cell_count(); ++c)
        if (cyl.open.cell[c] == 0.0) {
            EXPECT_EQ(coupling.beta()[c], 0.0);
        }
  }
}

TEST(CutCells3d, InconsistentFractionsAreRefused) {
    Cylinder cyl(8, 2, 0.02);
    SimpleSolver3d solver(cyl.g, kRho);
    OpenFractions3d bad = cyl.open;
    bad.face_x[cyl.g.face_x(1, 0, 0)] = 0.5;  // beside the blocked corner cell (0, 0, 0)
    EXPECT_THROW(solver.set_open_fractions(bad), Error);
    bad = cyl.open;
    bad.cell[3] = 1.5;
    EXPECT_THROW(solver.set_open_fractions(bad), Error);
    bad.cell.pop_back();
    EXPECT_THROW(solver.set_open_fractions(bad), Error);
}

}  // namespace
}  // namespace hotbed
