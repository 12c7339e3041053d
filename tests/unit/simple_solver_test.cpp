// SimpleSolver: the gas phase (A.1)-(A.2) on the staggered grid. Empty column, fixed packed bed against Ergun,
// mass balance with a moving voidage blob, a jet inlet, a very dense cell, warm start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/gas/simple_solver.hpp"

namespace {

using namespace hotbed;

constexpr double kRhoG = 74.84;   // kg/m^3, PP at 3.1 MPa
constexpr double kMuG = 1.0e-5;   // Pa s
constexpr double kDp = 1.0e-3;    // m

struct Column {
    StaggeredGrid grid;
    std::vector<double> beta, vx, vy, inlet;
    explicit Column(int nx, int ny, double width, double height, double inlet_u = 0.0)
        : grid(StaggeredGrid::over_bed(nx, ny, width, height, kDp)),
          beta(grid.cell_count(), 0.0),
          vx(grid.cell_count(), 0.0),
          vy(grid.cell_count(), 0.0),
          inlet(std::size_t(nx), inlet_u) {}
};

// Gidaspow's Ergun-consistent beta, kg/m^3/s, u the interstitial slip speed (m/s).
double ergun_beta(double eps, double u) {
    return 150.0 * (1 - eps) * (1 - eps) * kMuG / (eps * kDp * kDp) + 1.75 * (1 - eps) * kRhoG * std::abs(u) / kDp;
}

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

SimpleSettings with(PressurePreconditioner pc) {
    SimpleSettings s;
    s.preconditioner = pc;
    return s;
}

class SimpleSolverBoth : public ::testing::TestWithParam<PressurePreconditioner> {};

INSTANTIATE_TEST_SUITE_P(Preconditioners, SimpleSolverBoth,
                         ::testing::Values(PressurePreconditioner::frozen_cholesky, PressurePreconditioner::mic0),
                         [](const auto& info) {
                             return info.param == PressurePreconditioner::mic0 ? std::string("mic0")
                                                                               : std::string("frozen_cholesky");
                         });

// Empty column from rest: u_y -> U everywhere, u_x = 0, dp/dy = -rho_g g.
TEST_P(SimpleSolverBoth, EmptyColumnIsUniformAndHydrostatic) {
    const double u_in = 0.2;
    Column col(12, 30, 0.05, 0.12, u_in);
    SimpleSettings settings = with(GetParam());
    settings.continuity_tolerance = 1e-13;
    SimpleSolver solver(col.grid, kRhoG, settings);
    GasFields f = GasFields::for_grid(col.grid, 1.0);  // at rest, p = 0
    GasStepReport rep;
    for (int n = 0; n < 20; ++n) rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1e-3);
    EXPECT_TRUE(rep.converged);
    EXPECT_LT(max_abs(f.ux), 1e-10 * u_in);
    for (double u : f.uy) EXPECT_NEAR(u, u_in, 1e-10 * u_in);
    const auto& g = col.grid;
    const double expected = -kRhoG * kGravity;
    for (int j = 0; j + 1 < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const double dpdy = (f.pressure[g.cell(i, j + 1)] - f.pressure[g.cell(i, j)]) / g.dy;
            EXPECT_NEAR(dpdy, expected, 1e-8 * std::abs(expected)) << i << "," << j;
        }
    // p = 0 on the outlet face: the top cell carries half a cell of gas head.
    EXPECT_NEAR(f.pressure[g.cell(0, g.ny - 1)], kRhoG * kGravity * 0.5 * g.dy, 1e-8 * kRhoG * kGravity * g.dy);
    EXPECT_NEAR(bed_pressure_drop(f, g), kRhoG * kGravity * (g.ny - 1) * g.dy, 1e-6);
    EXPECT_NEAR(bed_pressure_drop_less_gas_head(f, g, kRhoG), 0.0, 1e-6);
    EXPECT_NEAR(rep.mass_out, rep.mass_in, 1e-12 * rep.mass_in);
}

// Fixed packed bed (eps = 0.45 in the lower half, particles at rest), beta from Ergun iterated with the gas
// velocity: the pressure gradient over the packed part less the gas head is Ergun's dp/L.
TEST_P(SimpleSolverBoth, PackedBedPressureDropMatchesErgun) {
    const double u_sup = 0.05, eps_bed = 0.45;
    Column col(10, 40, 0.04, 0.15, u_sup);
    const auto& g = col.grid;
    SimpleSolver solver(g, kRhoG, with(GetParam()));
    GasFields f = GasFields::for_grid(g, 1.0);
    for (int j = 0; j < g.ny / 2; ++j)
        for (int i = 0; i < g.nx; ++i) f.voidage[g.cell(i, j)] = eps_bed;
    solver.initialise_hydrostatic(f, col.inlet);
    for (int n = 0; n < 200; ++n) {
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int c = g.cell(i, j);
                const CellVelocity u = cell_gas_velocity(f, g, i, j);
                col.beta[c] = f.voidage[c] < 1.0 ? ergun_beta(f.voidage[c], std::hypot(u.x, u.y)) : 0.0;
            }
        const GasStepReport rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1e-3);
        ASSERT_TRUE(rep.converged);
        ASSERT_LE(rep.outer_iterations, 2);
    }
    const double e3 = eps_bed * eps_bed * eps_bed;
    const double ergun = 150.0 * (1 - eps_bed) * (1 - eps_bed) * kMuG * u_sup / (e3 * kDp * kDp) +
                         1.75 * (1 - eps_bed) * kRhoG * u_sup * u_sup / (e3 * kDp);  // Pa/m
    const int j1 = 2, j2 = g.ny / 2 - 3;  // inside the packing, away from the distributor and the surface
    for (int i = 0; i < g.nx; ++i) {
        const double length = (j2 - j1) * g.dy;
        const double dp = f.pressure[g.cell(i, j1)] - f.pressure[g.cell(i, j2)];
        const double dp_bed = dp - kRhoG * kGravity * length;
        EXPECT_NEAR(dp_bed / length, ergun, 0.02 * ergun) << "column " << i;
        EXPECT_NEAR(dp_bed / length, ergun, 1e-6 * ergun) << "column " << i;  // in fact exact
    }
    for (int j = 0; j <= g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const int fc = g.face_y(i, j);
            const double eps_f = j == 0 ? f.voidage[g.cell(i, 0)]
                                 : j == g.ny ? f.voidage[g.cell(i, g.ny - 1)]
                                             : 0.5 * (f.voidage[g.cell(i, j - 1)] + f.voidage[g.cell(i, j)]);
            EXPECT_NEAR(eps_f * f.uy[fc], u_sup, 1e-9 * u_sup);
        }
}

// A blob of low voidage moving through the column: every converged step balances the gas volume.
TEST_P(SimpleSolverBoth, MovingBlobConservesMass) {
    Column col(20, 50, 0.08, 0.2, 0.1);
    const auto& g = col.grid;
    SimpleSolver solver(g, kRhoG, with(GetParam()));
    GasFields f = GasFields::for_grid(g, 1.0);
    auto blob = [&](double t) {
        const double x0 = 0.03 + 0.3 * t, y0 = 0.05 + 0.5 * t, r = 0.015;
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy;
                const double w = std::exp(-((x - x0) * (x - x0) + (y - y0) * (y - y0)) / (r * r));
                const int c = g.cell(i, j);
                f.voidage[c] = 1.0 - 0.55 * w;
                col.beta[c] = f.voidage[c] < 0.999 ? ergun_beta(f.voidage[c], 0.1 / f.voidage[c]) : 0.0;
                col.vx[c] = 0.3 * w;
                col.vy[c] = 0.5 * w;
            }
    };
    blob(0.0);
    solver.initialise_hydrostatic(f, col.inlet);
    const double dt = 1e-4;
    for (int n = 1; n <= 400; ++n) {
        blob(n * dt);
        const GasStepReport rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, dt);
        ASSERT_TRUE(rep.converged) << "step " << n;
        ASSERT_LT(std::abs(rep.relative_mass_imbalance), 1e-6) << "step " << n;
        ASSERT_LE(rep.outer_iterations, 2);
        ASSERT_GT(std::abs(rep.mass_accumulation), 0.0);
    }
    EXPECT_LT(max_abs(f.uy), 10.0);
}

// Paper Fig. 9(c)-like jet: 3 centre cells carry the flow; stays finite, conserves mass.
TEST_P(SimpleSolverBoth, JetInletStaysFiniteAndConservesMass) {
    Column col(21, 60, 0.08, 0.22, 0.0);
    const auto& g = col.grid;
    for (int i = 9; i <= 11; ++i) col.inlet[i] = 1.5;
    SimpleSolver solver(g, kRhoG, with(GetParam()));
    GasFields f = GasFields::for_grid(g, 1.0);
    for (int j = 0; j < g.ny / 3; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const int c = g.cell(i, j);
            f.voidage[c] = 0.5;
            col.beta[c] = ergun_beta(0.5, 0.2);
        }
    solver.initialise_hydrostatic(f, col.inlet, 667.0);
    for (int n = 0; n < 1000; ++n) {
        const GasStepReport rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1e-4);
        ASSERT_TRUE(rep.converged) << "step " << n;
        ASSERT_LT(std::abs(rep.relative_mass_imbalance), 1e-6) << "step " << n;
    }
    for (double u : f.ux) ASSERT_TRUE(std::isfinite(u));
    EXPECT_LT(max_abs(f.ux), 5.0);
    EXPECT_LT(max_abs(f.uy), 10.0);
    // The jet spreads: above the bed the outflow is spread over more than the 3 jet columns.
    EXPECT_GT(f.uy[g.face_y(5, g.ny)], 0.0);
}

// One very dense cell with a huge beta (beta dt/(rho eps) ~ 1e5) moving with the particles: stable, the gas in
// it follows the particles, and the rest of the flow goes around it.
TEST_P(SimpleSolverBoth, VeryDenseCellIsStable) {
    Column col(10, 20, 0.04, 0.08, 0.1);
    const auto& g = col.grid;
    SimpleSolver solver(g, kRhoG, with(GetParam()));
    GasFields f = GasFields::for_grid(g, 1.0);
    const int dense = g.cell(4, 5);
    f.voidage[dense] = 0.36;
    col.beta[dense] = 1e9;
    col.vx[dense] = 0.05;
    solver.initialise_hydrostatic(f, col.inlet);
    GasStepReport rep;
    for (int n = 0; n < 300; ++n) {
        rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1e-3);
        ASSERT_TRUE(rep.converged) << "step " << n;
        ASSERT_LT(std::abs(rep.relative_mass_imbalance), 1e-6);
    }
    EXPECT_LT(max_abs(f.uy), 1.0);
    EXPECT_LT(max_abs(f.ux), 1.0);
    // The faces of the dense cell carry the particle velocity (face beta = (1e9 + 0)/2).
    EXPECT_NEAR(f.uy[g.face_y(4, 5)], 0.0, 2e-3);
    EXPECT_NEAR(f.uy[g.face_y(4, 6)], 0.0, 2e-3);
}

// Warm start: the second step from the converged state needs no or fewer PCG iterations than a cold one.
TEST(SimpleSolver, WarmStartNeedsFewerIterations) {
    Column col(41, 105, 0.154, 0.3825, 0.156);
    const auto& g = col.grid;
    SimpleSettings s = with(PressurePreconditioner::mic0);
    SimpleSolver solver(g, kRhoG, s);
    GasFields f = GasFields::for_grid(g, 1.0);
    for (int j = 0; j < g.ny / 3; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const int c = g.cell(i, j);
            f.voidage[c] = 0.45 + 0.1 * ((i * 7 + j * 3) % 5) / 5.0;
            col.beta[c] = ergun_beta(f.voidage[c], 0.156 / f.voidage[c]);
        }
    solver.initialise_hydrostatic(f, col.inlet);
    for (int n = 0; n < 5; ++n) ASSERT_TRUE(solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1.3e-5).converged);
    const GasStepReport warm = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1.3e-5);
    std::fill(f.pressure.begin(), f.pressure.end(), 0.0);  // cold: forget the pressure
    const GasStepReport cold = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1.3e-5);
    EXPECT_TRUE(cold.converged);
    EXPECT_TRUE(warm.converged);
    EXPECT_LT(warm.linear_iterations, cold.linear_iterations);
    EXPECT_GT(cold.linear_iterations, 10);
    EXPECT_LE(cold.outer_iterations, 2);
}

// The frozen factor is renewed when the iterations spent beyond the fewest since the last factor add up to
// refactor_cost_iterations: on a bed whose voidage drifts step by step, a cheap factor is renewed more
// often (fewer iterations per step), a dear one less often, and the steps converge either way.
TEST(SimpleSolver, FrozenFactorIsRenewedWhenTheExtraIterationsPayForIt) {
    auto run = [](double cost, double& iterations_per_step) {
        Column col(41, 105, 0.154, 0.3825, 0.156);
        const auto& g = col.grid;
        SimpleSettings s = with(PressurePreconditioner::frozen_cholesky);
        s.refactor_cost_iterations = cost;
        s.refactor_iterations = 1000;  // only the amortisation rule
        SimpleSolver solver(g, kRhoG, s);
        GasFields f = GasFields::for_grid(g, 1.0);
        auto set_bed = [&](int n) {  // a voidage pattern that moves slowly across the bottom third
            for (int j = 0; j < g.ny / 3; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const int c = g.cell(i, j);
                    f.voidage[c] = 0.5 + 0.1 * std::sin(0.3 * i + 0.2 * j + 0.01 * n);
                    col.beta[c] = ergun_beta(f.voidage[c], 0.156 / f.voidage[c]);
                }
        };
        set_bed(0);
        f.voidage_old = f.voidage;
        solver.initialise_hydrostatic(f, col.inlet);
        const int steps = 60;
        long iterations = 0;
        for (int n = 1; n <= steps; ++n) {
            set_bed(n);
            const GasStepReport rep = solver.step(f, col.beta, col.vx, col.vy, col.inlet, 1e-3);
            EXPECT_TRUE(rep.converged) << "step " << n;
            iterations += rep.linear_iterations;
        }
        iterations_per_step = double(iterations) / steps;
        return solver.factorizations();
    };
    double its_cheap = 0, its_dear = 0;
    const std::int64_t cheap = run(2.0, its_cheap), dear = run(50.0, its_dear);
    EXPECT_GT(cheap, dear);  // 28 and 3 factors, 2.2 and 3.8 iterations a step when written
    EXPECT_GE(dear, 1);
    EXPECT_LT(its_cheap, its_dear);
}

TEST(SimpleSolver, RejectsWrongSizes) {
    Column col(4, 6, 0.01, 0.02, 0.1);
    SimpleSolver solver(col.grid, kRhoG);
    GasFields f = GasFields::for_grid(col.grid, 1.0);
    std::vector<double> short_inlet(3, 0.1);
    EXPECT_THROW(solver.step(f, col.beta, col.vx, col.vy, short_inlet, 1e-4), Error);
    EXPECT_THROW(solver.step(f, col.beta, col.vx, col.vy, col.inlet, 0.0), Error);
}

}  // namespace
