#pragma once
// Growing polymer particles (issue 13; docs/growth.md). Each particle is a catalyst grain of w_c kg
// (density rho_cat) holding the polymer it has made, m_pol kg (density rho_pol):
//
//   V_p = w_c / rho_cat + m_pol / rho_pol,   m_p = w_c + m_pol,   d_p = (6 V_p / pi)^(1/3)
//
// Eq. (5) per particle with its own catalyst and an activity that decays first-order with the particle's
// age (a deactivation rate k_d), optionally times an effectiveness factor eta for monomer diffusion into
// the particle (the paper's remark on a wide size distribution):
//
//   R_p = eta k_p0 exp(-E / (R T)) p_r w_c a,   a = exp(-k_d age)
//
// The growth clock may run faster than the heat release (growth.time_scale s): polymer, age and
// deactivation advance by s dt per real dt, the heat release is R_p (-dH_r) of the real clock. Over one
// interval of the growth clock dtau with T (hence k) held, the polymer made is the exact integral
//
//   dm = k w_c exp(-k_d age) dtau phi(k_d dtau),   phi(x) = (1 - exp(-x)) / x   (phi(0) = 1),
//
// so that a constant-temperature particle follows the closed form m_pol(t) = k w_c (1 - exp(-k_d t)) / k_d
// to round-off whatever the step. SI units throughout.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

struct GrowthLaw {
    double catalyst_density = 1500.0;  // rho_cat, kg/m^3
    double polymer_density = 950.0;    // rho_pol, kg/m^3
    double deactivation_rate = 0.0;    // k_d, 1/s: activity exp(-k_d age)
    double time_scale = 1.0;           // s, growth clock per real second (polymer, age, deactivation)
};

// V_p = w_c / rho_cat + m_pol / rho_pol, m^3.
inline double grown_volume(const GrowthLaw& g, double catalyst_mass, double polymer_mass) {
    return catalyst_mass / g.catalyst_density + polymer_mass / g.polymer_density;
}

// The radius of a sphere of volume v, m.
inline double radius_of_volume(double v) { return std::cbrt(v * (3.0 / (4.0 * kPi))); }

// The same radius from a nearby one r0 (the particle's radius before an energy update added polymer): one
// Halley step for r^3 = a, a = 3 v / (4 pi),
//
//   r = r0 (r0^3 + 2 a) / (2 r0^3 + a),
//
// whose relative error is (2/81) e^3 for a = r0^3 (1 + e): below 3e-17, i.e. round-off, for |e| <= 1e-5
// (radius_step_exact() tells when it is not; then radius_of_volume). A division instead of a cube root, so
// the growth stage's loop vectorizes.
inline constexpr double kRadiusStepLimit = 1e-5;
inline double radius_near(double v, double r0) {
    const double a = v * (3.0 / (4.0 * kPi)), c = r0 * r0 * r0;
    return r0 * (c + 2.0 * a) / (2.0 * c + a);
}
// Whether the Halley step from r0 is exact to round-off for volume v: |a - r0^3| <= 1e-5 r0^3.
inline bool radius_step_exact(double v, double r0) {
    const double a = v * (3.0 / (4.0 * kPi)), c = r0 * r0 * r0;
    return std::fabs(a - c) <= kRadiusStepLimit * c;
}

// a = exp(-k_d age), the catalyst's remaining activity.
inline double catalyst_activity(double deactivation_rate, double age) { return std::exp(-deactivation_rate * age); }

// phi(x) = (1 - exp(-x)) / x for x >= 0 (series below 1e-2: truncation < x^6/5040).
inline double decay_average(double x) {
    if (x < 1e-2) {
        constexpr double c2 = 1.0 / 6, c3 = -1.0 / 24, c4 = 1.0 / 120, c5 = -1.0 / 720;
        return 1.0 + x * (-0.5 + x * (c2 + x * (c3 + x * (c4 + x * c5))));
    }
    return -std::expm1(-x) / x;
}

// Polymer made (kg) over the growth-clock interval dtau (s) by a particle of age `age` (s) holding w_c kg
// of catalyst, at the rate factor k = eta k_p0 exp(-E/(R T)) p_r (kg-polymer/s per kg-catalyst at full
// activity) held over the interval: the exact integral of k w_c exp(-k_d (age + s)) ds over [0, dtau].
// With the activity a = exp(-k_d age) and phi = phi(k_d dtau) given: k w_c a dtau phi (the energy step
// takes phi once for all particles).
inline double polymer_increment_of(double rate_factor, double catalyst_mass, double activity, double dtau, double phi) {
    return rate_factor * catalyst_mass * activity * dtau * phi;
}
inline double polymer_increment(double rate_factor, double catalyst_mass, double deactivation_rate, double age,
                                double dtau) {
    return polymer_increment_of(rate_factor, catalyst_mass, catalyst_activity(deactivation_rate, age), dtau,
                                decay_average(deactivation_rate * dtau));
}

// Monomer diffusion into a spherical particle (first order in the monomer, uniform activity): the Thiele
// modulus phi = r_p sqrt(k_v / D_e), k_v = R_p / (V_p C_m) the volumetric rate constant (1/s, R_p the
// intrinsic rate in kg/s, C_m the monomer concentration of the gas in kg/m^3), and the effectiveness
// factor of the sphere
//   eta = 3 / phi^2 (phi coth(phi) - 1)   (eta -> 1 - phi^2 / 15 + 2 phi^4 / 315 for phi -> 0, 3 / phi for
//   phi -> inf).
inline double thiele_modulus(double radius, double intrinsic_rate, double volume, double monomer_concentration,
                             double diffusivity) {
    return radius * std::sqrt(intrinsic_rate / (volume * monomer_concentration * diffusivity));
}
inline double sphere_effectiveness(double phi) {
    if (phi < 0.1) {  // the series (the closed form cancels: phi coth phi - 1 ~ phi^2 / 3); truncation < 1e-15
        const double x = phi * phi;
        return 1.0 + x * (-1.0 / 15.0 + x * (2.0 / 315.0 + x * (-1.0 / 1575.0 + x * (2.0 / 31185.0))));
    }
    if (phi > 20.0) return 3.0 / (phi * phi) * (phi - 1.0);  // coth(phi) = 1 to 1e-17
    return 3.0 / (phi * phi) * (phi / std::tanh(phi) - 1.0);
}

}  // namespace hotbed
