// The reacting bed as a whole (Eqs. 1-7 in the coupled step): the global energy balance closes, and a
// PE bed designed by Eq. (6) delivers its design outlet temperature.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/simulation.hpp"

namespace hotbed::test {
namespace {

// A 4.4 cm slice of the paper's PE bed (Table 2; 4,000 particles at the full bed's height), porous plate at
// 3 u_mf, inlet gas 293 K, particles at 363 K, w_c from Eq. (6) for the design outlet 363 K.
Case pe_slice() {
    Case c;
    c.name = "pe_slice";
    c.particles.count = 4000;
    c.particles.density = 717.0;
    c.particles.specific_heat = 2.30e3;
    c.particles.initial_temperature = 363.0;
    c.bed.width = 0.044;
    c.grid.nx = 12;
    c.gas.density = 20.44;
    c.gas.thermal_conductivity = 2.91e-2;
    c.gas.specific_heat = 1.80e3;
    c.gas.pressure = 2.1e6;
    c.gas.inlet_temperature = 293.0;
    c.gas.initial_temperature = 363.0;
    c.reaction.enabled = true;
    c.reaction.heat_of_polymerization = 3.77e6;
    c.reaction.design_outlet_temperature = 363.0;
    c.reaction.softening_temperature = 400.0;
    c.initial.settle_time = 0.1;
    c.time.step = 1.346e-5;
    return c;
}

TEST(ReactorEnergy, PeBedMeetsItsEq6DesignAndTheBalanceCloses) {
    const Case c = pe_slice();
    Simulation sim(c, 1);
    // Eq. (6) for this slice: the heat generated at T_p,0 equals rho_g c_p,g V_g (T_g,o - T_g,i).
    const double v_g = 3.0 * sim.wen_yu_umf() * c.bed.width * slab_depth(c);
    const double design_duty = c.gas.density * c.gas.specific_heat * v_g * (363.0 - 293.0);
    const double rate = arrhenius_rate_factor(c.reaction.rate_constant, c.reaction.activation_energy, 363.0,
                                              c.gas.pressure);
    EXPECT_NEAR(c.particles.count * rate * sim.catalyst_mass() * c.reaction.heat_of_polymerization, design_duty,
                1e-9 * design_duty);
    double removed = 0, generated = 0, outlet = 0;
    int samples = 0;
    while (sim.time() < 0.6) {
        sim.step();
        if (sim.time() > 0.3 && sim.steps() % 100 == 0) {
            const BedObservations o = sim.observe();
            removed += o.heat_removed;
            generated += o.heat_generated;
            outlet += o.outlet_gas_temperature;
            ++samples;
        }
    }
    const BedObservations o = sim.observe();
    std::printf("[ report ] PE slice 0.3-0.6 s: generated %.3f W, removed %.3f W (design %.3f W), outlet %.2f K, "
                "mean particle %.2f K, energy imbalance %.2e\n",
                generated / samples, removed / samples, design_duty, outlet / samples, o.mean_particle_temperature,
                o.energy_imbalance);
    // The bed sits at its design point: generation at 363 K carried off by gas leaving at ~363 K. The
    // outlet falls short by the gas that bypasses the bed in bubbles and by the cold distributor zone.
    EXPECT_NEAR(outlet / samples, 363.0, 3.0);
    EXPECT_NEAR(generated / samples, design_duty, 0.03 * design_duty);
    EXPECT_NEAR(removed / samples, generated / samples, 0.10 * generated / samples);
    // Global balance since t = 0: generated = carried out + stored in particles and gas.
    EXPECT_LT(std::fabs(o.energy_imbalance), 0.005);
    EXPECT_GT(sim.energy_totals().polymer, 0.0);
}

TEST(ReactorEnergy, ClosedBedWithoutExchangeHeatsAtTheReactionRate) {
    // No gas flow, no exchange (gas thermal conductivity ~0 and the particles at rest: Nu -> 2 times a tiny
    // conductivity): each particle heats at R_p (-dH_r) / (m c_p) (docs/paper-numbers.md 2.12: 2.04 K/s for
    // PP with the table's w_c = 7.0e-10 kg), to first order in the Arrhenius rise.
    Case c;
    c.particles.count = 600;
    c.bed.width = 0.03;
    c.bed.height = 0.08;
    c.grid.nx = 8;
    c.grid.ny = 21;
    c.distributor.type = "none";
    c.gas.thermal_conductivity = 1e-12;
    c.reaction.enabled = true;
    c.reaction.catalyst_mass = 7.0e-10;
    c.time.step = 1.298e-5;
    Simulation sim(c, 1);
    sim.run_until(0.5);
    const double m = particle_mass(c);
    const double rate0 = arrhenius_rate_factor(c.reaction.rate_constant, c.reaction.activation_energy, 343.0,
                                               c.gas.pressure) * 7.0e-10 * c.reaction.heat_of_polymerization /
                         (m * c.particles.specific_heat);
    EXPECT_NEAR(rate0, 2.04, 0.01);
    const BedObservations o = sim.observe();
    const double heating = (o.mean_particle_temperature - 343.0) / 0.5;
    std::printf("[ report ] closed PP bed: heats at %.4f K/s (R_p dH / m c_p at 343 K: %.4f K/s)\n", heating, rate0);
    // Over 1 K the Arrhenius factor grows by E/(R T^2) = 1.1 %/K: the mean rate is about 0.6 % above rate0.
    EXPECT_NEAR(heating, rate0 * 1.006, 0.003 * rate0);
}

TEST(ReactorEnergy, BalanceClosesWithTwoSizes) {
    // A reacting PP slice where every third particle is 0.7 mm instead of 1 mm (radius, mass and inertia
    // per particle): its m c_p, S_p = pi d^2 and Ranz-Marshall Re are its own, and the global balance
    // (generated = carried out + stored in particles, sum m_k c_p (T_k - T_k,0), and gas) closes to
    // round-off as for equal particles. (The sizes change after the set-up, so the first gas step sees the
    // voidage jump; placing mixed sizes is the packing's part of issue 12.)
    auto run = [](bool mixed) {
        Case c;
        c.particles.count = 600;
        c.bed.width = 0.03;
        c.bed.height = 0.08;
        c.grid.nx = 8;
        c.grid.ny = 21;
        c.reaction.enabled = true;
        c.reaction.catalyst_mass = 7.0e-9;
        c.gas.initial_temperature = 330.0;  // exchange from the start
        c.initial.settle_time = 0.02;
        c.time.step = 1.298e-5;
        Simulation sim(c, 1);
        if (mixed)
            for (std::size_t k = 0; k < sim.particles().size(); k += 3)
                sim.particles().set_sphere(k, 0.35e-3, c.particles.density);
        sim.run_until(0.1);
        return sim.observe();
    };
    const BedObservations equal = run(false), mixed = run(true);
    std::printf("[ report ] energy imbalance after 0.1 s: equal sizes %.2e, two sizes %.2e\n", equal.energy_imbalance,
                mixed.energy_imbalance);
    EXPECT_LT(std::fabs(equal.energy_imbalance), 1e-10);
    EXPECT_LT(std::fabs(mixed.energy_imbalance), 1e-10);
    EXPECT_NE(mixed.mean_particle_temperature, equal.mean_particle_temperature);
}

}  // namespace
}  // namespace hotbed::test
