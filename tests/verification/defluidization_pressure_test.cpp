// Defluidization by the pressure drop alone (issue 15 item 4; analysis/defluidization.hpp): a packed bed
// under gas at half its minimum fluidization velocity carries at most half its buoyant weight on the gas
// (Ergun's pressure drop A u + B u^2 is convex in u and equals the weight at u_mf, so at u_mf / 2 it is at
// most half of it). Such a bed is flagged defluidized by the pressure drop (no sintering: no agglomerate can
// span it) once its pressure drop has stayed below 90 % of the weight for `defluidization_time`, at the
// first time-series row that completes that time, and not when the run below the fraction is shorter than
// the set time. Whole runs through run_case (400 particles, 0.35 s), read back from timeseries.csv and
// summary.json.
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

// 400 PP particles of 1 mm in a bed 2 cm wide, settled without gas for 0.1 s, then 0.35 s of gas at
// 0.5 u_mf through a porous plate; no reaction, no sintering.
Case packed_bed(double defluidization_time) {
    Case c;
    c.name = "packed_bed";
    c.bed.width = 0.02;
    c.bed.height = 0.1;
    c.particles.count = 400;
    c.grid.nx = 5;
    c.grid.ny = 27;
    c.distributor.type = "porous";
    c.distributor.superficial_velocity_umf = 0.5;
    c.reaction.enabled = false;
    c.initial.settle_time = 0.1;
    c.time.step = 1.298e-5;
    c.time.end = 0.35;
    c.output.interval = 0.01;
    c.output.vtk = false;
    c.output.pictures = false;
    c.sintering.defluidization_time = defluidization_time;
    return c;
}

struct BedRun {
    CsvTable series;
    bool defluidized = false;
    double defluidized_at = NAN;
    std::string cause;
};

BedRun run_bed(const std::string& name, double defluidization_time) {
    const fs::path run = run_case_in_temp(packed_bed(defluidization_time), "hotbed_defluidization_pressure_" + name);
    const DefluidizationVerdict v = read_defluidization(run);
    BedRun out;
    out.defluidized = v.defluidized;
    out.defluidized_at = v.at;
    out.cause = v.cause;
    out.series = read_csv_table(run / "timeseries.csv");
    return out;
}

TEST(DefluidizationByPressureDrop, PackedBedBelowUmfFlaggedAfterTheSetTimeNotBefore) {
    constexpr double kDuration = 0.1;  // s
    const BedRun flagged = run_bed("short", kDuration);
    const CsvTable& t = flagged.series;
    const int time = t.column("t"), ratio = t.column("pressure_drop_over_weight"), flag = t.column("defluidized"),
              bonds = t.column("bonds");
    ASSERT_GE(time, 0);
    ASSERT_GE(ratio, 0);
    ASSERT_GE(flag, 0);
    ASSERT_GE(bonds, 0);
    ASSERT_GT(t.rows.size(), 20u);
    auto at = [](const std::vector<double>& row, int c) { return row[std::size_t(c)]; };
    // the first row below 90 % of the weight; from there on the packed bed stays below it
    std::size_t first_below = t.rows.size();
    for (std::size_t k = 0; k < t.rows.size() && first_below == t.rows.size(); ++k)
        if (at(t.rows[k], ratio) < 0.9) first_below = k;
    ASSERT_LT(first_below, t.rows.size() / 2) << "the bed at 0.5 u_mf never fell below 90 % of its weight";
    const double t_below = at(t.rows[first_below], time);
    double settled_max = 0.0;  // the ratio's largest value in the last half of the run
    for (std::size_t k = first_below; k < t.rows.size(); ++k) {
        EXPECT_LT(at(t.rows[k], ratio), 0.9) << "t = " << at(t.rows[k], time);
        EXPECT_EQ(at(t.rows[k], bonds), 0.0);
        if (k >= t.rows.size() / 2) settled_max = std::max(settled_max, at(t.rows[k], ratio));
    }
    // Ergun: at u_mf / 2 the gas carries at most half the weight (5 % for the plate's share and the
    // grid's voidage)
    EXPECT_LT(settled_max, 0.55);
    EXPECT_GT(settled_max, 0.0);
    // flagged at the first row at least kDuration after t_below, by the pressure drop; the flag column is 0
    // before it and 1 from it on
    double expected = NAN;
    for (std::size_t k = first_below; k < t.rows.size() && std::isnan(expected); ++k)
        if (at(t.rows[k], time) - t_below >= kDuration - 1e-9) expected = at(t.rows[k], time);
    ASSERT_FALSE(std::isnan(expected));
    EXPECT_TRUE(flagged.defluidized);
    EXPECT_NEAR(flagged.defluidized_at, expected, 1e-6);
    EXPECT_EQ(flagged.cause, "pressure drop");
    for (const auto& row : t.rows) EXPECT_EQ(at(row, flag), at(row, time) >= expected - 1e-9 ? 1.0 : 0.0);
    std::printf("[ report ] below 90 %% from t = %.3f s, flagged at %.3f s (set time %.2f s); pressure drop / "
                "buoyant weight at most %.3f over the run's last half\n",
                t_below, flagged.defluidized_at, kDuration, settled_max);

    // The same bed with a set time longer than its run below the fraction: the same rows (the watch does
    // not act on the bed), never flagged.
    const double long_time = at(t.rows.back(), time) - t_below + 0.05;
    const BedRun dip = run_bed("long", long_time);
    ASSERT_EQ(dip.series.rows.size(), t.rows.size());
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        EXPECT_EQ(at(dip.series.rows[k], ratio), at(t.rows[k], ratio));
        EXPECT_EQ(at(dip.series.rows[k], flag), 0.0);
    }
    EXPECT_FALSE(dip.defluidized);
    EXPECT_TRUE(std::isnan(dip.defluidized_at));
    EXPECT_EQ(dip.cause, "");
}

}  // namespace
}  // namespace hotbed::test
