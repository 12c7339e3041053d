#pragma once
// Gas-particle drag of Appendix A (Kaneko, Shiojima & Horio 1999, Eqs. A.9-A.12) and the single-particle
// quantities derived from it (Wen-Yu minimum fluidization velocity, terminal velocity).
//
// Conventions (SI units throughout):
//   - u is the interstitial gas velocity, v the solid velocity; slip_speed = |u - v| in m/s.
//   - Cell law (Ergun, eps < 0.8): the drag per unit cell volume on the solids is f = beta (u - v_mean),
//     beta in kg/m^3/s.
//   - Particle law (Wen-Yu, eps >= 0.8): the drag on particle l is F_l = gamma_l (u - v_l), gamma in kg/s.
//   - DragLaw::gidaspow (hotbed's default) is the Ergun-consistent form f = eps * f_paper. The paper's
//     printed Eqs. (A.9)-(A.10) carry one extra factor 1/eps; DragLaw::paper reproduces them as printed.
//     With gidaspow the two laws are the classic Gidaspow (1994) pair: summing gamma_l over the
//     n = (1 - eps) V_cell / V_p particles of a cell gives
//     beta_WY = 3/4 C_D eps (1 - eps) rho |u-v| / d * eps^-2.65.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

enum class DragLaw {
    gidaspow,  // Ergun-consistent: f = eps * f_paper (default)
    paper,     // Eqs. (A.9)-(A.10) exactly as printed (one more factor 1/eps)
};

inline constexpr double kErgunVoidageLimit = 0.8;      // Ergun below, Wen-Yu at and above (Appendix A)
inline constexpr double kWenYuReynoldsLimit = 1000.0;  // Re_l of the C_D branch switch (Eqs. A.11-A.12)

// Eq. (A.9) applies for eps < 0.8, Eq. (A.10) for eps >= 0.8.
inline bool uses_ergun(double eps) {
    return eps < kErgunVoidageLimit;
}

// Eqs. (A.11)-(A.12) without the voidage factor eps^-4.65: single-sphere drag coefficient C_D(Re), Re > 0.
inline double wen_yu_drag_coefficient(double reynolds) {
    if (reynolds < kWenYuReynoldsLimit) return 24.0 / reynolds * (1.0 + 0.15 * std::pow(reynolds, 0.687));
    return 0.44;
}

// Eq. (A.9), Ergun: beta in kg/m^3/s such that f = beta (u - v_mean) per unit cell volume.
// gidaspow: beta = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u-v| / d;  paper: that times 1/eps.
// eps: voidage (> 0); slip_speed: |u - v_mean| m/s; rho: gas density kg/m^3; mu: gas viscosity Pa s; d: m.
inline double ergun_beta(double eps, double slip_speed, double rho, double mu, double d,
                         DragLaw law = DragLaw::gidaspow) {
    const double solid = 1.0 - eps;
    const double inv_d = 1.0 / d;
    const double beta = solid * inv_d * (150.0 * solid * mu * inv_d / eps + 1.75 * rho * slip_speed);
    return law == DragLaw::paper ? beta / eps : beta;
}

// Eqs. (A.10)-(A.12), Wen-Yu per particle: gamma in kg/s such that F_l = gamma (u - v_l).
// gidaspow: gamma = (pi/8) d^2 rho C_D(Re_l) eps^-1.65 |u - v_l|, Re_l = rho eps d |u - v_l| / mu (the
// paper's Re_l includes eps); paper: that times 1/eps. Written as 3 pi mu d eps^-2.65 (1 + 0.15 Re^0.687) on
// the Re < 1000 branch, so it is finite (Stokes) at zero slip. Costs two pow calls (Re^0.687, eps^-1.65); the
// eps^-1.65 one is skipped at eps = 1.
inline double wen_yu_particle_coefficient(double eps, double slip_speed, double rho, double mu, double d,
                                          DragLaw law = DragLaw::gidaspow) {
    const double reynolds = rho * eps * d * slip_speed / mu;
    const double voidage_factor = eps == 1.0 ? 1.0 : std::pow(eps, -1.65);  // eps^-1.65
    double gamma;
    if (reynolds < kWenYuReynoldsLimit) {
        // (pi/8) d^2 rho |w| (24 / Re) = 3 pi mu d / eps
        gamma = 3.0 * kPi * mu * d / eps * (1.0 + 0.15 * std::pow(reynolds, 0.687)) * voidage_factor;
    } else {
        gamma = 0.125 * kPi * d * d * rho * 0.44 * slip_speed * voidage_factor;
    }
    return law == DragLaw::paper ? gamma / eps : gamma;
}

// Wen & Yu (1966) minimum fluidization velocity (m/s), as used for Table 2's u_mf:
// Ar = rho_g (rho_p - rho_g) g d^3 / mu^2, Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7,
// u_mf = Re_mf mu / (rho_g d).
inline double wen_yu_minimum_fluidization_velocity(double rho_g, double rho_p, double mu, double d,
                                                   double g = kGravity) {
    const double archimedes = rho_g * (rho_p - rho_g) * g * d * d * d / (mu * mu);
    // sqrt(a^2 + x) - a written as x / (sqrt(a^2 + x) + a): no cancellation at small Ar.
    const double x = 0.0408 * archimedes;
    const double reynolds_mf = x / (std::sqrt(33.7 * 33.7 + x) + 33.7);
    return reynolds_mf * mu / (rho_g * d);
}

// Terminal velocity (m/s) of one sphere falling in still gas: Eqs. (A.10)-(A.12) at eps = 1 balance the
// weight less buoyancy, (pi/8) d^2 rho_g C_D(Re) v^2 = (rho_p - rho_g) g pi d^3 / 6, Re = rho_g d v / mu.
// Solved by bisection on a bracket [0, v_hi] that is grown until the drag exceeds the net weight; the drag
// gamma(v) v is monotonic in v, so the root is unique (at Re = 1000 the drag steps up by 0.2 %, and if the
// balance falls inside that step the bisection returns the step, v at Re = 1000).
// Returns 0 if rho_p <= rho_g.
inline double terminal_velocity(double rho_g, double rho_p, double mu, double d, double g = kGravity) {
    const double net_weight = (rho_p - rho_g) * g * kPi * d * d * d / 6.0;  // N
    if (!(net_weight > 0.0)) return 0.0;
    auto excess_drag = [&](double v) {
        return wen_yu_particle_coefficient(1.0, v, rho_g, mu, d) * v - net_weight;
    };
    double lo = 0.0;
    // Stokes velocity: an upper bound, since the drag is >= the Stokes drag 3 pi mu d v on both branches
    // (0.44 > 24/Re for Re > 55). The doubling loop only guards the bracket against round-off.
    double hi = net_weight / (3.0 * kPi * mu * d);
    for (int k = 0; k < 200 && excess_drag(hi) < 0.0; ++k) {
        lo = hi;
        hi *= 2.0;
    }
    for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        (excess_drag(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace hotbed
