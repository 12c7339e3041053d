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

// Eq. (5) times -dH_r as the run evaluates it, the case's constants folded once: the heat release of a
// particle holding w_c kg of catalyst at T, W,
//   Q_r = (k_p0 p_r (-dH_r)) exp(-(E / R) / T) w_c
// (one exp and one division per particle). Equals
// polymerization_heat_rate(polymerization_rate(arrhenius_rate_factor(k_p0, E, T, p), w_c), -dH_r) to
// round-off (tested to 1e-14).
struct ArrheniusHeat {
    double heat_factor = 0;        // k_p0 p_r (-dH_r), W per kg catalyst at infinite temperature
    double activation_temperature = 0;  // E / R, K
    double operator()(double temperature, double catalyst_mass) const {
        return heat_factor * std::exp(-activation_temperature / temperature) * catalyst_mass;
    }
};
inline ArrheniusHeat arrhenius_heat(double k_p0, double activation_energy, double pressure,
                                    double heat_of_polymerization) {
    return {k_p0 * pressure * heat_of_polymerization, activation_energy / kGasConstant};
}

// Eq. (6): catalyst mass per particle (kg) such that the reaction heat of n_t particles at T_p,0 heats the
// gas flow V_g (m^3/s) from T_g,i to T_g,o:
//   w_c = V_g rho_g c_p,g (T_g,o - T_g,i) / (n_t k_p0 exp(-E / (R T_p,0)) p_r (-dH_r)).
// heat_of_polymerization = -dH_r > 0, J/kg (Table 2 prints kJ/kg values as "J/kg"; docs/paper-numbers.md,
// reading 1).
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

// Eq. (6) for mixed sizes: the same total catalyst n_t w_c (w_c of design_catalyst_mass or given per
// particle) shared per unit particle volume, w_c,i = n_t w_c V_i / sum V (kg). Equal particles get w_c.
inline double catalyst_mass_by_volume(double catalyst_mass, double particle_count, double volume,
                                      double total_volume) {
    return catalyst_mass * particle_count * volume / total_volume;
}

}  // namespace hotbed
