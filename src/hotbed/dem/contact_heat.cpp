#include "hotbed/dem/contact_heat.hpp"

#include <fmt/format.h>

#include <omp.h>

#include <algorithm>
#include <bit>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

double gas_lens_pair_conductance(double radius, double distance, double k_gas, double lens_thickness,
                                 double min_gap) {
    const double r = radius, d = distance, lens = (1.0 + lens_thickness) * r;
    if (!(d < 2.0 * lens)) return 0.0;
    const double r_out = std::sqrt(std::min(r * r, lens * lens - 0.25 * d * d));
    const double r_in = d < 2.0 * r ? std::sqrt(r * r - 0.25 * d * d) : 0.0;  // the overlap circle
    // where the gap is min_gap; none of the lens's gap is wider when min_gap > d (u_s = 0: r_s = r), as at
    // the wall
    const double u_s = std::max(0.5 * (d - min_gap), 0.0);
    const double r_s = u_s < r ? std::sqrt(r * r - u_s * u_s) : 0.0;
    double h = 0.0;
    if (r_s > r_in) h += kPi * k_gas * (std::min(r_s, r_out) * std::min(r_s, r_out) - r_in * r_in) / min_gap;
    const double r_lo = std::max(r_in, r_s);
    if (r_out > r_lo) {
        const double u_lo = std::sqrt(r * r - r_lo * r_lo), u_out = std::sqrt(r * r - r_out * r_out);
        h += 2.0 * kPi * k_gas * (0.5 * (u_out - u_lo) + 0.25 * d * std::log((d - 2.0 * u_out) / (d - 2.0 * u_lo)));
    }
    return h;
}

double gas_lens_wall_conductance(double radius, double height, double k_gas, double lens_thickness, double min_gap) {
    const double r = radius, hc = height, lens = (1.0 + lens_thickness) * r;
    if (!(hc < lens)) return 0.0;
    const double r_out = std::sqrt(std::min(r * r, lens * lens - hc * hc));
    const double r_in = hc < r ? std::sqrt(r * r - hc * hc) : 0.0;
    const double u_s = hc - min_gap;
    const double r_s = u_s < r ? std::sqrt(r * r - std::max(u_s, 0.0) * std::max(u_s, 0.0)) : 0.0;
    double h = 0.0;
    if (r_s > r_in) h += kPi * k_gas * (std::min(r_s, r_out) * std::min(r_s, r_out) - r_in * r_in) / min_gap;
    const double r_lo = std::max(r_in, r_s);
    if (r_out > r_lo) {
        const double u_lo = std::sqrt(r * r - r_lo * r_lo), u_out = std::sqrt(r * r - r_out * r_out);
        h += 2.0 * kPi * k_gas * ((u_out - u_lo) + hc * std::log((hc - u_out) / (hc - u_lo)));
    }
    return h;
}

ContactHeat::ContactHeat(const ContactHeatSettings& settings, DemSolver& dem) : s_(settings), threads_(dem.threads()) {
    // the time in touch of each pair: a row of the DEM's pair field table (it follows the pairs and is saved)
    if (s_.conduction || s_.gas_lens) pair_age_ = &dem.pair_fields().add("contact_heat_touch_time").values;
    for (int w = 0; w < kHeatWalls; ++w) surface_t_[std::size_t(w)] = s_.walls[std::size_t(w)].temperature;
}

bool ContactHeat::walls_exchange() const {
    return std::any_of(s_.walls.begin(), s_.walls.end(), [](const WallHeat& w) { return w.kind != WallHeatKind::adiabatic; });
}

double ContactHeat::heat_to_walls_rate() const {
    double total = 0;
    for (const double q : wall_rate_) total += q;
    return total;
}

void ContactHeat::set_gas_convection(int wall, double h_area, double h_area_t) {
    gas_ha_[std::size_t(wall)] = h_area;
    gas_hat_[std::size_t(wall)] = h_area_t;
}

// After a rebuild: every wall contact follows its particle through the permutation (the pairs' times in
// touch are a row of the DEM's pair field table, which carries them itself). More than one rebuild since
// the last call: the wall history starts afresh.
void ContactHeat::follow_list(const Particles& p, const DemSolver& dem) {
    if (!(s_.conduction || s_.gas_lens)) return;
    if (dem.rebuild_count() != seen_rebuilds_ || pair_q_.size() != dem.pair_partners().size()) carry_history(p, dem);
}

void ContactHeat::carry_history(const Particles& p, const DemSolver& dem) {
    const std::size_t n = p.size(), pairs = dem.pair_partners().size();
    // feed and withdrawal (DemSolver::particles_replaced): the kept particles' wall history through the index
    // each had before the change; a new particle starts without one
    const std::span<const std::int32_t> from = dem.replaced_from();
    const std::size_t old_n = wall_age_.size() / kHeatWalls;
    const bool carry = seen_rebuilds_ >= 0 && dem.rebuild_count() == seen_rebuilds_ + 1 &&
                       wall_age_.size() == old_n * kHeatWalls && (from.empty() ? old_n == n : from.size() == n);
    if (carry) {
        const std::int32_t* order = dem.last_order().data();
        const double* old_wall = wall_age_.data();
        wall_age_next_.resize(n * kHeatWalls);
        double* wall = wall_age_next_.data();
#pragma omp parallel for num_threads(threads_) schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const std::int32_t q = from.empty() ? order[i] : from[std::size_t(order[i])];
            for (int w = 0; w < kHeatWalls; ++w)
                wall[i * kHeatWalls + std::size_t(w)] =
                    q >= 0 && std::size_t(q) < old_n ? old_wall[std::size_t(q) * kHeatWalls + std::size_t(w)] : 0.0;
        }
        wall_age_.swap(wall_age_next_);
    } else {
        wall_age_.assign(n * kHeatWalls, 0.0);
    }
    pair_q_.resize(pairs);
    pair_h_.resize(pairs);
    seen_rebuilds_ = dem.rebuild_count();
}

namespace {

// The gas lens's constants (lens_conductance).
struct LensConstants {
    double reach, min_gap, pi_k, lo, hi, zero, one;  // 1 + f, S, pi k_g, log_positive's clamp, 0 and 1
};

// What the pair pass needs besides the arrays: the simulated contact and the real material, and the
// particles' size and mass when they are all equal.
struct PairHeatConstants {
    ConductionContact contact;
    double h_factor;     // 4 k1 k2 / (k1 + k2): H = h_factor a
    double endure;       // linear: 0.75 k / E*, the enduring radius a = (endure delta R*)^(1/3)
    double dt;
    bool fixed_radius, lens;
    double radius_fixed, k_gas, lens_thickness, min_gap;
    double radius, mass;  // uniform sizes: every particle's
    // uniform sizes and linear: m*, R*, the simulated impact's duration t_s = pi sqrt(m*/k) and
    // X Y = 15 m* / (16 E* sqrt R*) m*^2 / (R* E*^2) (corrected_contact_radius)
    double m_eff, r_eff, duration, xy;
    double impact;  // uniform: 2.868 sqrt(R* omega) (X Y)^(1/5) / t_s, a = impact sqrt(delta) (v0^2)^(-3/20)
    // the linear kernel's roots in float range (root3 and root5): their arguments times a power of two
    // the roots' arguments times powers of two (exact) that bring them near 1, and the results' inverse
    // factors: (s3 x)^(1/3) u3, (s5 x)^(1/5) u5, (s20 v0^2)^(-3/20) u20
    double scale3, unscale3, scale5, unscale5, scale20, unscale20;
    double root_lo = 1e-30, root_hi = 1e30;
    LensConstants lens_constants{};
    // 1 and 0 as run-time values: selects between constants let the compiler split the loop into branches
    // (jump threading), which keeps it from vectorizing
    double one = 1.0, zero = 0.0;
};

// gas_lens_pair_conductance without a branch, so that the loop it is in vectorizes (the cases as factors,
// square roots of clamped squares, log_positive for std::log; a test shows it equals the closed form to
// round-off): the lens of spheres of lens radius r (2 r_i r_j / (r_i + r_j)) with centres d apart.
[[gnu::always_inline]] inline double lens_conductance(double d, double r, const LensConstants& l) {
    const double zero = l.zero, s = l.min_gap, pk = l.pi_k;
    const double r2 = r * r, lens = l.reach * r, quarter_d2 = 0.25 * d * d;
    const double r_out2 = std::max(std::min(r2, lens * lens - quarter_d2), zero);
    const double r_in2 = std::max(r2 - quarter_d2, zero);  // the overlap circle (0 apart)
    const double u_s = std::max(0.5 * (d - s), zero);      // where the gap is min_gap (0: all of it, s > d)
    const double r_s2 = std::max(r2 - u_s * u_s, zero);    // 0 where u_s >= r
    const double flat = pk * std::max(std::min(r_s2, r_out2) - r_in2, zero) / s;  // gap <= min_gap
    const double r_lo2 = std::max(r_in2, r_s2);
    const double u_lo = std::sqrt(std::max(r2 - r_lo2, zero)), u_out = std::sqrt(std::max(r2 - r_out2, zero));
    const double ratio = (d - 2.0 * u_out) / std::max(d - 2.0 * u_lo, l.lo);
    const double curved = 2.0 * pk * (0.5 * (u_out - u_lo) + 0.25 * d * log_positive(ratio, l.lo, l.hi));
    // (selects between run-time 1 and 0, as factors: selects between results let the compiler split the
    // loop into branches, which keeps it from vectorizing; every term is finite)
    const double in_lens = d < 2.0 * lens ? l.one : zero, curved_part = r_out2 > r_lo2 ? l.one : zero;
    return in_lens * (flat + curved_part * curved);
}

// The conductance and heat flow of the pairs [begin, end) of the half list (the rationale at the top of
// contact_heat.hpp; corrected_contact_radius written out for the linear spring, the constants of equal
// particles hoisted): pairs apart get H = 0 (and the gas lens, if on) and lose their time in touch. The
// arrays come as restrict parameters: the stores do not alias the loads.
template <bool kLinear, bool kUniform, bool kSlab>
void pair_heat(std::size_t begin, std::size_t end, const PairHeatConstants& c, const std::int32_t* __restrict row_of,
               const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
               const double* __restrict z, const double* __restrict vx, const double* __restrict vy,
               const double* __restrict vz, const double* __restrict radius, const double* __restrict mass,
               const double* __restrict temp, double* __restrict age, double* __restrict q, double* __restrict hp) {
    const double k = c.contact.stiffness, e = c.contact.real_modulus;
    for (std::size_t m = begin; m < end; ++m) {
        const std::size_t i = std::size_t(row_of[m]), j = std::size_t(partner[m]);
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = kSlab ? z[j] - z[i] : 0.0;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double ri = kUniform ? c.radius : radius[i], rj = kUniform ? c.radius : radius[j];
        const double contact = ri + rj;
        double h = 0.0;
        if (d2 < contact * contact) {
            const double d = std::sqrt(d2), overlap = contact - d;
            double a = c.radius_fixed;
            if (!c.fixed_radius) {
                const double mi = kUniform ? c.mass : mass[i], mj = kUniform ? c.mass : mass[j];
                const double m_eff = kUniform ? c.m_eff : effective(mi, mj);
                const double r_eff = kUniform ? c.r_eff : effective(ri, rj);
                if constexpr (kLinear) {
                    const double duration = kUniform ? c.duration : kPi * std::sqrt(m_eff / k);
                    if (age[m] > 1.5 * duration) {  // enduring: the real Hertz radius of the force k delta
                        a = cube_root(c.endure * overlap * r_eff);
                    } else {  // an impact: v0 from (delta, v_n), the real radius at its phase, t_r / t_s
                        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = kSlab ? vz[i] - vz[j] : 0.0;
                        const double v_n = (dvx * dx + dvy * dy + dvz * dz) / d;
                        const double s = kPi / duration * overlap;  // omega delta
                        const double v0 = std::sqrt(v_n * v_n + s * s);
                        const double xy = kUniform ? c.xy
                                                   : 15.0 * m_eff / (16.0 * e * std::sqrt(r_eff)) *
                                                         (m_eff * m_eff / (r_eff * e * e));
                        a = std::sqrt(r_eff * std::min(1.0, s / v0)) * 2.868 * std::pow(xy * v0, 0.2) / duration;
                    }
                } else {
                    const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = kSlab ? vz[i] - vz[j] : 0.0;
                    const double v_n = (dvx * dx + dvy * dy + dvz * dz) / d;
                    a = corrected_contact_radius(c.contact, overlap, v_n, m_eff, r_eff, age[m]);
                }
            }
            h = c.h_factor * a;
            age[m] += c.dt;
        } else {
            age[m] = 0.0;
        }
        if (c.lens)
            h += gas_lens_pair_conductance(2.0 * effective(ri, rj), std::sqrt(d2), c.k_gas, c.lens_thickness, c.min_gap);
        hp[m] = h;
        q[m] = h * (temp[j] - temp[i]);
    }
}

// The linear spring's pairs without a branch, so that the loop vectorizes (as the force kernel): both
// regimes of corrected_contact_radius are computed for every pair and the right one kept, the roots by
// inverse_root. Pairs apart are computed with a small positive overlap and then given H = 0. kLens: the gas lens
// added here (the same lens_conductance as pair_heat_lens, over the same gathered state).
template <bool kUniform, bool kSlab, bool kLens>
[[gnu::always_inline]] inline void pair_heat_linear(
    std::size_t begin, std::size_t end, const PairHeatConstants& c, const std::int32_t* __restrict row_of,
    const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
    const double* __restrict z, const double* __restrict vx, const double* __restrict vy,
    const double* __restrict vz, const double* __restrict radius, const double* __restrict mass,
    const double* __restrict temp, double* __restrict age, double* __restrict q, double* __restrict hp) {
    const double k = c.contact.stiffness, e = c.contact.real_modulus, dt = c.dt, h_factor = c.h_factor;
    const double s3 = c.scale3, u3 = c.unscale3, s5 = c.scale5, u5 = c.unscale5, one = c.one, zero = c.zero;
    const double s20 = c.scale20, u20 = c.unscale20, lo = c.root_lo, hi = c.root_hi;
    const LensConstants lens = c.lens_constants;
#pragma omp simd
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = row_of[m], j = partner[m];
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = kSlab ? z[j] - z[i] : 0.0;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double ri = kUniform ? c.radius : radius[i], rj = kUniform ? c.radius : radius[j];
        const double contact = ri + rj;
        const bool touching = d2 < contact * contact;
        const double d = std::sqrt(d2);
        // (no operation under a condition, which could trap and keep the loop from vectorizing: pairs apart
        // get a tiny overlap and a factor 0; an overlap below 1e-12 of the diameters counts as that)
        const double overlap = std::max(contact - d, 1e-12 * contact);
        const double in_contact = touching ? one : zero;
        const double m_eff = kUniform ? c.m_eff : effective(mass[i], mass[j]);
        const double r_eff = kUniform ? c.r_eff : effective(ri, rj);
        const double duration = kUniform ? c.duration : kPi * std::sqrt(m_eff / k);  // the simulated impact's
        // enduring: the real Hertz radius of the force k delta, x^(1/3) = x (x^(-1/3))^2, x = 3 F R* / (4 E*)
        const double x3 = c.endure * overlap * r_eff * s3;
        const double r3 = inverse_root<3, 5>(x3, lo, hi);
        const double a_enduring = x3 * r3 * r3 * u3;
        // an impact: sqrt(R* delta / delta_max) 2.868 (X Y v0)^(1/5) / t_s (corrected_contact_radius) with
        // delta_max = v0 / omega, written as sqrt(R* omega delta) 2.868 (X Y)^(1/5) (v0^2)^(-3/20) / t_s
        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = kSlab ? vz[i] - vz[j] : 0.0;
        const double dv_d = dvx * dx + dvy * dy + dvz * dz;
        const double omega_delta = kPi / duration * overlap;
        const double v0_2 = dv_d * dv_d / std::max(d2, lo) + omega_delta * omega_delta;  // v_n^2 + (omega delta)^2
        const double r20 = inverse_root<20, 7>(v0_2 * s20, lo, hi);
        const double v0_factor = r20 * r20 * r20 * u20;  // (v0^2)^(-3/20)
        double impact;
        if constexpr (kUniform) {
            impact = c.impact * std::sqrt(overlap);
        } else {
            const double xy = 15.0 * m_eff / (16.0 * e * std::sqrt(r_eff)) * (m_eff * m_eff / (r_eff * e * e));
            const double x5 = xy * s5;
            const double r5 = inverse_root<20, 7>(x5 * x5 * x5 * x5, lo, hi);  // (xy s5)^(-1/5)
            impact = std::sqrt(r_eff * omega_delta) * 2.868 * (x5 * (r5 * r5) * (r5 * r5) * u5) / duration;
        }
        const double a_impact = impact * v0_factor;
        const double in_touch = age[m];
        const bool enduring = in_touch > 1.5 * duration;  // both finite: the sum is exact
        const double a = (enduring ? one : zero) * a_enduring + (enduring ? zero : one) * a_impact;
        double h = in_contact * (h_factor * a);
        if constexpr (kLens) h += lens_conductance(d, kUniform ? c.radius : 2.0 * r_eff, lens);
        age[m] = in_contact * (in_touch + dt);
        hp[m] = h;
        q[m] = h * (temp[j] - temp[i]);
    }
}

// Tests' fixed contact radius (heat.contact_radius): the pairs in touch [begin, end) after pair_heat_linear.
void pair_heat_fixed(std::size_t begin, std::size_t end, const PairHeatConstants& c, const std::int32_t* row_of,
                     const std::int32_t* partner, const double* temp, double* q, double* hp) {
    for (std::size_t m = begin; m < end; ++m) {
        if (hp[m] == 0.0) continue;
        hp[m] = c.h_factor * c.radius_fixed;
        q[m] = hp[m] * (temp[partner[m]] - temp[row_of[m]]);
    }
}

// The gas lens of the pairs [begin, end), added to what pair_heat_linear gave them (the lens alone, or with
// the tests' fixed contact radius; otherwise the linear kernel adds it itself).
template <bool kUniform, bool kSlab>
[[gnu::always_inline]] inline void pair_heat_lens(
    std::size_t begin, std::size_t end, const PairHeatConstants& c, const std::int32_t* __restrict row_of,
    const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
    const double* __restrict z, const double* __restrict radius, const double* __restrict temp,
    double* __restrict q, double* __restrict hp) {
    const LensConstants l = c.lens_constants;
#pragma omp simd
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = row_of[m], j = partner[m];
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = kSlab ? z[j] - z[i] : 0.0;
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double r = kUniform ? c.radius : 2.0 * effective(radius[i], radius[j]);
        hp[m] += lens_conductance(d, r, l);
        q[m] = hp[m] * (temp[j] - temp[i]);
    }
}

// Sintering necks (dem/sintering.hpp): a bonded pair conducts through its neck where the neck's radius x
// exceeds the contact's, H = h_factor x in place of the pair's conductance when larger (the gas lens, if on,
// included in the comparison), also apart within the bridge length. s = x^2 per pair of the DEM's list.
void pair_heat_neck(std::size_t begin, std::size_t end, double h_factor, const double* neck,
                    const std::int32_t* row_of, const std::int32_t* partner, const double* temp, double* q,
                    double* hp) {
    for (std::size_t m = begin; m < end; ++m) {
        if (!(neck[m] > 0.0)) continue;
        const double h = h_factor * std::sqrt(neck[m]);
        if (!(h > hp[m])) continue;
        hp[m] = h;
        q[m] = h * (temp[partner[m]] - temp[row_of[m]]);
    }
}

using PairHeatKernel = decltype(&pair_heat<false, true, false>);

// One SIMD-cloned function per linear composition (target_clones does not apply to templates).
#define HOTBED_HEAT_KERNEL(name, uniform, slab, lens)                                                             \
    HOTBED_SIMD_CLONES void name(std::size_t begin, std::size_t end, const PairHeatConstants& c,                 \
                                 const std::int32_t* row_of, const std::int32_t* partner, const double* x,       \
                                 const double* y, const double* z, const double* vx, const double* vy,           \
                                 const double* vz, const double* radius, const double* mass, const double* temp, \
                                 double* age, double* q, double* hp) {                                           \
        pair_heat_linear<uniform, slab, lens>(begin, end, c, row_of, partner, x, y, z, vx, vy, vz, radius, mass,  \
                                              temp, age, q, hp);                                                 \
    }
HOTBED_HEAT_KERNEL(heat_linear_sized_2d, false, false, false)
HOTBED_HEAT_KERNEL(heat_linear_sized_3d, false, true, false)
HOTBED_HEAT_KERNEL(heat_linear_uniform_2d, true, false, false)
HOTBED_HEAT_KERNEL(heat_linear_uniform_3d, true, true, false)
HOTBED_HEAT_KERNEL(heat_lens_linear_sized_2d, false, false, true)
HOTBED_HEAT_KERNEL(heat_lens_linear_sized_3d, false, true, true)
HOTBED_HEAT_KERNEL(heat_lens_linear_uniform_2d, true, false, true)
HOTBED_HEAT_KERNEL(heat_lens_linear_uniform_3d, true, true, true)
#undef HOTBED_HEAT_KERNEL

// lens: the linear kernel with the gas lens in it (the general kernel does the lens itself)
PairHeatKernel pair_heat_kernel(bool linear, bool uniform, bool slab, bool lens) {
    static constexpr PairHeatKernel kernels[12] = {
        pair_heat<false, false, false>, pair_heat<false, false, true>, pair_heat<false, true, false>,
        pair_heat<false, true, true>,   heat_linear_sized_2d,          heat_linear_sized_3d,
        heat_linear_uniform_2d,         heat_linear_uniform_3d,        heat_lens_linear_sized_2d,
        heat_lens_linear_sized_3d,      heat_lens_linear_uniform_2d,   heat_lens_linear_uniform_3d};
    return kernels[(linear ? (lens ? 8 : 4) : 0) + (uniform ? 2 : 0) + (slab ? 1 : 0)];
}

using LensKernel = void (*)(std::size_t, std::size_t, const PairHeatConstants&, const std::int32_t*, const std::int32_t*,
                            const double*, const double*, const double*, const double*, const double*, double*, double*);
#define HOTBED_LENS_KERNEL(name, uniform, slab)                                                                  \
    HOTBED_SIMD_CLONES void name(std::size_t begin, std::size_t end, const PairHeatConstants& c,                \
                                 const std::int32_t* row_of, const std::int32_t* partner, const double* x,      \
                                 const double* y, const double* z, const double* radius, const double* temp,    \
                                 double* q, double* hp) {                                                       \
        pair_heat_lens<uniform, slab>(begin, end, c, row_of, partner, x, y, z, radius, temp, q, hp);            \
    }
HOTBED_LENS_KERNEL(lens_sized_2d, false, false)
HOTBED_LENS_KERNEL(lens_sized_3d, false, true)
HOTBED_LENS_KERNEL(lens_uniform_2d, true, false)
HOTBED_LENS_KERNEL(lens_uniform_3d, true, true)
#undef HOTBED_LENS_KERNEL

LensKernel lens_kernel(bool uniform, bool slab) {
    static constexpr LensKernel kernels[4] = {lens_sized_2d, lens_sized_3d, lens_uniform_2d, lens_uniform_3d};
    return kernels[(uniform ? 2 : 0) + (slab ? 1 : 0)];
}

// The pair pass's constants; conduction off (the lens only): every pair as if apart, H from the lens.
// uniform: every particle of the sizes of the first.
PairHeatConstants pair_heat_constants(const ContactHeatSettings& s, const double* rad, const double* mass,
                                      std::size_t n, bool uniform, double dt) {
    const double kp = s.particle_conductivity, kg = s.gas_conductivity;
    const bool fixed_radius = s.contact_radius.has_value();
    const double radius_fixed = fixed_radius ? *s.contact_radius : 0.0;
    const bool conduction = s.conduction, lens = s.gas_lens;
    PairHeatConstants pc{};
    pc.contact = s.pair;
    pc.h_factor = contact_conductance(1.0, kp, kp);
    pc.endure = 0.75 * s.pair.stiffness / s.pair.real_modulus;
    pc.dt = dt;
    pc.fixed_radius = fixed_radius;
    pc.lens = lens;
    pc.radius_fixed = radius_fixed;
    pc.k_gas = kg;
    pc.lens_thickness = s.lens_thickness;
    pc.min_gap = s.min_gap;
    pc.lens_constants = {1.0 + s.lens_thickness, s.min_gap, kPi * kg, 1e-300, 1e300, 0.0, 1.0};
    if (uniform) {
        pc.radius = rad[0];
        pc.mass = mass[0];
        pc.m_eff = effective(pc.mass, pc.mass);
        pc.r_eff = effective(pc.radius, pc.radius);
        pc.duration = kPi * std::sqrt(pc.m_eff / s.pair.stiffness);
        const double e = s.pair.real_modulus;
        pc.xy = 15.0 * pc.m_eff / (16.0 * e * std::sqrt(pc.r_eff)) * (pc.m_eff * pc.m_eff / (pc.r_eff * e * e));
        pc.impact = 2.868 * std::sqrt(pc.r_eff * kPi / pc.duration) * std::pow(pc.xy, 0.2) / pc.duration;
    }
    // the roots' arguments brought near 1 by powers of two (exact), from the first particle's sizes
    if (n > 0) {
        const double r = effective(rad[0], rad[0]), me = effective(mass[0], mass[0]), e = s.pair.real_modulus;
        const double x3 = pc.endure * 1e-3 * r * r;
        const double x5 = 15.0 * me / (16.0 * e * std::sqrt(r)) * (me * me / (r * e * e)) * 0.1;
        const int k3 = x3 > 0 ? int(std::lround(-std::log2(x3) / 3.0)) : 0;
        const int k5 = x5 > 0 ? int(std::lround(-std::log2(x5) / 5.0)) : 0;
        pc.scale3 = std::ldexp(1.0, 3 * k3), pc.unscale3 = std::ldexp(1.0, -k3);
        pc.scale5 = std::ldexp(1.0, 5 * k5), pc.unscale5 = std::ldexp(1.0, -k5);
        pc.scale20 = 1.0, pc.unscale20 = 1.0;  // v0^2 in m^2/s^2 is well inside float's range
    }
    // without conduction the lens still needs every pair: a contact radius of 0 (h_factor 0) does that
    if (!conduction) {
        pc.fixed_radius = true;
        pc.radius_fixed = 0.0;
        pc.h_factor = 0.0;
    }
    return pc;
}

}  // namespace

// step's arrays, constants and kernels, read by its passes
struct ContactHeat::HeatPass {
    std::size_t n, pairs;
    bool slab;
    const double *x, *y, *z, *vx, *vy, *vz, *rad, *mass;
    double* temp;
    const std::int32_t *row, *row_of, *partner, *col, *col_pair;
    const std::uint8_t* near_wall;
    double kg, h_pw_factor;
    bool fixed_radius;
    double radius_fixed;
    bool conduction, lens;
    PairHeatConstants pc;
    bool linear, lens_in_kernel;  // the linear kernel adds the lens itself, except where the tests' fixed
                                  // radius is set after it
    PairHeatKernel kernel;
    LensKernel lens_pass;
    double *age, *q, *hp;
    const double* neck;  // with sintering and conduction, the bonded pairs' necks (the DEM's list)
    std::size_t chunks;  // of kChunk particles
    double width, height, depth;
    bool cylinder;  // a cylinder's round wall (Box::cylinder) is wall kWallLeft, the side walls' jacket
    std::array<bool, kHeatWalls> conducting;
    int wall_bits;  // the walls that exchange heat
    bool all_near;
    double* wall_age;
    std::array<double, kHeatWalls> ts;  // the walls' surface temperatures
    double cp, dt;
};

namespace {
constexpr std::size_t kChunk = 1024;
// A particle at (x, z) in a vertical cylinder of radius R about (R, R): the distance from its centre to the
// wall, R - rho, and its speed towards it, v . n (n outward from the axis).
inline void cylinder_gap(double radius, double x, double z, double vx, double vz, double& gap, double& toward) {
    const double dx = x - radius, dz = z - radius, rho = std::sqrt(dx * dx + dz * dz);
    gap = radius - rho;
    toward = rho > 0.0 ? (vx * dx + vz * dz) / rho : 0.0;
}  // particles of one chunk of the per-wall sums
constexpr int kSums = 3;              // heat out, sum H, sum H T
}  // namespace

ContactHeat::HeatPass ContactHeat::heat_pass(Particles& p, const DemSolver& dem, double dt) {
    HeatPass pass{};
    pass.n = p.size();
    pass.pairs = dem.pair_partners().size();
    const std::size_t n = pass.n;
    const bool slab = pass.slab = p.dimension == 3;
    pass.x = p.x.data();
    pass.y = p.y.data();
    pass.z = slab ? p.z.data() : nullptr;
    pass.vx = p.vx.data();
    pass.vy = p.vy.data();
    pass.vz = slab ? p.vz.data() : nullptr;
    pass.rad = p.radius.data();
    pass.mass = p.mass.data();
    pass.temp = p.temperature.data();
    pass.row = dem.pair_row_starts().data();
    pass.row_of = dem.pair_rows().data();
    pass.partner = dem.pair_partners().data();
    pass.col = dem.partner_pair_starts().data();
    pass.col_pair = dem.partner_pairs().data();
    pass.near_wall = dem.near_walls().data();
    pass.kg = s_.gas_conductivity;
    pass.h_pw_factor = contact_conductance(1.0, s_.particle_conductivity, s_.wall_conductivity);
    pass.fixed_radius = s_.contact_radius.has_value();
    pass.radius_fixed = pass.fixed_radius ? *s_.contact_radius : 0.0;
    pass.conduction = s_.conduction, pass.lens = s_.gas_lens;
    const bool uniform = dem.uniform_sizes() && n > 0;
    pass.pc = pair_heat_constants(s_, pass.rad, pass.mass, n, uniform, dt);
    pass.linear = s_.pair.normal == NormalModel::linear;
    pass.lens_in_kernel = pass.linear && pass.lens && !pass.pc.fixed_radius;
    pass.kernel = pair_heat_kernel(pass.linear, uniform, slab, pass.lens_in_kernel);
    pass.lens_pass = lens_kernel(uniform, slab);
    pass.age = pair_age_->data();
    pass.q = pair_q_.data();
    pass.hp = pair_h_.data();
    // the necks of sintering's bonds, a row of the DEM's pair field table when that part is on
    const PairField* neck = dem.pair_fields().find("sintering_neck");
    const bool necks = pass.conduction && neck && neck->values.size() == pass.pairs;
    pass.neck = necks ? neck->values.data() : nullptr;
    pass.chunks = (n + kChunk - 1) / kChunk;
    partials_.resize(pass.chunks * kHeatWalls * kSums);
    pass.width = dem.box().width, pass.height = dem.box().height, pass.depth = dem.box().depth;
    pass.cylinder = dem.box().cylinder;
    pass.wall_bits = 0;
    for (int w = 0; w < kHeatWalls; ++w) {
        // a cylinder: its round wall takes the side walls' place (kWallLeft); no right, front or back wall
        const bool absent = pass.cylinder && (w == kWallRight || w == kWallFront || w == kWallBack);
        const bool on = s_.walls[std::size_t(w)].kind != WallHeatKind::adiabatic && w != kWallTop &&
                        (slab || w < kWallFront) && !absent;
        pass.conducting[std::size_t(w)] = on;
        pass.wall_bits |= on ? 1 << w : 0;
    }
    // the DEM's near-wall marks reach r + skin: enough for contacts; the gas lens may reach farther
    pass.all_near = pass.lens;
    if (wall_age_.size() != n * kHeatWalls) wall_age_.assign(n * kHeatWalls, 0.0);
    pass.wall_age = wall_age_.data();
    pass.ts = surface_t_;
    pass.cp = s_.specific_heat;
    pass.dt = dt;
    return pass;
}

// Pass 1: every pair of the half list once, in equal shares of the pairs (this thread: me of team).
[[gnu::always_inline]] inline void ContactHeat::pair_flows(const HeatPass& pass, std::size_t me,
                                                          std::size_t team) {
    const std::size_t pairs = pass.pairs;
    const PairHeatConstants& pc = pass.pc;
    const double *x = pass.x, *y = pass.y, *z = pass.z, *vx = pass.vx, *vy = pass.vy, *vz = pass.vz;
    const double *rad = pass.rad, *mass = pass.mass;
    double *temp = pass.temp, *age = pass.age, *q = pass.q, *hp = pass.hp;
    const std::int32_t *row_of = pass.row_of, *partner = pass.partner;
    const bool linear = pass.linear, fixed_radius = pass.fixed_radius, conduction = pass.conduction;
    const bool lens = pass.lens;
    const std::size_t begin = pairs * me / team, end = pairs * (me + 1) / team;
    pass.kernel(begin, end, pc, row_of, partner, x, y, z, vx, vy, vz, rad, mass, temp, age, q, hp);
    if (linear && fixed_radius && conduction) pair_heat_fixed(begin, end, pc, row_of, partner, temp, q, hp);
    if (linear && lens && !pass.lens_in_kernel)
        pass.lens_pass(begin, end, pc, row_of, partner, x, y, z, rad, temp, q, hp);
    if (pass.neck) pair_heat_neck(begin, end, pc.h_factor, pass.neck, row_of, partner, temp, q, hp);
}

// Pass 2 over the particles of chunk c: each particle its pairs in a fixed order, its walls, then its
// temperature; the chunk's per-wall sums.
[[gnu::always_inline]] inline void ContactHeat::particle_heat(const HeatPass& pass, std::size_t c) {
    const std::size_t n = pass.n;
    const bool slab = pass.slab, conduction = pass.conduction, lens = pass.lens;
    const bool fixed_radius = pass.fixed_radius;
    const double *x = pass.x, *y = pass.y, *z = pass.z, *vx = pass.vx, *vy = pass.vy, *vz = pass.vz;
    const double *rad = pass.rad, *mass = pass.mass;
    double* temp = pass.temp;
    const std::int32_t *row = pass.row, *col = pass.col, *col_pair = pass.col_pair;
    const std::uint8_t* near_wall = pass.near_wall;
    const double* q = pass.q;
    const double width = pass.width, height = pass.height, depth = pass.depth, kg = pass.kg;
    const double h_pw_factor = pass.h_pw_factor;
    const double radius_fixed = pass.radius_fixed, cp = pass.cp, dt = pass.dt;
    const std::array<bool, kHeatWalls>& conducting = pass.conducting;
    const std::array<double, kHeatWalls>& ts = pass.ts;
    const int wall_bits = pass.wall_bits;
    const bool all_near = pass.all_near;
    double* wall_age = pass.wall_age;
    double* part = partials_.data() + c * kHeatWalls * kSums;
    std::fill(part, part + kHeatWalls * kSums, 0.0);
    const std::size_t end = std::min(n, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i < end; ++i) {
        double flow = 0.0;
        for (std::int32_t m = row[i]; m < row[i + 1]; ++m) flow += q[m];
        for (std::int32_t k = col[i]; k < col[i + 1]; ++k) flow -= q[col_pair[k]];
        if (wall_bits & (all_near ? 0xff : near_wall[i])) {
            const double ri = rad[i];
            // the distance from the centre to each wall and the particle's speed towards it
            // (a cylinder's round wall in the left wall's place: R - rho, and the speed along the outward n)
            double side_gap = x[i], side_toward = -vx[i];
            if (pass.cylinder) cylinder_gap(0.5 * width, x[i], z[i], vx[i], vz[i], side_gap, side_toward);
            const double gap[kHeatWalls] = {side_gap, width - x[i], y[i], height - y[i], slab ? z[i] : 0.0,
                                            slab ? depth - z[i] : 0.0};
            const double toward[kHeatWalls] = {side_toward, vx[i], -vy[i], vy[i], slab ? -vz[i] : 0.0,
                                               slab ? vz[i] : 0.0};
            for (int w = 0; w < kHeatWalls; ++w) {
                if (!conducting[std::size_t(w)]) continue;
                double& a_w = wall_age[i * kHeatWalls + std::size_t(w)];
                const double overlap = ri - gap[w];
                double h = 0.0;
                if (conduction && overlap > 0.0) {
                    const double a = fixed_radius ? radius_fixed
                                                  : corrected_contact_radius(s_.wall, overlap, toward[w], mass[i], ri, a_w);
                    h += h_pw_factor * a;
                    a_w += dt;
                } else {
                    a_w = 0.0;
                }
                if (lens) h += gas_lens_wall_conductance(ri, gap[w], kg, s_.lens_thickness, s_.min_gap);
                if (h == 0.0) continue;
                const double into = h * (ts[std::size_t(w)] - temp[i]);
                flow += into;
                part[w * kSums] -= into;
                part[w * kSums + 1] += h;
                part[w * kSums + 2] += h * temp[i];
            }
        }
        heat_flow_[i] = flow;
        temp[i] += flow * dt / (mass[i] * cp);
    }
}

// The per-wall totals of the step's chunks (in chunk order), and each cooled wall's surface for the next
// step: what the bed gives it equals what it gives the coolant.
void ContactHeat::wall_totals(std::size_t chunks) {
    for (int w = 0; w < kHeatWalls; ++w) {
        double out = 0, sum_h = 0, sum_ht = 0;
        for (std::size_t c = 0; c < chunks; ++c) {
            const double* part = partials_.data() + c * kHeatWalls * kSums + w * kSums;
            out += part[0];
            sum_h += part[1];
            sum_ht += part[2];
        }
        const std::size_t k = std::size_t(w);
        wall_rate_[k] = out;
        particle_h_[k] = sum_h;
        particle_ht_[k] = sum_ht;
        // A cooled wall's surface for the next step: what the bed gives it equals what it gives the coolant.
        const WallHeat& wall = s_.walls[k];
        if (wall.kind == WallHeatKind::cooled) {
            const double ua = wall.coolant_coefficient * wall.area;
            surface_t_[k] = (sum_ht + gas_hat_[k] + ua * wall.temperature) / (sum_h + gas_ha_[k] + ua);
        }
    }
}

// Walls with gas convection only (no conduction, no lens): their surfaces.
void ContactHeat::surfaces_from_gas() {
    for (int w = 0; w < kHeatWalls; ++w) {
        const WallHeat& wall = s_.walls[std::size_t(w)];
        if (wall.kind != WallHeatKind::cooled) continue;
        const double ua = wall.coolant_coefficient * wall.area;
        surface_t_[std::size_t(w)] = (gas_hat_[std::size_t(w)] + ua * wall.temperature) / (gas_ha_[std::size_t(w)] + ua);
    }
}

void ContactHeat::step(Particles& p, const DemSolver& dem, double dt) {
    if (!(s_.conduction || s_.gas_lens)) {
        surfaces_from_gas();
        return;
    }
    follow_list(p, dem);
    heat_flow_.resize(p.size());
    const HeatPass pass = heat_pass(p, dem, dt);
    const std::size_t chunks = pass.chunks;
    // One parallel region, two passes (the barrier between them: pass 2 reads every pair's flow).
#pragma omp parallel num_threads(threads_)
    {
        pair_flows(pass, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
#pragma omp barrier
        // Pass 2: per-wall sums in fixed chunks, added in chunk order (wall_totals).
#pragma omp for schedule(static) nowait
        for (std::size_t c = 0; c < chunks; ++c) particle_heat(pass, c);
    }  // omp parallel
    wall_totals(chunks);
}

void ContactHeat::save_state(StateWriter& w) const {
    w.tag("HEAT");  // the pairs' times in touch are in the DEM's pair field table
    w.vec(wall_age_);
    for (const auto* a : {&surface_t_, &gas_ha_, &gas_hat_, &wall_rate_})
        for (const double v : *a) w.f64(v);
}

void ContactHeat::load_state(StateReader& r, const DemSolver& dem, std::size_t particles) {
    r.expect_tag("HEAT");
    // the wall contacts' history exists only with conduction or the gas lens (follow_list and step keep it
    // empty otherwise), and before the first step of a run it is not sized yet
    r.vec(wall_age_);
    const std::size_t needed = s_.conduction || s_.gas_lens ? particles * kHeatWalls : 0;
    if (wall_age_.empty() && needed > 0) wall_age_.assign(needed, 0.0);
    if (wall_age_.size() != needed)
        throw Error(fmt::format("{}: the contact heat's wall history has {} entries, the case needs {}", r.what(),
                                wall_age_.size(), needed));
    for (auto* a : {&surface_t_, &gas_ha_, &gas_hat_, &wall_rate_})
        for (double& v : *a) v = r.f64();
    pair_q_.assign(dem.pair_partners().size(), 0.0);
    pair_h_.assign(dem.pair_partners().size(), 0.0);
    seen_rebuilds_ = dem.rebuild_count();  // the list was restored as it was built
}


}  // namespace hotbed
