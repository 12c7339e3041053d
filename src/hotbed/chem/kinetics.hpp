#pragma once
// Polymerization kinetics (Kaneko, Shiojima & Horio 1999, Eqs. 5-6): an Arrhenius-type, zeroth-order rate
// per particle, proportional to its catalyst mass. SI units; heats of polymerization are positive numbers,
// -dH_r in J/kg.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

// Eq. (5) without w_c: k_p0 exp(-E / (R T)) p_r, kg-polymer/s per kg-catalyst.
// k_p0: kg-polymer/s/Pa/kg-cat; E: J/mol; T: particle temperature K; p: monomer pressure Pa.
inline double arrhenius_rate_factor(double k_p0, double activation_energy, double temperature,
                                    double pressure) {
    return k_p0 * std::exp(-activation_energy / (kGasConstant * temperature)) * pressure;
}

// Eq. (5): R_p = rate_factor * w_c, kg-polymer/s for one particle holding w_c kg of catalyst.
inline double polymerization_rate(double rate_factor, double catalyst_mass) {
    return rate_factor * catalyst_mass;
}

// Eq. (7)'s source term: heat released by one particle, R_p (-dH_r), W (heat_of_polymerization > 0, J/kg).
inline double polymerization_heat_rate(double rate, double heat_of_polymerization) {
    return rate * heat_of_polymerization;
}

// Eq. (6): catalyst mass per particle (kg) such that the reaction heat of n_t particles at T_p,0 heats the
// gas flow V_g (m^3/s) from T_g,i to T_g,o:
//   w_c = V_g rho_g c_p,g (T_g,o - T_g,i) / (n_t k_p0 exp(-E / (R T_p,0)) p_r (-dH_r)).
// heat_of_polymerization = -dH_r > 0, J/kg (Table 2 prints kJ/kg values as "J/kg"; see REFERENCE.md).
inline double design_catalyst_mass(double particle_count, double gas_flow_rate, double rho_g, double cp_g,
                                   double outlet_temperature, double inlet_temperature, double k_p0,
                                   double activation_energy, double initial_particle_temperature,
                                   double pressure, double heat_of_polymerization) {
    const double gas_heating = gas_flow_rate * rho_g * cp_g * (outlet_temperature - inlet_temperature);  // W
    const double heat_per_catalyst =
        arrhenius_rate_factor(k_p0, activation_energy, initial_particle_temperature, pressure) *
        heat_of_polymerization;  // W per kg catalyst
    return gas_heating / (particle_count * heat_per_catalyst);
}

}  // namespace hotbed
