#pragma once
// Small helpers for DEM tests: the paper's PP particle (Table 1-2) and a bare DemSolver on a few particles.
#include <cmath>

#include "hotbed/core/constants.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed::test {

inline constexpr double kDiameter = 1.0e-3;  // m
inline constexpr double kDensity = 667.0;    // kg/m^3 (PP)
inline constexpr double kStiffness = 800.0;  // N/m
inline constexpr double kRestitution = 0.9;

inline double pp_mass() { return kDensity * kPi * kDiameter * kDiameter * kDiameter / 6.0; }

// The paper's linear contact as the model's parts, with the numbers that tests compare against; converts to
// the ContactModel that DemSolver takes.
struct PpLaw {
    ContactModel model;
    double radius, mass, inertia, stiffness, damping_pair, damping_wall;
    operator const ContactModel&() const { return model; }
};

inline PpLaw pp_law(double friction = 0.3, double restitution = kRestitution) {
    PpLaw law;
    law.model.normal = NormalModel::linear;
    law.model.pair.stiffness = law.model.pair.tangential_stiffness = kStiffness;
    law.model.pair.damping = damping_eta(restitution);
    law.model.pair.friction = friction;
    law.model.wall = law.model.pair;
    law.radius = 0.5 * kDiameter;
    law.mass = pp_mass();
    law.inertia = 0.4 * law.mass * law.radius * law.radius;
    law.stiffness = kStiffness;
    law.damping_pair = dashpot_coefficient(restitution, 0.5 * law.mass, kStiffness);
    law.damping_wall = dashpot_coefficient(restitution, law.mass, kStiffness);
    return law;
}

inline Particles particles_at(std::initializer_list<std::array<double, 4>> states) {
    Particles p;
    p.resize(states.size());
    p.set_spheres(0.5 * kDiameter, kDensity);
    std::size_t i = 0;
    for (const auto& s : states) {
        p.x[i] = s[0];
        p.y[i] = s[1];
        p.vx[i] = s[2];
        p.vy[i] = s[3];
        ++i;
    }
    return p;
}

// A sticking wall impact (no sliding): the contact point's tangential velocity u follows the damped oscillator
// m_t u'' + c u' + k u = 0, m_t = m / (1 + m r^2 / I) = 2 m / 7, over the normal contact time t_c from u = vt.
struct StickingImpact {
    double m_t, u_end;  // kg, m/s
};
inline StickingImpact sticking_impact(const PpLaw& law, double vt) {
    const double m = law.mass, k = law.stiffness, c = law.damping_wall, r = law.radius;
    const double m_t = m / (1.0 + m * r * r / law.inertia);
    const double t_c = contact_duration(kRestitution, m, k);
    const double w0 = std::sqrt(k / m_t), zeta = c / (2.0 * std::sqrt(k * m_t));
    const double wd = w0 * std::sqrt(1.0 - zeta * zeta);
    return {m_t, vt * std::exp(-zeta * w0 * t_c) *
                     (std::cos(wd * t_c) - zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t_c))};
}

// Index of the particle with persistent id `id` (the solver may reorder particles).
inline std::size_t index_of(const Particles& p, int id) {
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == id) return i;
    return p.size();
}

}  // namespace hotbed::test
