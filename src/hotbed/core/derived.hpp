#pragma once
// Numbers derived from a Case: particle mass, the time step of Eq. (8), collision time, slab depth.
#include <cmath>

#include "hotbed/core/case.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/dem/contact_model.hpp"

namespace hotbed {

inline double particle_radius(const Case& c) { return 0.5 * c.particles.diameter; }
inline double particle_volume(const Case& c) {
    const double d = c.particles.diameter;
    return kPi * d * d * d / 6.0;
}
inline double particle_mass(const Case& c) { return c.particles.density * particle_volume(c); }
// Slab depth: one particle diameter unless given (assumption 3).
inline double slab_depth(const Case& c) { return c.bed.depth > 0 ? c.bed.depth : c.particles.diameter; }

// The stiffness of Eq. (8) and of the collision checks: the linear part's k; for Hertz, the linear spring
// whose undamped contact lasts as long as the Hertz impact of two particles at contact.impact_velocity,
// k = m* (pi / t_H)^2 (the Hertz contact stiffens with the impact velocity, so the case states it).
inline double time_step_stiffness(const Case& c) {
    if (c.contact.normal != "hertz") return c.particles.spring_constant;
    const double m_eff = 0.5 * particle_mass(c), r_eff = 0.5 * particle_radius(c);
    const double t_hertz = hertz_contact_duration(
        m_eff, r_eff, hertz_effective_modulus(c.contact.youngs_modulus, c.contact.poisson_ratio),
        c.contact.impact_velocity);
    return m_eff * (kPi / t_hertz) * (kPi / t_hertz);
}

// Eq. (8): dt = (1/5) 2 pi sqrt(m / k) (Tsuji et al. 1993).
inline double eq8_time_step(const Case& c) {
    return 0.2 * 2.0 * kPi * std::sqrt(particle_mass(c) / time_step_stiffness(c));
}
// The step actually used: time.step if given, else Eq. (8) times time.step_fraction.
inline double time_step(const Case& c) {
    return c.time.step ? *c.time.step : c.time.step_fraction * eq8_time_step(c);
}
// Collision time of two equal particles, pi sqrt(m / (2 k)) (undamped half period with m_eff = m/2).
inline double collision_time(const Case& c) {
    return kPi * std::sqrt(particle_mass(c) / (2.0 * time_step_stiffness(c)));
}

}  // namespace hotbed
