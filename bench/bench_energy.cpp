// The energy balances on the paper's case: one gas energy step (Eq. 1, GasEnergySolver::step) on the 41 x 105
// grid (0.154 m x 0.3825 m, depth 1 mm, PP at 3.1 MPa, dt = 1.3e-5 s, porous plate at 3 u_mf = 0.156 m/s,
// velocities from one SimpleSolver step through a bed-like voidage), and the particle update (Eq. 7) for
// 14,000 particles:
//   bm_particle_update:  advance_particle_temperatures alone (the exact exponential, heat to the gas);
//   bm_particle_thermal: the whole per-particle thermal pass a coupled step needs: gather T_g and the slip
//                        speed from the particle's cell, h_p by Ranz-Marshall (Eqs. 3-4, one sqrt), Q_r by
//                        Arrhenius (Eq. 5, one exp), the A/B exchange terms scattered to the cells, then the
//                        update; plus zeroing A/B. held = 0: h_p and Q_r computed every step; 1: Q_r held;
//                        2: both held (the caller refreshes them on its own schedule);
//   bm_particle_exchange_fused: advance_particle_temperatures_in_cells, the one-pass form of held = 2.
// Budget: the energy equations may add at most 15 % to a coupled step of ~0.5-0.8 ms (75-120 us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/coupling/heat_transfer.hpp"
#include "hotbed/coupling/particle_energy.hpp"
#include "hotbed/gas/gas_energy.hpp"
#include "hotbed/gas/simple_solver.hpp"

namespace {

using namespace hotbed;

constexpr double kRhoG = 74.84, kCpG = 1.67e3, kMuG = 1.0e-5, kLambdaG = 2.09e-2, kDp = 1.0e-3;
constexpr double kRhoP = 667.0, kCpP = 1.67e3, kUSup = 0.156, kDt = 1.3e-5;
constexpr int kParticles = 14000;

struct Scene {
    StaggeredGrid grid = StaggeredGrid::over_bed(41, 105, 0.154, 0.3825, kDp);
    GasFields fields = GasFields::for_grid(grid, 1.0);
    std::vector<double> beta, vx, vy, inlet, eps_old, temperature, a, b;

    static void voidage(const StaggeredGrid& g, double t, std::vector<double>& eps) {
        const double bx[3] = {0.04, 0.09, 0.125}, by[3] = {0.03, 0.07, 0.10}, br[3] = {0.010, 0.014, 0.008};
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy;
                double e = y < 0.13 ? 0.45 : 0.45 + 0.55 * std::min(1.0, (y - 0.13) / 0.02);
                for (int k = 0; k < 3; ++k) {
                    const double yb = by[k] + 0.3 * t;
                    const double r2 = ((x - bx[k]) * (x - bx[k]) + (y - yb) * (y - yb)) / (br[k] * br[k]);
                    e += (0.95 - e) * std::exp(-r2 * r2);
                }
                eps[g.cell(i, j)] = std::min(e, 1.0);
            }
    }

    Scene() {
        const std::size_t n = grid.cell_count();
        beta.assign(n, 0.0);
        vx.assign(n, 0.0);
        vy.assign(n, 0.0);
        inlet.assign(std::size_t(grid.nx), kUSup);
        voidage(grid, 0.0, fields.voidage);
        SimpleSolver gas(grid, kRhoG);
        gas.initialise_hydrostatic(fields, inlet, kRhoP);
        auto set_beta = [&] {
            for (std::size_t c = 0; c < n; ++c) {
                const double e = fields.voidage[c];
                beta[c] = e < 0.999 ? 150.0 * (1 - e) * (1 - e) * kMuG / (e * kDp * kDp) +
                                          1.75 * (1 - e) * kRhoG * (kUSup / e) / kDp
                                    : 0.0;
            }
        };
        for (int s = 1; s <= 20; ++s) {
            eps_old = fields.voidage;
            voidage(grid, s * kDt, fields.voidage);
            set_beta();
            gas.step(fields, beta, vx, vy, inlet, kDt);
        }
        // Hot emulsion, cooler bubbles; particles of the cell 1 K hotter than the gas.
        temperature.assign(n, 343.0);
        a.assign(n, 0.0);
        b.assign(n, 0.0);
        const double vp = kPi * kDp * kDp * kDp / 6.0, hs = 439.0 * kPi * kDp * kDp;
        for (std::size_t c = 0; c < n; ++c) {
            temperature[c] = 343.0 + 3.0 * (1.0 - fields.voidage[c]);
            b[c] = (1.0 - fields.voidage[c]) * grid.cell_volume() / vp * hs;
            a[c] = b[c] * (temperature[c] + 1.0);
        }
    }
};

void bm_gas_energy_step(benchmark::State& state) {
    Scene scene;
    GasEnergySettings settings;
    settings.exchange =
        state.range(0) == 0 ? ExchangeTreatment::explicit_gas : ExchangeTreatment::semi_implicit;
    GasEnergySolver solver(scene.grid, kRhoG, kCpG, settings);
    GasEnergyReport rep;
    for (auto _ : state) {
        rep = solver.step(scene.fields, scene.eps_old, scene.temperature, scene.a, scene.b, scene.inlet,
                          343.0, kDt);
        benchmark::DoNotOptimize(scene.temperature.data());
    }
    state.counters["N_max"] = rep.max_cell_number;
    state.counters["imbalance_W"] = rep.imbalance;
    state.counters["cells"] = double(scene.grid.cell_count());
}

struct Swarm {
    std::vector<double> temperature, gas_temperature, conductance, reaction_heat, heat;
    std::vector<double> x, y, slip;
    std::vector<std::int32_t> cell;
    explicit Swarm(const StaggeredGrid& g) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> ut(343.0, 348.0), ux(0.0, g.width()), uy(0.0, 0.13),
            us(0.0, 0.5);
        const double hs = 439.0 * kPi * kDp * kDp;
        for (int k = 0; k < kParticles; ++k) {
            temperature.push_back(ut(rng));
            gas_temperature.push_back(ut(rng));
            conductance.push_back(hs * (0.8 + 0.4 * us(rng)));
            reaction_heat.push_back(1.19e-3);
            heat.push_back(0.0);
            x.push_back(ux(rng));
            y.push_back(uy(rng));
            slip.push_back(us(rng));
        }
        // Sorted by cell, as the DEM keeps them.
        std::vector<std::int32_t> order(kParticles);
        for (int k = 0; k < kParticles; ++k) order[k] = k;
        std::sort(order.begin(), order.end(),
                  [&](int p, int q) { return g.cell_of(x[p], y[p]) < g.cell_of(x[q], y[q]); });
        std::vector<double> xs(kParticles), ys(kParticles);
        for (int k = 0; k < kParticles; ++k) {
            xs[k] = x[order[k]];
            ys[k] = y[order[k]];
        }
        x = xs;
        y = ys;
        for (int k = 0; k < kParticles; ++k) cell.push_back(g.cell_of(x[k], y[k]));
    }
};

void bm_particle_update(benchmark::State& state) {
    const StaggeredGrid grid = StaggeredGrid::over_bed(41, 105, 0.154, 0.3825, kDp);
    Swarm s(grid);
    const double mc = kRhoP * kPi * kDp * kDp * kDp / 6.0 * kCpP;
    for (auto _ : state) {
        const double q = advance_particle_temperatures(s.temperature, s.gas_temperature, s.conductance,
                                                       s.reaction_heat, mc, kDt, s.heat);
        benchmark::DoNotOptimize(q);
    }
    state.counters["particles"] = kParticles;
}

void bm_particle_thermal(benchmark::State& state) {
    Scene scene;
    Swarm s(scene.grid);
    const double mc = kRhoP * kPi * kDp * kDp * kDp / 6.0 * kCpP, area = kPi * kDp * kDp;
    const double rm = 0.6 * std::cbrt(prandtl(kCpG, kMuG, kLambdaG));  // per case
    const double re_per_speed = kRhoG * kDp / kMuG, k_p0 = 8.948e-6, e_act = 10585.0, p_r = 3.1e6;
    const double w_c = 7.0e-10, heat_of_reaction = 2.51e6;
    std::vector<double>& a = scene.a;
    std::vector<double>& b = scene.b;
    const int mode = int(state.range(0));  // 0: h_p and Q_r every step; 1: Q_r held; 2: h_p and Q_r held
    for (auto _ : state) {
        std::fill(a.begin(), a.end(), 0.0);
        std::fill(b.begin(), b.end(), 0.0);
        for (int k = 0; k < kParticles; ++k) {
            const int c = s.cell[k];
            s.gas_temperature[k] = scene.temperature[c];
            if (mode < 2) {
                const double nu = 2.0 + rm * std::sqrt(re_per_speed * s.slip[k]);  // Eq. (3)
                s.conductance[k] = nu * kLambdaG / kDp * area;                     // Eq. (4)
            }
            if (mode < 1)
                s.reaction_heat[k] = polymerization_heat_rate(
                    polymerization_rate(arrhenius_rate_factor(k_p0, e_act, s.temperature[k], p_r), w_c),
                    heat_of_reaction);  // Eq. (5)
            const ExchangeTerms e =
                exchange_terms(s.temperature[k], s.conductance[k], s.reaction_heat[k], mc, kDt);
            a[c] += e.a;
            b[c] += e.b;
        }
        const double q = advance_particle_temperatures(s.temperature, s.gas_temperature, s.conductance,
                                                       s.reaction_heat, mc, kDt, s.heat);
        benchmark::DoNotOptimize(q);
        benchmark::DoNotOptimize(a.data());
    }
    state.counters["particles"] = kParticles;
}

// The one-pass coupling: advance_particle_temperatures_in_cells (gather T_g by cell, update, scatter A/B),
// h_p and Q_r as given (held, or refreshed by the caller on its own schedule).
void bm_particle_exchange_fused(benchmark::State& state) {
    Scene scene;
    Swarm s(scene.grid);
    const double mc = kRhoP * kPi * kDp * kDp * kDp / 6.0 * kCpP;
    for (auto _ : state) {
        const double q =
            advance_particle_temperatures_in_cells(s.temperature, s.cell, s.conductance, s.reaction_heat, mc,
                                                   kDt, scene.temperature, s.heat, scene.a, scene.b);
        benchmark::DoNotOptimize(q);
        benchmark::DoNotOptimize(scene.a.data());
    }
    state.counters["particles"] = kParticles;
}

}  // namespace

BENCHMARK(bm_gas_energy_step)->ArgName("semi_implicit")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_particle_update)->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_particle_exchange_fused)->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_particle_thermal)->ArgName("held")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
