// Snapshot outputs for the paper's 14,000-particle bed (0.154 m x 0.3825 m, 41 x 105 gas cells): the VTK
// documents (.vtp particles with 4 scalars, velocity, id, tracer, radius and diameter; .vtr grid with 3 cell
// scalars and the gas velocity), built in memory and written atomically (fsync included), and the PNG
// pictures (particles, a cell field, solid-velocity vectors, a line plot).
// Budget: outputs < 5 % of a run; at one snapshot per 0.05 s of simulated time and 20-60 wall seconds per
// simulated second, a snapshot may cost up to 0.05 * 20 * 0.05 = 50 ms (all files together).
// Counters: bytes = size of the file written.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "hotbed/io/png_writer.hpp"
#include "hotbed/io/vtk_writer.hpp"

namespace {

using namespace hotbed;

struct BedSnapshot {
    static constexpr double kWidth = 0.154, kHeight = 0.3825, kRadius = 0.5e-3;
    static constexpr int kParticles = 14000;
    StaggeredGrid grid = StaggeredGrid::over_bed(41, 105, kWidth, kHeight, 2.0 * kRadius);
    std::vector<double> x, y, vx, vy, omega, temperature, catalyst_mass, polymer_mass;
    std::vector<std::int32_t> id;
    std::vector<std::uint8_t> tracer;
    std::vector<double> voidage, pressure, gas_temperature, ugx, ugy;
    std::filesystem::path dir;

    BedSnapshot() {
        std::mt19937 rng(2024);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (int p = 0; p < kParticles; ++p) {
            x.push_back(kRadius + u(rng) * (kWidth - 2 * kRadius));
            y.push_back(kRadius + u(rng) * (kHeight - 2 * kRadius));
            vx.push_back(0.1 * (u(rng) - 0.5));
            vy.push_back(0.3 * (u(rng) - 0.5));
            omega.push_back(100.0 * (u(rng) - 0.5));
            temperature.push_back(343.15 + 10.0 * u(rng));
            catalyst_mass.push_back(1e-9 * (1.0 + u(rng)));
            polymer_mass.push_back(1e-7 * u(rng));
            id.push_back(p);
            tracer.push_back(x.back() < 0.5 * kWidth ? 1 : 0);
        }
        const std::size_t n = grid.cell_count();
        for (std::size_t c = 0; c < n; ++c) {
            voidage.push_back(0.4 + 0.6 * u(rng));
            pressure.push_back(3000.0 * u(rng));
            gas_temperature.push_back(343.15 + 5.0 * u(rng));
            ugx.push_back(0.05 * (u(rng) - 0.5));
            ugy.push_back(0.3 * u(rng));
        }
        dir = std::filesystem::temp_directory_path() / "hotbed_bench_output";
        std::filesystem::create_directories(dir);
    }

    VtpParticles particles() const {
        VtpParticles p;
        p.x = x;
        p.y = y;
        p.z = kRadius;
        p.uniform_radius = kRadius;
        p.scalars = {{"temperature", temperature},
                     {"catalyst_mass", catalyst_mass},
                     {"polymer_mass", polymer_mass},
                     {"omega", omega}};
        p.vectors = {{"velocity", vx, vy}};
        p.integers = {{"id", std::span<const std::int32_t>(id)},
                      {"tracer", std::span<const std::uint8_t>(tracer)}};
        return p;
    }
    VtrGridFields gas() const {
        VtrGridFields g;
        g.grid = grid;
        g.cell_scalars = {{"voidage", voidage}, {"pressure", pressure}, {"gas_temperature", gas_temperature}};
        g.cell_vectors = {{"gas_velocity", ugx, ugy}};
        return g;
    }
    BedPictureOptions picture(const char* label) const {
        BedPictureOptions o;
        o.title = "bench_bed  t = 6.20 s";
        o.value_label = label;
        return o;
    }
};

const BedSnapshot& bed() {
    static const BedSnapshot b;
    return b;
}

VtkEncoding encoding_of(const benchmark::State& state) {
    return state.range(0) == 0 ? VtkEncoding::kAscii : VtkEncoding::kAppendedRaw;
}

void BM_VtpString(benchmark::State& state) {
    const VtpParticles p = bed().particles();
    std::size_t bytes = 0;
    for (auto _ : state) {
        const std::string doc = particles_vtp_string(p, encoding_of(state));
        bytes = doc.size();
        benchmark::DoNotOptimize(doc.data());
    }
    state.counters["bytes"] = double(bytes);
    state.SetLabel(state.range(0) == 0 ? "ascii" : "appended raw");
}
BENCHMARK(BM_VtpString)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_WriteVtp(benchmark::State& state) {
    const VtpParticles p = bed().particles();
    const auto path = bed().dir / "particles.vtp";
    for (auto _ : state) write_particles_vtp(path, p, encoding_of(state));
    state.counters["bytes"] = double(std::filesystem::file_size(path));
    state.SetLabel(state.range(0) == 0 ? "ascii" : "appended raw");
}
BENCHMARK(BM_WriteVtp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_WriteVtr(benchmark::State& state) {
    const VtrGridFields g = bed().gas();
    const auto path = bed().dir / "gas.vtr";
    for (auto _ : state) write_grid_vtr(path, g, encoding_of(state));
    state.counters["bytes"] = double(std::filesystem::file_size(path));
    state.SetLabel(state.range(0) == 0 ? "ascii" : "appended raw");
}
BENCHMARK(BM_WriteVtr)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_WritePvd(benchmark::State& state) {
    PvdCollection pvd;
    for (int k = 0; k < 200; ++k) pvd.add(0.05 * k, "particles/particles_" + std::to_string(k) + ".vtp");
    const auto path = bed().dir / "particles.pvd";
    for (auto _ : state) pvd.write(path);
    state.counters["bytes"] = double(std::filesystem::file_size(path));
}
BENCHMARK(BM_WritePvd)->Unit(benchmark::kMillisecond);

void BM_RenderParticlesPng(benchmark::State& state) {
    const BedSnapshot& b = bed();
    const auto path = b.dir / "particles.png";
    const std::vector<double> radius{BedSnapshot::kRadius};
    const BedPictureOptions o = b.picture("particle temperature (K)");
    for (auto _ : state) render_particles_png(path, o, b.x, b.y, radius, b.temperature);
    state.counters["bytes"] = double(std::filesystem::file_size(path));
}
BENCHMARK(BM_RenderParticlesPng)->Unit(benchmark::kMillisecond);

void BM_RenderCellFieldPng(benchmark::State& state) {
    const BedSnapshot& b = bed();
    const auto path = b.dir / "gas_temperature.png";
    const BedPictureOptions o = b.picture("gas temperature (K)");
    for (auto _ : state) render_cell_field_png(path, o, b.grid.nx, b.grid.ny, b.gas_temperature);
    state.counters["bytes"] = double(std::filesystem::file_size(path));
}
BENCHMARK(BM_RenderCellFieldPng)->Unit(benchmark::kMillisecond);

// Solid velocity averaged per cell on a 14 x 35 grid (cell_mean included), as for Fig. 9.
void BM_RenderVectorsPng(benchmark::State& state) {
    const BedSnapshot& b = bed();
    const auto path = b.dir / "vectors.png";
    const BedPictureOptions o = b.picture("");
    for (auto _ : state) {
        const auto mvx = cell_mean(14, 35, BedSnapshot::kWidth, BedSnapshot::kHeight, b.x, b.y, b.vx);
        const auto mvy = cell_mean(14, 35, BedSnapshot::kWidth, BedSnapshot::kHeight, b.x, b.y, b.vy);
        render_vectors_png(path, o, CellVectors{14, 35, mvx, mvy});
    }
    state.counters["bytes"] = double(std::filesystem::file_size(path));
}
BENCHMARK(BM_RenderVectorsPng)->Unit(benchmark::kMillisecond);

// Two series of 2,000 points (a 100 s run sampled every 0.05 s).
void BM_RenderLinePlotPng(benchmark::State& state) {
    std::vector<double> t, a, m;
    for (int k = 0; k < 2000; ++k) {
        t.push_back(0.05 * k);
        a.push_back(std::exp(-0.05 * t.back()) + 1e-3);
        m.push_back(1.0 + 10.0 * std::exp(-0.05 * t.back()));
    }
    const std::vector<LineSeries> series{{"sigma/sigma_0", t, a}, {"sigma/sigma_r", t, m}};
    LinePlotOptions o;
    o.title = "bench_bed  mixing";
    o.y_label = "mixing index (-)";
    o.log_y = true;
    const auto path = bed().dir / "mixing.png";
    for (auto _ : state) render_line_plot_png(path, o, series);
    state.counters["bytes"] = double(std::filesystem::file_size(path));
}
BENCHMARK(BM_RenderLinePlotPng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
