// One gas step (SimpleSolver::step) on the paper's grid: 41 x 105 cells, 0.154 m x 0.3825 m, depth 1 mm,
// PP at 3.1 MPa (rho_g = 74.84 kg/m^3), dt = 1.3e-5 s (Table 1), porous plate at 3 u_mf = 0.156 m/s.
// The voidage is bed-like and moves every step: a dense bed over the bottom third (eps ~ 0.45) with three
// rising bubbles (eps ~ 0.95, 0.3 m/s), a splash zone, and per-cell oscillations (particles jostling,
// +-0.005 at 20-200 Hz). beta from Ergun/Gidaspow (eps < 0.8) or Wen-Yu (eps >= 0.8) at |u - v| = U/eps.
// Arguments: preconditioner (0 frozen Cholesky, 1 MIC(0)), warm start (0 cold: p = 0 before every step,
// 1 previous pressure, 2 previous pressure extrapolated in time).
// Counters: linear (PCG) iterations per step, outer (SIMPLE) iterations per step, refactorizations per step,
// the worst relative mass imbalance seen.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hotbed/gas/simple_solver.hpp"

namespace {

using namespace hotbed;

struct BedScene {
    StaggeredGrid grid = StaggeredGrid::over_bed(41, 105, 0.154, 0.3825, 1.0e-3);
    double rho_g = 74.84, mu_g = 1.0e-5, d_p = 1.0e-3, u_sup = 0.156;
    std::vector<double> freq, phase;
    std::vector<double> beta, vx, vy, inlet;

    BedScene() {
        const std::size_t n = grid.cell_count();
        std::mt19937 rng(12345);
        std::uniform_real_distribution<double> uf(20.0, 200.0), up(0.0, 6.283185307179586);
        freq.resize(n);
        phase.resize(n);
        for (std::size_t c = 0; c < n; ++c) {
            freq[c] = uf(rng);
            phase[c] = up(rng);
        }
        beta.assign(n, 0.0);
        vx.assign(n, 0.0);
        vy.assign(n, 0.0);
        inlet.assign(std::size_t(grid.nx), u_sup);
    }

    // Voidage at time t (s) into eps, and the drag coefficient and particle velocity per cell.
    void fill(double t, std::vector<double>& eps) {
        const double bed_top = 0.13, splash = 0.02;
        const double bx[3] = {0.04, 0.09, 0.125}, by0[3] = {0.03, 0.07, 0.10}, br[3] = {0.010, 0.014, 0.008};
        for (int j = 0; j < grid.ny; ++j) {
            const double y = (j + 0.5) * grid.dy;
            for (int i = 0; i < grid.nx; ++i) {
                const double x = (i + 0.5) * grid.dx;
                const int c = grid.cell(i, j);
                double e = y < bed_top ? 0.45 : 0.45 + 0.55 * std::min(1.0, (y - bed_top) / splash);
                double wx = 0.0, wy = 0.0;
                for (int b = 0; b < 3; ++b) {
                    const double yb = by0[b] + std::fmod(0.3 * t, 0.1);
                    const double r2 = ((x - bx[b]) * (x - bx[b]) + (y - yb) * (y - yb)) / (br[b] * br[b]);
                    const double w = std::exp(-r2 * r2);  // a flat-topped bubble
                    e = e + (0.95 - e) * w;
                    wx += 0.1 * (x - bx[b]) / br[b] * std::exp(-0.5 * r2);
                    wy += 0.2 * std::exp(-0.5 * r2);
                }
                if (e < 0.9) e += 0.005 * std::sin(6.283185307179586 * freq[c] * t + phase[c]);
                e = std::min(e, 1.0);
                eps[c] = e;
                vx[c] = e < 0.99 ? wx : 0.0;
                vy[c] = e < 0.99 ? wy : 0.0;
                const double u = u_sup / e;
                if (e >= 0.999) {
                    beta[c] = 0.0;
                } else if (e < 0.8) {
                    beta[c] = 150.0 * (1 - e) * (1 - e) * mu_g / (e * d_p * d_p) + 1.75 * (1 - e) * rho_g * u / d_p;
                } else {
                    const double re = rho_g * e * d_p * u / mu_g;
                    const double cd = re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
                    beta[c] = 0.75 * cd * e * (1 - e) * rho_g * u / d_p * std::pow(e, -2.65);
                }
            }
        }
    }
};

void bm_gas_step(benchmark::State& state) {
    BedScene scene;
    SimpleSettings settings;
    settings.preconditioner =
        state.range(0) == 0 ? PressurePreconditioner::frozen_cholesky : PressurePreconditioner::mic0;
    const int warm = int(state.range(1));
    settings.extrapolate_pressure = warm == 2;
    const double dt = 1.3e-5;
    SimpleSolver solver(scene.grid, scene.rho_g, settings);
    GasFields f = GasFields::for_grid(scene.grid, 1.0);
    double t = 0.0;
    scene.fill(t, f.voidage);
    solver.initialise_hydrostatic(f, scene.inlet, 667.0);
    // Spin up 200 steps so that pressure and velocity are the scene's own.
    for (int n = 0; n < 200; ++n) {
        t += dt;
        scene.fill(t, f.voidage);
        solver.step(f, scene.beta, scene.vx, scene.vy, scene.inlet, dt);
    }
    long steps = 0, linear = 0, outer = 0, refactors = 0;
    double worst_imbalance = 0.0;
    for (auto _ : state) {
        state.PauseTiming();
        t += dt;
        scene.fill(t, f.voidage);
        if (warm == 0) std::fill(f.pressure.begin(), f.pressure.end(), 0.0);
        state.ResumeTiming();
        const GasStepReport rep = solver.step(f, scene.beta, scene.vx, scene.vy, scene.inlet, dt);
        benchmark::DoNotOptimize(f.pressure.data());
        ++steps;
        linear += rep.linear_iterations;
        outer += rep.outer_iterations;
        refactors += rep.refactored ? 1 : 0;
        worst_imbalance = std::max(worst_imbalance, std::abs(rep.relative_mass_imbalance));
    }
    state.counters["lin_its"] = double(linear) / double(std::max(steps, 1L));
    state.counters["outer"] = double(outer) / double(std::max(steps, 1L));
    state.counters["refactor"] = double(refactors) / double(std::max(steps, 1L));
    state.counters["imbalance"] = worst_imbalance;
}

}  // namespace

BENCHMARK(bm_gas_step)
    ->ArgNames({"precond", "warm"})
    ->Args({0, 2})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 2})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
