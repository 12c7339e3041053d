// The gas energy balance, Eq. (1), on the 3-D grid (gas/gas_energy_3d.hpp, issue 27 item 3): a z-uniform flow
// gives every layer the 2-D solver's temperatures, a uniform temperature stays exactly uniform and the energy
// balance closes on SimpleSolver3d's flows through a voidage varying in x, y, z and time, exchanging x and z
// exchanges the temperatures, and a bad step is refused naming the cell (i, j, k).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/gas/gas_energy.hpp"
#include "hotbed/gas/gas_energy_3d.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"

namespace hotbed {
namespace {

constexpr double kRhoG = 74.84, kMuG = 1e-5, kCpG = 1.67e3, kDp = 1e-3;  // PP's gas at 3.1 MPa (Table 2)
constexpr double kT0 = 343.0;                                            // K

// A low-voidage blob (0.45 at its centre, 1 outside) moving up and sideways through the bed, x, y, z in units
// of the box; z_weight 0 makes it z-uniform.
double blob_voidage(double x, double y, double z, double t, double z_weight) {
    const double xc = 0.35 + 10.0 * t, yc = 0.3 + 30.0 * t, zc = 0.4 + 8.0 * t;  // t in s
    const double r2 = (x - xc) * (x - xc) + (y - yc) * (y - yc) + z_weight * (z - zc) * (z - zc);
    return 1.0 - 0.55 * std::exp(-r2 / 0.03);
}

// A particle temperature field that varies on every axis (K).
double particle_temperature(double x, double y, double z) {
    return 350.0 + 15.0 * x + 10.0 * y * y - 8.0 * z;
}

// ---------------------------------------------------------------------------------------------------------
// 3-D flows from SimpleSolver3d: the blob's voidage per cell, Ergun's drag, the solids moving with the blob,
// an inlet varying in x and z, and the exchange terms of (1 - eps) V / V_p particles per cell at T_p.
struct Bed3d {
    StaggeredGrid3d grid;
    GasFields3d fields;
    std::vector<double> beta, vx, vy, vz, inlet, eps_old, a, b;
    SimpleSolver3d gas;
    static SimpleSettings3d settings() {
        SimpleSettings3d s;
        s.continuity_tolerance = 1e-13;
        s.pressure.tolerance = 1e-14;
        s.pressure.max_iterations = 500;
        s.max_outer_iterations = 20;
        return s;
    }
    explicit Bed3d(const StaggeredGrid3d& g)
        : grid(g),
          fields(GasFields3d::for_grid(g, 1.0)),
          beta(g.cell_count()),
          vx(g.cell_count()),
          vy(g.cell_count()),
          vz(g.cell_count()),
          inlet(std::size_t(g.nx) * g.nz),
          a(g.cell_count()),
          b(g.cell_count()),
          gas(g, kRhoG, settings()) {
        for (int k = 0; k < g.nz; ++k)
            for (int i = 0; i < g.nx; ++i)
                inlet[i + g.nx * k] = 0.08 + 0.05 * (i + 0.5) / g.nx + 0.03 * (k + 0.5) / g.nz;
        set_voidage(0.0);
        gas.initialise_hydrostatic(fields, inlet, 900.0);
    }
    void set_voidage(double t) {
        const StaggeredGrid3d& g = grid;
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const int c = g.cell(i, j, k);
                    const double x = (i + 0.5) / g.nx, y = (j + 0.5) / g.ny, z = (k + 0.5) / g.nz;
                    const double e = blob_voidage(x, y, z, t, 1.0);
                    fields.voidage[c] = e;
                    beta[c] = e < 0.999 ? ergun_beta(e, 0.1 / e, kRhoG, kMuG, kDp) : 0.0;
                    const double w = (1.0 - e) / 0.55;
                    vx[c] = 10.0 * w * g.width();  // the blob's velocity, m/s
                    vy[c] = 30.0 * w * g.height();
                    vz[c] = 8.0 * w * g.depth();
                    const double particles =
                        (1.0 - e) * g.cell_volume() / (3.14159265358979 * kDp * kDp * kDp / 6);
                    b[c] = particles * 1.38e-3;  // W/K: h S of the paper's particles
                    a[c] = b[c] * particle_temperature(x, y, z);
                }
    }
    // eps^{n+1} at t, the gas step; eps_old keeps eps^n (the step overwrites fields.voidage_old).
    void advance(double t, double dt) {
        eps_old = fields.voidage;
        set_voidage(t);
        const GasStepReport3d rep = gas.step(fields, beta, vx, vy, vz, inlet, dt);
        ASSERT_TRUE(rep.converged) << "t = " << t << ": continuity residual " << rep.continuity_residual;
    }
};

StaggeredGrid3d bed_grid() {
    return StaggeredGrid3d::over_bed(7, 10, 5, 0.028, 0.04, 0.02);
}

// ---------------------------------------------------------------------------------------------------------
// A z-uniform problem: the 2-D SimpleSolver's flow through a blob varying in x, y and t, the same in every
// layer of nz (u_z = 0), exchange terms varying in x and y (per 3-D cell 1/nz of the 2-D cell's): every
// layer's temperature is the 2-D GasEnergySolver's on the x-y grid with depth nz dz, step after step (one
// layer, nz = 1: the same bits).
TEST(GasEnergy3d, ZUniformFlowEqualsTheTwoDimensionalSolver) {
    constexpr int kNx = 8, kNy = 12, kSteps = 200;
    constexpr double kDt = 1e-4, kTin = 330.0;
    for (int nz : {1, 3, 4}) {
        const StaggeredGrid g2 = StaggeredGrid::over_bed(kNx, kNy, 0.032, 0.048, 3e-3);
        const StaggeredGrid3d g3 = StaggeredGrid3d::over_bed(kNx, kNy, nz, 0.032, 0.048, 3e-3);
        SimpleSettings tight;
        tight.continuity_tolerance = 1e-13;
        tight.max_linear_iterations = 2000;
        SimpleSolver flow(g2, kRhoG, tight);
        GasFields f2 = GasFields::for_grid(g2, 1.0);
        GasFields3d f3 = GasFields3d::for_grid(g3, 1.0);
        const std::size_t n2 = g2.cell_count(), n3 = g3.cell_count();
        std::vector<double> beta(n2), vx(n2), vy(n2), inlet2(kNx), a2(n2), b2(n2), t2(n2, kT0), eps_old(n2);
        std::vector<double> inlet3(std::size_t(kNx) * nz), a3(n3), b3(n3), t3(n3, kT0);
        for (int i = 0; i < kNx; ++i) {
            inlet2[i] = 0.06 + 0.08 * (i + 0.5) / kNx;
            for (int k = 0; k < nz; ++k) inlet3[i + kNx * k] = inlet2[i];
        }
        auto set_bed = [&](double t) {
            for (int j = 0; j < kNy; ++j)
                for (int i = 0; i < kNx; ++i) {
                    const int c = g2.cell(i, j);
                    const double x = (i + 0.5) / kNx, y = (j + 0.5) / kNy;
                    const double e = blob_voidage(x, y, 0.0, t, 0.0);
                    f2.voidage[c] = e;
                    beta[c] = e < 0.999 ? ergun_beta(e, 0.1 / e, kRhoG, kMuG, kDp) : 0.0;
                    vx[c] = 10.0 * 0.032 * (1.0 - e) / 0.55;  // the blob's velocity, m/s
                    vy[c] = 30.0 * 0.048 * (1.0 - e) / 0.55;
                    b2[c] = (1.0 - e) * 0.5 + 1e-3 * x;  // W/K
                    a2[c] = b2[c] * particle_temperature(x, y, 0.0);
                }
        };
        auto copy_to_layers = [&] {  // every layer the 2-D bed and flow
            for (int k = 0; k < nz; ++k) {
                for (int j = 0; j < kNy; ++j) {
                    for (int i = 0; i <= kNx; ++i) f3.ux[g3.face_x(i, j, k)] = f2.ux[g2.face_x(i, j)];
                    for (int i = 0; i < kNx; ++i) {
                        const int c2 = g2.cell(i, j), c3 = g3.cell(i, j, k);
                        f3.voidage[c3] = f2.voidage[c2];
                        a3[c3] = a2[c2] / nz;
                        b3[c3] = b2[c2] / nz;
                    }
                }
                for (int j = 0; j <= kNy; ++j)
                    for (int i = 0; i < kNx; ++i) f3.uy[g3.face_y(i, j, k)] = f2.uy[g2.face_y(i, j)];
            }
        };
        set_bed(0.0);
        flow.initialise_hydrostatic(f2, inlet2, 900.0);
        copy_to_layers();
        GasEnergySolver e2(g2, kRhoG, kCpG);
        GasEnergySolver3d e3(g3, kRhoG, kCpG);
        e3.remember_voidage(f3.voidage);  // the 3-D solver remembers eps^n, the 2-D one is given it
        double worst = 0.0, worst_flow = 0.0;
        for (int s = 1; s <= kSteps; ++s) {
            eps_old = f2.voidage;
            set_bed(s * kDt);
            ASSERT_TRUE(flow.step(f2, beta, vx, vy, inlet2, kDt).converged);
            copy_to_layers();
            const GasEnergyReport r2 = e2.step(f2, eps_old, t2, a2, b2, inlet2, kTin, kDt);
            const GasEnergyReport r3 = e3.step(f3, t3, a3, b3, inlet3, kTin, kDt);
            for (int k = 0; k < nz; ++k)
                for (std::size_t c = 0; c < n2; ++c)
                    worst = std::max(worst, std::abs(t3[c + n2 * k] - t2[c]) / t2[c]);
            const double flows3[] = {r3.energy_in, r3.energy_out, r3.exchange, r3.stored_change};
            const double flows2[] = {r2.energy_in, r2.energy_out, r2.exchange, r2.stored_change};
            for (int q = 0; q < 4; ++q)
                worst_flow = std::max(worst_flow, std::abs(flows3[q] - flows2[q]) /
                                                      (std::abs(r2.energy_in) + std::abs(r2.exchange)));
            EXPECT_NEAR(r3.max_cell_number, r2.max_cell_number, 1e-12 * r2.max_cell_number);
            EXPECT_NEAR(r3.outlet_temperature, r2.outlet_temperature, 1e-12 * r2.outlet_temperature);
        }
        double spread = 0.0;  // the run heats and cools the gas: the comparison is not of a constant
        for (double t : t2) spread = std::max(spread, std::abs(t - kT0));
        std::printf(
            "[ report ] z-uniform, nz %d: max relative |T_3d - T_2d| %.2e over %d steps (max |T - T0| %.2f "
            "K), "
            "energy flows %.2e\n",
            nz, worst, kSteps, spread, worst_flow);
        EXPECT_LT(worst, 1e-12);
        EXPECT_LT(worst_flow, 1e-12);
        EXPECT_GT(spread, 1.0);
    }
}

// A uniform temperature stays uniform as the 3-D blob passes (voidage 0.45-1 varying in x, y, z and t), with
// Q = 0 and with particles at the gas temperature (A = B T0): exactly with the continuity correction, to the
// continuity residual of SimpleSolver3d's converged velocities in the plain conservative form.
TEST(GasEnergy3d, UniformTemperatureStaysUniformWhateverTheVoidageDoes) {
    constexpr double kDt = 1e-4;
    for (bool correction : {true, false}) {
        Bed3d bed(bed_grid());
        GasEnergySettings s;
        s.continuity_correction = correction;
        GasEnergySolver3d energy(bed.grid, kRhoG, kCpG, s);
        const std::size_t n = bed.grid.cell_count();
        std::vector<double> t_q0(n, kT0), t_eq(n, kT0), zero(n, 0.0), a(n);
        double worst_dev = 0.0, worst_residual = 0.0, deps = 0.0;
        for (int step = 1; step <= 60; ++step) {
            bed.advance(step * kDt, kDt);
            for (std::size_t c = 0; c < n; ++c) {
                a[c] = bed.b[c] * kT0;
                deps = std::max(deps, std::abs(bed.fields.voidage[c] - bed.eps_old[c]));
            }
            const GasEnergyReport r1 =
                energy.step(bed.fields, bed.eps_old, t_q0, zero, zero, bed.inlet, kT0, kDt);
            energy.step(bed.fields, bed.eps_old, t_eq, a, bed.b, bed.inlet, kT0, kDt);
            worst_residual = std::max(worst_residual, r1.continuity_residual);
            for (std::size_t c = 0; c < n; ++c)
                worst_dev = std::max({worst_dev, std::abs(t_q0[c] - kT0), std::abs(t_eq[c] - kT0)});
        }
        std::printf(
            "[ report ] uniform T, correction %d: max |T - T0| = %.3g K over 60 steps, max continuity "
            "residual %.3g, max |deps| per step %.3g\n",
            int(correction), worst_dev, worst_residual, deps);
        EXPECT_GT(deps, 1e-3);  // the voidage does move
        EXPECT_LT(worst_residual, 1e-12);
        if (correction)
            EXPECT_EQ(worst_dev, 0.0);
        else
            EXPECT_LT(worst_dev, 1e-9);
    }
}

// The balance stored = in - out + exchange + defect closes to round-off every step and over the run, on the
// 3-D blob's flow with a hot region, a colder inlet and particles at T_p(x, y, z); the stored change is the
// content's, and the continuity defect is tiny.
TEST(GasEnergy3d, EnergyBalanceCloses) {
    constexpr double kDt = 1e-4, kTin = 330.0;
    for (ExchangeTreatment treatment : {ExchangeTreatment::explicit_gas, ExchangeTreatment::semi_implicit}) {
        Bed3d bed(bed_grid());
        GasEnergySettings s;
        s.exchange = treatment;
        GasEnergySolver3d energy(bed.grid, kRhoG, kCpG, s);
        energy.remember_voidage(bed.fields.voidage);
        const StaggeredGrid3d& g = bed.grid;
        std::vector<double> t(g.cell_count()), a(g.cell_count()), b(g.cell_count());
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i)
                    t[g.cell(i, j, k)] = (i > 1 && i < 5 && j > 3 && j < 8 && k > 0 && k < 3) ? 370.0 : kT0;
        auto content = [&] {
            double e = 0.0;
            for (std::size_t c = 0; c < t.size(); ++c)
                e += kRhoG * kCpG * g.cell_volume() * bed.fields.voidage[c] * t[c];
            return e;
        };
        const double e_start = content();
        double sum_in = 0, sum_out = 0, sum_ex = 0, sum_def = 0, sum_stored = 0, scale = 0, worst_rel = 0;
        for (int step = 1; step <= 80; ++step) {
            bed.advance(step * kDt, kDt);
            for (std::size_t c = 0; c < a.size(); ++c) {  // 30 times the paper's h S: the exchange counts
                a[c] = 30.0 * bed.a[c];
                b[c] = 30.0 * bed.b[c];
            }
            const GasEnergyReport r = energy.step(bed.fields, t, a, b, bed.inlet, kTin, kDt);
            const double step_scale = std::abs(r.energy_in) + std::abs(r.energy_out) + std::abs(r.exchange);
            worst_rel = std::max(worst_rel, std::abs(r.imbalance) / step_scale);
            ASSERT_LT(std::abs(r.continuity_defect), 1e-9 * r.energy_in);
            sum_in += r.energy_in * kDt;
            sum_out += r.energy_out * kDt;
            sum_ex += r.exchange * kDt;
            sum_def += r.continuity_defect * kDt;
            sum_stored += r.stored_change * kDt;
            scale += step_scale * kDt;
        }
        const double e_end = content();
        std::printf(
            "[ report ] 3-D balance, %s: in %.6g J, out %.6g J, exchange %.6g J, defect %.3g J, stored "
            "%.6g J; worst step |imbalance|/scale %.3g, content change - stored %.3g J\n",
            treatment == ExchangeTreatment::explicit_gas ? "explicit" : "semi-implicit", sum_in, sum_out,
            sum_ex, sum_def, sum_stored, worst_rel, e_end - e_start - sum_stored);
        EXPECT_LT(worst_rel, 1e-12);
        EXPECT_NEAR(sum_stored, sum_in - sum_out + sum_ex + sum_def, 1e-12 * scale);
        EXPECT_NEAR(e_end - e_start, sum_stored, 1e-9 * scale);
        EXPECT_GT(std::abs(sum_ex), 1e-3 * scale);  // the exchange matters in this run
    }
}

// ---------------------------------------------------------------------------------------------------------
// The problem with x and z exchanged (grid nz x ny x nx with dz, dy, dx; u_x <-> u_z; the inlet transposed)
// gives the exchanged temperatures: the scheme treats the two horizontal axes alike.
TEST(GasEnergy3d, ExchangingXAndZExchangesTheTemperatures) {
    constexpr double kDt = 1e-4, kTin = 330.0;
    Bed3d bed(bed_grid());
    const StaggeredGrid3d& ga = bed.grid;
    const StaggeredGrid3d gb{ga.nz, ga.ny, ga.nx, ga.dz, ga.dy, ga.dx};
    GasFields3d fb = GasFields3d::for_grid(gb, 1.0);
    auto cb = [&](int i, int j, int k) { return gb.cell(k, j, i); };  // cell (i, j, k) of A in B
    std::vector<double> ta(ga.cell_count()), tb(gb.cell_count()), ab(gb.cell_count()), bb(gb.cell_count());
    std::vector<double> eps_old_b(gb.cell_count()), inlet_b(bed.inlet.size());
    for (int k = 0; k < ga.nz; ++k)
        for (int j = 0; j < ga.ny; ++j)
            for (int i = 0; i < ga.nx; ++i) {
                const double v = kT0 + 20.0 * std::sin(1.3 * i + 0.7 * j) * std::cos(0.9 * k);
                ta[ga.cell(i, j, k)] = v;
                tb[cb(i, j, k)] = v;
            }
    GasEnergySolver3d ea(ga, kRhoG, kCpG), eb(gb, kRhoG, kCpG);
    double worst = 0.0, change = 0.0;
    for (int step = 1; step <= 60; ++step) {
        bed.advance(step * kDt, kDt);
        const GasFields3d& fa = bed.fields;
        for (int k = 0; k < ga.nz; ++k) {
            for (int i = 0; i < ga.nx; ++i) inlet_b[k + gb.nx * i] = bed.inlet[i + ga.nx * k];
            for (int j = 0; j < ga.ny; ++j) {
                for (int i = 0; i <= ga.nx; ++i) fb.uz[gb.face_z(k, j, i)] = fa.ux[ga.face_x(i, j, k)];
                for (int i = 0; i < ga.nx; ++i) {
                    const int c = ga.cell(i, j, k);
                    fb.voidage[cb(i, j, k)] = fa.voidage[c];
                    eps_old_b[cb(i, j, k)] = bed.eps_old[c];
                    ab[cb(i, j, k)] = bed.a[c];
                    bb[cb(i, j, k)] = bed.b[c];
                }
            }
            for (int j = 0; j <= ga.ny; ++j)
                for (int i = 0; i < ga.nx; ++i) fb.uy[gb.face_y(k, j, i)] = fa.uy[ga.face_y(i, j, k)];
        }
        for (int k = 0; k <= ga.nz; ++k)
            for (int j = 0; j < ga.ny; ++j)
                for (int i = 0; i < ga.nx; ++i) fb.ux[gb.face_x(k, j, i)] = fa.uz[ga.face_z(i, j, k)];
        const std::vector<double> t_before = ta;
        const GasEnergyReport ra = ea.step(fa, bed.eps_old, ta, bed.a, bed.b, bed.inlet, kTin, kDt);
        const GasEnergyReport rb = eb.step(fb, eps_old_b, tb, ab, bb, inlet_b, kTin, kDt);
        for (int k = 0; k < ga.nz; ++k)
            for (int j = 0; j < ga.ny; ++j)
                for (int i = 0; i < ga.nx; ++i) {
                    const int c = ga.cell(i, j, k);
                    worst = std::max(worst, std::abs(tb[cb(i, j, k)] - ta[c]) / ta[c]);
                    change = std::max(change, std::abs(ta[c] - t_before[c]));
                }
        EXPECT_NEAR(rb.energy_out, ra.energy_out, 1e-12 * std::abs(ra.energy_in));
        EXPECT_NEAR(rb.exchange, ra.exchange, 1e-12 * std::abs(ra.exchange));
    }
    double uz = 0.0;
    for (double w : bed.fields.uz) uz = std::max(uz, std::abs(w));
    std::printf(
        "[ report ] x <-> z exchanged: max relative |T_B - T_A| %.2e over 60 steps (max |u_z| %.3g m/s, "
        "largest change of T in a step %.3g K)\n",
        worst, uz, change);
    EXPECT_GT(uz, 1e-4);  // the z faces carry flow
    EXPECT_LT(worst, 1e-13);
}

// ---------------------------------------------------------------------------------------------------------
// A plug flow U through an empty box (eps = 1, u_y = U on every y face): continuity holds exactly.
struct PlugFlow {
    StaggeredGrid3d grid = StaggeredGrid3d::over_bed(4, 6, 3, 0.016, 0.024, 0.012);
    GasFields3d fields = GasFields3d::for_grid(grid, 1.0);
    std::vector<double> t, a, b, inlet;
    explicit PlugFlow(double u)
        : t(grid.cell_count(), kT0),
          a(grid.cell_count(), 0.0),
          b(grid.cell_count(), 0.0),
          inlet(std::size_t(grid.nx) * grid.nz, u) {
        std::fill(fields.uy.begin(), fields.uy.end(), u);
    }
};

TEST(GasEnergy3d, StabilityRefusalNamesTheCell) {
    PlugFlow pf(0.2);
    GasEnergySolver3d energy(pf.grid, kRhoG, kCpG);
    // A stiff exchange term in cell (2, 3, 1): N = dt (U A_y + B/(rho c))/(eps V) = 2.4 there, U dt/dy =
    // 0.005 elsewhere.
    const int cell = pf.grid.cell(2, 3, 1);
    const double dt = 1e-4, capacity = pf.grid.cell_volume();
    pf.b[cell] = (2.4 * capacity / dt - 0.2 * pf.grid.dx * pf.grid.dz) * kRhoG * kCpG;
    pf.a[cell] = pf.b[cell] * 400.0;
    const std::vector<double> before = pf.t;
    try {
        energy.step(pf.fields, pf.fields.voidage, pf.t, pf.a, pf.b, pf.inlet, kT0 + 5.0, dt);
        FAIL() << "no throw";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("cell (2, 3, 1)"), std::string::npos) << what;
        EXPECT_NE(what.find("2.4"), std::string::npos) << what;
    }
    EXPECT_EQ(pf.t, before);  // unchanged when refused
    // Semi-implicit exchange: stable; the cell relaxes towards T_p without overshoot.
    energy.settings().exchange = ExchangeTreatment::semi_implicit;
    const GasEnergyReport rep =
        energy.step(pf.fields, pf.fields.voidage, pf.t, pf.a, pf.b, pf.inlet, kT0, dt);
    EXPECT_LT(rep.max_cell_number, 1.0);
    EXPECT_GT(pf.t[cell], kT0);
    EXPECT_LT(pf.t[cell], 400.0);
    // Velocities that do not satisfy continuity with the voidages given are refused too.
    std::vector<double> eps_old(pf.grid.cell_count(), 0.9);
    EXPECT_THROW(energy.step(pf.fields, eps_old, pf.t, pf.a, pf.b, pf.inlet, kT0, dt), Error);
}

TEST(GasEnergy3d, WrongSizesAreRefusedByName) {
    PlugFlow pf(0.1);
    GasEnergySolver3d energy(pf.grid, kRhoG, kCpG);
    const std::vector<double> eps = pf.fields.voidage, short_cells(pf.grid.cell_count() - 1, 1.0);
    auto expect_refused = [&](const GasFields3d& f, const std::vector<double>& eps_old,
                              std::vector<double>& t, const std::vector<double>& a,
                              const std::vector<double>& b, const std::vector<double>& inlet,
                              const char* name) {
        try {
            energy.step(f, eps_old, t, a, b, inlet, kT0, 1e-4);
            ADD_FAILURE() << name << ": no throw";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    std::vector<double> t_short = short_cells;
    expect_refused(pf.fields, short_cells, pf.t, pf.a, pf.b, pf.inlet, "voidage_old");
    expect_refused(pf.fields, eps, t_short, pf.a, pf.b, pf.inlet, "temperature");
    expect_refused(pf.fields, eps, pf.t, short_cells, pf.b, pf.inlet, "exchange_a");
    expect_refused(pf.fields, eps, pf.t, pf.a, short_cells, pf.inlet, "exchange_b");
    expect_refused(pf.fields, eps, pf.t, pf.a, pf.b, std::vector<double>(pf.grid.nx, 0.1), "inlet");
    for (auto member : {&GasFields3d::ux, &GasFields3d::uy, &GasFields3d::uz, &GasFields3d::voidage}) {
        GasFields3d f = pf.fields;
        (f.*member).pop_back();
        expect_refused(f, eps, pf.t, pf.a, pf.b, pf.inlet,
                       member == &GasFields3d::ux   ? "ux"
                       : member == &GasFields3d::uy ? "uy"
                       : member == &GasFields3d::uz ? "uz"
                                                    : "voidage");
    }
    EXPECT_THROW(energy.step(pf.fields, eps, pf.t, pf.a, pf.b, pf.inlet, kT0, 0.0), Error);
    EXPECT_THROW(energy.remember_voidage(short_cells), Error);
    EXPECT_THROW(GasEnergySolver3d(StaggeredGrid3d{4, 6, 0, 1e-3, 1e-3, 1e-3}, kRhoG, kCpG), Error);
}

// save/load carries eps^n: a solver restored from a checkpoint takes the same step as the one saved.
TEST(GasEnergy3d, SaveAndLoadCarryTheRememberedVoidage) {
    constexpr double kDt = 1e-4;
    Bed3d bed(bed_grid());
    GasEnergySolver3d first(bed.grid, kRhoG, kCpG);
    first.remember_voidage(bed.fields.voidage);
    std::vector<double> t1(bed.grid.cell_count(), kT0);
    bed.advance(kDt, kDt);
    first.step(bed.fields, t1, bed.a, bed.b, bed.inlet, 330.0, kDt);  // remembers eps^1
    StateWriter w;
    first.save_state(w);
    GasEnergySolver3d second(bed.grid, kRhoG, kCpG);
    std::vector<double> t2 = t1;
    EXPECT_THROW(second.step(bed.fields, t2, bed.a, bed.b, bed.inlet, 330.0, kDt),
                 Error);  // nothing remembered
    StateReader r(w.bytes(), "test checkpoint");
    second.load_state(r);
    EXPECT_TRUE(r.at_end());
    bed.advance(2 * kDt, kDt);
    first.step(bed.fields, t1, bed.a, bed.b, bed.inlet, 330.0, kDt);
    second.step(bed.fields, t2, bed.a, bed.b, bed.inlet, 330.0, kDt);
    EXPECT_EQ(t1, t2);
    // A checkpoint of another grid is refused.
    GasEnergySolver3d other(StaggeredGrid3d::over_bed(7, 10, 4, 0.028, 0.04, 0.016), kRhoG, kCpG);
    StateReader r2(w.bytes(), "test checkpoint");
    EXPECT_THROW(other.load_state(r2), Error);
}

TEST(GasEnergy3d, OutletTemperatureIsFluxWeightedOverAllLayers) {
    PlugFlow pf(0.0);
    const StaggeredGrid3d& g = pf.grid;
    std::fill(pf.fields.uy.begin(), pf.fields.uy.end(), 0.0);
    const int top = g.ny - 1;
    pf.fields.uy[g.face_y(0, g.ny, 0)] = 0.1;
    pf.fields.uy[g.face_y(1, g.ny, 2)] = 0.3;
    pf.fields.uy[g.face_y(3, g.ny, 1)] = -0.2;  // back-flow: not leaving
    pf.fields.voidage[g.cell(1, top, 2)] = 0.5;
    pf.t[g.cell(0, top, 0)] = 340.0;
    pf.t[g.cell(1, top, 2)] = 350.0;
    pf.t[g.cell(3, top, 1)] = 400.0;
    EXPECT_NEAR(outlet_temperature(g, pf.fields, pf.t), (0.1 * 340 + 0.15 * 350) / 0.25, 1e-12);
    std::fill(pf.fields.uy.begin(), pf.fields.uy.end(), 0.0);
    const double n_top = double(g.nx) * g.nz;
    EXPECT_NEAR(outlet_temperature(g, pf.fields, pf.t), ((n_top - 3) * kT0 + 340.0 + 350.0 + 400.0) / n_top,
                1e-12);
}

}  // namespace
}  // namespace hotbed
