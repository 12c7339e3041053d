// Verification of the energy balances: Eq. (7) for one particle (exponential relaxation with the time
// constant m c_p/(h S) of docs/paper-numbers.md 2.9, adiabatic heating at R_p (-dH)/(m c_p)), Eq. (1) for
// the gas (a temperature front carried at the gas velocity, a uniform temperature kept uniform by a moving
// voidage blob whose velocities come from SimpleSolver, the global energy balance, the stability check) and
// the exact exchange of energy between the particle update and the gas step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/coupling/heat_transfer.hpp"
#include "hotbed/coupling/particle_energy.hpp"
#include "hotbed/gas/gas_energy.hpp"
#include "hotbed/gas/simple_solver.hpp"

namespace {

using namespace hotbed;

// PP at 3.1 MPa, Table 2.
constexpr double kRhoP = 667.0, kCpP = 1.67e3, kDp = 1.0e-3;
constexpr double kRhoG = 74.84, kMuG = 1.0e-5, kLambdaG = 2.09e-2, kCpG = 1.67e3;
constexpr double kPressure = 3.1e6, kKp0 = 8.948e-6, kActivation = 10585.0, kHeat = 2.51e6, kWc = 7.0e-10;
constexpr double kT0 = 343.0;
constexpr double kDt = 1.3e-5;  // s, Table 1

double particle_mass() {
    return kRhoP * kPi * kDp * kDp * kDp / 6.0;
}
double particle_heat_capacity() {
    return particle_mass() * kCpP;
}  // J/K
double particle_area() {
    return kPi * kDp * kDp;
}  // m^2

// Wen-Yu u_mf (docs/paper-numbers.md 2.3): 0.0520 m/s for PP.
double wen_yu_umf() {
    const double ar = kRhoG * (kRhoP - kRhoG) * kGravity * kDp * kDp * kDp / (kMuG * kMuG);
    const double re = std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7;
    return re * kMuG / (kRhoG * kDp);
}

double pp_conductance() {  // h S at 3 u_mf, W/K
    return ranz_marshall_coefficient(kRhoG, kDp, 3.0 * wen_yu_umf(), kMuG, kCpG, kLambdaG) * particle_area();
}

// --------------------------------------------------------------------------------------------------------
// Eq. (7): one particle

TEST(ParticleEnergy, ReferenceNumbers) {
    EXPECT_NEAR(particle_mass(), 3.4924e-7, 1e-11);
    EXPECT_NEAR(wen_yu_umf(), 0.0520, 1e-4);
    const double h = pp_conductance() / particle_area();
    EXPECT_NEAR(h, 439.0, 1.0);  // docs/paper-numbers.md 2.5: h_p = 439 W/m^2/K
    EXPECT_NEAR(particle_thermal_time_constant(particle_heat_capacity(), pp_conductance()), 0.42, 0.005);
}

TEST(ParticleEnergy, ExchangeFactorMatchesClosedForm) {
    EXPECT_EQ(exchange_factor(0.0), 1.0);
    for (double x : {1e-12, 1e-8, 3e-5, 1e-3, 0.00999, 0.01, 0.0101, 0.1, 1.0, 10.0, 1e3}) {
        const double exact = x < 1e-6 ? 1.0 - x / 2 + x * x / 6 : -std::expm1(-x) / x;
        EXPECT_NEAR(exchange_factor(x), exact, 4e-16 * exact) << x;
    }
}

// A fixed particle in a steady uniform gas relaxes on exp(-t/tau), tau = m c/(h S) = 0.42 s, dt = 1.3e-5 s.
TEST(ParticleEnergy, RelaxesOnTheExponentialWithTheReferenceTimeConstant) {
    const double hs = pp_conductance(), mc = particle_heat_capacity();
    const double tau = mc / hs;
    for (double t_start : {kT0 + 10.0, kT0 - 10.0}) {  // cooling and heating
        double t_p = t_start, heat = 0.0;
        const int steps = int(std::lround(1.0 / kDt));
        for (int n = 1; n <= steps; ++n) {
            const ParticleHeatStep s = particle_heat_step(t_p, kT0, hs, 0.0, mc, kDt);
            t_p = s.temperature;
            heat += s.heat_to_gas;
            if (n % 7700 == 0) {  // every 0.1 s
                const double expected = (t_start - kT0) * std::exp(-n * kDt / tau);
                ASSERT_NEAR(t_p - kT0, expected, 0.01 * std::abs(expected)) << "t = " << n * kDt;
                ASSERT_NEAR(t_p - kT0, expected, 1e-9 * std::abs(expected)) << "t = " << n * kDt;  // exact
            }
        }
        // Fitted time constant within 1 % of 0.42 s (docs/paper-numbers.md 2.9); the heat went to the gas.
        const double t_end = steps * kDt;
        const double tau_fit = -t_end / std::log((t_p - kT0) / (t_start - kT0));
        EXPECT_NEAR(tau_fit, 0.42, 0.01 * 0.42);
        EXPECT_NEAR(tau_fit, tau, 1e-8 * tau);
        EXPECT_NEAR(heat, mc * (t_start - t_p), 1e-12 * mc * std::abs(t_start - kT0));
    }
}

// No exchange: the particle heats at R_p (-dH)/(m c_p) = 2.04 K/s (PP, table w_c 7e-10 kg;
// docs/paper-numbers.md 2.12).
TEST(ParticleEnergy, AdiabaticHeatingRate) {
    const double mc = particle_heat_capacity();
    const double factor = arrhenius_rate_factor(kKp0, kActivation, kT0, kPressure);
    EXPECT_NEAR(factor, 0.6778, 1e-4);
    const double q_r = polymerization_heat_rate(polymerization_rate(factor, kWc), kHeat);  // W
    EXPECT_NEAR(q_r / mc, 2.04, 0.005);
    // One step with h S = 0 is exactly T + Q_r dt/(m c); over 1 s at the fixed rate: 2.04 K.
    const ParticleHeatStep one = particle_heat_step(kT0, 300.0, 0.0, q_r, mc, kDt);
    // (to the rounding of storing T ~ 343 K: ulp 5.7e-14 K against a change of 2.7e-5 K; heat_to_gas is that
    // rounding times m c, ~1e-9 of Q_r dt)
    EXPECT_NEAR(one.temperature - kT0, q_r * kDt / mc, 1e-13);
    EXPECT_NEAR(one.heat_to_gas, 0.0, 1e-8 * q_r * kDt);
    double t_p = kT0;
    const int steps = int(std::lround(1.0 / kDt));
    for (int n = 0; n < steps; ++n) t_p = particle_heat_step(t_p, 300.0, 0.0, q_r, mc, kDt).temperature;
    EXPECT_NEAR((t_p - kT0) / (steps * kDt), 2.04, 0.005);
    EXPECT_NEAR((t_p - kT0) / (steps * kDt), q_r / mc, 1e-8 * q_r / mc);
    // With the Arrhenius rate at the particle's own temperature the rise is faster: with k = E/(R T^2) = 1.1
    // %/K, dT = r0 t (1 + k r0 t / 2) to first order, 1.1 % more after 1 s.
    t_p = kT0;
    for (int n = 0; n < steps; ++n) {
        const double q = polymerization_heat_rate(
            polymerization_rate(arrhenius_rate_factor(kKp0, kActivation, t_p, kPressure), kWc), kHeat);
        t_p = particle_heat_step(t_p, 300.0, 0.0, q, mc, kDt).temperature;
    }
    const double r0 = q_r / mc, k = kActivation / (kGasConstant * kT0 * kT0), t1 = steps * kDt;
    EXPECT_NEAR(t_p - kT0, r0 * t1 * (1.0 + 0.5 * k * r0 * t1), 5e-4 * r0 * t1);
}

// With reaction and exchange the particle settles at T_inf = T_g + Q_r/(h S) (0.86 K above the gas for PP),
// and every step conserves energy: m c (T_new - T) = Q_r dt - heat_to_gas.
TEST(ParticleEnergy, SteadyStateAndStepEnergyConservation) {
    const double hs = pp_conductance(), mc = particle_heat_capacity();
    const double q_r = polymerization_heat_rate(
        polymerization_rate(arrhenius_rate_factor(kKp0, kActivation, kT0, kPressure), kWc), kHeat);
    const double t_inf = kT0 + q_r / hs;
    EXPECT_NEAR(t_inf - kT0, 0.86, 0.01);
    double t_p = kT0;
    for (int n = 0; n < int(8.0 / kDt); ++n) {
        const ParticleHeatStep s = particle_heat_step(t_p, kT0, hs, q_r, mc, kDt);
        ASSERT_NEAR(mc * (s.temperature - t_p), q_r * kDt - s.heat_to_gas, 1e-22);
        t_p = s.temperature;
    }
    EXPECT_NEAR(t_p, t_inf, 1e-7);  // 19 time constants
    // The exact update for a large step (x = 5) lands on the exponential too.
    const double big = 5.0 * mc / hs;
    const ParticleHeatStep s = particle_heat_step(kT0 + 5.0, kT0, hs, q_r, mc, big);
    EXPECT_NEAR(s.temperature, t_inf + (kT0 + 5.0 - t_inf) * std::exp(-5.0), 1e-12);
}

// The A/B terms reproduce the particle's heat to the gas for any gas temperature.
TEST(ParticleEnergy, ExchangeTermsMatchTheParticleUpdate) {
    const double mc = particle_heat_capacity();
    for (double hs : {0.0, pp_conductance(), 100.0 * pp_conductance()})
        for (double dt : {kDt, 1e-3, 0.5})
            for (double t_g : {330.0, 343.0, 360.0}) {
                const double t_p = 347.0, q_r = 1.2e-3;
                const ParticleHeatStep s = particle_heat_step(t_p, t_g, hs, q_r, mc, dt);
                const ExchangeTerms e = exchange_terms(t_p, hs, q_r, mc, dt);
                EXPECT_NEAR(e.a - e.b * t_g, s.heat_to_gas / dt, 1e-9 * (std::abs(q_r) + hs * 20.0))
                    << hs << " " << dt << " " << t_g;
            }
    const double hs = pp_conductance();
    const ExchangeTerms e = exchange_terms(350.0, hs, 0.0, mc, kDt);  // phi -> 1 at dt << tau
    EXPECT_NEAR(e.b, hs, 2e-5 * hs);
    EXPECT_NEAR(e.a, hs * 350.0, 2e-5 * hs * 350.0);
}

TEST(ParticleEnergy, BatchUpdateMatchesSingleParticle) {
    const double mc = particle_heat_capacity();
    std::vector<double> t = {343.0, 350.0, 330.0, 345.0}, tg = {343.0, 343.0, 340.0, 360.0};
    std::vector<double> hs = {pp_conductance(), pp_conductance(), 0.0, 1e3 * pp_conductance()};
    std::vector<double> qr = {1.2e-3, 0.0, 1.2e-3, 5e-3}, heat(4, 0.0);
    const std::vector<double> t0 = t;
    const double total = advance_particle_temperatures(t, tg, hs, qr, mc, kDt, heat);
    double sum = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const ParticleHeatStep s = particle_heat_step(t0[k], tg[k], hs[k], qr[k], mc, kDt);
        EXPECT_DOUBLE_EQ(t[k], s.temperature);
        EXPECT_DOUBLE_EQ(heat[k], s.heat_to_gas);
        sum += heat[k];
    }
    EXPECT_DOUBLE_EQ(total, sum);
    std::vector<double> short_heat(3);
    EXPECT_THROW(advance_particle_temperatures(t, tg, hs, qr, mc, kDt, short_heat), Error);
}

// The one-pass form: particles by cell, A/B such that A - B T_g = the particles' heat / dt in every cell.
TEST(ParticleEnergy, InCellsUpdateMatchesAndFillsTheExchangeTerms) {
    const double mc = particle_heat_capacity(), hs = pp_conductance();
    const std::vector<double> cell_tg = {340.0, 345.0, 350.0};
    std::vector<std::int32_t> cell = {0, 0, 2, 1, 2, 2, 0};  // not sorted: runs of any length
    std::vector<double> t = {343.0, 344.0, 348.0, 346.0, 352.0, 349.0, 339.0};
    std::vector<double> cond(t.size(), hs), qr(t.size(), 1.2e-3), heat(t.size()), a(3, 9.0), b(3, 9.0);
    cond[1] = 0.0;
    const std::vector<double> t0 = t;
    const double total =
        advance_particle_temperatures_in_cells(t, cell, cond, qr, mc, kDt, cell_tg, heat, a, b);
    std::vector<double> heat_cell(3, 0.0), hs_cell(3, 0.0);
    double sum = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const ParticleHeatStep s = particle_heat_step(t0[k], cell_tg[cell[k]], cond[k], qr[k], mc, kDt);
        EXPECT_DOUBLE_EQ(t[k], s.temperature);
        EXPECT_DOUBLE_EQ(heat[k], s.heat_to_gas);
        heat_cell[cell[k]] += heat[k];
        hs_cell[cell[k]] += cond[k];
        sum += heat[k];
    }
    EXPECT_DOUBLE_EQ(total, sum);
    for (int c = 0; c < 3; ++c) {
        EXPECT_DOUBLE_EQ(b[c], hs_cell[c]);
        EXPECT_NEAR(a[c] - b[c] * cell_tg[c], heat_cell[c] / kDt, 1e-12 * hs * 350.0);
    }
    cell[3] = 3;  // outside the grid
    EXPECT_THROW(advance_particle_temperatures_in_cells(t, cell, cond, qr, mc, kDt, cell_tg, heat, a, b),
                 Error);
}

// Mixed sizes: particles of 0.5, 1 and 1.6 mm in still-held gas at 343 K, each with its own m c_p (per-particle
// heat capacities) and its own h_p S_p (Ranz-Marshall with its own d at the same slip): each relaxes on its own
// exponential, tau = m c_p / (h_p S_p) = rho_p c_p d^2 / (6 Nu(d) lambda_g), and the heat given to the gas is
// what the particles lost.
TEST(ParticleEnergy, EachSizeRelaxesOnItsOwnExponential) {
    const std::vector<double> diameters = {0.5e-3, 1.0e-3, 1.6e-3};
    const double slip = 3.0 * wen_yu_umf();
    const RanzMarshallGas gas = ranz_marshall_gas(kRhoG, kMuG, kCpG, kLambdaG);
    const std::size_t n = diameters.size();
    std::vector<double> t(n, kT0 + 10.0), hs(n), mc(n), qr(n, 0.0), heat(n), a(1), b(1), tau(n);
    const std::vector<double> cell_tg = {kT0};
    const std::vector<std::int32_t> cell(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
        const double d = diameters[k];
        hs[k] = ranz_marshall_conductance(gas, ranz_marshall_particle(gas, d), slip);
        mc[k] = kRhoP * kPi * d * d * d / 6.0 * kCpP;
        // the numbered correlation, Eqs. (3)-(4), with S_p = pi d^2
        tau[k] = mc[k] / (ranz_marshall_coefficient(kRhoG, d, slip, kMuG, kCpG, kLambdaG) * kPi * d * d);
    }
    EXPECT_LT(tau[0], tau[1]);
    EXPECT_LT(tau[1], tau[2]);
    EXPECT_NEAR(tau[1], 0.42, 0.005);  // docs/paper-numbers.md 2.9, the case's 1 mm particle
    const double dt = 1e-3;
    double given = 0.0;
    const int steps = 400;
    for (int s = 0; s < steps; ++s)
        given += advance_particle_temperatures_in_cells(t, cell, hs, qr, ParticleHeatCapacities{mc, dt}, dt, cell_tg,
                                                        heat, a, b);
    double lost = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double expected = kT0 + 10.0 * std::exp(-steps * dt / tau[k]);
        EXPECT_NEAR(t[k], expected, 1e-9 * 10.0) << "d = " << diameters[k];
        lost += mc[k] * (kT0 + 10.0 - t[k]);
    }
    EXPECT_NEAR(given, lost, 1e-12 * lost);
    // One heat capacity for all equals the per-particle form with equal values, bit for bit.
    std::vector<double> t1(n, 350.0), t2(n, 350.0), heat2(n), a2(1), b2(1);
    const std::vector<double> mc_equal(n, mc[1]);
    advance_particle_temperatures_in_cells(t1, cell, hs, qr, mc[1], kDt, cell_tg, heat, a, b);
    advance_particle_temperatures_in_cells(t2, cell, hs, qr, ParticleHeatCapacities{mc_equal, kDt}, kDt, cell_tg,
                                           heat2, a2, b2);
    EXPECT_TRUE(t1 == t2 && heat == heat2 && a == a2 && b == b2);
    // One per particle: a missing or non-positive one is refused.
    EXPECT_THROW(advance_particle_temperatures_in_cells(t2, cell, hs, qr, ParticleHeatCapacities{{mc.data(), 2}, kDt},
                                                        kDt, cell_tg, heat2, a2, b2),
                 Error);
}

// --------------------------------------------------------------------------------------------------------
// Eq. (1): the gas

struct Channel {
    StaggeredGrid grid;
    GasFields fields;
    std::vector<double> temperature, a, b, inlet;
    Channel(int nx, int ny, double width, double height, double eps, double u_sup)
        : grid(StaggeredGrid::over_bed(nx, ny, width, height, kDp)),
          fields(GasFields::for_grid(grid, eps)),
          temperature(grid.cell_count(), kT0),
          a(grid.cell_count(), 0.0),
          b(grid.cell_count(), 0.0),
          inlet(std::size_t(nx), u_sup) {
        std::fill(fields.uy.begin(), fields.uy.end(), u_sup / eps);
    }
};

// Where the column's temperature crosses `level` going up (m, linear between cell centres).
double crossing_height(const Channel& ch, int i, double level) {
    const auto& g = ch.grid;
    for (int j = 0; j + 1 < g.ny; ++j) {
        const double t1 = ch.temperature[g.cell(i, j)], t2 = ch.temperature[g.cell(i, j + 1)];
        if ((t1 - level) * (t2 - level) <= 0.0 && t1 != t2)
            return (j + 0.5 + (t1 - level) / (t1 - t2)) * g.dy;
    }
    return -1.0;
}

// A temperature step entering a particle-free channel (eps = 1, uniform upward u) moves at u: the mid value
// is at u t within a couple of cells. Upwind smears the front like a diffusivity D = u dy (1 - C)/2.
TEST(GasEnergy, TemperatureStepTravelsAtTheGasVelocity) {
    const double u = 0.2, t_in = kT0 + 10.0;
    Channel ch(3, 100, 3 * 3.756e-3, 100 * 3.643e-3, 1.0, u);  // the paper's cells
    GasEnergySolver solver(ch.grid, kRhoG, kCpG);
    const double t_end = 1.0;
    const int steps = int(std::lround(t_end / kDt));
    double worst = 0.0;
    for (int n = 0; n < steps; ++n) {
        const GasEnergyReport rep =
            solver.step(ch.fields, ch.fields.voidage, ch.temperature, ch.a, ch.b, ch.inlet, t_in, kDt);
        ASSERT_LT(std::abs(rep.imbalance), 1e-9 * rep.energy_in);
        worst = std::max(worst, rep.max_cell_number);
    }
    const double t = steps * kDt, dy = ch.grid.dy;
    EXPECT_NEAR(worst, u * kDt / dy, 1e-12);
    for (int i = 0; i < ch.grid.nx; ++i) {
        const double mid = crossing_height(ch, i, kT0 + 5.0);
        EXPECT_NEAR(mid, u * t, 2.0 * dy) << "column " << i;
        // Smearing: 10 %-90 % width vs the upwind diffusion 2 * 1.2816 * sqrt(2 D t).
        const double width = crossing_height(ch, i, kT0 + 1.0) - crossing_height(ch, i, kT0 + 9.0);
        const double d_num = 0.5 * u * dy * (1.0 - u * kDt / dy);
        const double predicted = 2.0 * 1.2816 * std::sqrt(2.0 * d_num * t);
        EXPECT_NEAR(width, predicted, 0.15 * predicted) << "column " << i;
        if (i == 0)
            std::printf(
                "[ front ] mid value at %.4f m (u t = %.4f m, dy = %.4f m); 10-90 %% width %.4f m "
                "(%.1f cells; upwind diffusion predicts %.4f m)\n",
                mid, u * t, dy, width, width / dy, predicted);
    }
    // Behind the front the gas is at the inlet temperature, ahead at the initial one; no over/undershoot.
    for (double v : ch.temperature) {
        EXPECT_GE(v, kT0 - 1e-12);
        EXPECT_LE(v, t_in + 1e-12);
    }
    EXPECT_NEAR(ch.temperature[ch.grid.cell(1, 2)], t_in, 1e-9);
    // (the upwind precursor: 45 cells ahead of the front it is down to ~3e-7 K)
    EXPECT_NEAR(ch.temperature[ch.grid.cell(1, ch.grid.ny - 1)], kT0, 1e-5);
}

// The moving low-voidage blob of tests/unit/simple_solver_test.cpp, with the velocities from SimpleSolver.
struct BlobBed {
    StaggeredGrid grid = StaggeredGrid::over_bed(20, 50, 0.08, 0.2, kDp);
    GasFields fields = GasFields::for_grid(grid, 1.0);
    std::vector<double> beta, vx, vy, inlet, weight;
    SimpleSolver gas;
    explicit BlobBed(double tolerance)
        : beta(grid.cell_count(), 0.0),
          vx(grid.cell_count(), 0.0),
          vy(grid.cell_count(), 0.0),
          inlet(std::size_t(grid.nx), 0.1),
          weight(grid.cell_count(), 0.0),
          gas(grid, kRhoG, settings(tolerance)) {
        blob(0.0);
        gas.initialise_hydrostatic(fields, inlet);
    }
    static SimpleSettings settings(double tolerance) {
        SimpleSettings s;
        s.continuity_tolerance = tolerance;
        return s;
    }
    static double ergun_beta(double eps, double u) {
        return 150.0 * (1 - eps) * (1 - eps) * kMuG / (eps * kDp * kDp) +
               1.75 * (1 - eps) * kRhoG * std::abs(u) / kDp;
    }
    void blob(double t) {
        const double x0 = 0.03 + 0.3 * t, y0 = 0.05 + 0.5 * t, r = 0.015;
        for (int j = 0; j < grid.ny; ++j)
            for (int i = 0; i < grid.nx; ++i) {
                const double x = (i + 0.5) * grid.dx, y = (j + 0.5) * grid.dy;
                const double w = std::exp(-((x - x0) * (x - x0) + (y - y0) * (y - y0)) / (r * r));
                const int c = grid.cell(i, j);
                fields.voidage[c] = 1.0 - 0.55 * w;
                weight[c] = w;
                beta[c] =
                    fields.voidage[c] < 0.999 ? ergun_beta(fields.voidage[c], 0.1 / fields.voidage[c]) : 0.0;
                vx[c] = 0.3 * w;
                vy[c] = 0.5 * w;
            }
    }
    // Next voidage at t, SimpleSolver step; returns eps^n (the caller's copy, since step overwrites it).
    void advance(double t, double dt, std::vector<double>& eps_old) {
        eps_old = fields.voidage;  // eps^n (= fields.voidage_old before the step)
        blob(t);
        const GasStepReport rep = gas.step(fields, beta, vx, vy, inlet, dt);
        ASSERT_TRUE(rep.converged);
    }
    // h S summed over the particles of each cell: (1 - eps) V / V_p particles of h S = pp_conductance().
    void conductance(std::vector<double>& b) const {
        const double vp = kPi * kDp * kDp * kDp / 6.0;
        for (std::size_t c = 0; c < b.size(); ++c)
            b[c] = (1.0 - fields.voidage[c]) * grid.cell_volume() / vp * pp_conductance();
    }
};

// A uniform temperature stays uniform as the blob (voidage 0.45-1, moving at 0.3, 0.5 m/s) passes, with the
// particles at the gas temperature exchanging heat (A = B T). With the continuity correction: exactly; in the
// plain conservative form: to the continuity residual of SimpleSolver's velocities (~ round-off at 1e-13).
TEST(GasEnergy, UniformTemperatureStaysUniformWithMovingVoidage) {
    for (bool correction : {true, false}) {
        BlobBed bed(1e-13);
        GasEnergySettings s;
        s.continuity_correction = correction;
        GasEnergySolver energy(bed.grid, kRhoG, kCpG, s);
        std::vector<double> temperature(bed.grid.cell_count(), kT0), a(temperature.size()),
            b(temperature.size());
        std::vector<double> eps_old;
        const double dt = 1e-4;
        double worst_residual = 0.0, worst_dev = 0.0, accumulation = 0.0;
        for (int n = 1; n <= 400; ++n) {
            bed.advance(n * dt, dt, eps_old);
            bed.conductance(b);
            for (std::size_t c = 0; c < a.size(); ++c) a[c] = b[c] * kT0;
            const GasEnergyReport rep =
                energy.step(bed.fields, eps_old, temperature, a, b, bed.inlet, kT0, dt);
            worst_residual = std::max(worst_residual, rep.continuity_residual);
            accumulation = std::max(accumulation, std::abs(rep.stored_change));
            for (double v : temperature) worst_dev = std::max(worst_dev, std::abs(v - kT0));
        }
        std::printf(
            "[ uniform ] correction %d: max |T - T0| = %.3g K over 400 steps, max continuity residual "
            "%.3g\n",
            int(correction), worst_dev, worst_residual);
        EXPECT_LT(worst_residual, 1e-11);
        if (correction)
            EXPECT_EQ(worst_dev, 0.0);
        else
            EXPECT_LT(worst_dev, 1e-9);
    }
}

// The wiring mistake: eps^n lost (SimpleSolver::step copies eps^{n+1} into voidage_old) is caught.
TEST(GasEnergy, ThrowsWhenVelocitiesDoNotMatchTheVoidage) {
    BlobBed bed(1e-10);
    GasEnergySolver energy(bed.grid, kRhoG, kCpG);
    std::vector<double> temperature(bed.grid.cell_count(), kT0), zero(temperature.size(), 0.0), eps_old;
    std::vector<double> t_before;
    for (int n = 1; n <= 5; ++n) {
        bed.advance(n * 1e-4, 1e-4, eps_old);
        t_before = temperature;
        // fields.voidage_old == fields.voidage after the gas step: not eps^n.
        EXPECT_THROW(
            energy.step(bed.fields, bed.fields.voidage_old, temperature, zero, zero, bed.inlet, kT0, 1e-4),
            Error);
        EXPECT_EQ(temperature, t_before);  // unchanged when it throws
        EXPECT_NO_THROW(energy.step(bed.fields, eps_old, temperature, zero, zero, bed.inlet, kT0, 1e-4));
    }
    // The overload that remembers eps^n needs a start.
    GasEnergySolver fresh(bed.grid, kRhoG, kCpG);
    EXPECT_THROW(fresh.step(bed.fields, temperature, zero, zero, bed.inlet, kT0, 1e-4), Error);
}

// Global balance over a run with a hot region, a cold inlet and particle exchange:
// in - out + exchange + continuity_defect - stored = 0 to round-off, every step and summed; the defect is
// itself ~1e-10 of the inflow.
TEST(GasEnergy, GlobalBalanceCloses) {
    for (ExchangeTreatment treatment : {ExchangeTreatment::explicit_gas, ExchangeTreatment::semi_implicit}) {
        BlobBed bed(1e-10);
        GasEnergySettings s;
        s.exchange = treatment;
        GasEnergySolver energy(bed.grid, kRhoG, kCpG, s);
        energy.remember_voidage(bed.fields.voidage);
        const auto& g = bed.grid;
        std::vector<double> temperature(g.cell_count()), a(g.cell_count()), b(g.cell_count());
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                temperature[g.cell(i, j)] = (i > 5 && i < 12 && j > 20 && j < 35) ? 370.0 : kT0;
        std::vector<double> eps_old;
        const double dt = 1e-4, t_in = 330.0;
        double sum_in = 0, sum_out = 0, sum_ex = 0, sum_def = 0, sum_stored = 0, scale = 0, worst_rel = 0;
        double energy_start = 0.0;
        for (std::size_t c = 0; c < temperature.size(); ++c)
            energy_start += kRhoG * kCpG * g.cell_volume() * bed.fields.voidage[c] * temperature[c];
        for (int n = 1; n <= 400; ++n) {
            bed.advance(n * dt, dt, eps_old);
            bed.conductance(b);
            for (std::size_t c = 0; c < a.size(); ++c) a[c] = b[c] * (350.0 + 10.0 * bed.weight[c]);  // T_p
            const GasEnergyReport rep = energy.step(bed.fields, temperature, a, b, bed.inlet, t_in, dt);
            const double step_scale =
                std::abs(rep.energy_in) + std::abs(rep.energy_out) + std::abs(rep.exchange);
            worst_rel = std::max(worst_rel, std::abs(rep.imbalance) / step_scale);
            ASSERT_LT(std::abs(rep.continuity_defect), 1e-8 * rep.energy_in);
            sum_in += rep.energy_in * dt;
            sum_out += rep.energy_out * dt;
            sum_ex += rep.exchange * dt;
            sum_def += rep.continuity_defect * dt;
            sum_stored += rep.stored_change * dt;
            scale += step_scale * dt;
        }
        double energy_end = 0.0;
        for (std::size_t c = 0; c < temperature.size(); ++c)
            energy_end += kRhoG * kCpG * g.cell_volume() * bed.fields.voidage[c] * temperature[c];
        std::printf(
            "[ balance ] %s: in %.6g J, out %.6g J, exchange %.6g J, defect %.3g J, stored %.6g J, "
            "residual %.3g J; worst step |imbalance|/scale %.3g\n",
            treatment == ExchangeTreatment::explicit_gas ? "explicit" : "semi-implicit", sum_in, sum_out,
            sum_ex, sum_def, sum_stored, sum_stored - (sum_in - sum_out + sum_ex + sum_def), worst_rel);
        EXPECT_LT(worst_rel, 1e-12);
        EXPECT_NEAR(sum_stored, sum_in - sum_out + sum_ex + sum_def, 1e-12 * scale);
        EXPECT_NEAR(energy_end - energy_start, sum_stored,
                    1e-9 * scale);                  // the stored change is the content's
        EXPECT_GT(std::abs(sum_ex), 1e-3 * scale);  // exchange matters in this run
    }
}

// Particles and gas together in a closed box (no inlet, gas at rest): the particle update and the explicit
// gas step exchange the same energy, and gas + particles gain exactly the reaction heat.
class ParticlesAndGas : public ::testing::TestWithParam<bool> {};  // true: advance_..._in_cells
INSTANTIATE_TEST_SUITE_P(Coupling, ParticlesAndGas, ::testing::Values(false, true), [](const auto& info) {
    return info.param ? std::string("in_cells") : std::string("exchange_terms");
});

TEST_P(ParticlesAndGas, ConserveEnergyTogether) {
    const bool in_cells = GetParam();
    Channel box(2, 2, 2 * 3.756e-3, 2 * 3.643e-3, 0.45, 0.0);
    std::fill(box.fields.uy.begin(), box.fields.uy.end(), 0.0);
    const auto& g = box.grid;
    GasEnergySolver energy(g, kRhoG, kCpG);
    const double mc = particle_heat_capacity(), hs = pp_conductance();
    const int per_cell = 15;
    const std::size_t np = g.cell_count() * per_cell;
    std::vector<double> t_p(np), t_gp(np), cond(np, hs), q_r(np), heat(np);
    std::vector<std::int32_t> cell_of(np);
    for (std::size_t k = 0; k < np; ++k) {
        cell_of[k] = int(k / per_cell);
        t_p[k] = 343.0 + 0.7 * double(k % 11);
        q_r[k] = 1.2e-3 * double(k % 3);
    }
    auto total = [&] {
        double e = 0.0;
        for (std::size_t c = 0; c < g.cell_count(); ++c)
            e += kRhoG * kCpG * g.cell_volume() * box.fields.voidage[c] * box.temperature[c];
        for (double t : t_p) e += mc * t;
        return e;
    };
    const double e0 = total();
    double released = 0.0, worst_mismatch = 0.0, heat_sum = 0.0;
    const int steps = 20000;
    for (int n = 0; n < steps; ++n) {
        double given = 0.0;
        if (in_cells) {
            given = advance_particle_temperatures_in_cells(t_p, cell_of, cond, q_r, mc, kDt, box.temperature,
                                                           heat, box.a, box.b);
        } else {
            std::fill(box.a.begin(), box.a.end(), 0.0);
            std::fill(box.b.begin(), box.b.end(), 0.0);
            for (std::size_t k = 0; k < np; ++k) {
                t_gp[k] = box.temperature[cell_of[k]];
                const ExchangeTerms e =
                    exchange_terms(t_p[k], cond[k], q_r[k], mc, kDt);  // before the update
                box.a[cell_of[k]] += e.a;
                box.b[cell_of[k]] += e.b;
            }
            given = advance_particle_temperatures(t_p, t_gp, cond, q_r, mc, kDt, heat);
        }
        const GasEnergyReport rep =
            energy.step(box.fields, box.fields.voidage, box.temperature, box.a, box.b, box.inlet, kT0, kDt);
        worst_mismatch = std::max(worst_mismatch, std::abs(rep.exchange * kDt - given) / (1e-3 * kDt * np));
        for (double q : q_r) released += q * kDt;
        heat_sum += given;
    }
    const double e1 = total();
    std::printf(
        "[ closed box ] energy gained %.9g J, reaction heat %.9g J, relative error %.3g; worst "
        "particle/gas exchange mismatch per step %.3g (relative to 1 mW per particle)\n",
        e1 - e0, released, (e1 - e0 - released) / released, worst_mismatch);
    EXPECT_LT(worst_mismatch, 1e-8);
    EXPECT_NEAR(e1 - e0, released, 1e-6 * released);  // round-off of absolute energies ~ 1e-13 of e0
    EXPECT_GT(heat_sum, 0.0);
}

TEST(GasEnergy, StabilityCheckNamesTheCell) {
    Channel ch(4, 10, 4 * 3.756e-3, 10 * 3.643e-3, 1.0, 0.2);
    GasEnergySolver solver(ch.grid, kRhoG, kCpG);
    // C = u dt/dy = 1.1 in every cell: throws, names a cell, leaves T alone.
    const double dt = 1.1 * ch.grid.dy / 0.2;
    const std::vector<double> before = ch.temperature;
    try {
        solver.step(ch.fields, ch.fields.voidage, ch.temperature, ch.a, ch.b, ch.inlet, kT0 + 1, dt);
        FAIL() << "no throw";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("cell ("), std::string::npos) << what;
        EXPECT_NE(what.find("1.1"), std::string::npos) << what;
    }
    EXPECT_EQ(ch.temperature, before);
    // A stiff exchange term: explicit throws, semi-implicit does not.
    std::fill(ch.b.begin(), ch.b.end(), 0.0);
    ch.b[ch.grid.cell(1, 4)] = 10.0;  // W/K: eps rho c V / B = 1.7e-4 s
    ch.a[ch.grid.cell(1, 4)] = 10.0 * 350.0;
    EXPECT_THROW(solver.step(ch.fields, ch.fields.voidage, ch.temperature, ch.a, ch.b, ch.inlet, kT0, 1e-3),
                 Error);
    solver.settings().exchange = ExchangeTreatment::semi_implicit;
    const GasEnergyReport rep =
        solver.step(ch.fields, ch.fields.voidage, ch.temperature, ch.a, ch.b, ch.inlet, kT0, 1e-3);
    EXPECT_LT(rep.max_cell_number, 1.0);
    const double t = ch.temperature[ch.grid.cell(1, 4)];
    EXPECT_GT(t, kT0);
    EXPECT_LT(t, 350.0);
}

TEST(GasEnergy, OutletTemperatureIsFluxWeighted) {
    Channel ch(3, 4, 3e-3, 4e-3, 1.0, 0.0);
    const auto& g = ch.grid;
    ch.fields.uy[g.face_y(0, g.ny)] = 0.1;
    ch.fields.uy[g.face_y(1, g.ny)] = 0.3;
    ch.fields.uy[g.face_y(2, g.ny)] = -0.2;  // back-flow: not leaving
    ch.temperature[g.cell(0, g.ny - 1)] = 340.0;
    ch.temperature[g.cell(1, g.ny - 1)] = 350.0;
    ch.temperature[g.cell(2, g.ny - 1)] = 400.0;
    EXPECT_NEAR(outlet_temperature(g, ch.fields, ch.temperature), (0.1 * 340 + 0.3 * 350) / 0.4, 1e-12);
    std::fill(ch.fields.uy.begin(), ch.fields.uy.end(), 0.0);
    EXPECT_NEAR(outlet_temperature(g, ch.fields, ch.temperature), (340.0 + 350 + 400) / 3, 1e-12);
}

}  // namespace
