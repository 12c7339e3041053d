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
//   - DragLaw::beetstra: the correlation of Beetstra, van der Hoef & Kuipers (2007) per particle in every
//     cell (dense and dilute alike), with its polydisperse correction; no Ergun/Wen-Yu switch.
//   - Mixed sizes: Wen-Yu and Beetstra per particle with its own diameter d_l; the cell law (Ergun) with the
//     cell's Sauter mean diameter d_32 = sum V / sum (V / d) over the particles' shares in the cell.
// Each correlation is written once, here; where the run needs the cell's part taken out of the particle loop
// (Wen-Yu), the factored form is here too and tests/unit/correlations_test.cpp shows it equals the numbered
// function to 1e-14 over a sweep.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

enum class DragLaw {
    gidaspow,  // Ergun-consistent: f = eps * f_paper (default)
    paper,     // Eqs. (A.9)-(A.10) exactly as printed (one more factor 1/eps)
    beetstra,  // Beetstra, van der Hoef & Kuipers (2007), per particle in every cell, polydisperse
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

// Eqs. (A.10)-(A.12) with the cell's part taken out of the particle loop (the run's form of
// wen_yu_particle_coefficient): per cell, for a reference particle of diameter d and volume V_p = 1 / inv_vp,
//   reynolds = rho eps d / mu                         (Re_l per m/s of slip)
//   viscous  = 3 pi mu d / eps eps^-1.65 / V_p         (gamma / V_p on the Re < 1000 branch, over 1 + 0.15 Re^0.687)
//   inertial = (pi/8) d^2 rho 0.44 eps^-1.65 / V_p     (gamma / (V_p |w|) on the Re >= 1000 branch)
// (each times 1/eps more for DragLaw::paper). One pow per cell instead of one per particle.
struct WenYuCellFactors {
    double reynolds = 0;  // s/m
    double viscous = 0;   // kg/m^3/s
    double inertial = 0;  // kg/m^4
};
inline WenYuCellFactors wen_yu_cell_factors(double eps, double rho, double mu, double d, double inv_vp,
                                            DragLaw law = DragLaw::gidaspow) {
    const double voidage_factor = (eps == 1.0 ? 1.0 : std::pow(eps, -1.65)) * (law == DragLaw::paper ? 1.0 / eps : 1.0);
    return {rho * eps * d / mu, 3.0 * kPi * mu * d / eps * voidage_factor * inv_vp,
            0.125 * kPi * d * d * rho * 0.44 * voidage_factor * inv_vp};
}

// A particle of diameter d_l and volume V_l against the reference particle (d, V_p) of the cell factors:
// Re scales with d_l / d, the viscous branch's gamma / V with (d_l / d) (V_p / V_l), the inertial one's with
// (d_l / d)^2 (V_p / V_l). All exactly 1 for the reference particle itself.
struct WenYuSizeScale {
    double reynolds = 1, viscous = 1, inertial = 1;
};
inline WenYuSizeScale wen_yu_size_scale(double d_l, double v_l, double d, double v_p) {
    const double s = d_l / d, q = v_p / v_l;
    return {s, s * q, s * s * q};
}

// gamma_l / V_l (kg/m^3/s) of Eqs. (A.10)-(A.12) from the cell factors at slip |u - v_l| (m/s): times the
// part of the particle's volume inside the cell, its share of the drag coefficient. Equals
// wen_yu_particle_coefficient(eps, slip, rho, mu, d_l, law) / V_l to round-off (tested to 1e-14).
inline double wen_yu_coefficient_per_volume(const WenYuCellFactors& f, double slip, const WenYuSizeScale& s = {}) {
    const double re = f.reynolds * slip * s.reynolds;
    return re < kWenYuReynoldsLimit ? f.viscous * (1.0 + 0.15 * std::pow(re, 0.687)) * s.viscous
                                    : f.inertial * slip * s.inertial;
}

// Beetstra, van der Hoef & Kuipers (2007), "Drag force of intermediate Reynolds number flow past mono- and
// bidisperse arrays of spheres", AIChE J. 53, 489-501: lattice-Boltzmann fits of the drag on a sphere in a
// random array at solid fraction phi = 1 - eps, normalised by the Stokes drag at the superficial slip,
// F = F_d / (3 pi mu d U_s), U_s = eps |u - v|, Re = rho U_s d / mu. F_d is the drag without the mean
// pressure gradient's part (the particle force of this model is F_d - V_p grad p, Eq. A.16), so
//   monodisperse:  F(phi, Re) = 10 phi / (1-phi)^2 + (1-phi)^2 (1 + 1.5 sqrt(phi))
//                    + 0.413 Re / (24 (1-phi)^2) (1/(1-phi) + 3 phi (1-phi) + 8.4 Re^-0.343)
//                                                / (1 + 10^(3 phi) Re^(-(1 + 4 phi)/2))
//   polydisperse:  F_i = (eps y_i + phi y_i^2 + 0.064 eps y_i^3) F(phi, <Re>),  y_i = d_i / <d>,
//                  <d> the Sauter mean diameter of the cell and <Re> = rho U_s <d> / mu
//   per particle:  F_d,i = gamma_i (u - v_i),  gamma_i = 3 pi mu d_i eps F_i  (kg/s).
// Note: at y_i = 1 the polydisperse factor is 1 + 0.064 eps, not 1 (as published); a monodisperse bed with
// this law therefore carries the factor too. Low Re, dense: n gamma = 180 phi^2 mu / (eps d^2), the
// Carman-Kozeny counterpart of Ergun's 150 (gidaspow). The inertial term is written as
// (a Re + 8.4 Re^0.657) R / (R + 10^(3 phi)), R = Re^((1 + 4 phi)/2), which is finite (0) at Re = 0.
// Cell part (phi, <d>) once per cell; two pow per particle.
struct BeetstraCellFactors {
    double eps = 1, phi = 0;
    double viscous = 1;     // F at Re = 0: 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
    double inertial = 0;    // 0.413 / (24 eps^2)
    double linear = 0;      // 1/eps + 3 phi eps
    double exponent = 0.5;  // (1 + 4 phi) / 2
    double crossover = 1;   // 10^(3 phi)
    double reynolds = 0;    // <Re> per m/s of interstitial slip: rho eps <d> / mu
    double inv_mean_diameter = 0;  // 1 / <d>, 1/m
};
inline BeetstraCellFactors beetstra_cell_factors(double eps, double rho, double mu, double mean_diameter) {
    const double phi = 1.0 - eps;
    return {eps,
            phi,
            10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi)),
            0.413 / (24.0 * eps * eps),
            1.0 / eps + 3.0 * phi * eps,
            0.5 * (1.0 + 4.0 * phi),
            std::pow(10.0, 3.0 * phi),
            rho * eps * mean_diameter / mu,
            1.0 / mean_diameter};
}
// F(phi, Re) of the cell at the mixture's Reynolds number Re >= 0.
inline double beetstra_normalised_drag(const BeetstraCellFactors& f, double reynolds) {
    const double r = std::pow(reynolds, f.exponent);
    return f.viscous +
           f.inertial * (f.linear * reynolds + 8.4 * std::pow(reynolds, 0.657)) * r / (r + f.crossover);
}
inline double beetstra_normalised_drag(double phi, double reynolds) {
    return beetstra_normalised_drag(beetstra_cell_factors(1.0 - phi, 1.0, 1.0, 1.0), reynolds);
}
// eps y + phi y^2 + 0.064 eps y^3, y = d_i / <d>.
inline double beetstra_polydisperse_factor(double eps, double y) {
    return y * (eps + y * ((1.0 - eps) + 0.064 * eps * y));
}
// gamma_i (kg/s) of a particle of diameter d (m) at interstitial slip |u - v_i| (m/s) in the cell.
inline double beetstra_particle_coefficient(const BeetstraCellFactors& f, double slip, double mu, double d) {
    const double y = d * f.inv_mean_diameter;
    return 3.0 * kPi * mu * d * f.eps * beetstra_normalised_drag(f, f.reynolds * slip) *
           beetstra_polydisperse_factor(f.eps, y);
}
// The same from the cell's voidage and Sauter mean diameter <d> (m).
inline double beetstra_particle_coefficient(double eps, double slip, double rho, double mu, double d,
                                            double mean_diameter) {
    return beetstra_particle_coefficient(beetstra_cell_factors(eps, rho, mu, mean_diameter), slip, mu, d);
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
