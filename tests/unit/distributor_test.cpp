// The distributor's superficial velocity per bottom cell (Section 4.3, Fig. 9; docs/paper-numbers.md,
// choice 1: the reading of "5 holes").
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "hotbed/core/error.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/gas/distributor.hpp"

namespace hotbed {
namespace {

StaggeredGrid paper_grid(const Case& c) {
    return StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, c.particles.diameter);
}

TEST(Distributor, PorousIsUniformAtThreeWenYuUmf) {
    Case c;  // PP defaults, 3 u_mf
    const std::vector<double> u = inlet_superficial_velocities(c, paper_grid(c));
    ASSERT_EQ(u.size(), 41u);
    EXPECT_NEAR(case_wen_yu_umf(c), 0.0520, 5e-5);  // docs/paper-numbers.md 2.3
    for (double v : u) EXPECT_NEAR(v, 3 * case_wen_yu_umf(c), 1e-15);
}

TEST(Distributor, PerforatedHolesCarryThePorousPlatesFlow) {
    Case c;
    c.distributor.type = "perforated";
    c.distributor.superficial_velocity_umf.reset();
    c.distributor.superficial_velocity = 0.156;
    const StaggeredGrid g = paper_grid(c);
    const std::vector<double> u = inlet_superficial_velocities(c, g);
    // 5 holes, each one cell wide: 5 open cells at 41/5 times the mean; the same total flow.
    EXPECT_EQ(std::count_if(u.begin(), u.end(), [](double v) { return v > 0; }), 5);
    EXPECT_NEAR(std::accumulate(u.begin(), u.end(), 0.0) * g.dx, 0.156 * c.bed.width, 1e-12);
    for (double v : u) {
        if (v > 0) {
            EXPECT_NEAR(v, 0.156 * 41.0 / 5.0, 1e-12);
        }
    }
    // Evenly spaced with half a pitch to each wall (8.2 cells): centres in cells 4, 12, 20, 28, 36.
    for (int i : {4, 12, 20, 28, 36}) EXPECT_GT(u[i], 0.0) << i;
    // A hole reaching outside the bed is refused.
    c.distributor.hole_positions = {0.001};
    EXPECT_THROW(inlet_superficial_velocities(c, g), Error);
}

TEST(Distributor, Fig9bProfileKeepsTheMeanAtThreeUmf) {
    Case c;
    c.distributor.type = "profile";
    c.distributor.profile_umf.assign(41, 2.5);
    for (int i = 19; i < 22; ++i) c.distributor.profile_umf[i] = 9.33;
    const std::vector<double> u = inlet_superficial_velocities(c, paper_grid(c));
    const double umf = case_wen_yu_umf(c);
    EXPECT_NEAR(u[20], 9.33 * umf, 1e-15);
    EXPECT_NEAR(u[0], 2.5 * umf, 1e-15);
    EXPECT_NEAR(mean_superficial_velocity(c), (3 * 9.33 + 38 * 2.5) / 41 * umf, 1e-15);
    EXPECT_NEAR(mean_superficial_velocity(c) / umf, 3.0, 0.001);
    c.distributor.profile_umf.pop_back();
    EXPECT_THROW(inlet_superficial_velocities(c, paper_grid(c)), Error);
}

}  // namespace
}  // namespace hotbed
