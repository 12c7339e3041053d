// The frozen pressure factor on wide beds: StripCholesky (vertical separators, strips of at most W columns)
// against one BandCholesky of bandwidth nx, for nx = 41, 82, 164, 328 and ny = 105 (the paper's grid and
// beds 2, 4 and 8 times as wide). A pressure-like matrix: couplings over 3 orders of magnitude in blobs
// (dense bed vs bubbles), Dirichlet on the top row.
// Arguments: nx, W (strip width; Band*: unused), threads. Counter per_cell: seconds per cell (factor, or one
// application z = M^{-1} r in single precision).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hotbed/gas/band_cholesky.hpp"
#include "hotbed/gas/strip_cholesky.hpp"
#include "support/pressure_matrix.hpp"

namespace {

using namespace hotbed;

constexpr int kNy = 105;

struct Matrix {
    int nx, ny;
    std::vector<double> diag, east, north, r, z;

    Matrix(int nx_, int ny_) : nx(nx_), ny(ny_) {
        const std::size_t n = std::size_t(nx) * ny;
        z.assign(n, 0.0);
        std::mt19937 rng(4321);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<double> g(n);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                // a bed over the lower two thirds with bubbles (~8 cells, every ~20 columns), freeboard above
                const double bubble = std::sin(0.16 * i) * std::sin(0.12 * j) > 0.8 ? 1.0 : 0.0;
                const double w = j > 2 * ny / 3 ? 1.0 : bubble;
                g[i + nx * j] = std::pow(10.0, -3.0 + 3.0 * w) * (0.5 + u(rng));
            }
        test::assemble_pressure_matrix(nx, ny, g, diag, east, north);
        r.resize(n);
        std::uniform_real_distribution<double> ur(-1.0, 1.0);
        for (double& x : r) x = ur(rng);
    }
    double cells() const { return double(nx) * ny; }
};

void per_cell(benchmark::State& state, double cells) {
    state.counters["per_cell"] =
        benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BandFactor(benchmark::State& state) {
    Matrix a(int(state.range(0)), kNy);
    BandCholesky f;
    f.resize(a.nx * a.ny, a.nx);
    for (auto _ : state) f.factor(a.diag.data(), a.east.data(), a.north.data());
    per_cell(state, a.cells());
}

void BandSolve(benchmark::State& state) {
    Matrix a(int(state.range(0)), kNy);
    BandCholesky f;
    f.resize(a.nx * a.ny, a.nx);
    f.factor(a.diag.data(), a.east.data(), a.north.data());
    const std::size_t n = a.r.size();
    for (auto _ : state) {  // as SimpleSolver applies it: r in, z out, in double
        float* y = f.work();
        for (std::size_t c = 0; c < n; ++c) y[c] = float(a.r[c]);
        f.forward();
        f.backward();
        for (std::size_t c = 0; c < n; ++c) a.z[c] = y[c];
        benchmark::DoNotOptimize(a.z.data());
    }
    per_cell(state, a.cells());
}

void StripFactor(benchmark::State& state) {
    Matrix a(int(state.range(0)), kNy);
    StripCholesky f;
    f.resize(a.nx, a.ny, int(state.range(1)), int(state.range(2)));
    for (auto _ : state) f.factor(a.diag.data(), a.east.data(), a.north.data());
    per_cell(state, a.cells());
    state.counters["strips"] = f.strips();
}

void StripSolve(benchmark::State& state) {
    Matrix a(int(state.range(0)), kNy);
    StripCholesky f;
    f.resize(a.nx, a.ny, int(state.range(1)), int(state.range(2)));
    f.factor(a.diag.data(), a.east.data(), a.north.data());
    for (auto _ : state) {
        f.solve(a.r.data(), a.z.data());
        benchmark::DoNotOptimize(a.z.data());
    }
    per_cell(state, a.cells());
    state.counters["strips"] = f.strips();
}

void band_args(benchmark::internal::Benchmark* b) {
    for (int nx : {41, 82, 164, 328}) b->Args({nx, 0, 1});
}
void strip_args(benchmark::internal::Benchmark* b) {
    for (int w : {16, 20, 40})
        for (int nx : {41, 82, 164, 328}) b->Args({nx, w, 1});
    for (int nx : {41, 82, 164, 328}) b->Args({nx, 16, 2});
}

}  // namespace

BENCHMARK(BandFactor)->Apply(band_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BandSolve)->Apply(band_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(StripFactor)->Apply(strip_args)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(StripSolve)->Apply(strip_args)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
