// Every model runs with the gas resolved through the depth (issue 27: "contact heat, cooled walls, growth,
// feed and withdrawal, and sintering run in 3-D"): the composition test's small reacting bed
// (tests/support/composition_models.hpp) made a 3-D bed 4 mm deep with two layers of gas cells (grid.nz = 2),
// each model of the 2-D pairs' list switched on in turn, 0.05 s: the gas volume balance closes to 1e-12 at
// every row, the energy balance to 1e-9, the bed's mass balance to round-off, 1 and 2 threads give the same
// bits, and a restart from half time gives the same bits as the straight run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hotbed/core/case.hpp"
#include "hotbed/simulation.hpp"
#include "support/composition_models.hpp"

namespace hotbed::test {
namespace {

Case resolved_bed() {
    Case c = composition_bed();
    c.bed.dimension = 3;
    c.bed.depth = 4.0e-3;  // four diameters: two layers of 2 mm gas cells
    c.particles.count = 900;
    c.grid.nz = 2;
    return c;
}

class Composition3d : public ::testing::TestWithParam<int> {};

TEST_P(Composition3d, ModelRunsWithTheGasThroughTheDepth) {
    const Model& m = models()[std::size_t(GetParam())];
    Case c = resolved_bed();
    m.apply(c);
    c.name = std::string(m.name) + "+gas3d";
    ASSERT_EQ(c.grid.nz, 2);
    ASSERT_NO_THROW((void)Simulation::check_before_run(c)) << c.name;
    expect_composed_run(c, 1e-12);  // the gas volume balance of each row: issue 27's target
}

// The same small reacting bed in a cylinder 20 mm across (bed.shape = "cylinder": the particles' round wall,
// the gas's cut cells on 5 x 15 x 5 cells of 4 mm, the plate's flow through the circle), with the particles'
// conduction to a fixed jacket: the same balances, threads and restart, and no particle past the wall.
TEST(Composition3d, CylinderRunsWithClosedBalances) {
    Case c = resolved_bed();
    c.name = "cylinder+gas3d";
    c.bed.shape = "cylinder";
    c.bed.diameter = 0.02;
    c.bed.width = 0.02;  // the bounding box, as the case reader fills it from the diameter
    c.bed.depth = 0.02;
    c.particles.count = 3500;  // the box's bed height: 900 over 20 x 4 mm
    c.grid.nx = 5;
    c.grid.nz = 5;
    c.heat.contact_conduction = true;
    c.heat.side_walls = "fixed";
    c.heat.wall_temperature = 330.0;
    ASSERT_NO_THROW((void)Simulation::check_before_run(c)) << c.name;
    expect_composed_run(c, 1e-12);
    Simulation sim(c, 1);
    sim.run_until(0.02);
    const Particles& p = sim.particles();
    double worst = -1;  // rho + r - R, m
    for (std::size_t k = 0; k < p.size(); ++k)
        worst = std::max(worst, std::hypot(p.x[k] - 0.01, p.z[k] - 0.01) + p.radius[k] - 0.01);
    EXPECT_LT(worst, 0.01 * c.particles.diameter);
    EXPECT_GT(sim.observe().heat_to_walls, 0.0);  // the bed at 343 K loses heat to the 330 K jacket
}

INSTANTIATE_TEST_SUITE_P(EveryModel, Composition3d, ::testing::Range(0, int(models().size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                             return std::string(models()[std::size_t(info.param)].name);
                         });

}  // namespace
}  // namespace hotbed::test
