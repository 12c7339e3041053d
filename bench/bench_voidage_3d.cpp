// The voidage of a 3-D cell (issue 27): one sphere's volume split over the cells of a uniform 3-D grid
// (coupling/sphere_box_volume.hpp), per sphere. 4,096 spheres of 1 mm at random positions in cubic cells of
// 1, 2 or 4 diameters (the argument): in cells of 2 diameters about 1 - (1 - 1/2)^3 = 7/8 of them cross a
// face (the costly case), in cells of 4 diameters 1 - (3/4)^3 = 58 %.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "hotbed/coupling/sphere_box_volume.hpp"

namespace {

using namespace hotbed;

void bm_sphere_cell_pieces(benchmark::State& state) {
    const double d = 1e-3, h = d * double(state.range(0));
    UniformGrid3d g;
    g.n = {20, 40, 10};
    g.h = {h, h, h};
    const std::size_t n = 4096;
    std::vector<std::array<double, 3>> centres(n);
    std::mt19937_64 rng(27);
    for (auto& c : centres) {
        for (int a = 0; a < 3; ++a) c[a] = std::uniform_real_distribution<double>(d, g.n[a] * h - d)(rng);
    }
    std::vector<double> solid(std::size_t(g.n[0] * g.n[1] * g.n[2]), 0.0);
    for (auto _ : state) {
        for (const auto& c : centres) {
            const SphereCellPieces p = sphere_cell_pieces(c, 0.5 * d, g);
            for (int q = 0; q < p.count; ++q) solid[std::size_t(p.cell[q])] += p.volume[q];
        }
        benchmark::DoNotOptimize(solid.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
}
BENCHMARK(bm_sphere_cell_pieces)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
