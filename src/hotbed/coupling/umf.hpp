#pragma once
// u_mf of the case's particles and gas (Wen-Yu, coupling/drag.hpp): the coupling's number, handed to the
// distributor (gas/distributor.hpp) and to Eq. (6), so that the gas does not depend on the drag laws.
#include "hotbed/core/case.hpp"
#include "hotbed/coupling/drag.hpp"

namespace hotbed {

// u_mf by Wen-Yu for the case's particles and gas, m/s.
inline double case_wen_yu_umf(const Case& c) {
    return wen_yu_minimum_fluidization_velocity(c.gas.density, c.particles.density, c.gas.viscosity,
                                                c.particles.diameter);
}

}  // namespace hotbed
