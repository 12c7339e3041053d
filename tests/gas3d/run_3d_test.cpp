// The run with the gas resolved through the depth (issue 27): `hotbed run` of cases/slab_air_3d.toml writes
// the 3-D grid for ParaView, the slices and the hottest particle's z; the gas there carries the fluidized
// bed's weight as the depth-averaged gas does.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "hotbed/core/case.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/gas/distributor.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/simulation.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {
namespace {

namespace fs = std::filesystem;

const std::string kSlab3d = std::string(HOTBED_SOURCE_DIR) + "/cases/slab_air_3d.toml";

// `hotbed run` on one thread. OpenMPI keeps its plugins' blocks to the process's end, which LeakSanitizer
// (the asan preset) would report as leaks of the binary: its leak check is off for this command only.
CommandResult run_hotbed_3d(const std::string& args) {
    return run_command("ASAN_OPTIONS=detect_leaks=0 OMP_NUM_THREADS=1 " + std::string(HOTBED_BINARY) + " " + args);
}

TEST(Run3d, SlabAir3dWritesTheGridThroughTheDepthItsSlicesAndTheHottestZ) {
    const fs::path out = fs::temp_directory_path() / "hotbed_run3d_outputs";
    fs::remove_all(out);
    const CommandResult r = run_hotbed_3d("run " + kSlab3d + " --quiet --out " + out.string() +
                                          " --set particles.count=4000 --set initial.settle_time=0.01"
                                          " --set time.end=0.01 --set output.interval=0.005"
                                          " --set output.snapshot_interval=0.01");
    ASSERT_EQ(r.status, 0) << r.output;
    // the grid: 20 x 50 x 2 cells, x, y and z coordinates, the gas velocity's three components
    const std::string vtr = read_file(out / "snapshots" / "grid_00000.vtr");
    EXPECT_NE(vtr.find("WholeExtent=\"0 20 0 50 0 2\""), std::string::npos);
    // the depth average and the slices, each of the gas temperature and the voidage
    for (const char* kind : {"voidage", "gas_T", "voidage_mid", "gas_T_mid", "voidage_xz", "gas_T_xz"})
        EXPECT_TRUE(fs::exists(out / "pictures" / (std::string(kind) + "_00001.png"))) << kind;
    const std::string series = read_file(out / "timeseries.csv");
    EXPECT_NE(series.substr(0, series.find('\n')).find("max_particle_z"), std::string::npos);
    const std::string report = read_file(out / "report.html");
    EXPECT_NE(report.find("voidage_xz_00001.png"), std::string::npos);
    EXPECT_NE(report.find("horizontal slice"), std::string::npos);
    fs::remove_all(out);
}

// The slab of cases/slab_air_3d.toml, 48 mm wide with 6,000 particles, at 2.5 u_mf from its settled state: the
// start lifts the bed as a plug (the pressure drop falls below the bed's buoyant weight while the plug
// accelerates and opens), a flow almost uniform through the depth, so the gas through the depth (grid.nz = 2)
// must give what the depth-averaged gas gives (grid.nz = 1): the pressure drop over the bed's buoyant weight
// per plate area, m g (1 - rho_g / rho_p) / A, averaged over 0.01-0.06 s (every 1 ms), and the bed height at
// 0.06 s, each within 2 %.
struct StartUp {
    double pressure_over_weight = 0, bed_height = 0;
};
StartUp start_up(int nz) {
    Case c = load_case(kSlab3d);
    c.particles.count = 6000;
    c.bed.width = 0.048;
    c.grid.nx = 12;
    c.initial.settle_time = 0.04;
    c.grid.nz = nz;
    Simulation sim(c, 2);
    const double m = double(c.particles.count) * particle_mass(c);
    const double weight = m * kGravity * (1.0 - c.gas.density / c.particles.density) / (c.bed.width * c.bed.depth);
    sim.run_until(0.01);
    double sum = 0;
    int n = 0;
    for (double t = 0.011; t < 0.06 + 1e-9; t += 0.001, ++n) {
        sim.run_until(t);
        EXPECT_TRUE(sim.health_problem(0.2).empty()) << sim.health_problem(0.2);
        sum += sim.observe().pressure_drop;
    }
    return {sum / n / weight, sim.observe().bed_height};
}

TEST(Run3d, StartUpOfASlabAsTheDepthAveragedGasGivesIt) {
    const StartUp resolved = start_up(2), averaged = start_up(1);
    std::printf("[ report ] start-up, pressure drop over buoyant weight: nz = 2 %.4f, nz = 1 %.4f; bed height %.4g, "
                "%.4g m\n",
                resolved.pressure_over_weight, averaged.pressure_over_weight, resolved.bed_height,
                averaged.bed_height);
    EXPECT_NEAR(resolved.pressure_over_weight / averaged.pressure_over_weight, 1.0, 0.02);
    EXPECT_NEAR(resolved.bed_height / averaged.bed_height, 1.0, 0.02);
}

// The 2-D plate reaches the run: a slab 8 mm deep on round holes in a triangular pattern; the gas part's inlet
// is the distributor's nx nz values, and the gas entering each gas step is the porous plate's flow U W D.
TEST(Run3d, PerforatedTwoDimensionalPlateFeedsTheGasItsHoles) {
    Case c = load_case(kSlab3d);
    c.particles.count = 2000;
    c.initial.settle_time = 0.01;
    c.distributor.type = "perforated";
    c.distributor.pattern = "triangular";
    c.distributor.pitch = 0.006;
    c.distributor.hole_diameter = 0.002;
    Simulation sim(c, 1);
    const GasPart& gas = *sim.gas_part();
    const std::vector<double> plate = inlet_superficial_velocities(c, gas.grid_3d(), sim.wen_yu_umf());
    const std::span<const double> inlet = gas.inlet_superficial_velocity();
    ASSERT_EQ(inlet.size(), std::size_t(c.grid.nx * c.grid.nz));
    for (std::size_t q = 0; q < plate.size(); ++q) EXPECT_EQ(inlet[q], plate[q]) << q;
    int closed = 0;
    for (const double u : inlet) closed += u == 0.0;
    EXPECT_GT(closed, 0);  // cells between the holes pass no gas
    sim.run_until(0.005);
    const double U = sim.wen_yu_umf() * *c.distributor.superficial_velocity_umf;
    EXPECT_NEAR(sim.last_gas_report().mass_in / (U * c.bed.width * c.bed.depth), 1.0, 1e-12);
}

}  // namespace
}  // namespace hotbed::test
