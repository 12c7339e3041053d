// The 3-D SIMPLE solver of the gas (gas/simple_solver_3d.hpp, issue 27 item 1): a flow uniform in z equals the
// 2-D solver's on the same x-y grid (a packed bed, and a voidage varying in x, y and time), a fixed packed bed
// in a 3-D box gives Ergun's pressure drop, the gas volume balance closes every step, and a pressure solve
// that does not converge is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"

namespace hotbed {
namespace {

constexpr double kRho = 74.84, kMu = 1e-5, kDiameter = 1e-3;  // PP's gas at 3.1 MPa (Table 2), 1 mm particles

// Both solvers with tight linear tolerances: the continuity residual to 1e-13 of the flow, the 2-D PCG and
// the 3-D CG (hypre) with it.
SimpleSettings tight_2d() {
    SimpleSettings s;
    s.continuity_tolerance = 1e-13;
    s.max_linear_iterations = 2000;
    s.preconditioner = PressurePreconditioner::mic0;
    return s;
}
SimpleSettings3d tight_3d() {
    SimpleSettings3d s;
    s.continuity_tolerance = 1e-13;
    s.pressure.tolerance = 1e-14;
    s.pressure.max_iterations = 500;
    return s;
}

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::fabs(x));
    return m;
}

// A problem given on the x-y grid (per 2-D cell): voidage eps(i, j, step), drag coefficient from Ergun at the
// inlet's interstitial velocity, solid velocities, and an inlet per column.
struct Problem2d {
    int nx, ny;
    double width, height, depth;
    double (*voidage)(int i, int j, int step, int nx, int ny);
    double (*inlet)(int i, int nx);
    double solid_vx, solid_vy;
};

struct Differences {
    double p = 0.0, u = 0.0, w = 0.0;  // max |3-D - 2-D| / max |2-D| (p; u_x and u_y together), max |u_z| / max |u_y|
};

// Runs both solvers `steps` steps of dt on the problem, the 3-D one with nz identical layers; returns the
// largest relative differences over all steps and layers.
Differences z_uniform_against_2d(const Problem2d& pb, int nz, int steps, double dt) {
    const StaggeredGrid g2 = StaggeredGrid::over_bed(pb.nx, pb.ny, pb.width, pb.height, pb.depth);
    const StaggeredGrid3d g3 = StaggeredGrid3d::over_bed(pb.nx, pb.ny, nz, pb.width, pb.height, pb.depth);
    SimpleSolver s2(g2, kRho, tight_2d());
    SimpleSolver3d s3(g3, kRho, tight_3d());
    GasFields f2 = GasFields::for_grid(g2, 1.0);
    GasFields3d f3 = GasFields3d::for_grid(g3, 1.0);
    const std::size_t n2 = g2.cell_count(), n3 = g3.cell_count();
    std::vector<double> beta2(n2), vx2(n2, pb.solid_vx), vy2(n2, pb.solid_vy), inlet2(std::size_t(pb.nx));
    std::vector<double> beta3(n3), vx3(n3, pb.solid_vx), vy3(n3, pb.solid_vy), vz3(n3, 0.0);
    std::vector<double> inlet3(std::size_t(pb.nx) * nz);
    for (int i = 0; i < pb.nx; ++i) {
        inlet2[i] = pb.inlet(i, pb.nx);
        for (int k = 0; k < nz; ++k) inlet3[i + pb.nx * k] = inlet2[i];
    }
    auto set_voidage = [&](int step) {
        for (int j = 0; j < pb.ny; ++j)
            for (int i = 0; i < pb.nx; ++i) {
                const double e = pb.voidage(i, j, step, pb.nx, pb.ny);
                const double b = e < 1.0 ? ergun_beta(e, inlet2[i] / e, kRho, kMu, kDiameter) : 0.0;
                f2.voidage[g2.cell(i, j)] = e;
                beta2[g2.cell(i, j)] = b;
                for (int k = 0; k < nz; ++k) {
                    f3.voidage[g3.cell(i, j, k)] = e;
                    beta3[g3.cell(i, j, k)] = b;
                }
            }
    };
    set_voidage(0);
    s2.initialise_hydrostatic(f2, inlet2, 900.0);
    s3.initialise_hydrostatic(f3, inlet3, 900.0);
    Differences d;
    for (int s = 1; s <= steps; ++s) {
        set_voidage(s);
        const GasStepReport r2 = s2.step(f2, beta2, vx2, vy2, inlet2, dt);
        const GasStepReport3d r3 = s3.step(f3, beta3, vx3, vy3, vz3, inlet3, dt);
        EXPECT_TRUE(r2.converged) << "2-D step " << s;
        EXPECT_TRUE(r3.converged) << "3-D step " << s;
        EXPECT_TRUE(r3.pressure_converged) << "3-D step " << s;
        const double p_scale = max_abs(f2.pressure), u_scale = std::max(max_abs(f2.ux), max_abs(f2.uy));
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < pb.ny; ++j)
                for (int i = 0; i <= pb.nx; ++i) {
                    if (i < pb.nx) {
                        d.p = std::max(d.p, std::fabs(f3.pressure[g3.cell(i, j, k)] - f2.pressure[g2.cell(i, j)]) / p_scale);
                        d.u = std::max(d.u, std::fabs(f3.uy[g3.face_y(i, j + 1, k)] - f2.uy[g2.face_y(i, j + 1)]) / u_scale);
                    }
                    d.u = std::max(d.u, std::fabs(f3.ux[g3.face_x(i, j, k)] - f2.ux[g2.face_x(i, j)]) / u_scale);
                }
        d.w = std::max(d.w, max_abs(f3.uz) / u_scale);
    }
    return d;
}

TEST(SimpleSolver3d, ZUniformPackedBedEqualsTheTwoDimensionalSolver) {
    // A packed bed (eps = 0.4) in the lower half of a 6 x 16 grid, the freeboard above; nz = 3 and nz = 4
    // layers of the same voidage and inlet, slip front and back walls: every layer is the 2-D result.
    Problem2d pb{6, 16, 6e-3, 16e-3, 3e-3,
                 [](int, int j, int, int, int ny) { return j < ny / 2 ? 0.4 : 1.0; },
                 [](int, int) { return 0.1; }, 0.0, 0.0};
    for (int nz : {3, 4}) {
        const Differences d = z_uniform_against_2d(pb, nz, 40, 1e-4);
        std::printf("[ report ] z-uniform packed bed, nz %d: max rel. difference p %.2e, u %.2e; max |w|/|u| %.2e\n",
                    nz, d.p, d.u, d.w);
        EXPECT_LT(d.p, 1e-10);
        EXPECT_LT(d.u, 1e-10);
        EXPECT_LT(d.w, 1e-13);
    }
}

TEST(SimpleSolver3d, ZUniformVaryingVoidageEqualsTheTwoDimensionalSolver) {
    // A voidage that varies in x and y and moves up in time (a bubble-like dip from 0.45 to 0.95), an inlet
    // that varies along x, moving solids: u_x, convection and storage all act; every layer is the 2-D result.
    Problem2d pb{8, 12, 8e-3, 12e-3, 2e-3,
                 [](int i, int j, int step, int nx, int ny) {
                     const double x = (i + 0.5) / nx, y = (j + 0.5) / ny, yc = 0.3 + 0.01 * step;
                     const double r2 = (x - 0.4) * (x - 0.4) + (y - yc) * (y - yc);
                     return y > 0.8 ? 1.0 : 0.45 + 0.5 * std::exp(-r2 / 0.02);
                 },
                 [](int i, int nx) { return 0.05 + 0.1 * (i + 0.5) / nx; }, 0.002, -0.003};
    for (int nz : {3, 4}) {
        const Differences d = z_uniform_against_2d(pb, nz, 30, 5e-5);
        std::printf("[ report ] z-uniform varying voidage, nz %d: max rel. difference p %.2e, u %.2e; max |w|/|u| %.2e\n",
                    nz, d.p, d.u, d.w);
        EXPECT_LT(d.p, 1e-10);
        EXPECT_LT(d.u, 1e-10);
        EXPECT_LT(d.w, 1e-13);
    }
}

TEST(SimpleSolver3d, UniformFlowThroughAnEmptyBoxKeepsThePlugFlowAndTheGasHead) {
    // eps = 1, no drag, a uniform inlet: the plug flow u_y = U stays (its convection balances through every
    // control volume), u_x = u_z = 0, and the pressure is the gas's own head rho_g g (H - y) at the cell centres.
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(5, 8, 4, 5e-3, 8e-3, 4e-3);
    SimpleSolver3d solver(g, kRho, tight_3d());
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    const std::size_t n = g.cell_count();
    constexpr double kU = 0.3;
    std::vector<double> zeros(n, 0.0), inlet(std::size_t(g.nx) * g.nz, kU);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 20; ++s) ASSERT_TRUE(solver.step(f, zeros, zeros, zeros, zeros, inlet, 1e-4).converged);
    double dp = 0.0, du = 0.0;
    const double head = kRho * kGravity * g.height();
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double y = (j + 0.5) * g.dy;
                dp = std::max(dp, std::fabs(f.pressure[g.cell(i, j, k)] - kRho * kGravity * (g.height() - y)) / head);
                du = std::max(du, std::fabs(f.uy[g.face_y(i, j + 1, k)] - kU) / kU);
            }
    std::printf("[ report ] plug flow in an empty box: max rel. error p %.2e, u_y %.2e; max |u_x| %.1e, |u_z| %.1e\n",
                dp, du, max_abs(f.ux), max_abs(f.uz));
    EXPECT_LT(dp, 1e-12);
    EXPECT_LT(du, 1e-12);
    EXPECT_LT(max_abs(f.ux), 1e-12 * kU);
    EXPECT_LT(max_abs(f.uz), 1e-12 * kU);
}

double ergun_gradient(double eps, double d, double rho, double mu, double u) {
    return 150 * (1 - eps) * (1 - eps) * mu * u / (eps * eps * eps * d * d) +
           1.75 * (1 - eps) * rho * u * u / (eps * eps * eps * d);
}

TEST(SimpleSolver3d, FixedPackedBedInABoxGivesErgun) {
    // A packed bed (eps = 0.4, 1 mm spheres) in the lower 10 of 20 layers of a 4 x 20 x 4 box, 0.1 m/s
    // superficial; the drag coefficient of each cell from Ergun at its own gas velocity (the gidaspow law of the
    // 2-D test's packed bed, tests/verification/gas_coupling_test.cpp). At steady state the pressure gradient
    // inside the bed less the gas head is Ergun's.
    constexpr int kNx = 4, kNy = 20, kNz = 4, kRows = 10;
    constexpr double kEps = 0.4, kU = 0.1;
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(kNx, kNy, kNz, 16e-3, 80e-3, 16e-3);
    SimpleSolver3d solver(g, kRho, tight_3d());
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    const std::size_t n = g.cell_count();
    for (int k = 0; k < kNz; ++k)
        for (int j = 0; j < kRows; ++j)
            for (int i = 0; i < kNx; ++i) f.voidage[g.cell(i, j, k)] = kEps;
    std::vector<double> beta(n, 0.0), zeros(n, 0.0), inlet(std::size_t(kNx) * kNz, kU);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 400; ++s) {
        for (int k = 0; k < kNz; ++k)
            for (int j = 0; j < kRows; ++j)
                for (int i = 0; i < kNx; ++i) {
                    const double uy = 0.5 * (f.uy[g.face_y(i, j, k)] + f.uy[g.face_y(i, j + 1, k)]);
                    const double ux = 0.5 * (f.ux[g.face_x(i, j, k)] + f.ux[g.face_x(i + 1, j, k)]);
                    const double uz = 0.5 * (f.uz[g.face_z(i, j, k)] + f.uz[g.face_z(i, j, k + 1)]);
                    beta[g.cell(i, j, k)] = ergun_beta(kEps, std::sqrt(ux * ux + uy * uy + uz * uz), kRho, kMu, kDiameter);
                }
        const GasStepReport3d r = solver.step(f, beta, zeros, zeros, zeros, inlet, 1e-4);
        ASSERT_TRUE(r.converged) << "step " << s;
    }
    auto layer_mean = [&](int j) {
        double sum = 0;
        for (int k = 0; k < kNz; ++k)
            for (int i = 0; i < kNx; ++i) sum += f.pressure[g.cell(i, j, k)];
        return sum / (kNx * kNz);
    };
    const double measured = (layer_mean(1) - layer_mean(8)) / (7 * g.dy) - kRho * kGravity;
    const double expected = ergun_gradient(kEps, kDiameter, kRho, kMu, kU);
    std::printf("[ report ] 3-D packed bed: gradient %.2f Pa/m, Ergun %.2f Pa/m, relative error %.2e\n", measured,
                expected, measured / expected - 1.0);
    EXPECT_NEAR(measured, expected, 0.01 * expected);
}

// A 3-D problem varying in x, y, z and time: a dip of the voidage moving up and to the front, an inlet varying
// in x and z, moving solids.
struct Bubbling3d {
    StaggeredGrid3d g = StaggeredGrid3d::over_bed(6, 10, 5, 6e-3, 10e-3, 5e-3);
    std::vector<double> beta, vx, vy, vz, inlet;
    Bubbling3d() {
        const std::size_t n = g.cell_count();
        beta.assign(n, 0.0);
        vx.assign(n, 0.001);
        vy.assign(n, -0.002);
        vz.assign(n, 0.0015);
        inlet.resize(std::size_t(g.nx) * g.nz);
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i) inlet[i + g.nx * k] = 0.06 + 0.05 * ((i + 0.5) / g.nx) * ((k + 1.0) / g.nz);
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
                    f.voidage[c] = e;
                    beta[c] = e < 1.0 ? ergun_beta(e, 0.2, kRho, kMu, kDiameter) : 0.0;
                }
    }
};

TEST(SimpleSolver3d, GasVolumeBalanceClosesEveryStep) {
    // inflow - outflow - storage over the whole grid, every step, with the voidage changing in x, y, z and t.
    Bubbling3d b;
    SimpleSolver3d solver(b.g, kRho, tight_3d());
    GasFields3d f = GasFields3d::for_grid(b.g, 1.0);
    b.set_voidage(f, 0);
    solver.initialise_hydrostatic(f, b.inlet, 900.0);
    double worst = 0.0, worst_storage = 0.0;
    for (int s = 1; s <= 30; ++s) {
        b.set_voidage(f, s);
        const GasStepReport3d r = solver.step(f, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
        ASSERT_TRUE(r.converged) << "step " << s;
        worst = std::max(worst, std::fabs(r.relative_mass_imbalance));
        worst_storage = std::max(worst_storage, std::fabs(r.mass_accumulation / r.mass_in));
        EXPECT_LT(std::fabs(r.relative_mass_imbalance), 1e-12) << "step " << s;
    }
    std::printf("[ report ] 3-D gas volume balance: worst |in - out - storage| / in %.2e (storage up to %.2f of in), "
                "max |w| %.3e m/s\n",
                worst, worst_storage, max_abs(f.uz));
    EXPECT_GT(worst_storage, 0.01);  // the storage term is exercised
    EXPECT_GT(max_abs(f.uz), 1e-6);  // and the flow is 3-D
}

TEST(SimpleSolver3d, ReusedPressureSetUpGivesTheSameFlowToTheTolerance) {
    // PFMG's hierarchy kept for 4 later steps (Pressure3dSettings::reuse_setup): every step still converges
    // to the continuity tolerance, the flow is the one with a set-up every step to that tolerance, and the
    // set-ups are fewer.
    Bubbling3d b;
    SimpleSettings3d reuse = tight_3d();
    reuse.pressure.reuse_setup = 4;
    SimpleSolver3d every(b.g, kRho, tight_3d()), kept(b.g, kRho, reuse);
    GasFields3d f1 = GasFields3d::for_grid(b.g, 1.0);
    b.set_voidage(f1, 0);
    every.initialise_hydrostatic(f1, b.inlet, 900.0);
    GasFields3d f2 = f1;
    constexpr int kSteps = 20;
    double du = 0.0;
    int reused = 0;
    for (int s = 1; s <= kSteps; ++s) {
        b.set_voidage(f1, s);
        b.set_voidage(f2, s);
        const GasStepReport3d r1 = every.step(f1, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
        const GasStepReport3d r2 = kept.step(f2, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
        ASSERT_TRUE(r1.converged) << "step " << s;
        ASSERT_TRUE(r2.converged) << "step " << s;
        EXPECT_LT(r2.continuity_residual, reuse.continuity_tolerance) << "step " << s;
        reused += r2.last_pressure.reused ? 1 : 0;
        EXPECT_GT(r1.pressure_solve_seconds, 0.0) << "step " << s;  // the timers of the pressure's parts
        EXPECT_GT(r1.pressure_matrix_seconds, 0.0) << "step " << s;
        const double scale = std::max(max_abs(f1.ux), max_abs(f1.uy));
        for (std::size_t q = 0; q < f1.uy.size(); ++q)
            du = std::max(du, std::fabs(f2.uy[q] - f1.uy[q]) / scale);
        for (std::size_t q = 0; q < f1.ux.size(); ++q)
            du = std::max(du, std::fabs(f2.ux[q] - f1.ux[q]) / scale);
        for (std::size_t q = 0; q < f1.uz.size(); ++q)
            du = std::max(du, std::fabs(f2.uz[q] - f1.uz[q]) / scale);
    }
    std::printf(
        "[ report ] pressure set-up reuse over %d steps: %d set-ups (%d with every step), %d steps "
        "reused; max rel. difference of u %.2e\n",
        kSteps, kept.pressure_solver().setups(), every.pressure_solver().setups(), reused, du);
    EXPECT_LE(kept.pressure_solver().setups(), kSteps / 5 + 2);
    EXPECT_GE(reused, kSteps / 2);
    EXPECT_LT(du, 1e-10);
}

TEST(SimpleSolver3d, ExchangingXAndZExchangesTheVelocities) {
    // The front/back walls are gas walls as the side walls are: the 3-D problem above on its grid turned about
    // y (x and z exchanged, cell (i, j, k) -> (k, j, i), the solids' v_x and v_z exchanged) gives the same
    // pressure and u_y, and u_z where u_x was. It checks the z momentum (A.2) against the x momentum on a flow
    // that varies along all three axes.
    Bubbling3d a;
    Bubbling3d b;
    b.g = StaggeredGrid3d::over_bed(a.g.nz, a.g.ny, a.g.nx, a.g.depth(), a.g.height(), a.g.width());
    std::swap(b.vx, b.vz);
    for (int k = 0; k < a.g.nz; ++k)
        for (int i = 0; i < a.g.nx; ++i) b.inlet[k + b.g.nx * i] = a.inlet[i + a.g.nx * k];
    SimpleSolver3d sa(a.g, kRho, tight_3d()), sb(b.g, kRho, tight_3d());
    GasFields3d fa = GasFields3d::for_grid(a.g, 1.0), fb = GasFields3d::for_grid(b.g, 1.0);
    auto turn = [&](int step) {
        a.set_voidage(fa, step);
        for (int k = 0; k < a.g.nz; ++k)
            for (int j = 0; j < a.g.ny; ++j)
                for (int i = 0; i < a.g.nx; ++i) {
                    fb.voidage[b.g.cell(k, j, i)] = fa.voidage[a.g.cell(i, j, k)];
                    b.beta[b.g.cell(k, j, i)] = a.beta[a.g.cell(i, j, k)];
                }
    };
    turn(0);
    sa.initialise_hydrostatic(fa, a.inlet, 900.0);
    sb.initialise_hydrostatic(fb, b.inlet, 900.0);
    double dp = 0.0, du = 0.0;
    for (int s = 1; s <= 20; ++s) {
        turn(s);
        ASSERT_TRUE(sa.step(fa, a.beta, a.vx, a.vy, a.vz, a.inlet, 5e-5).converged);
        ASSERT_TRUE(sb.step(fb, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5).converged);
        const double p_scale = max_abs(fa.pressure), u_scale = max_abs(fa.uy);
        const StaggeredGrid3d& g = a.g;
        for (int k = 0; k <= g.nz; ++k)
            for (int j = 0; j <= g.ny; ++j)
                for (int i = 0; i <= g.nx; ++i) {
                    const bool in_x = i < g.nx, in_y = j < g.ny, in_z = k < g.nz;
                    if (in_x && in_y && in_z)
                        dp = std::max(dp, std::fabs(fa.pressure[g.cell(i, j, k)] - fb.pressure[b.g.cell(k, j, i)]) / p_scale);
                    if (in_x && in_z)
                        du = std::max(du, std::fabs(fa.uy[g.face_y(i, j, k)] - fb.uy[b.g.face_y(k, j, i)]) / u_scale);
                    if (in_y && in_z)
                        du = std::max(du, std::fabs(fa.ux[g.face_x(i, j, k)] - fb.uz[b.g.face_z(k, j, i)]) / u_scale);
                    if (in_x && in_y)
                        du = std::max(du, std::fabs(fa.uz[g.face_z(i, j, k)] - fb.ux[b.g.face_x(k, j, i)]) / u_scale);
                }
    }
    std::printf("[ report ] x and z exchanged: max rel. difference p %.2e, u %.2e (max |u_x| %.3f, |u_z| %.3f m/s)\n",
                dp, du, max_abs(fa.ux), max_abs(fa.uz));
    EXPECT_LT(dp, 1e-10);
    EXPECT_LT(du, 1e-10);
}

TEST(SimpleSolver3d, UnconvergedPressureSolveIsReported) {
    // One CG iteration cannot reach 1e-14: the step returns with the report saying so, and no exception.
    Bubbling3d b;
    SimpleSettings3d s = tight_3d();
    s.pressure.max_iterations = 1;
    s.max_outer_iterations = 2;
    SimpleSolver3d solver(b.g, kRho, s);
    GasFields3d f = GasFields3d::for_grid(b.g, 1.0);
    b.set_voidage(f, 0);
    solver.initialise_hydrostatic(f, b.inlet, 900.0);
    b.set_voidage(f, 1);
    GasStepReport3d r;
    EXPECT_NO_THROW(r = solver.step(f, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5));
    EXPECT_FALSE(r.pressure_converged);
    EXPECT_FALSE(r.last_pressure.converged);
    EXPECT_EQ(r.last_pressure.iterations, 1);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.outer_iterations, 2);
}

TEST(SimpleSolver3d, RestartFromACheckpointTakesTheSameSteps) {
    // 12 steps straight, against 6 steps, a checkpoint of the solver (and the fields), a new solver loading it
    // and 6 more: the same bits (the warm start's extrapolation carried over).
    Bubbling3d b;
    GasFields3d straight = GasFields3d::for_grid(b.g, 1.0);
    SimpleSolver3d s1(b.g, kRho, tight_3d());
    b.set_voidage(straight, 0);
    s1.initialise_hydrostatic(straight, b.inlet, 900.0);
    GasFields3d restarted = straight;
    for (int s = 1; s <= 12; ++s) {
        b.set_voidage(straight, s);
        s1.step(straight, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
    }
    SimpleSolver3d s2(b.g, kRho, tight_3d());
    s2.initialise_hydrostatic(restarted, b.inlet, 900.0);
    for (int s = 1; s <= 6; ++s) {
        b.set_voidage(restarted, s);
        s2.step(restarted, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
    }
    StateWriter w;
    s2.save_state(w);
    SimpleSolver3d s3(b.g, kRho, tight_3d());
    StateReader r(w.bytes(), "test checkpoint");
    s3.load_state(r);
    for (int s = 7; s <= 12; ++s) {
        b.set_voidage(restarted, s);
        s3.step(restarted, b.beta, b.vx, b.vy, b.vz, b.inlet, 5e-5);
    }
    EXPECT_EQ(straight.pressure, restarted.pressure);
    EXPECT_EQ(straight.ux, restarted.ux);
    EXPECT_EQ(straight.uy, restarted.uy);
    EXPECT_EQ(straight.uz, restarted.uz);
    // a checkpoint of another grid is refused, naming what differs
    SimpleSolver3d other(StaggeredGrid3d::over_bed(6, 10, 4, 6e-3, 10e-3, 4e-3), kRho);
    StateReader r2(w.bytes(), "test checkpoint");
    EXPECT_THROW(other.load_state(r2), Error);
}

TEST(SimpleSolver3d, WrongSizesAreRefused) {
    Bubbling3d b;
    SimpleSolver3d solver(b.g, kRho);
    GasFields3d f = GasFields3d::for_grid(b.g, 1.0);
    std::vector<double> short_inlet(b.inlet.size() - 1, 0.1);
    EXPECT_THROW(solver.step(f, b.beta, b.vx, b.vy, b.vz, short_inlet, 1e-4), Error);
    f.uz.pop_back();
    EXPECT_THROW(solver.step(f, b.beta, b.vx, b.vy, b.vz, b.inlet, 1e-4), Error);
}

}  // namespace
}  // namespace hotbed
