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
// The bond (parts/sintering_part.cpp, the pass after the kernel): a pair with s > 0 keeps its normal spring acting in tension (the
// linear part's k, or for Hertz the flat-punch stiffness 2 E* x of a contact of radius x) and its tangential
// spring elastic without Coulomb's limit, and a bending spring against the relative rotation (k_r = k_b x^2 / 4,
// its moment in place of the contact's rolling resistance), also apart within the bridge length. It breaks
// (s = 0) when the tension or the shear force exceeds F_max, the moment M_max = sigma_b pi x^3 / 4, or the gap
// the bridge length; it may form again.
#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"
#include "hotbed/dem/contact_model.hpp"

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

// ---- The bond in a 3-D slab (issue 26; docs/physics.md, "The bond in 3-D") ----
// The 2-D bond above written with vectors, after the parallel bond of Potyondy & Cundall (2004, Int. J. Rock
// Mech. Min. Sci. 41, 1329-1364): a cylinder of the neck's radius x between the two particles, of area
// A = pi x^2, second moment I = pi x^4 / 4 and polar moment J = pi x^4 / 2, with stiffnesses per area
// kn = k_b / A and ks = k_t / A. We read their law as: the normal force kn A along n, the shear force ks A in
// the tangent plane, the bending moment kn I against the relative rotation perpendicular to n (k_r =
// k_b x^2 / 4, the 2-D law's) and the twisting moment ks J against the relative rotation along n
// (k_tw = k_t x^2 / 2). The 2-D law is this one in the x-y plane: n and F_t in the plane, the rotation along
// z, so perpendicular to n (bending only), and the spring's length kept as it turns with the tangent.

// (B1) The bond's normal stiffness k_b: the linear part's k, or for Hertz the flat punch 2 E* x of a contact
// of the neck's radius (k.stiffness = 4/3 E*, so 2 E* = 1.5 k.stiffness).
inline double bond_normal_stiffness(const ContactCoefficients& k, bool hertz, double x_neck) {
    return hertz ? 1.5 * k.stiffness * x_neck : k.stiffness;
}

// (B2) The bond's normal force apart (gap > 0, in tension): F_n = -k_b gap + eta sqrt(m* k_b) v_n, N (> 0
// compression, as the contact's F_n; v_n = (v_i - v_j) . n > 0 approaching).
inline double bond_normal_force(const ContactCoefficients& k, double k_b, double gap, double v_n, double m_eff) {
    return -k_b * gap + k.damping * std::sqrt(m_eff * k_b) * v_n;
}

// (B3) The bond's shear stiffness before the step's cap: the linear part's k, or Mindlin's 8 G* a with a the
// larger of the contact's radius sqrt(R* delta) and the neck's x (k.tangential_stiffness = 8 G*).
inline double bond_shear_stiffness(const ContactCoefficients& k, bool hertz, double r_eff, double gap,
                                   double x_neck) {
    return hertz ? k.tangential_stiffness * std::max(std::sqrt(r_eff * std::max(-gap, 0.0)), x_neck) : k.stiffness;
}

// The explicit step's caps on a bond's springs (dem/sintering.cpp, bond_pass): a bonded cluster's particles
// turning together like meshed gears oscillate at omega^2 = 2 z k_t r^2 / I, neighbours turning against each
// other at omega^2 = 2 z k_r / I (and twisting so at 2 z k_tw / I), with z bonds per particle; omega dt <= 1.6
// gives k_t <= cap I / r^2 and k_r, k_tw <= cap I with cap = (1.6 / dt)^2 / (2 z): z = 6 in a 2-D packing,
// 12 in 3-D (the most equal spheres that touch one).
inline double bond_spring_cap(int dimension, double dt) {
    const double z = dimension == 3 ? 12.0 : 6.0;
    return (1.6 / dt) * (1.6 / dt) / (2.0 * z);
}

inline double dot3(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double length3(const Vec3& a) { return std::sqrt(dot3(a, a)); }

// (B4) The spring xi of the last step turned into this step's tangent plane (normal to n) with its length
// kept: the 2-D spring, a length along t, turns with t; the 3-D contact's spring is projected (its normal
// part dropped), which in the plane would shorten it by cos of the turn each step.
inline Vec3 turned_into_plane(const Vec3& xi, const Vec3& n) {
    const double along = dot3(xi, n);
    const Vec3 in_plane{xi.x - along * n.x, xi.y - along * n.y, xi.z - along * n.z};
    const double length = length3(xi), projected = length3(in_plane);
    const double scale = projected > 0.0 ? length / projected : 0.0;
    return {in_plane.x * scale, in_plane.y * scale, in_plane.z * scale};
}

// The bond's strengths (Potyondy & Cundall's largest stresses on the bridge's rim, each against sigma_b
// alone, as the 2-D law does): in tension and in shear F_max = sigma_b pi x^2 (bridge_force_limit), in
// bending M_max = sigma_b pi x^3 / 4 (sigma = M x / I; bridge_moment_limit), in twisting
// M_tw,max = sigma_b pi x^3 / 2 (tau = M x / J).
inline double bridge_twist_limit(const SinteringModel& s, double neck) {
    return s.bridge_strength * kPi * neck * std::sqrt(neck) / 2.0;
}

// One bonded pair of a 3-D slab at this step: n the unit vector from i to j, gap = d - (r_i + r_j) (< 0 in
// contact), the velocities and spins of both, the history of the last step and the pair's sizes.
struct Bond3Input {
    Vec3 n;
    double gap;
    bool touching;           // the pair overlaps: the contact's own normal force stands
    double contact_f_n;      // that force, N (> 0 compression; the pair kernel's)
    Vec3 v_rel;              // v_i - v_j, m/s
    Vec3 w_i, w_j;           // omega_i, omega_j, rad/s
    double r_i, r_j;         // m
    Vec3 spring;             // xi of the last step, m
    Vec3 bend;               // the bending part of the relative rotation, rad (perpendicular to the last n)
    double twist;            // the twisting part (along n), rad
    double neck;             // s = x^2, m^2
    double m_eff, r_eff;     // m*, R*
    double i_i, i_j;         // the moments of inertia, kg m^2
};
struct Bond3Result {
    Vec3 force;     // on i (j: the opposite), N
    double f_n;     // > 0 compression, N
    Vec3 f_t;       // the shear force on i, N
    Vec3 spring;    // xi now, m
    Vec3 bend;      // the bending rotation now, rad
    double twist;   // the twisting rotation now, rad
    Vec3 moment;    // the bending and twisting moment on i (j: the opposite), N m
    bool holds;     // false: broken (beyond the bridge length or a strength)
};

// The 3-D bond law (B1-B7) over one step dt: cap = bond_spring_cap(3, dt).
//   relative velocity of the contact points  v_t = v_rel - v_n n + (r_i w_i + r_j w_j) x n, v_n = v_rel . n
//   (B5) shear   xi = turned(xi) + v_t dt,  F_t = -k_t xi - c_t v_t,  k_t = min(B3, cap min(I_i / r_i^2,
//                I_j / r_j^2)), c_t = eta sqrt(m* k_t)
//   (B6) turning w = w_i - w_j; bending  phi_b = turned(phi_b) + (w - (w . n) n) dt,
//                M_b = -k_r phi_b - c_r (w - (w . n) n), k_r = min(k_b x^2 / 4, cap min(I_i, I_j));
//                twisting  theta = theta + (w . n) dt,  M_tw = (-k_tw theta - c_tw (w . n)) n,
//                k_tw = min(B3 x^2 / 2, cap min(I_i, I_j)); c = eta sqrt(I* k), I* = I_i I_j / (I_i + I_j)
//   (B7) holds   gap <= bridge length, -F_n <= F_max, |F_t| <= F_max + mu max(F_n, 0), |M_b| <= M_max,
//                |M_tw| <= M_tw,max
// The force on i is -F_n n + F_t (the contact's convention), its torque r_i n x F_t + M (the caller's).
inline Bond3Result bond_law_3d(const ContactCoefficients& k, bool hertz, const SinteringModel& s, double dt,
                               double cap, const Bond3Input& in) {
    const Vec3 n = in.n;
    const double x_neck = std::sqrt(in.neck);
    Bond3Result out{};
    // normal (B1, B2): in contact the contact's force, apart the bond's spring
    const double k_b = bond_normal_stiffness(k, hertz, x_neck);
    out.f_n = in.touching ? in.contact_f_n : bond_normal_force(k, k_b, in.gap, dot3(in.v_rel, n), in.m_eff);
    // shear (B3-B5)
    const double v_n = dot3(in.v_rel, n);
    const Vec3 ws{in.r_i * in.w_i.x + in.r_j * in.w_j.x, in.r_i * in.w_i.y + in.r_j * in.w_j.y,
                  in.r_i * in.w_i.z + in.r_j * in.w_j.z};
    const Vec3 v_t{in.v_rel.x - v_n * n.x + (ws.y * n.z - ws.z * n.y),
                   in.v_rel.y - v_n * n.y + (ws.z * n.x - ws.x * n.z),
                   in.v_rel.z - v_n * n.z + (ws.x * n.y - ws.y * n.x)};
    const double k_t_bond = bond_shear_stiffness(k, hertz, in.r_eff, in.gap, x_neck);
    const double k_t = std::min(k_t_bond, cap * std::min(in.i_i / (in.r_i * in.r_i), in.i_j / (in.r_j * in.r_j)));
    const double c_t = k.damping * std::sqrt(in.m_eff * k_t);
    const Vec3 xi0 = turned_into_plane(in.spring, n);
    out.spring = {xi0.x + v_t.x * dt, xi0.y + v_t.y * dt, xi0.z + v_t.z * dt};
    out.f_t = {-k_t * out.spring.x - c_t * v_t.x, -k_t * out.spring.y - c_t * v_t.y,
               -k_t * out.spring.z - c_t * v_t.z};
    // bending and twisting (B6)
    const Vec3 w{in.w_i.x - in.w_j.x, in.w_i.y - in.w_j.y, in.w_i.z - in.w_j.z};
    const double w_n = dot3(w, n);
    const Vec3 w_b{w.x - w_n * n.x, w.y - w_n * n.y, w.z - w_n * n.z};
    const double i_eff = effective(in.i_i, in.i_j), turn_cap = cap * std::min(in.i_i, in.i_j);
    const double k_r = std::min(0.25 * k_b * in.neck, turn_cap);
    const double k_tw = std::min(0.5 * k_t_bond * in.neck, turn_cap);
    const double c_r = k.damping * std::sqrt(i_eff * k_r), c_tw = k.damping * std::sqrt(i_eff * k_tw);
    const Vec3 phi0 = turned_into_plane(in.bend, n);
    out.bend = {phi0.x + w_b.x * dt, phi0.y + w_b.y * dt, phi0.z + w_b.z * dt};
    out.twist = in.twist + w_n * dt;
    const Vec3 m_b{-k_r * out.bend.x - c_r * w_b.x, -k_r * out.bend.y - c_r * w_b.y,
                   -k_r * out.bend.z - c_r * w_b.z};
    const double m_tw = -k_tw * out.twist - c_tw * w_n;
    out.moment = {m_b.x + m_tw * n.x, m_b.y + m_tw * n.y, m_b.z + m_tw * n.z};
    out.force = {-out.f_n * n.x + out.f_t.x, -out.f_n * n.y + out.f_t.y, -out.f_n * n.z + out.f_t.z};
    // breaking (B7)
    const double limit = bridge_force_limit(s, in.neck);
    out.holds = !(in.gap > s.bridge_length) && !(-out.f_n > limit) &&
                !(length3(out.f_t) > limit + k.friction * std::max(out.f_n, 0.0)) &&
                !(length3(m_b) > bridge_moment_limit(s, in.neck)) && !(std::fabs(m_tw) > bridge_twist_limit(s, in.neck));
    return out;
}

}  // namespace hotbed
