// The gas-particle coupling of one gas step on the paper's bed: 14,000 particles of 1 mm (PP, Table 1-2) in the
// lower 0.15 m of the 41 x 105 grid (0.154 m x 0.3825 m, one diameter deep), sorted by height as the DEM leaves
// them, with a jostling velocity; the gas rising at 3 u_mf / eps. Per iteration: deposit (Appendix B, voidage
// and the shares), exchange coefficients (Ergun/Wen-Yu per cell and share, Eqs. A.9-A.15) and the gas force
// on every particle (Eq. A.16): what the "deposit" and "gas_forces" stages of `hotbed run --profile` cost
// per gas step. Argument: threads; mixed = 1 gives every third particle 0.6 mm (the polydisperse path).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hotbed/coupling/gas_particle_coupling.hpp"

namespace {

using namespace hotbed;

void bm_coupling_gas_step(benchmark::State& state) {
    const int threads = int(state.range(0));
    const bool mixed = state.range(1) != 0;
    const double d = 1e-3;
    const StaggeredGrid grid = StaggeredGrid::over_bed(41, 105, 0.154, 0.3825, d);
    const std::size_t n = 14000;
    Particles p;
    p.resize(n);
    p.set_spheres(0.5 * d, 667.0);
    if (mixed)
        for (std::size_t k = 0; k < n; k += 3) p.set_sphere(k, 0.3e-3, 667.0);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(d, 0.154 - d), uy(d, 0.15);
    std::normal_distribution<double> uv(0.0, 0.1);
    for (std::size_t k = 0; k < n; ++k) p.y[k] = uy(rng);
    std::sort(p.y.begin(), p.y.end());
    for (std::size_t k = 0; k < n; ++k) {
        p.x[k] = ux(rng);
        p.vx[k] = uv(rng);
        p.vy[k] = uv(rng);
    }
    CouplingProperties props{74.84, 1e-5, d, DragLaw::gidaspow, 0.2, threads};
    GasParticleCoupling coupling(grid, props, n);
    GasFields f = GasFields::for_grid(grid, 1.0);
    std::fill(f.uy.begin(), f.uy.end(), 0.3);
    for (auto _ : state) {
        coupling.deposit(p, f);
        coupling.exchange_coefficients(p, f);
        const CouplingTotals t = coupling.particle_forces(p, f);
        benchmark::DoNotOptimize(t);
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(n));
}

}  // namespace

BENCHMARK(bm_coupling_gas_step)
    ->ArgNames({"threads", "mixed"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
