#pragma once
// Sintering of softened particles (issue 15): the cohesion part of the contact model. Above the softening
// point a polymer particle is a viscous melt at its surface; where two touch, surface tension draws a neck
// between them (Frenkel 1945), and the neck, once formed, is a bridge that holds the pair together until it
// is pulled or sheared beyond its strength.
//
//   melt viscosity   eta(T) = eta_ref exp(E/R (1/T - 1/T_ref))          (Arrhenius, T > T_soft only)
//   neck (Frenkel)   s = x^2,  ds/dt = 3 gamma a / (2 eta(T))           ((x/a)^2 = 3 gamma t / (2 eta a))
//                    a = 2 r_i r_j / (r_i + r_j) (the radius, for equal spheres), T = (T_i + T_j) / 2;
//                    capped at x = cap a (Frenkel's law holds to x/a ~ 0.3; no later-stage law);
//                    grows only in contacts that have lasted longer than the run's longest binary
//                    collision (a soft spring's collision lasts far longer than a real one; a neck must not
//                    grow in it), and only above T_soft; it persists when the contact cools.
//   bridge strength  F_max = sigma_b pi x^2
//
// The bond (dem_solver.cpp, bond_pass): a pair with s > 0 keeps its normal spring acting in tension (the
// linear part's k, or for Hertz the flat-punch stiffness 2 E* x of a contact of radius x) and its tangential
// spring elastic without Coulomb's limit, and a bending spring against the relative rotation (k_r = k_b x^2 / 4,
// its moment in place of the contact's rolling resistance), also apart within the bridge length. It breaks
// (s = 0) when the tension or the shear force exceeds F_max, the moment M_max = sigma_b pi x^3 / 4, or the gap
// the bridge length; it may form again.
#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

struct SinteringModel {
    double reference_viscosity = 1.0e5;  // eta_ref, Pa s, at reference_temperature
    double reference_temperature = 450;  // T_ref, K (>= softening_temperature)
    double activation_energy = 4.0e4;    // E, J/mol, of the melt's viscous flow
    double softening_temperature = 430;  // T_soft, K: no sintering below it
    double surface_tension = 0.03;       // gamma, N/m
    double bridge_strength = 1.0e6;      // sigma_b, Pa
    double bridge_length = 5.0e-5;       // m: the largest gap a bond holds over
    double neck_cap = 0.3;               // x/a where the neck stops growing
    double enduring_time = 0.0;          // s: a contact grows a neck once it has lasted longer than this
};

// eta(T), Pa s (Arrhenius about the reference temperature). Only meaningful above the softening point.
inline double melt_viscosity(const SinteringModel& s, double temperature) {
    constexpr double kGas = 8.314462618;  // J/mol/K
    return s.reference_viscosity *
           std::exp(s.activation_energy / kGas * (1.0 / temperature - 1.0 / s.reference_temperature));
}

// Frenkel's neck growth ds/dt = 3 gamma a / (2 eta(T)), m^2/s; zero at or below the softening point.
inline double neck_growth_rate(const SinteringModel& s, double a, double temperature) {
    if (!(temperature > s.softening_temperature)) return 0.0;
    return 1.5 * s.surface_tension * a / melt_viscosity(s, temperature);
}

// The neck s = x^2 after dt of growth at the rate ds/dt, capped at (cap a)^2.
inline double capped_neck(const SinteringModel& s, double neck, double a, double rate, double dt) {
    const double cap = s.neck_cap * a;
    return std::min(neck + rate * dt, std::max(neck, cap * cap));
}

// The neck s = x^2 after dt of growth at the temperature, capped at (cap a)^2.
inline double grown_neck(const SinteringModel& s, double neck, double a, double temperature, double dt) {
    return capped_neck(s, neck, a, neck_growth_rate(s, a, temperature), dt);
}

// Frenkel's rate above the softening point with eta(T) given (the same operations as neck_growth_rate).
inline double neck_growth_rate_at(const SinteringModel& s, double a, double viscosity) {
    return 1.5 * s.surface_tension * a / viscosity;
}

// The bridge's strength F_max = sigma_b pi x^2, N.
inline double bridge_force_limit(const SinteringModel& s, double neck) { return s.bridge_strength * kPi * neck; }

// The bridge's bending strength M_max = sigma_b pi x^3 / 4 (a beam of radius x: sigma = M x / I, I = pi x^4 / 4), N m.
inline double bridge_moment_limit(const SinteringModel& s, double neck) {
    return s.bridge_strength * kPi * neck * std::sqrt(neck) / 4.0;
}

// The Frenkel radius 2 r_i r_j / (r_i + r_j) of a pair (the radius for equal spheres).
inline double sintering_radius(double ri, double rj) { return 2.0 * ri * rj / (ri + rj); }

}  // namespace hotbed
