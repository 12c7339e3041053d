#pragma once
// The soft-sphere contact model, built from parts (in the spirit of LAMMPS GRANULAR's sub-models, done at
// compile time): a normal part, its damping from the restitution, a tangential part with spring history and
// Coulomb's limit, an optional rolling resistance, and slots for cohesion and contact heat (the issues that
// follow fill them). A composition is chosen once per run (ContactModel::kernel()) and instantiated as one
// branch-free kernel (dem_solver.cpp); particle-wall contacts call the same functions with the wall as a
// body of infinite radius and mass.
//
// Conventions (2-D, rotation about z; the 3-D form below). For a contact of particle i with j, n points from i to j and the
// tangent is t = (-n_y, n_x). With the relative velocity of i's contact point w.r.t. j's
//     v_n = (v_i - v_j) . n                          (> 0 approaching)
//     v_t = (v_i - v_j) . t + omega_i r_i + omega_j r_j
// the normal force magnitude is F_n = k_n delta + c_n v_n (not clamped at zero, so a binary collision's
// restitution is exactly e), the tangential spring grows as xi += v_t dt and
//     F_t = -k_t xi - c_t v_t,  |F_t| <= mu |F_n|   (Eqs. A.6-A.7; when sliding, xi is reset so that the
//     spring and dashpot together give exactly the Coulomb force).
// Particle i receives -F_n n + F_t t and torque r_i F_t; j receives the opposite force and torque r_j F_t.
// v_t is symmetric in i and j, so the stored history xi needs no sign flip when a pair's order changes.
// In 3-D: v_rel = v_i - v_j + (r_i omega_i + r_j omega_j) x n, v_n = v_rel . n, v_t = v_rel - v_n n (a
// vector); i receives -F_n n + F_t and torque r_i n x F_t, j the opposite force and torque r_j n x F_t. With
// omega along z this is the 2-D law (omega x n = omega t).
//
// Where a new part goes: a normal law is a struct with evaluate() (below: LinearNormal, HertzNormal) and a
// row in NormalModel and ContactModel::kernel(); a rolling, cohesion or heat part is a template flag of the
// kernel and its function here. Each part's coefficients are checked in ContactModel::from_case-like
// construction (contact_model_for in simulation.cpp), with the key named.
#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

// Eq. (A.8): dimensionless damping from the restitution coefficient.
inline double damping_eta(double restitution) {
    const double l = std::log(restitution);
    return -2.0 * l / std::sqrt(kPi * kPi + l * l);
}

// Dashpot coefficient c = eta sqrt(m_eff k) (docs/paper-numbers.md, reading 4): a free binary collision
// then rebounds with exactly the restitution e.
inline double dashpot_coefficient(double restitution, double effective_mass, double stiffness) {
    return damping_eta(restitution) * std::sqrt(effective_mass * stiffness);
}

// Duration of a normal contact of the damped linear spring (the overlap returns to zero):
// pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(k / m_eff), zeta = eta / 2.
inline double contact_duration(double restitution, double effective_mass, double stiffness) {
    const double zeta = 0.5 * damping_eta(restitution);
    return kPi / (std::sqrt(stiffness / effective_mass) * std::sqrt(1.0 - zeta * zeta));
}

// Effective radius and mass of a pair: R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j); a wall is a
// body of infinite radius and mass (R* = r_i, m* = m_i).
inline double effective(double a, double b) { return a * b / (a + b); }

// Hertz: the effective modulus of two bodies of one material, E* = E / (2 (1 - nu^2)), and the effective
// shear modulus of Mindlin's tangential stiffness, G* = G / (2 (2 - nu)), G = E / (2 (1 + nu)). The walls are
// of the particles' material.
inline double hertz_effective_modulus(double youngs_modulus, double poisson_ratio) {
    return youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
}
inline double mindlin_effective_shear_modulus(double youngs_modulus, double poisson_ratio) {
    const double g = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
    return g / (2.0 * (2.0 - poisson_ratio));
}

// Duration of an undamped Hertz impact (Johnson 1985, Eq. 11.24): 2.868 (m*^2 / (R* E*^2 v))^(1/5), v the
// normal impact velocity.
inline double hertz_contact_duration(double effective_mass, double effective_radius, double effective_modulus,
                                     double impact_velocity) {
    return 2.868 * std::pow(effective_mass * effective_mass /
                                (effective_radius * effective_modulus * effective_modulus * impact_velocity),
                            0.2);
}

// Hertz damping factor alpha (c_n = alpha sqrt(m* S_n), S_n = 2 E* sqrt(R* delta), the same form as
// LIGGGHTS' 2 sqrt(5/6) beta) that gives exactly the restitution e. With this damping the restitution does
// not depend on the impact velocity (Tsuji et al. 1992), so alpha(e) is found once from the dimensionless
// impact x'' = -x^(3/2) - alpha sqrt(3/2) x^(1/4) x' (RK4 + bisection). 1 >= e > 0.
double hertz_damping_for_restitution(double restitution);

// Coefficients of one kind of contact (particle-particle or particle-wall).
struct ContactCoefficients {
    double stiffness = 0;             // linear: k (N/m); Hertz: 4/3 E* (Pa), k_n = that x sqrt(R* delta)
    double tangential_stiffness = 0;  // linear: k (Eq. A.6 uses the normal k); Hertz: 8 G* (Pa)
    double damping = 0;               // linear: eta of Eq. (A.8); Hertz: alpha (hertz_damping_for_restitution)
    double friction = 0;              // Coulomb mu (Eq. A.7)
    double rolling_friction = 0;      // mu_r: rolling torque up to mu_r R* |F_n| (with rolling on)
};

// The normal part's result for one contact: the normal force and the tangential spring and dashpot.
struct NormalForce {
    double f_n, k_t, c_t;
};

// Linear spring-dashpot, Eq. (A.5): F_n = k delta + c v_n, c = eta sqrt(m* k); tangential k_t = k, c_t = c
// (Eq. A.6 uses the same k and eta).
struct LinearNormal {
    static NormalForce evaluate(const ContactCoefficients& k, double overlap, double v_n, double m_eff,
                                double /*r_eff*/) {
        const double c = k.damping * std::sqrt(m_eff * k.stiffness);
        return {k.stiffness * overlap + c * v_n, k.stiffness, c};
    }
};

// Hertz with Mindlin's tangential stiffness: F_n = 4/3 E* sqrt(R*) delta^(3/2) + c_n v_n, c_n = alpha
// sqrt(m* S_n), S_n = 2 E* sqrt(R* delta); k_t = 8 G* sqrt(R* delta), c_t = alpha sqrt(m* k_t). Branch-free:
// a negative overlap (not touching) gives zero stiffness; the caller discards that contact's force.
struct HertzNormal {
    static NormalForce evaluate(const ContactCoefficients& k, double overlap, double v_n, double m_eff,
                                double r_eff) {
        const double a = std::sqrt(r_eff * (overlap > 0.0 ? overlap : 0.0));  // the contact radius
        const double k_n = k.stiffness * a, k_t = k.tangential_stiffness * a;
        const double c_n = k.damping * std::sqrt(m_eff * 1.5 * k_n), c_t = k.damping * std::sqrt(m_eff * k_t);
        return {k_n * overlap + c_n * v_n, k_t, c_t};
    }
};

// Tangential force with Coulomb's limit (Eqs. A.6-A.7). Updates the spring xi; returns F_t. Written without
// branches (selects), so that the pair loop that inlines it vectorizes. k > 0 where the contact touches.
inline double tangential_force(double& xi, double v_t, double f_n, double k, double c, double mu, double dt) {
    const double xi_trial = xi + v_t * dt;
    const double f_trial = -k * xi_trial - c * v_t;
    const double limit = mu * std::fabs(f_n);
    const bool sliding = std::fabs(f_trial) > limit;
    const double f_t = sliding ? std::copysign(limit, f_trial) : f_trial;
    xi = sliding ? -(f_t + c * v_t) / k : xi_trial;
    return f_t;
}

// The same law for a 3-D contact: the spring xi and the tangential velocity v_t are vectors in the contact's
// tangent plane, and Coulomb's limit bounds the magnitude of F_t = -k xi - c v_t (when sliding, F_t keeps
// its direction and xi is reset as in 2-D). Branch-free.
struct Vec3 {
    double x, y, z;
};
[[gnu::always_inline]] inline Vec3 tangential_force(Vec3& xi, const Vec3& v_t, double f_n, double k, double c,
                                                   double mu, double dt) {
    const Vec3 trial{xi.x + v_t.x * dt, xi.y + v_t.y * dt, xi.z + v_t.z * dt};
    const Vec3 f{-k * trial.x - c * v_t.x, -k * trial.y - c * v_t.y, -k * trial.z - c * v_t.z};
    const double limit = mu * std::fabs(f_n);
    const double magnitude = std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
    const bool sliding = magnitude > limit;
    const double scale = sliding ? limit / magnitude : 1.0;
    const Vec3 f_t{f.x * scale, f.y * scale, f.z * scale};
    const double inv_k = 1.0 / k;  // one division (none for a constant k, hoisted out of the pair loop)
    xi.x = sliding ? -(f_t.x + c * v_t.x) * inv_k : trial.x;
    xi.y = sliding ? -(f_t.y + c * v_t.y) * inv_k : trial.y;
    xi.z = sliding ? -(f_t.z + c * v_t.z) * inv_k : trial.z;
    return f_t;
}

// The most spheres (discs in 2-D) that can sit around one when each takes, seen from its centre, a cap (an
// arc) of half-angle alpha, sin alpha = sin_half_angle: floor(pi / alpha) in 2-D, floor(2 / (1 - cos alpha))
// in 3-D (the caps' area against the sphere's). The rolling stop below and the heat checks' neighbour counts
// (core/case_checks.cpp) both bound a particle's contacts with it.
inline double most_around(int dimension, double sin_half_angle) {
    const double s = sin_half_angle;
    const double count = dimension == 3 ? 2.0 / (1.0 - std::sqrt(1.0 - s * s)) : kPi / std::asin(s);
    return std::floor(count + 1e-9);  // a count that is whole but for round-off (6 touching discs: 5.999...)
}

// How many steps one contact's rolling torque takes at least to stop its relative rolling: N_max = q n_p +
// n_w / 2 (docs/physics.md, "Rolling resistance"). A torque that stops w_rel in one step overshoots when a
// particle has several contacts: their stops add up, and the step's update of the spins, omega' = omega -
// sum_j (I_rel / I_i) (omega_i - omega_j), grows without bound once a particle has three or more (for equal
// spheres, the weighted graph Laplacian's eigenvalues reach 1 - contacts). With each contact stopping at
// most 1/N_max of its rolling per step, the rolling torques never increase the rotational kinetic energy
// (K <= 2 M, Gershgorin on the update's matrix): n_p is the most particles that can touch one (one of r_max
// among neighbours of r_min), n_w the walls (4 in 2-D, 6 in 3-D), each counting half (a wall's term of the
// update is not doubled), and q = I_max / (I_min + I_max) bounds a pair's I_rel / I_i (1/2 for equal
// spheres). dimension 2 or 3; the radii and moments of inertia are the bed's extremes (> 0).
inline double rolling_stop_steps(int dimension, double r_min, double r_max, double inertia_min,
                                 double inertia_max) {
    // Neighbours may press 10 % of a diameter into one another (a run's overlaps are ~1 %): the sine of
    // the half angle each (shrunk to r_min, touching where it touched) takes at i's centre, at the least.
    const double s = 0.9 * r_min / (r_min + r_max);
    const double n_p = most_around(dimension, s);
    const double n_w = dimension == 3 ? 6.0 : 4.0;
    const double q = inertia_max / (inertia_min + inertia_max);
    return std::max(1.0, q * n_p + 0.5 * n_w);
}

// Rolling resistance, a constant torque (model A of Ai et al. 2011): up to mu_r R* |F_n|, against the
// relative rolling w_rel = omega_i - omega_j (wall: omega_i), and never more than stops w_rel within
// stop_time (the torque I_rel w_rel / stop_time that brings w_rel to zero with the pair's rotational inertia
// I_rel; stop_time = rolling_stop_steps() x dt, so that a particle's contacts together cannot overshoot).
// Returns the torque on i (j receives the opposite). Branch-free.
inline double rolling_torque(double w_rel, double f_n, double r_eff, double mu_r, double inertia_rel,
                             double stop_time) {
    const double limit = mu_r * r_eff * std::fabs(f_n);
    const double stop = inertia_rel * w_rel / stop_time;  // the torque that stops the rolling in stop_time
    return -(std::fabs(stop) < limit ? stop : std::copysign(limit, w_rel));
}

// 3-D rolling resistance: the torque on i against the rolling part of w_rel = omega_i - omega_j (its
// component normal to n), up to mu_r R* |F_n| and never more than stops it within stop_time.
inline Vec3 rolling_torque(const Vec3& w_rel, const Vec3& n, double f_n, double r_eff, double mu_r,
                           double inertia_rel, double stop_time) {
    const double along = w_rel.x * n.x + w_rel.y * n.y + w_rel.z * n.z;
    const Vec3 w{w_rel.x - along * n.x, w_rel.y - along * n.y, w_rel.z - along * n.z};
    const double speed = std::sqrt(w.x * w.x + w.y * w.y + w.z * w.z);
    const double limit = mu_r * r_eff * std::fabs(f_n), stop = inertia_rel * speed / stop_time;
    const double scale = -(stop < limit ? inertia_rel / stop_time : (speed > 0.0 ? limit / speed : 0.0));
    return {scale * w.x, scale * w.y, scale * w.z};
}

// One contact's forces: the chosen normal part, then the tangential part (and the spring update).
struct ContactForce {
    double f_n, f_t;
};
template <class Normal>
inline ContactForce contact_force(const ContactCoefficients& k, double overlap, double v_n, double v_t, double& xi,
                                  double m_eff, double r_eff, double dt) {
    const NormalForce n = Normal::evaluate(k, overlap, v_n, m_eff, r_eff);
    const double f_t = tangential_force(xi, v_t, n.f_n, n.k_t, n.c_t, k.friction, dt);
    return {n.f_n, f_t};
}
struct ContactForce3 {
    double f_n;
    Vec3 f_t;
};
// (always inlined: the 3-D walls call it once per wall in the particle loop, where a call costs more than
// the law; the pair kernels inline it anyway to vectorize)
template <class Normal>
[[gnu::always_inline]] inline ContactForce3 contact_force(const ContactCoefficients& k, double overlap, double v_n,
                                                          const Vec3& v_t, Vec3& xi, double m_eff, double r_eff,
                                                          double dt) {
    const NormalForce n = Normal::evaluate(k, overlap, v_n, m_eff, r_eff);
    const Vec3 f_t = tangential_force(xi, v_t, n.f_n, n.k_t, n.c_t, k.friction, dt);
    return {n.f_n, f_t};
}

enum class NormalModel { linear, hertz };

// The run's contact model: the composition and the coefficients of each kind of contact.
struct ContactModel {
    NormalModel normal = NormalModel::linear;
    bool rolling = false;  // rolling resistance on
    ContactCoefficients pair, wall;
    ContactCoefficients front_back;  // the front and back walls of a 3-D slab (the paper's are frictionless)
};

}  // namespace hotbed
