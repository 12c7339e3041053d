#pragma once
// Beds the heat tests share (contact_heat_test, heat_limits_test).
#include "hotbed/core/case.hpp"

namespace hotbed::test {

// A small bed at rest, gas off: 300 particles of 1 mm settled for 0.08 s in 2 x 4 cm, the case's conduction
// through the Simulation.
inline Case resting_bed() {
    Case c;
    c.particles.count = 300;
    c.bed.width = 0.02;
    c.bed.height = 0.04;
    c.gas.enabled = false;
    c.distributor.type = "none";
    c.mixing.enabled = false;
    c.initial.settle_time = 0.08;
    c.time.step = 1.298e-5;
    c.heat.contact_conduction = true;
    return c;
}

}  // namespace hotbed::test
