#pragma once
// Particle-to-gas heat transfer: the Ranz-Marshall correlation (Kaneko, Shiojima & Horio 1999, Eqs. 3-4).
// SI units.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

// Eq. (4): Pr = c_p,g mu_g / lambda_g (cp J/kg/K, mu Pa s, lambda W/m/K).
inline double prandtl(double cp, double mu, double lambda) {
    return cp * mu / lambda;
}

// Eq. (4): Re_p = rho_g d_p |u - v_l| / mu_g (no voidage factor, unlike the drag's Re_l).
inline double particle_reynolds(double rho, double d, double slip_speed, double mu) {
    return rho * d * std::abs(slip_speed) / mu;
}

// Eq. (3): Nu = 2.0 + 0.6 Pr^(1/3) Re_p^(1/2).
inline double ranz_marshall_nusselt(double reynolds, double prandtl_number) {
    return 2.0 + 0.6 * std::cbrt(prandtl_number) * std::sqrt(reynolds);
}

// Eq. (4): h_p = Nu lambda_g / d_p, W/m^2/K.
inline double heat_transfer_coefficient_from_nusselt(double nusselt, double lambda, double d) {
    return nusselt * lambda / d;
}

// Eqs. (3)-(4) together: h_p (W/m^2/K) of a particle of diameter d (m) at slip speed |u - v_l| (m/s).
// Per-particle cost: one cbrt and one sqrt; in a hot loop, precompute 0.6 Pr^(1/3) once per case instead.
inline double ranz_marshall_coefficient(double rho, double d, double slip_speed, double mu, double cp,
                                        double lambda) {
    const double nusselt =
        ranz_marshall_nusselt(particle_reynolds(rho, d, slip_speed, mu), prandtl(cp, mu, lambda));
    return heat_transfer_coefficient_from_nusselt(nusselt, lambda, d);
}

// Eqs. (3)-(4) as the run evaluates them, the gas's part once and the particle's part once per diameter:
//   h_p S_p = (2 + 0.6 Pr^(1/3) sqrt(rho d |u - v| / mu)) (lambda / d) (pi d^2)   (W/K, S_p = pi d^2),
// one sqrt per particle. Equals ranz_marshall_coefficient(...) * pi d^2 to round-off (tested to 1e-14).
struct RanzMarshallGas {
    double re_factor = 0;  // 0.6 Pr^(1/3)
    double density = 0, viscosity = 0, conductivity = 0;  // rho_g kg/m^3, mu_g Pa s, lambda_g W/m/K
};
inline RanzMarshallGas ranz_marshall_gas(double rho, double mu, double cp, double lambda) {
    return {0.6 * std::cbrt(prandtl(cp, mu, lambda)), rho, mu, lambda};
}
struct RanzMarshallParticle {
    double reynolds_per_speed = 0;  // rho d / mu, s/m
    double conductance_per_nusselt = 0;  // (lambda / d) pi d^2, W/K
};
inline RanzMarshallParticle ranz_marshall_particle(const RanzMarshallGas& g, double d) {
    return {g.density * d / g.viscosity, g.conductivity / d * (kPi * d * d)};
}
// h_p S_p (W/K) at slip speed |u - v_l| >= 0 (m/s).
inline double ranz_marshall_conductance(const RanzMarshallGas& g, const RanzMarshallParticle& p, double slip_speed) {
    const double re = p.reynolds_per_speed * slip_speed;  // Eq. (4)
    return (2.0 + g.re_factor * std::sqrt(re)) * p.conductance_per_nusselt;  // Eq. (3)
}

}  // namespace hotbed
