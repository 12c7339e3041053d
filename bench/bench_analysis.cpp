// The analysis observers on the paper's short bed size: 14,000 particles, 41 x 105 fluid cells, 20 x 52
// sampling cells. Particles are placed at random over the lower 0.15 m (about a fluidized bed) in random
// memory order (the worst case for the binning loops). Figure: time per call; items_per_second counts
// particles (cells for the voidage histogram).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "hotbed/analysis/hot_spots.hpp"
#include "hotbed/analysis/mixing_index.hpp"
#include "hotbed/analysis/profiles.hpp"
#include "hotbed/analysis/voidage_histogram.hpp"

namespace {

constexpr double kWidth = 0.154, kHeight = 0.3825;
constexpr std::size_t kParticles = 14000;

struct Snapshot {
    hotbed::StaggeredGrid grid = hotbed::StaggeredGrid::over_bed(41, 105, kWidth, kHeight, 1e-3);
    std::vector<double> x, y, vx, vy, temperature, voidage, gas_temperature;
    std::vector<std::int32_t> id;
    std::vector<std::uint8_t> tracer;
};

const Snapshot& snapshot() {
    static const Snapshot s = [] {
        Snapshot s;
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> ux(0.0, kWidth), uy(0.0, 0.15), uv(-0.3, 0.3),
            ut(363.0, 420.0), ue(0.35, 1.0);
        for (std::size_t k = 0; k < kParticles; ++k) {
            s.x.push_back(ux(rng));
            s.y.push_back(uy(rng));
            s.vx.push_back(uv(rng));
            s.vy.push_back(uv(rng));
            s.temperature.push_back(ut(rng));
            s.id.push_back(std::int32_t(k));
        }
        std::shuffle(s.id.begin(), s.id.end(), rng);
        s.tracer.resize(kParticles);
        hotbed::tag_tracers_below(s.y, hotbed::kTracerHeight, s.tracer);
        for (std::size_t c = 0; c < s.grid.cell_count(); ++c) {
            s.voidage.push_back(ue(rng));
            s.gas_temperature.push_back(ut(rng));
        }
        return s;
    }();
    return s;
}

void BM_MixingIndex(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::MixingIndex mixing;
    for (auto _ : state) {
        const hotbed::MixingResult r = mixing.evaluate(s.x, s.y, s.tracer);
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * kParticles));
}
BENCHMARK(BM_MixingIndex);

void BM_TagTracers(benchmark::State& state) {
    const Snapshot& s = snapshot();
    std::vector<std::uint8_t> flags(kParticles);
    for (auto _ : state) {
        benchmark::DoNotOptimize(hotbed::tag_tracers_below(s.y, hotbed::kTracerHeight, flags));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * kParticles));
}
BENCHMARK(BM_TagTracers);

void BM_VoidageHistogram(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::VoidageHistogram h;
    for (auto _ : state) {
        benchmark::DoNotOptimize(h.sample(1.0, s.voidage));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * s.grid.cell_count()));
}
BENCHMARK(BM_VoidageHistogram);

void BM_VerticalProfiles(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::VerticalProfiles prof(s.grid);
    for (auto _ : state) {
        benchmark::DoNotOptimize(prof.sample(1.0, s.y, s.temperature, s.gas_temperature));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * kParticles));
}
BENCHMARK(BM_VerticalProfiles);

void BM_SolidVelocityField(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::SolidVelocityField field(s.grid);
    for (auto _ : state) {
        benchmark::DoNotOptimize(field.sample(1.0, s.x, s.y, s.vx, s.vy));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * kParticles));
}
BENCHMARK(BM_SolidVelocityField);

void BM_HotSpotTracker(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::HotSpotTracker tracker(kParticles);
    double t = 0.0;
    for (auto _ : state) {
        t += 1e-3;
        const hotbed::HotSpotState& r = tracker.update(t, 1e-3, s.temperature, s.id, s.x, s.y, 400.0);
        benchmark::DoNotOptimize(r.hottest_temperature);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations() * kParticles));
}
BENCHMARK(BM_HotSpotTracker);

// The CSV writes (text building + atomic write with fsync), for scale.
void BM_SolidVelocityFieldWriteCsv(benchmark::State& state) {
    const Snapshot& s = snapshot();
    hotbed::SolidVelocityField field(s.grid);
    field.sample(1.0, s.x, s.y, s.vx, s.vy);
    const auto path = std::filesystem::temp_directory_path() / "hotbed_bench_solid_velocity.csv";
    for (auto _ : state) field.write_csv(path);
    std::filesystem::remove(path);
    state.SetItemsProcessed(std::int64_t(state.iterations() * s.grid.cell_count()));
}
BENCHMARK(BM_SolidVelocityFieldWriteCsv)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
