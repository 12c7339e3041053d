#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hotbed/analysis/bubbles.hpp"
#include "hotbed/core/constants.hpp"

namespace hotbed {
namespace {

TEST(Bubbles, FindsTwoBlobsBelowTheSurfaceAndIgnoresTheFreeboard) {
    const StaggeredGrid g = StaggeredGrid::over_bed(20, 40, 0.02, 0.04, 0.001);  // 1 mm cells
    std::vector<double> eps(g.cell_count(), 0.45);
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            if (j >= 30) eps[g.cell(i, j)] = 1.0;                                    // freeboard
            if (i >= 2 && i < 6 && j >= 5 && j < 9) eps[g.cell(i, j)] = 0.95;       // 16 cells
            if (i >= 10 && i < 19 && j >= 12 && j < 21) eps[g.cell(i, j)] = 0.9;    // 81 cells
            if (i == 15 && j == 2) eps[g.cell(i, j)] = 0.99;                        // one cell: noise
        }
    BubbleFinder finder(g);
    const BubbleStatistics s = finder.find(eps, 0.030);
    ASSERT_EQ(s.count, 2);
    const double d1 = std::sqrt(4 * 16e-6 / kPi), d2 = std::sqrt(4 * 81e-6 / kPi);
    EXPECT_NEAR(s.mean_diameter, 0.5 * (d1 + d2), 1e-12);
    EXPECT_NEAR(s.largest_diameter, d2, 1e-12);
    EXPECT_NEAR(s.gas_fraction, 97.0 / (30 * 20), 1e-12);
    // A bubble touching the surface row is still found; the freeboard above is not a bubble.
    EXPECT_EQ(finder.find(std::vector<double>(g.cell_count(), 0.5), 0.03).count, 0);
}

// The bubble cells' and the emulsion cells' gas temperatures: a constructed field whose means are known.
TEST(Bubbles, PhaseGasTemperaturesAverageTheirOwnCellsBelowTheSurface) {
    const StaggeredGrid g = StaggeredGrid::over_bed(10, 40, 0.01, 0.04, 0.001);  // 1 mm cells
    std::vector<double> eps(g.cell_count(), 0.45), temp(g.cell_count(), 0.0);
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const int c = g.cell(i, j);
            temp[c] = 300.0 + j;                                          // warms upward, 1 K per row
            if (j >= 30) eps[c] = 1.0;                                    // freeboard: neither phase
            if (i >= 2 && i < 4 && j >= 1 && j < 3) eps[c] = 0.9;          // a low bubble, rows 1-2
            if (i >= 5 && i < 7 && j >= 10 && j < 14) eps[c] = 0.95;       // a high bubble, rows 10-13
            if (i == 9 && j < 30) eps[c] = 0.7;                         // between the phases: left out
        }
    const PhaseGasTemperatures t = phase_gas_temperatures(g, eps, temp, 0.030, 0.005);
    // bubbles: 4 cells at rows 1-2 (mean row 1.5) and 8 at rows 10-13 (mean 11.5)
    EXPECT_NEAR(t.bubble, 300.0 + (4 * 1.5 + 8 * 11.5) / 12.0, 1e-12);
    EXPECT_NEAR(t.bubble_low, 301.5, 1e-12);
    // emulsion: 9 columns minus the bubbles' cells, rows 0-29: 270 - 12 cells; row sums 9 each, less the bubbles'
    const double rows_sum = 9.0 * (29.0 * 30.0 / 2.0) - (2 * 1 + 2 * 2) - 2 * (10 + 11 + 12 + 13);
    EXPECT_NEAR(t.emulsion, 300.0 + rows_sum / (270 - 12), 1e-12);
    // the lowest 5 mm: rows 0-4, 45 cells less the low bubble's 4
    EXPECT_NEAR(t.emulsion_low, 300.0 + (9.0 * 10.0 - 6.0) / 41.0, 1e-12);
    // no bubble at all: NaN, not a number that looks like a temperature
    EXPECT_TRUE(std::isnan(phase_gas_temperatures(g, std::vector<double>(g.cell_count(), 0.45), temp, 0.03, 0.005).bubble));
}

}  // namespace
}  // namespace hotbed

#include "hotbed/analysis/umf_estimate.hpp"

namespace hotbed {
namespace {

TEST(UmfEstimate, FallingLineMeetsThePlateau) {
    // Plateau 300 Pa above u = 0.1 m/s; below, the line dp = 4000 u - 100 (a straight falling line) meets it
    // at u = 0.1 m/s exactly.
    const double u[] = {0.20, 0.15, 0.12, 0.09, 0.07, 0.05, 0.03};
    const double dp[] = {300, 301, 299, 260, 180, 100, 20};
    const UmfEstimate e = estimate_umf(u, dp, 305.0);
    EXPECT_EQ(e.plateau_levels, 3);
    EXPECT_NEAR(e.plateau, 300.0, 1e-12);
    EXPECT_EQ(e.falling_levels, 3);  // 260 Pa is above 85 % of the plateau: neither plateau nor line
    EXPECT_NEAR(e.u_mf, 0.1, 1e-12);
    // A sweep that never leaves the plateau gives no estimate.
    const double flat[] = {300, 300, 300};
    EXPECT_TRUE(std::isnan(estimate_umf(std::span(u, 3), flat, 305.0).u_mf));
}

}  // namespace
}  // namespace hotbed
