// The particle phase on the paper's settled 14,000-particle PP bed (cases/pp_settle.toml): particle-steps
// per second on 1 and 2 threads. The bed is settled once (0.5 s of the case, 2 threads), then each
// benchmark steps a copy of it. Figure: the items_per_second column = particle-steps per second.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "hotbed/core/derived.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/simulation.hpp"

namespace {

struct SettledBed {
    hotbed::Case c;
    hotbed::Particles particles;
};

const SettledBed& settled_bed() {
    static const SettledBed bed = [] {
        SettledBed b;
        b.c = hotbed::load_case(HOTBED_SOURCE_DIR "/cases/pp_settle.toml");
        hotbed::Simulation sim(b.c, 2);
        sim.run_until(b.c.time.end);
        b.particles = sim.particles();
        const auto o = sim.observe();
        std::fprintf(stderr, "settled bed: %zu particles, height %.4f m, kinetic energy %.3g J\n", b.particles.size(),
                     o.bed_height, o.kinetic_energy);
        return b;
    }();
    return bed;
}

void BM_SettledBed(benchmark::State& state) {
    const SettledBed& bed = settled_bed();
    hotbed::Particles p = bed.particles;
    const int threads = int(state.range(0));
    hotbed::DemSolver dem(hotbed::contact_model_for(bed.c), hotbed::Box{bed.c.bed.width, bed.c.bed.height},
                          hotbed::time_step(bed.c), hotbed::kGravity,
                          bed.c.particles.neighbour_skin * bed.c.particles.diameter, threads);
    dem.initialise(p);
    for (auto _ : state) dem.step(p);
    state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
    state.counters["contacts"] = double(dem.contact_count());
    state.counters["rebuilds"] = double(dem.rebuild_count());
}
BENCHMARK(BM_SettledBed)->Arg(1)->Arg(2)->ArgName("threads")->MinTime(3.0)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
