// DemSolver's sintering pass (dem/sintering.hpp), in its own file: dem_solver.cpp's kernels compile as they
// did without it (a larger file changed the compiler's inlining of the 3-D wall law).
#include <algorithm>
#include <cmath>

#include "hotbed/dem/dem_solver.hpp"

namespace hotbed {

std::size_t DemSolver::bond_count() const {
    std::size_t count = 0;
    for (const double s : neck_) count += s > 0.0;
    return count;
}

void DemSolver::keep_springs(std::size_t begin, std::size_t end) {
    std::copy(spring_.begin() + std::ptrdiff_t(begin), spring_.begin() + std::ptrdiff_t(end),
              spring_before_.begin() + std::ptrdiff_t(begin));
}

// Before the step: the pass runs only when a particle is above the softening point (a pair's mean can pass
// it only then) or a bond exists (it holds, and may break, cold too). Otherwise every pair's time in touch
// would be reset (a pair counts it only while touching above the softening point): done once, when the bed
// goes cold. The pass does not run in the cold bed of a reacting run: sintering costs nothing there.
void DemSolver::prepare_bonds(const Particles& p) {
    bool hot = false;
    for (const double t : p.temperature) hot |= t > sinter_.softening_temperature;
    std::size_t bonds = 0;
    for (const std::size_t b : bonds_by_part_) bonds += b;
    bonds_active_ = hot || bonds > 0;
    if (bonds_active_) {
        touch_dirty_ = true;
        bonds_by_part_.assign(std::size_t(threads_), 0);
    } else if (touch_dirty_) {
        std::fill(touch_time_.begin(), touch_time_.end(), 0.0);
        touch_dirty_ = false;
    }
}

// After the kernel, over the pairs [begin, end) (a thread's own rows): the time in touch, the neck's growth
// (Frenkel, in contacts that have lasted longer than the run's longest collision, above the softening
// point), and for bonded pairs the bond's force in place of the kernel's (dem/sintering.hpp): the normal
// spring acts in tension too, apart within the bridge length; the tangential spring is elastic, up to
// Coulomb's limit plus the bridge's strength. A bond breaks (s = 0) beyond F_max in tension, beyond that
// limit in shear, beyond M_max in bending, or beyond the bridge length; the kernel's contact force then
// stands. A pair counts its time in touch only while touching above the softening point (its mean
// temperature); a cold pair without a bond is skipped after resetting it.
void DemSolver::bond_pass(const Particles& p, std::size_t begin, std::size_t end, int part) {
    const SinteringModel& s = sinter_;
    const ContactCoefficients& k = model_.pair;
    const bool hertz = model_.normal == NormalModel::hertz;
    const double dt = dt_;
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* w = p.omega.data();
    const double* radius = p.radius.data();
    const double* mass = p.mass.data();
    const double* temperature = p.temperature.data();
    const double* inertia = p.inertia.data();
    // A bonded cluster's particles turning together like meshed gears (the tangential springs of all their
    // bonds wound the same way) oscillate at omega^2 = 2 z k_t r^2 / I, z bonds per particle: up to 6 in a
    // 2-D packing. Unlike a contact's spring, capped by Coulomb's limit, a bond's is elastic up to F_max, so
    // the explicit step must resolve that mode: omega dt <= 1.6 (the leapfrog's limit 2, less a margin for
    // the dashpot), that is k_t <= (1.6 / dt)^2 I / (12 r^2). At the paper's step (3.6 steps per
    // collision) the linear k is about 4.5 times that, and the mode grew until the bonds broke.
    const double shear_limit = (1.6 / dt) * (1.6 / dt) / 12.0;
    // The bond's bending spring (the bridge a beam of radius x: k_r = k_b x^2 / 4, k_b its normal stiffness,
    // Potyondy & Cundall's parallel bond) has the same kind of mode, neighbours turning against each other:
    // omega^2 = 2 z k_r / I, so k_r <= (1.6 / dt)^2 I / 12 as well (far above k_b x^2 / 4 at the paper's step).
    // Its moment replaces the contact's rolling resistance of a bonded pair; without rolling resistance the
    // kernel writes no moments, so this pass writes every pair's.
    const bool rolling = model_.rolling;
    double* moment = pair_roll_.data();
    std::size_t bonds = 0;
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = pair_row_[m], j = partner_[m];
        if (!rolling) moment[m] = 0.0;
        const double t_pair = 0.5 * (temperature[i] + temperature[j]);
        const bool hot = t_pair > s.softening_temperature;
        if (!hot && neck_[m] == 0.0) {  // cold and unbonded: nothing to grow or hold
            touch_time_[m] = 0.0;
            continue;
        }
        const double dx = x[j] - x[i], dy = y[j] - y[i], d2 = dx * dx + dy * dy;
        const double ri = radius[i], rj = radius[j], contact = ri + rj;
        const bool touching = d2 < contact * contact;
        const double in_touch = touching && hot ? touch_time_[m] + dt : 0.0;
        touch_time_[m] = in_touch;
        double neck = neck_[m];
        if (touching && in_touch > s.enduring_time) neck = grown_neck(s, neck, sintering_radius(ri, rj), t_pair, dt);
        if (neck == 0.0) {
            roll_angle_[m] = 0.0;
            continue;
        }
        const double d = std::sqrt(d2), gap = d - contact;
        if (gap > s.bridge_length) {  // torn apart beyond the bridge (the kernel's force is zero)
            neck_[m] = 0.0;
            roll_angle_[m] = 0.0;
            continue;
        }
        const double nx = dx / d, ny = dy / d;
        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
        const double v_n = dvx * nx + dvy * ny;
        const double v_t = -dvx * ny + dvy * nx + w[i] * ri + w[j] * rj;
        const double m_eff = effective(mass[i], mass[j]), r_eff = effective(ri, rj);
        const double x_neck = std::sqrt(neck);
        double f_n;  // > 0 compression
        if (touching) {
            f_n = -(pair_fx_[m] * nx + pair_fy_[m] * ny);
        } else {
            const double k_b = hertz ? 1.5 * k.stiffness * x_neck : k.stiffness;
            f_n = -k_b * gap + k.damping * std::sqrt(m_eff * k_b) * v_n;
        }
        // The bond's shear spring, no stiffer than the step resolves in a bonded cluster (below)
        const double k_t = std::min(hertz ? k.tangential_stiffness *
                                                std::max(std::sqrt(r_eff * std::max(-gap, 0.0)), x_neck)
                                          : k.stiffness,
                                    shear_limit * std::min(inertia[i] / (ri * ri), inertia[j] / (rj * rj)));
        const double c_t = k.damping * std::sqrt(m_eff * k_t);
        const double xi = spring_before_[m] + v_t * dt;
        const double f_t = -k_t * xi - c_t * v_t;
        // bending: the relative rotation phi and the moment on i (on j the opposite)
        const double k_b = hertz ? 1.5 * k.stiffness * x_neck : k.stiffness;
        const double ii = inertia[i], ij = inertia[j];
        const double k_r = std::min(0.25 * k_b * neck, shear_limit * std::min(ii, ij));
        const double dw = w[i] - w[j];
        const double phi = roll_angle_[m] + dw * dt;
        const double m_r = -k_r * phi - k.damping * std::sqrt(effective(ii, ij) * k_r) * dw;
        const double limit = bridge_force_limit(s, neck);
        if (-f_n > limit || std::fabs(f_t) > limit + k.friction * std::max(f_n, 0.0) ||
            std::fabs(m_r) > bridge_moment_limit(s, neck)) {
            neck_[m] = 0.0;  // broken: the kernel's contact force, spring and rolling moment stand
            roll_angle_[m] = 0.0;
            continue;
        }
        roll_angle_[m] = phi;
        moment[m] = m_r;
        ++bonds;
        neck_[m] = neck;
        spring_[m] = xi;
        pair_fx_[m] = -f_n * nx - f_t * ny;
        pair_fy_[m] = -f_n * ny + f_t * nx;
        pair_ft_[m] = f_t;
    }
    bonds_by_part_[std::size_t(part)] = bonds;
}

}  // namespace hotbed
