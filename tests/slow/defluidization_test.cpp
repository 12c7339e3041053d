// Defluidization by sintering (issue 15; analysis/defluidization.hpp, dem/sintering.hpp): a small bed held
// above its softening point at 1.5 u_mf agglomerates into a lump that spans the bed's width and is flagged
// defluidized, while the same bed with sintering off at 1.5 u_mf, and with sintering on at 4 u_mf, keeps
// fluidizing (Seville, Silomon-Pflug & Knight 1998: the excess gas velocity that keeps a sintering bed
// fluidized grows as 1/eta; here eta = 1e4 Pa s, x/a = 0.1 after 1.1 s of contact). Whole runs through
// run_case, read back from their timeseries.csv and summary.json. Three runs of 1.5 s of 1,000 particles:
// about a minute on one core, hence the label `slow`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "hotbed/io/run_directory.hpp"
#include "hotbed/run.hpp"
#include "support/defluidization_run.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {
namespace {

namespace fs = std::filesystem;

// 1,000 PP particles of 1 mm in a bed 2 cm wide (20 diameters), 20 cm tall, at 343 K, 13 K above a softening
// point of 330 K, gas at the same temperature, no reaction: the bed stays above the softening point.
Case lump_bed(bool sintering, double u_over_umf) {
    Case c;
    c.name = "lump_bed";
    c.bed.width = 0.02;
    c.bed.height = 0.2;
    c.particles.count = 1000;
    c.grid.nx = 5;
    c.grid.ny = 54;
    c.distributor.type = "porous";
    c.distributor.superficial_velocity_umf = u_over_umf;
    c.reaction.enabled = false;
    c.reaction.softening_temperature = 330.0;
    c.given["reaction.softening_temperature"] = "test";
    c.time.step = 1.298e-5;
    c.time.end = 1.5;
    c.output.interval = 0.01;
    c.output.vtk = false;
    c.output.pictures = false;
    c.sintering.enabled = sintering;
    c.sintering.reference_temperature = 343.0;
    c.sintering.reference_viscosity = 1e4;
    c.sintering.defluidization_time = 0.3;
    return c;
}

struct Outcome {
    bool defluidized = false;
    double defluidized_at = NAN, largest = 0, mean_ratio = NAN;
    std::string cause;
};

Outcome run_bed(const std::string& name, bool sintering, double u_over_umf) {
    const fs::path run = run_case_in_temp(lump_bed(sintering, u_over_umf), "hotbed_defluidization_" + name);
    const DefluidizationVerdict v = read_defluidization(run);
    Outcome out;
    out.defluidized = v.defluidized;
    out.defluidized_at = v.at;
    out.cause = v.cause;
    // the largest agglomerate at the end, and the pressure drop over the buoyant weight from 0.7 s
    const CsvTable t = read_csv_table(run / "timeseries.csv");
    const int time = t.column("t"), ratio = t.column("pressure_drop_over_weight"),
              largest = t.column("largest_agglomerate_particles");
    EXPECT_GE(time, 0);
    EXPECT_GE(ratio, 0);
    EXPECT_GE(largest, 0);
    double sum = 0;
    int n = 0;
    for (const auto& row : t.rows)
        if (row[std::size_t(time)] >= 0.7 - 1e-9) sum += row[std::size_t(ratio)], ++n;
    out.mean_ratio = n ? sum / n : NAN;
    out.largest = t.rows.empty() ? 0 : t.rows.back()[std::size_t(largest)];
    std::printf("[ report ] %s: defluidized %s (at %.3g s, %s), largest agglomerate %g particles, pressure drop "
                "/ buoyant weight %.3f over 0.7-1.5 s\n", name.c_str(), out.defluidized ? "yes" : "no",
                out.defluidized_at, out.cause.c_str(), out.largest, out.mean_ratio);
    return out;
}

TEST(Defluidization, SinteringBedAtOnePointFiveUmfLocksWhileFasterOrWithoutSinteringItFluidizes) {
    const Outcome lump = run_bed("sintering_1.5umf", true, 1.5);
    EXPECT_TRUE(lump.defluidized);
    EXPECT_EQ(lump.cause.find("spanning agglomerate") == std::string::npos, false) << lump.cause;
    EXPECT_GE(lump.largest, 20.0);  // spanning 20 diameters takes at least 20 particles
    const Outcome off = run_bed("off_1.5umf", false, 1.5);
    EXPECT_FALSE(off.defluidized);
    EXPECT_EQ(off.largest, 0.0);
    EXPECT_NEAR(off.mean_ratio, 1.0, 0.1);  // a fluidized bed carries its buoyant weight
    const Outcome fast = run_bed("sintering_4umf", true, 4.0);
    EXPECT_FALSE(fast.defluidized);
    EXPECT_NEAR(fast.mean_ratio, 1.0, 0.2);  // bubbling at 4 u_mf: the pressure drop fluctuates more
}

}  // namespace
}  // namespace hotbed::test
