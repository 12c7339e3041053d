#pragma once
// The particle energy balance, Eq. (7) (Kaneko, Shiojima & Horio 1999), for one particle over one step with
// the gas temperature held at T_g (the value of the particle's cell at the start of the step):
//
//   (7)  m c_p,p dT/dt = Q_r - h_p S_p (T - T_g),     Q_r = R_p (-dH_r)  (W),  m = rho_p V_p,  S_p = pi d_p^2
//
// Exact solution over dt (T_g, h_p S_p, Q_r constant over the step), x = h S dt / (m c):
//   T_new = T_inf + (T - T_inf) exp(-x),   T_inf = T_g + Q_r / (h S)
// written without T_inf (so that h S -> 0 is regular) as
//   T_new - T = phi(x) dt (Q_r - h S (T - T_g)) / (m c),   phi(x) = (1 - exp(-x)) / x  (phi(0) = 1)
// which gives T + Q_r dt / (m c) for h S = 0. The heat given to the gas over the step is whatever the
// particle released and did not store,
//   heat_to_gas = Q_r dt - m c (T_new - T) = dt [(1 - phi) Q_r + phi h S (T - T_g)]   (J),
// computed from the temperature change actually stored (T_new - T of the two doubles, exact by Sterbenz), so
// m c (T_new - T) + heat_to_gas = Q_r dt holds to the rounding of one product.
//
// Exchange terms for the gas solver (gas/gas_energy.hpp, Q_g = A - B T_g per cell, summed over the cell's
// particles): per particle
//   a = (1 - phi) Q_r + phi h S T_p  (W),   b = phi h S  (W/K),   a - b T_g = heat_to_gas / dt,
// i.e. the same heat as the particle update when the gas solver evaluates Q_g at the old gas temperature
// (ExchangeTreatment::explicit_gas): the two phases then exchange exactly the same energy. For the step
// dt = 1.3e-5 s and the particle time constant m c/(h S) = 0.42 s (PP), x = 3e-5 and phi = 1 - 1.5e-5: the
// paper's form a = h S T_p, b = h S is the limit phi -> 1 (dt -> 0).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "hotbed/core/error.hpp"

namespace hotbed {

// phi(x) = (1 - exp(-x)) / x for x >= 0, accurate to round-off (series below 0.01, truncation < x^6/5040).
inline double exchange_factor(double x) {
    if (x < 1e-2) return 1.0 + x * (-1.0 / 2 + x * (1.0 / 6 + x * (-1.0 / 24 + x * (1.0 / 120 - x / 720))));
    return -std::expm1(-x) / x;
}

// m c_p,p / (h_p S_p), s (0.42 s for PP at 3 u_mf, REFERENCE.md).
inline double particle_thermal_time_constant(double heat_capacity, double conductance) {
    return heat_capacity / conductance;
}

struct ParticleHeatStep {
    double temperature = 0.0;  // T_new, K
    double heat_to_gas = 0.0;  // J over the step (positive: the particle heats the gas)
};

// Eq. (7) over dt with T_g held. temperature T and gas_temperature T_g in K; conductance h_p S_p (W/K, >= 0);
// reaction_heat Q_r = R_p (-dH_r) (W); heat_capacity m c_p,p (J/K, > 0); dt (s).
inline ParticleHeatStep particle_heat_step(double temperature, double gas_temperature, double conductance,
                                           double reaction_heat, double heat_capacity, double dt) {
    const double dt_mc = dt / heat_capacity;  // the same operations as advance_particle_temperatures
    const double phi = exchange_factor(conductance * dt_mc);
    const double t_new =
        temperature + phi * dt_mc * (reaction_heat - conductance * (temperature - gas_temperature));
    return {t_new, reaction_heat * dt - heat_capacity * (t_new - temperature)};
}

struct ExchangeTerms {
    double a = 0.0;  // W
    double b = 0.0;  // W/K
};

// One particle's share of Q_g = A - B T_g (W into the gas), consistent with particle_heat_step over the same
// dt: a - b T_g = heat_to_gas / dt for any T_g (to rounding).
inline ExchangeTerms exchange_terms(double temperature, double conductance, double reaction_heat,
                                    double heat_capacity, double dt) {
    const double phi = exchange_factor(conductance * (dt / heat_capacity));
    return {(1.0 - phi) * reaction_heat + phi * conductance * temperature, phi * conductance};
}

// Eq. (7) for every particle: temperature (K) advanced in place; gas_temperature (K, per particle: the gas
// temperature the particle sees), conductance h_p S_p (W/K) and reaction_heat Q_r (W) per particle, one heat
// capacity m c_p,p (J/K, equal particles); heat_to_gas (J over the step) written per particle. Returns the
// total heat given to the gas (J). No allocation.
inline double advance_particle_temperatures(std::span<double> temperature,
                                            std::span<const double> gas_temperature,
                                            std::span<const double> conductance,
                                            std::span<const double> reaction_heat, double heat_capacity,
                                            double dt, std::span<double> heat_to_gas) {
    const std::size_t n = temperature.size();
    if (gas_temperature.size() != n || conductance.size() != n || reaction_heat.size() != n ||
        heat_to_gas.size() != n)
        throw Error("advance_particle_temperatures: " + std::to_string(n) +
                    " particles but the gas temperature, conductance, reaction heat or heat-to-gas arrays "
                    "differ in size");
    if (!(heat_capacity > 0.0) || !(dt > 0.0))
        throw Error("advance_particle_temperatures: the heat capacity and the step must be positive");
    double* t = temperature.data();
    const double* tg = gas_temperature.data();
    const double* hs = conductance.data();
    const double* qr = reaction_heat.data();
    double* out = heat_to_gas.data();
    const double dt_mc = dt / heat_capacity;
    double hs_max = 0.0;
#pragma omp simd reduction(max : hs_max)
    for (std::size_t k = 0; k < n; ++k) hs_max = std::max(hs_max, hs[k]);
    double total = 0.0;
    if (hs_max * dt_mc < 1e-2) {
        // Every particle on the series branch of exchange_factor (dt << m c/(h S), the paper's case):
        // branch-free, vectorised. The same operations as particle_heat_step.
#pragma omp simd reduction(+ : total)
        for (std::size_t k = 0; k < n; ++k) {
            const double x = hs[k] * dt_mc;
            const double phi =
                1.0 + x * (-1.0 / 2 + x * (1.0 / 6 + x * (-1.0 / 24 + x * (1.0 / 120 - x / 720))));
            const double t_old = t[k];
            const double t_new = t_old + phi * dt_mc * (qr[k] - hs[k] * (t_old - tg[k]));
            t[k] = t_new;
            const double q = qr[k] * dt - heat_capacity * (t_new - t_old);
            out[k] = q;
            total += q;
        }
    } else {
        for (std::size_t k = 0; k < n; ++k) {
            const ParticleHeatStep step = particle_heat_step(t[k], tg[k], hs[k], qr[k], heat_capacity, dt);
            t[k] = step.temperature;
            out[k] = step.heat_to_gas;
            total += step.heat_to_gas;
        }
    }
    return total;
}

}  // namespace hotbed
