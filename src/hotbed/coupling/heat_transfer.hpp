#pragma once
// Particle-to-gas heat transfer: the Ranz-Marshall correlation (Kaneko, Shiojima & Horio 1999, Eqs. 3-4).
// SI units.
#include <cmath>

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

}  // namespace hotbed
