#pragma once
// The models of issue 26's composition test and the small reacting bed they run on, shared by the 2-D gas's
// pairs (tests/verification/composition_test.cpp) and the 3-D gas's (tests/gas3d/composition_3d_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/simulation.hpp"
#include "support/simulation_state.hpp"

namespace hotbed::test {

// The small bed every pair runs on: 300 of the paper's PP particles in a 2 cm slice, reacting (so that the
// energy balance has a heat to close against), with a soft spring so that the fed 0.5 mm particles'
// collisions are resolved at 1e-5 s.
inline Case composition_bed() {
    Case c;
    c.name = "composition";
    c.particles.count = 300;
    c.particles.spring_constant = 80.0;
    c.bed.width = 0.02;
    c.bed.height = 0.06;
    c.bed.depth = 1.3e-3;
    c.grid.nx = 5;
    c.grid.ny = 15;
    c.reaction.enabled = true;
    c.reaction.catalyst_mass = 7.0e-10;
    c.initial.settle_time = 0.02;
    c.gas.step_interval = 5;  // the gas every 5th particle step, energy every 10th (the default)
    c.time.step = 1e-5;
    c.time.end = 0.05;
    c.mixing.enabled = false;
    return c;
}

inline void grow(Case& c) {
    c.growth.enabled = true;
    c.growth.polymer_density = c.particles.density;
    c.growth.deactivation_rate = 1e-3;
    c.growth.time_scale = 2000.0;  // sizes change within the run
}

struct Model {
    const char* name;
    std::function<void(Case&)> apply;
};

// The models of issue 26's list. The normal law is one key, so linear (the default), Hertz and JKR are not
// paired with each other; feed, withdrawal and the population need growth and switch it on.
inline const std::vector<Model>& models() {
    static const std::vector<Model> list = {
        {"sizes",
         [](Case& c) {
             c.particles.size_distribution = "normal";
             c.particles.diameter_std = 0.1e-3;
             c.particles.diameter_min = 0.8e-3;
             c.particles.diameter_max = 1.2e-3;
         }},
        {"slab",
         [](Case& c) {
             c.bed.dimension = 3;
             c.bed.depth = 3.0e-3;  // three diameters
         }},
        {"hertz",
         [](Case& c) {
             c.contact.normal = NormalModel::hertz;
             c.contact.youngs_modulus = 2.0e6;  // a soft material: the contact resolved at 1e-5 s
         }},
        {"jkr",
         [](Case& c) {
             c.contact.normal = NormalModel::jkr;
             c.contact.youngs_modulus = 2.0e6;
             c.contact.surface_energy = 0.005;  // J/m^2: cohesive, pull-off 3 pi gamma R* = 12 uN, the weight 5 uN
         }},
        {"rolling",
         [](Case& c) {
             c.contact.rolling_friction = 0.05;
             c.contact.wall_rolling_friction = 0.05;
         }},
        {"beetstra", [](Case& c) { c.gas.drag_law = "beetstra"; }},
        {"growth", [](Case& c) { grow(c); }},
        {"feed",
         [](Case& c) {
             grow(c);
             c.feed.enabled = true;
             c.feed.rate = 2000.0;
             c.feed.diameter = 0.5e-3;
             c.feed.catalyst_diameter = 0.1e-3;
             c.feed.spread = 0.006;
         }},
        {"withdrawal",
         [](Case& c) {
             grow(c);
             c.withdrawal.enabled = true;
             c.withdrawal.mode = "rate";
             c.withdrawal.rate = 5e-4;
         }},
        {"population",
         [](Case& c) {
             grow(c);
             c.growth.time_scale = 1.0;
             c.growth.deactivation_rate = 2.778e-4;
             c.population.enabled = true;
             c.population.residence_time = 1800.0;
             c.population.min_diameter = 0.4e-3;
         }},
        {"conduction", [](Case& c) { c.heat.contact_conduction = true; }},
        {"lens", [](Case& c) { c.heat.gas_lens = true; }},
        {"cooled_walls",
         [](Case& c) {
             c.heat.walls = "cooled";
             c.heat.coolant_coefficient = 200.0;
             c.heat.gas_wall_coefficient = 50.0;  // the gas reaches the walls whatever else is on
         }},
        {"sintering",
         [](Case& c) {
             c.sintering.enabled = true;
             c.reaction.softening_temperature = 330.0;  // the bed at 343 K is above it: contacts sinter
             c.sintering.reference_temperature = 343.0;
             c.sintering.reference_viscosity = 1.0e2;  // fast necks: bonds within the run
         }},
    };
    return list;
}

// Bed mass: what the bed holds against what was placed, made, fed and withdrawn.
inline double bed_mass(const Particles& p) {
    double m = 0;
    for (const double v : p.mass) m += v;
    return m;
}

// One composed case run 0.05 s (time.end): the gas mass and the energy balances close to 1e-9, the bed's mass
// balance to round-off (bed mass = placed + polymer made + fed - withdrawn), 1 and 2 threads give the same
// bits, and a run restarted from its state at half time gives the same bits as the straight run.
// gas_balance: the limit of the gas volume balance at each row (the 3-D gas's solver closes it to 1e-12).
inline void expect_composed_run(const Case& c, double gas_balance = 1e-9) {
    Simulation one(c, 1);
    const double m0 = bed_mass(one.particles());
    one.run_until(0.5 * c.time.end);
    const std::string middle = state_of(one);
    double worst_mass = 0;  // the gas's relative volume imbalance at each of the rows below
    for (double t = 0.5 * c.time.end + 0.005; t < c.time.end + 1e-9; t += 0.005) {
        one.run_until(t);
        ASSERT_TRUE(one.health_problem(0.2).empty()) << c.name << ": " << one.health_problem(0.2);
        worst_mass = std::max(worst_mass, std::fabs(one.observe().mass_imbalance));
    }
    one.run_until(c.time.end);
    const BedObservations o = one.observe();
    EXPECT_LT(worst_mass, gas_balance) << c.name;
    EXPECT_LT(std::fabs(o.energy_imbalance), 1e-9) << c.name;
    // every model that changes the bed's mass says by how much (growth: polymer; feed; withdrawal)
    const double polymer = c.growth.enabled ? o.polymer_produced : 0.0;
    const double balance = (bed_mass(one.particles()) - m0) - (polymer + o.mass_fed - o.mass_withdrawn);
    EXPECT_LT(std::fabs(balance), 1e-12 * m0) << c.name;

    Simulation two(c, 2);
    two.run_until(c.time.end);
    const std::string end_state = state_of(one);
    EXPECT_TRUE(end_state == state_of(two)) << c.name << ": 1 and 2 threads differ";
    const auto resumed = Simulation::from_state(c, 1, middle, c.name);
    resumed->run_until(c.time.end);
    EXPECT_TRUE(end_state == state_of(*resumed)) << c.name << ": the restart differs from the straight run";
    std::printf("[ report ] %-24s energy imbalance %.1e, gas %.1e, mass balance %.1e of the bed, %zu particles\n",
                c.name.c_str(), o.energy_imbalance, worst_mass, balance / m0, one.particles().size());
}

}  // namespace hotbed::test
