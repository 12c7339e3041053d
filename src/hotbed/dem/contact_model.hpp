#pragma once
// The soft-sphere contact law of Appendix A: Hookean spring and dashpot, normal and tangential, with the
// tangential spring history kept per contact and Coulomb's limit (Eqs. A.5-A.8). Particle-wall contacts use
// the same law with the wall as a body of infinite mass.
//
// Conventions (2-D, rotation about z). For a contact of particle i with j, n points from i to j and the
// tangent is t = (-n_y, n_x). With the relative velocity of i's contact point w.r.t. j's
//     v_n = (v_i - v_j) . n                      (> 0 approaching)
//     v_t = (v_i - v_j) . t + (omega_i + omega_j) r
// the normal force magnitude is F_n = k delta + c v_n (Eq. A.5, delta the overlap; not clamped at zero, so a
// binary collision's restitution is exactly e), the tangential spring grows as xi += v_t dt and
//     F_t = -k xi - c v_t,  |F_t| <= mu |F_n|   (Eqs. A.6-A.7; when sliding, xi is reset so that the
//     spring and dashpot together give exactly the Coulomb force).
// Particle i receives -F_n n + F_t t and torque r F_t; j receives the opposite force and the same torque.
// v_t is symmetric in i and j, so the stored history xi needs no sign flip when a pair's order changes.
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

// Eq. (A.8): dimensionless damping from the restitution coefficient.
inline double damping_eta(double restitution) {
    const double l = std::log(restitution);
    return -2.0 * l / std::sqrt(kPi * kPi + l * l);
}

// Dashpot coefficient c = eta sqrt(m_eff k) (REFERENCE.md item 4): a free binary collision then rebounds
// with exactly the restitution e.
inline double dashpot_coefficient(double restitution, double effective_mass, double stiffness) {
    return damping_eta(restitution) * std::sqrt(effective_mass * stiffness);
}

// Duration of a normal contact of the damped linear spring (the overlap returns to zero):
// pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(k / m_eff), zeta = eta / 2.
inline double contact_duration(double restitution, double effective_mass, double stiffness) {
    const double zeta = 0.5 * damping_eta(restitution);
    return kPi / (std::sqrt(stiffness / effective_mass) * std::sqrt(1.0 - zeta * zeta));
}

struct ContactLaw {
    double radius = 0;           // r_p, m
    double mass = 0;             // m, kg
    double inertia = 0;          // I = 2/5 m r^2, kg m^2
    double stiffness = 0;        // k, N/m (normal and tangential, as in Eqs. A.5-A.6)
    double damping_pair = 0;     // c for particle-particle (m_eff = m/2), N s/m
    double damping_wall = 0;     // c for particle-wall (m_eff = m), N s/m
    double friction_pair = 0;    // mu
    double friction_wall = 0;    // mu against walls
};

// Tangential force with Coulomb's limit (Eqs. A.6-A.7). Updates the spring xi; returns F_t. Written without
// branches (selects), so that the pair loop that inlines it vectorizes.
inline double tangential_force(double& xi, double v_t, double f_n, double k, double c, double mu, double dt) {
    const double xi_trial = xi + v_t * dt;
    const double f_trial = -k * xi_trial - c * v_t;
    const double limit = mu * std::fabs(f_n);
    const bool sliding = std::fabs(f_trial) > limit;
    const double f_t = sliding ? std::copysign(limit, f_trial) : f_trial;
    xi = sliding ? -(f_t + c * v_t) / k : xi_trial;
    return f_t;
}

}  // namespace hotbed
