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
// (ExchangeTreatment::explicit_gas): the two phases then exchange the same energy (to ~1e-9 of it: the
// particle's heat comes from its stored, rounded temperature change, a - b T_g from the formula). For the
// step dt = 1.3e-5 s and the particle time constant m c/(h S) = 0.42 s (PP), x = 3e-5 and phi = 1 - 1.5e-5:
// the paper's form a = h S T_p, b = h S is the limit phi -> 1 (dt -> 0).
// advance_particle_temperatures_in_cells does update and exchange terms in one pass and makes A - B T_g^n
// exactly the particles' heat / dt (to ~1e-13): the recommended coupling (see gas/gas_energy.hpp, Wiring).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "hotbed/core/error.hpp"

namespace hotbed {

// phi(x) = (1 - exp(-x)) / x by its series, for 0 <= x < 0.01 (truncation < x^6/5040 < 2e-16).
inline double exchange_factor_series(double x) {
    constexpr double c2 = 1.0 / 6, c3 = -1.0 / 24, c4 = 1.0 / 120, c5 = -1.0 / 720;
    return 1.0 + x * (-0.5 + x * (c2 + x * (c3 + x * (c4 + x * c5))));
}

// phi(x) = (1 - exp(-x)) / x for x >= 0, accurate to round-off.
inline double exchange_factor(double x) {
    if (x < 1e-2) return exchange_factor_series(x);
    return -std::expm1(-x) / x;
}

// m c_p,p / (h_p S_p), s (0.42 s for PP at 3 u_mf, docs/paper-numbers.md 2.9).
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

// The heat capacity m c_p,p (J/K) of the particles of a batch update: one for equal particles, or one per
// particle (mixed sizes). dt_mc(k) = dt / (m c)_k: computed once for equal particles, per particle otherwise.
struct EqualHeatCapacity {
    double value, dt_over;
    EqualHeatCapacity(double heat_capacity, double dt) : value(heat_capacity), dt_over(dt / heat_capacity) {}
    double operator[](std::size_t) const { return value; }
    double dt_mc(std::size_t) const { return dt_over; }
    bool valid(std::size_t) const { return value > 0.0; }  // positive
};
struct ParticleHeatCapacities {
    std::span<const double> value;  // per particle, J/K
    double dt;                      // the step of the update, s
    double operator[](std::size_t k) const { return value[k]; }
    double dt_mc(std::size_t k) const { return dt / value[k]; }
    bool valid(std::size_t n) const {  // one per particle, all positive
        bool ok = value.size() == n;
        for (const double v : value) ok = ok && v > 0.0;
        return ok;
    }
};

// One particle's step on the series branch of exchange_factor (dt << m c / (h S)): updates T, returns the
// heat given to the gas (J), taken from the temperature change actually stored (energy conserved).
inline double series_heat_step(double& t, double t_gas, double hs, double qr, double heat_capacity, double dt_mc,
                               double dt) {
    const double phi = exchange_factor_series(hs * dt_mc);
    const double t_old = t;
    t = t_old + phi * dt_mc * (qr - hs * (t_old - t_gas));
    return qr * dt - heat_capacity * (t - t_old);
}

// Eq. (7) for every particle: temperature (K) advanced in place; gas_temperature (K, per particle: the gas
// temperature the particle sees), conductance h_p S_p (W/K) and reaction_heat Q_r (W) per particle, the heat
// capacity m c_p,p (J/K) one for all (equal particles) or one per particle; heat_to_gas (J over the step)
// written per particle. Returns the total heat given to the gas (J). No allocation.
template <class HeatCapacity>
    requires requires(const HeatCapacity& h) { h.dt_mc(0); }
double advance_particle_temperatures(std::span<double> temperature, std::span<const double> gas_temperature,
                                     std::span<const double> conductance, std::span<const double> reaction_heat,
                                     const HeatCapacity& heat_capacity, double dt, std::span<double> heat_to_gas) {
    const std::size_t n = temperature.size();
    if (gas_temperature.size() != n || conductance.size() != n || reaction_heat.size() != n ||
        heat_to_gas.size() != n)
        throw Error("advance_particle_temperatures: " + std::to_string(n) +
                    " particles but the gas temperature, conductance, reaction heat or heat-to-gas arrays "
                    "differ in size");
    if (!heat_capacity.valid(n) || !(dt > 0.0))
        throw Error("advance_particle_temperatures: the heat capacity (one, or one per particle) and the step "
                    "must be positive");
    double* t = temperature.data();
    const double* tg = gas_temperature.data();
    const double* hs = conductance.data();
    const double* qr = reaction_heat.data();
    double* out = heat_to_gas.data();
    double x_max = 0.0;  // the largest h S dt / (m c)
#pragma omp simd reduction(max : x_max)
    for (std::size_t k = 0; k < n; ++k) x_max = std::max(x_max, hs[k] * heat_capacity.dt_mc(k));
    double total = 0.0;
    if (x_max < 1e-2) {
        // Every particle on the series branch of exchange_factor (dt << m c/(h S), the paper's case):
        // branch-free, vectorised. The same operations as particle_heat_step.
#pragma omp simd reduction(+ : total)
        for (std::size_t k = 0; k < n; ++k) {
            total += out[k] =
                series_heat_step(t[k], tg[k], hs[k], qr[k], heat_capacity[k], heat_capacity.dt_mc(k), dt);
        }
    } else {
        for (std::size_t k = 0; k < n; ++k) {
            const ParticleHeatStep step = particle_heat_step(t[k], tg[k], hs[k], qr[k], heat_capacity[k], dt);
            t[k] = step.temperature;
            out[k] = step.heat_to_gas;
            total += step.heat_to_gas;
        }
    }
    return total;
}
inline double advance_particle_temperatures(std::span<double> temperature, std::span<const double> gas_temperature,
                                            std::span<const double> conductance,
                                            std::span<const double> reaction_heat, double heat_capacity, double dt,
                                            std::span<double> heat_to_gas) {
    return advance_particle_temperatures(temperature, gas_temperature, conductance, reaction_heat,
                                         EqualHeatCapacity(heat_capacity, dt), dt, heat_to_gas);
}

// Eq. (7) for particles that each belong to one gas cell (e.g. the cell of the centre, Eq. 2's "particles in
// the fluid cell"), together with the gas's exchange terms, in one pass (the cheap way to couple):
//   cell[k]: the cell of particle k (grid.cell index, 0 <= cell < cell_gas_temperature.size());
//   cell_gas_temperature: T_g^n per cell (K), held over the step;
//   heat_capacity: m c_p,p (J/K), one (a double or EqualHeatCapacity: equal particles) or one per particle
//   (ParticleHeatCapacities: mixed sizes);
//   heat_to_gas (per particle, J) written;
//   exchange_a (W), exchange_b (W/K) per cell OVERWRITTEN with
//     B_c = sum_k h_k S_k,   A_c = sum_k heat_to_gas_k / dt + B_c T_g,c^n,
//   so that the gas step with ExchangeTreatment::explicit_gas applies Q_g = A - B T_g^n = the heat the
//   particles gave (to rounding: ~1e-13 of the exchange), and its stability check sees the stiffness B.
//   (semi_implicit would apply that heat less B (T_g^{n+1} - T_g^n): stable, not exactly conservative.)
// Returns the total heat given to the gas (J). No allocation.
template <class HeatCapacity>
    requires requires(const HeatCapacity& h) { h.dt_mc(0); }
double advance_particle_temperatures_in_cells(std::span<double> temperature, std::span<const std::int32_t> cell,
                                              std::span<const double> conductance,
                                              std::span<const double> reaction_heat,
                                              const HeatCapacity& heat_capacity, double dt,
                                              std::span<const double> cell_gas_temperature,
                                              std::span<double> heat_to_gas, std::span<double> exchange_a,
                                              std::span<double> exchange_b) {
    const std::size_t n = temperature.size(), nc = cell_gas_temperature.size();
    if (cell.size() != n || conductance.size() != n || reaction_heat.size() != n || heat_to_gas.size() != n ||
        exchange_a.size() != nc || exchange_b.size() != nc)
        throw Error(
            "advance_particle_temperatures_in_cells: per particle: temperature, cell, conductance, "
            "reaction heat, heat to gas; per cell: gas temperature, exchange a and b: sizes differ");
    if (!heat_capacity.valid(n) || !(dt > 0.0))
        throw Error("advance_particle_temperatures_in_cells: the heat capacity (one, or one per particle) and the "
                    "step must be positive");
    double* t = temperature.data();
    const std::int32_t* ck = cell.data();
    const double* hs = conductance.data();
    const double* qr = reaction_heat.data();
    const double* tgc = cell_gas_temperature.data();
    double* out = heat_to_gas.data();
    double x_max = 0.0;  // the largest h S dt / (m c)
    std::int32_t c_min = 0, c_max = 0;
#pragma omp simd reduction(max : x_max, c_max) reduction(min : c_min)
    for (std::size_t k = 0; k < n; ++k) {
        x_max = std::max(x_max, hs[k] * heat_capacity.dt_mc(k));
        c_min = std::min(c_min, ck[k]);
        c_max = std::max(c_max, ck[k]);
    }
    if (c_min < 0 || (n > 0 && std::size_t(c_max) >= nc))
        throw Error("advance_particle_temperatures_in_cells: a particle's cell index is outside 0.." +
                    std::to_string(nc - 1) + " (" + std::to_string(c_min < 0 ? c_min : c_max) + ")");
    const bool series = x_max < 1e-2;
    double total = 0.0;
    if (series) {
#pragma omp simd reduction(+ : total)
        for (std::size_t k = 0; k < n; ++k) {
            total += out[k] = series_heat_step(t[k], tgc[ck[k]], hs[k], qr[k], heat_capacity[k],
                                               heat_capacity.dt_mc(k), dt);
        }
    } else {
        for (std::size_t k = 0; k < n; ++k) {
            const ParticleHeatStep step =
                particle_heat_step(t[k], tgc[ck[k]], hs[k], qr[k], heat_capacity[k], dt);
            t[k] = step.temperature;
            out[k] = step.heat_to_gas;
            total += step.heat_to_gas;
        }
    }
    // Scatter, run by run of equal cells (particles sorted by cell make long runs; any order is correct):
    // sum heat (J) and h S (W/K) per cell, then A = sum heat / dt + B T_g.
    double* a = exchange_a.data();
    double* b = exchange_b.data();
    std::fill(a, a + nc, 0.0);
    std::fill(b, b + nc, 0.0);
    if (n > 0) {
        std::int32_t run = ck[0];
        double heat = 0.0, sum_hs = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            if (ck[k] != run) {
                a[run] += heat;
                b[run] += sum_hs;
                run = ck[k];
                heat = sum_hs = 0.0;
            }
            heat += out[k];
            sum_hs += hs[k];
        }
        a[run] += heat;
        b[run] += sum_hs;
    }
    const double inv_dt = 1.0 / dt;
#pragma omp simd
    for (std::size_t c = 0; c < nc; ++c) a[c] = a[c] * inv_dt + b[c] * tgc[c];
    return total;
}

inline double advance_particle_temperatures_in_cells(
    std::span<double> temperature, std::span<const std::int32_t> cell, std::span<const double> conductance,
    std::span<const double> reaction_heat, double heat_capacity, double dt,
    std::span<const double> cell_gas_temperature, std::span<double> heat_to_gas, std::span<double> exchange_a,
    std::span<double> exchange_b) {
    return advance_particle_temperatures_in_cells(temperature, cell, conductance, reaction_heat,
                                                  EqualHeatCapacity(heat_capacity, dt), dt, cell_gas_temperature,
                                                  heat_to_gas, exchange_a, exchange_b);
}
}  // namespace hotbed
