// The sintering part's pass (parts/sintering_part.hpp): the bonds' forces, the times in touch and the necks'
// growth over a thread's own pairs, after the DEM's contact kernel (dem/pair_part.hpp).
#include "hotbed/parts/sintering_part.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <fmt/format.h>

#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/dem/pair_fields.hpp"

namespace hotbed {

namespace {

// The bonds' forces (dem/sintering.hpp) of the bonded pairs list[0, count) (pair indices m): for each, into
// slot k of the outputs, whether it holds (1) or breaks (0: torn beyond the bridge length or loaded beyond
// its strength), and if it holds its force on the row particle, F_t, tangential spring, relative rotation
// and bending moment. Branch-free over contiguous outputs, so that the loop vectorizes (gathers, no
// scatters: AVX2 has none); the same operations in the same order as the scalar pass it replaces, so with
// -ffp-contract=off the same bits. The arrays come as separate restrict parameters (pair_forces_2d).
struct BondConstants {
    ContactCoefficients k;
    double dt, shear_limit, bridge_length, bridge_strength;
    // uniform sizes (every particle's radius, mass and inertia the same bits): the pair's r, m*, R*, I*,
    // min(I_i / r_i^2, I_j / r_j^2) and min(I_i, I_j), taken once by the same operations (bond_pass)
    double radius, m_eff, r_eff, i_eff, shear_inertia, inertia;
};

template <bool kHertz, bool kUniform>
[[gnu::always_inline]] inline void bond_forces_body(
    const BondConstants& c, std::size_t count, const std::int32_t* __restrict list,
    const std::int32_t* __restrict row_of, const std::int32_t* __restrict partner, const double* __restrict x,
    const double* __restrict y, const double* __restrict vx, const double* __restrict vy,
    const double* __restrict w, const double* __restrict radius, const double* __restrict mass,
    const double* __restrict inertia, const double* __restrict neck, const double* __restrict roll_angle,
    const double* __restrict spring_before, const double* __restrict kernel_fx, const double* __restrict kernel_fy,
    double* __restrict out_fx, double* __restrict out_fy, double* __restrict out_ft, double* __restrict out_xi,
    double* __restrict out_phi, double* __restrict out_moment, double* __restrict out_holds) {
    const ContactCoefficients k = c.k;
    constexpr bool hertz = kHertz;
    const double dt = c.dt, shear_limit = c.shear_limit, bridge_length = c.bridge_length;
    const double strength = c.bridge_strength;
#pragma omp simd
    for (std::size_t q = 0; q < count; ++q) {
        const std::int32_t m = list[q];
        const std::int32_t i = row_of[m], j = partner[m];
        const double dx = x[j] - x[i], dy = y[j] - y[i], d2 = dx * dx + dy * dy;
        const double ri = kUniform ? c.radius : radius[i], rj = kUniform ? c.radius : radius[j];
        const double contact = ri + rj;
        const bool touching = d2 < contact * contact;
        const double s = neck[m];
        const double d = std::sqrt(d2), gap = d - contact;
        const double nx = dx / d, ny = dy / d;
        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
        const double v_n = dvx * nx + dvy * ny;
        const double v_t = -dvx * ny + dvy * nx + w[i] * ri + w[j] * rj;
        const double m_eff = kUniform ? c.m_eff : effective(mass[i], mass[j]);
        const double r_eff = kUniform ? c.r_eff : effective(ri, rj);
        const double x_neck = std::sqrt(s);
        // the normal stiffness of the bond: the linear part's k, or for Hertz the flat punch 2 E* x
        const double k_b = hertz ? 1.5 * k.stiffness * x_neck : k.stiffness;
        // > 0 compression: in touch the kernel's contact force, apart the bond's spring in tension
        const double f_touching = -(kernel_fx[m] * nx + kernel_fy[m] * ny);
        const double f_apart = -k_b * gap + k.damping * std::sqrt(m_eff * k_b) * v_n;
        const double f_n = touching ? f_touching : f_apart;
        // the bond's shear spring, no stiffer than the step resolves in a bonded cluster (bond_pass)
        const double k_hertz = k.tangential_stiffness * std::max(std::sqrt(r_eff * std::max(-gap, 0.0)), x_neck);
        const double shear_inertia =
            kUniform ? c.shear_inertia : std::min(inertia[i] / (ri * ri), inertia[j] / (rj * rj));
        const double k_t = std::min(hertz ? k_hertz : k.stiffness, shear_limit * shear_inertia);
        const double c_t = k.damping * std::sqrt(m_eff * k_t);
        const double xi = spring_before[q] + v_t * dt;  // (packed in the list's order)
        const double f_t = -k_t * xi - c_t * v_t;
        // bending: the relative rotation phi and the moment on i (on j the opposite)
        const double ii = kUniform ? c.inertia : inertia[i], ij = kUniform ? c.inertia : inertia[j];
        const double k_r = std::min(0.25 * k_b * s, shear_limit * (kUniform ? c.inertia : std::min(ii, ij)));
        const double dw = w[i] - w[j];
        const double phi = roll_angle[m] + dw * dt;
        const double i_eff = kUniform ? c.i_eff : effective(ii, ij);
        const double m_r = -k_r * phi - k.damping * std::sqrt(i_eff * k_r) * dw;
        const double limit = strength * kPi * s;                          // F_max (bridge_force_limit)
        const double moment_limit = strength * kPi * s * x_neck / 4.0;    // M_max (bridge_moment_limit)
        const bool holds = !(gap > bridge_length) & !(-f_n > limit) &
                           !(std::fabs(f_t) > limit + k.friction * std::max(f_n, 0.0)) &
                           !(std::fabs(m_r) > moment_limit);
        out_fx[q] = -f_n * nx - f_t * ny;
        out_fy[q] = -f_n * ny + f_t * nx;
        out_ft[q] = f_t;
        out_xi[q] = xi;
        out_phi[q] = phi;
        out_moment[q] = m_r;
        out_holds[q] = holds ? 1.0 : 0.0;  // (a narrower flag, or a count here too, kept the loop scalar)
    }
}

// Frenkel's growth of a neck s = x^2 over dt with eta(T) given, capped at (cap a)^2: the operations of
// grown_neck (neck_growth_rate_at, capped_neck) with std::min and std::max written as selects, which GCC
// if-converts; the vectorized pass and the scalar loop for the stale pairs both take it, so the same bits.
[[gnu::always_inline]] inline double neck_after(double s, double a, double viscosity, double surface_tension,
                                                double cap_ratio, double dt) {
    const double rate = 1.5 * surface_tension * a / viscosity;                // neck_growth_rate_at
    const double cap = cap_ratio * a;                                         // capped_neck
    const double reach = s + rate * dt, top = s < cap * cap ? cap * cap : s;  // std::max(s, cap^2)
    return top < reach ? top : reach;                                         // std::min(reach, top)
}

// The constants of the pass before the kernel (touch_and_grow).
struct TouchConstants {
    double soft, dt, enduring, surface_tension, cap_ratio;
    double contact, a;  // uniform sizes: r + r and sintering_radius(r, r)
};

// One pass over the pairs m in [begin, end): the time in touch, counted while the pair touches above the
// softening point (its mean temperature) and reset to zero otherwise; and the neck's growth in a contact
// that has lasted longer than the run's longest collision (so above the softening point), with eta(T)
// cached at the pair's mean temperature (eta_temperature). A growing pair without it cached is left for the
// scalar loop (stale[m] = 1; the count is returned: in most steps none, and that loop with its exp() is
// skipped). Branch-free, so that the loop vectorizes (the count as an omp simd reduction); kUniform: every
// particle's radius the same bits (the contact and Frenkel radius constants, the same operations once).
template <bool k3d, bool kUniform>
[[gnu::always_inline]] inline double touch_and_grow_body(
    const TouchConstants& c, std::size_t begin, std::size_t end, const std::int32_t* __restrict row_of,
    const std::int32_t* __restrict partner, const double* __restrict x, const double* __restrict y,
    const double* __restrict z, const double* __restrict radius, const double* __restrict temperature,
    const double* __restrict eta_temperature, const double* __restrict eta, double* __restrict touch,
    double* __restrict stale, double* __restrict neck) {
    const double soft = c.soft, dt = c.dt, enduring = c.enduring;
    const double surface_tension = c.surface_tension, cap_ratio = c.cap_ratio;
    double count = 0.0;
#pragma omp simd reduction(+ : count)
    for (std::size_t m = begin; m < end; ++m) {
        const std::int32_t i = row_of[m], j = partner[m];
        const double t_pair = 0.5 * (temperature[i] + temperature[j]);
        const bool hot = t_pair > soft;
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        double d2 = dx * dx + dy * dy;
        if constexpr (k3d) {
            const double dz = z[j] - z[i];
            d2 = dx * dx + dy * dy + dz * dz;
        }
        const double ri = kUniform ? 0.0 : radius[i], rj = kUniform ? 0.0 : radius[j];
        const double contact = kUniform ? c.contact : ri + rj;
        const bool touching = d2 < contact * contact;
        const double in_touch = touching & hot ? touch[m] + dt : 0.0;
        touch[m] = in_touch;
        const bool growing = touching & (in_touch > enduring);
        const bool cached = eta_temperature[m] == t_pair;
        stale[m] = growing & !cached ? 1.0 : 0.0;
        count += growing & !cached ? 1.0 : 0.0;
        const double s = neck[m];
        const double a = kUniform ? c.a : sintering_radius(ri, rj);
        const double grown = neck_after(s, a, eta[m], surface_tension, cap_ratio, dt);
        neck[m] = growing & cached ? grown : s;
    }
    return count;
}

// One SIMD-cloned function per dimension and sizes (target_clones on plain functions).
#define HOTBED_TOUCH_AND_GROW(name, k3d, uniform)                                                                    \
    HOTBED_SIMD_CLONES double name(const TouchConstants& c, std::size_t begin, std::size_t end,                     \
                                   const std::int32_t* __restrict row_of, const std::int32_t* __restrict partner,   \
                                   const double* __restrict x, const double* __restrict y,                          \
                                   const double* __restrict z, const double* __restrict radius,                     \
                                   const double* __restrict temperature, const double* __restrict eta_temperature,  \
                                   const double* __restrict eta, double* __restrict touch,                          \
                                   double* __restrict stale, double* __restrict neck) {                             \
        return touch_and_grow_body<k3d, uniform>(c, begin, end, row_of, partner, x, y, z, radius, temperature,      \
                                                 eta_temperature, eta, touch, stale, neck);                         \
    }
HOTBED_TOUCH_AND_GROW(touch_and_grow_2d, false, false)
HOTBED_TOUCH_AND_GROW(touch_and_grow_2d_uniform, false, true)
HOTBED_TOUCH_AND_GROW(touch_and_grow_3d, true, false)
HOTBED_TOUCH_AND_GROW(touch_and_grow_3d_uniform, true, true)
#undef HOTBED_TOUCH_AND_GROW

// The bonded pairs (neck != 0) among [begin, end), in increasing order, into list; returns their count. A
// plain compaction, or with AVX-512 sixteen pairs at a time (the compress instruction, stored masked so that
// nothing is written beyond the count: the slots after it belong to no one else only up to end).
std::size_t bonded_pairs_scalar(const double* neck, std::size_t begin, std::size_t end, std::int32_t* list) {
    std::size_t count = 0;
    for (std::size_t m = begin; m < end; ++m) {
        list[count] = std::int32_t(m);
        count += neck[m] != 0.0;
    }
    return count;
}
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(HOTBED_NO_CLONES)
#define HOTBED_COMPRESS 1
[[gnu::target("avx512f")]] std::size_t bonded_pairs_avx512(const double* neck, std::size_t begin, std::size_t end,
                                                            std::int32_t* list) {
    std::size_t count = 0, m = begin;
    const __m512i step = _mm512_set1_epi32(16);
    __m512i index = _mm512_add_epi32(_mm512_set1_epi32(std::int32_t(begin)),
                                     _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    const __m512d zero = _mm512_setzero_pd();
    for (; m + 16 <= end; m += 16) {
        const __mmask8 lo = _mm512_cmp_pd_mask(_mm512_loadu_pd(neck + m), zero, _CMP_NEQ_UQ);
        const __mmask8 hi = _mm512_cmp_pd_mask(_mm512_loadu_pd(neck + m + 8), zero, _CMP_NEQ_UQ);
        const __mmask16 bonded = __mmask16(lo | (unsigned(hi) << 8));
        const __m512i packed = _mm512_maskz_compress_epi32(bonded, index);
        const int n = __builtin_popcount(unsigned(bonded));
        _mm512_mask_storeu_epi32(list + count, __mmask16((1u << n) - 1u), packed);
        count += std::size_t(n);
        index = _mm512_add_epi32(index, step);
    }
    return count + bonded_pairs_scalar(neck, m, end, list + count);
}
#endif
std::size_t bonded_pairs(const double* neck, std::size_t begin, std::size_t end, std::int32_t* list) {
#ifdef HOTBED_COMPRESS
    static const bool avx512 = __builtin_cpu_supports("avx512f");
    if (avx512) return bonded_pairs_avx512(neck, begin, end, list);
#endif
    return bonded_pairs_scalar(neck, begin, end, list);
}

// One SIMD-cloned function per normal model (target_clones does not apply to templates; a run-time flag in
// the loop kept it from vectorizing).
#define HOTBED_BOND_FORCES(name, hertz, uniform)                                                                         \
    HOTBED_SIMD_CLONES void name(const BondConstants& c, std::size_t count, const std::int32_t* __restrict list,                      \
                                  const std::int32_t* __restrict row_of, const std::int32_t* __restrict partner,           \
                                  const double* __restrict x, const double* __restrict y, const double* __restrict vx,    \
                                  const double* __restrict vy, const double* __restrict w,                                \
                                  const double* __restrict radius, const double* __restrict mass,                         \
                                  const double* __restrict inertia, const double* __restrict neck,                        \
                                  const double* __restrict roll_angle, const double* __restrict spring_before,            \
                                  const double* __restrict kernel_fx, const double* __restrict kernel_fy,                 \
                                  double* __restrict out_fx, double* __restrict out_fy, double* __restrict out_ft,        \
                                  double* __restrict out_xi, double* __restrict out_phi, double* __restrict out_moment,   \
                                  double* __restrict out_holds) {                                   \
        bond_forces_body<hertz, uniform>(c, count, list, row_of, partner, x, y, vx, vy, w, radius, mass, inertia,  \
                                       neck, roll_angle, spring_before, kernel_fx, kernel_fy, out_fx, out_fy,     \
                                       out_ft, out_xi, out_phi, out_moment, out_holds);                           \
    }
HOTBED_BOND_FORCES(bond_forces_linear, false, false)
HOTBED_BOND_FORCES(bond_forces_hertz, true, false)
HOTBED_BOND_FORCES(bond_forces_linear_uniform, false, true)
HOTBED_BOND_FORCES(bond_forces_hertz_uniform, true, true)
#undef HOTBED_BOND_FORCES

}  // namespace

std::size_t SinteringPart::bond_count() const {
    std::size_t count = 0;
    if (neck_)
        for (const double s : *neck_) count += s > 0.0;
    return count;
}

void SinteringPart::add_rows(PairFields& rows) {
    neck_ = &rows.add("sintering_neck").values;
    touch_time_ = &rows.add("sintering_touch_time").values;
    roll_angle_ = &rows.add("sintering_bond_rotation").values;
    // a 3-D slab's bond rotation about x and y and its twist (dem/sintering.hpp, bond_law_3d)
    roll_angle_x_ = &rows.add("sintering_bond_rotation_x", true).values;
    roll_angle_y_ = &rows.add("sintering_bond_rotation_y", true).values;
    twist_angle_ = &rows.add("sintering_bond_twist", true).values;
    // the eta(T) cache: carried, not checkpointed
    eta_temperature_ = &rows.add("sintering_eta_temperature", false, false).values;
    eta_ = &rows.add("sintering_eta", false, false).values;
}

void SinteringPart::check_reach(double skin) const {
    if (!(model_.bridge_length < skin))
        throw Error(fmt::format("the bridge length ({} m) must be shorter than the neighbour skin ({} m): the list "
                                "must keep every bonded pair",
                                model_.bridge_length, skin));
}

void SinteringPart::list_rebuilt(std::size_t pairs, int dimension) {
    for (auto* a : {&spring_before_, &bond_fx_, &bond_fy_, &bond_ft_, &bond_xi_, &bond_phi_, &bond_moment_,
                    &bond_holds_})
        a->resize(pairs);
    if (dimension == 3)  // the spring's y and z before the kernel
        for (auto* a : {&spring_before_y_, &spring_before_z_}) a->resize(pairs);
    bonded_.resize(pairs);
}

// The bonds that a withdrawn particle took are no longer counted, and a restored run counts those it read:
// the next step's pass runs (or not) for the bonds that are there, the same in a run restarted here.
void SinteringPart::histories_changed() {
    touch_dirty_ = true;  // the pass runs when anything is bonded or hot (prepare)
    bonds_by_share_.assign(1, bond_count());
}

// Before the step: the pass runs only when a particle is above the softening point (a pair's mean can pass
// it only then) or a bond exists (it holds, and may break, cold too). Otherwise every pair's time in touch
// would be reset (a pair counts it only while touching above the softening point): done once, when the bed
// goes cold. The pass does not run in the cold bed of a reacting run: sintering costs nothing there.
bool SinteringPart::prepare(const Particles& p, int threads) {
    bool hot = false;
    for (const double t : p.temperature) hot |= t > model_.softening_temperature;
    std::size_t bonds = 0;
    for (const std::size_t b : bonds_by_share_) bonds += b;
    const bool active = hot || bonds > 0;
    if (active) {
        touch_dirty_ = true;
        bonds_by_share_.assign(std::size_t(threads), 0);
        listed_by_share_.assign(std::size_t(threads), 0);
    } else if (touch_dirty_) {
        std::fill(touch_time_->begin(), touch_time_->end(), 0.0);
        touch_dirty_ = false;
    }
    return active;
}

// Before the kernel, which reads none of it, over the pairs [begin, end): every pair's time in touch and
// its neck's growth (touch_and_grow, vectorized; the growing pairs without eta(T) cached after it in
// grow_stale), the list of bonded pairs (bonded_pairs), and the springs of the listed pairs as the last step
// left them, packed in the list's order (the bonds' law starts from them, not from the kernel's, which caps
// them at Coulomb's limit): a gather of the bonded pairs instead of a copy of every pair's spring.
void SinteringPart::before_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                                  int share) {
    const SinteringModel& m = model_;
    const double r = s.radius;
    const TouchConstants c{m.softening_temperature, s.dt, m.enduring_time, m.surface_tension, m.neck_cap,
                           r + r, sintering_radius(r, r)};
    const bool slab = s.dimension == 3;
    const auto pass = slab ? (s.uniform ? touch_and_grow_3d_uniform : touch_and_grow_3d)
                           : (s.uniform ? touch_and_grow_2d_uniform : touch_and_grow_2d);
    // the growing pairs without eta(T) cached (1) or not (0), in bond_holds_'s slots (free until bond_forces)
    double* stale = bond_holds_.data();
    const double count_stale =
        pass(c, begin, end, s.row_of, s.partner, p.x.data(), p.y.data(), slab ? p.z.data() : nullptr,
             p.radius.data(), p.temperature.data(), eta_temperature_->data(), eta_->data(), touch_time_->data(),
             stale, neck_->data());
    if (count_stale > 0.0) grow_stale(p, s, begin, end, stale);
    std::int32_t* list = bonded_.data() + begin;  // the thread's own slots
    const std::size_t count = bonded_pairs(neck_->data(), begin, end, list);
    listed_by_share_[std::size_t(share)] = count;
    double* kept = spring_before_.data() + begin;
    for (std::size_t q = 0; q < count; ++q) kept[q] = s.spring[list[q]];
    if (!slab) return;
    double* kept_y = spring_before_y_.data() + begin;
    double* kept_z = spring_before_z_.data() + begin;
    for (std::size_t q = 0; q < count; ++q) kept_y[q] = s.spring_y[list[q]], kept_z[q] = s.spring_z[list[q]];
}

void SinteringPart::after_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end,
                                 int share) {
    if (s.dimension == 3)
        bond_pass_3d(p, s, begin, end, share);
    else
        bond_pass(p, s, begin, end, share);
}

// The growth (Frenkel) of the growing pairs among [begin, end) whose eta(T) was not cached at their mean
// temperature (stale[m] set; after the steps that advance the energy balances, and for pairs new to the
// list): eta taken (one exp each) and cached, then the same growth as touch_and_grow's.
void SinteringPart::grow_stale(const Particles& p, const PairStep& st, std::size_t begin, std::size_t end,
                               const double* stale) {
    const SinteringModel& s = model_;
    const std::int32_t* __restrict row_of = st.row_of;
    const std::int32_t* __restrict partner = st.partner;
    const double* __restrict temperature = p.temperature.data();
    const double* __restrict radius = p.radius.data();
    double* __restrict neck = neck_->data();
    double* __restrict eta_temperature = eta_temperature_->data();
    double* __restrict eta = eta_->data();
    for (std::size_t m = begin; m < end; ++m) {
        if (stale[m] == 0.0) continue;
        const std::int32_t i = row_of[m], j = partner[m];
        const double t_pair = 0.5 * (temperature[i] + temperature[j]);
        eta_temperature[m] = t_pair;
        eta[m] = melt_viscosity(s, t_pair);
        neck[m] = neck_after(neck[m], sintering_radius(radius[i], radius[j]), eta[m], s.surface_tension, s.neck_cap,
                             st.dt);
    }
}

// After the kernel, over the bonded pairs that before_kernel listed among [begin, end) (a thread's own rows):
// vectorized (bond_forces), the bonds' forces over the list, in place of the kernel's (dem/sintering.hpp):
// the normal spring acts in tension too, apart within the bridge length; the tangential spring is elastic,
// up to Coulomb's limit plus the bridge's strength. A bond breaks (s = 0) beyond F_max in tension, beyond
// that limit in shear, beyond M_max in bending, or beyond the bridge length; the kernel's contact force then
// stands.
void SinteringPart::bond_pass(const Particles& p, const PairStep& st, std::size_t begin, std::size_t end,
                              int share) {
    const SinteringModel& s = model_;
    const double dt = st.dt;
    const std::int32_t* __restrict row_of = st.row_of;
    const std::int32_t* __restrict partner = st.partner;
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict radius = p.radius.data();
    double* __restrict neck = neck_->data();
    double* __restrict roll = roll_angle_->data();
    const std::int32_t* __restrict list = bonded_.data() + begin;  // the thread's own slots (before_kernel)
    const std::size_t count = listed_by_share_[std::size_t(share)];
    // Its moment replaces the contact's rolling resistance of a bonded pair; without rolling resistance the
    // kernel writes no moments (zero from the rebuild on), so a bond that breaks sets its own back to zero.
    const ContactModel& model = *st.model;
    const bool rolling = model.rolling;
    double* __restrict moment = st.roll;
    // A bonded cluster's particles turning together like meshed gears (the tangential springs of all their
    // bonds wound the same way) oscillate at omega^2 = 2 z k_t r^2 / I, z bonds per particle: up to 6 in a
    // 2-D packing. Unlike a contact's spring, capped by Coulomb's limit, a bond's is elastic up to F_max, so
    // the explicit step must resolve that mode: omega dt <= 1.6 (the leapfrog's limit 2, less a margin for
    // the dashpot), that is k_t <= (1.6 / dt)^2 I / (12 r^2). At the paper's step (3.6 steps per
    // collision) the linear k is about 4.5 times that, and the mode grew until the bonds broke.
    // The bond's bending spring (the bridge a beam of radius x: k_r = k_b x^2 / 4, k_b its normal stiffness,
    // Potyondy & Cundall's parallel bond) has the same kind of mode, neighbours turning against each other:
    // omega^2 = 2 z k_r / I, so k_r <= (1.6 / dt)^2 I / 12 as well (far above k_b x^2 / 4 at the paper's step).
    // With uniform sizes the pair's masses and inertias are loop constants (the same operations, once).
    const double r = st.radius, mass = st.mass, inertia = st.inertia;
    const BondConstants c{model.pair, dt, bond_spring_cap(2, dt), s.bridge_length, s.bridge_strength,
                          r, effective(mass, mass), effective(r, r), effective(inertia, inertia),
                          std::min(inertia / (r * r), inertia / (r * r)), std::min(inertia, inertia)};
    const bool hertz = normal_law_is_hertzian(model.normal);
    const auto bond_forces = st.uniform ? (hertz ? bond_forces_hertz_uniform : bond_forces_linear_uniform)
                                        : (hertz ? bond_forces_hertz : bond_forces_linear);
    double* __restrict ofx = bond_fx_.data() + begin;
    double* __restrict ofy = bond_fy_.data() + begin;
    double* __restrict oft = bond_ft_.data() + begin;
    double* __restrict oxi = bond_xi_.data() + begin;
    double* __restrict ophi = bond_phi_.data() + begin;
    double* __restrict omom = bond_moment_.data() + begin;
    double* __restrict holds = bond_holds_.data() + begin;
    bond_forces(c, count, list, row_of, partner, x, y, p.vx.data(), p.vy.data(), p.omega.data(), radius,
                p.mass.data(), p.inertia.data(), neck, roll, spring_before_.data() + begin, st.fx, st.fy, ofx, ofy, oft,
                oxi, ophi, omom, holds);
    double* __restrict spring = st.spring;
    double* __restrict pfx = st.fx;
    double* __restrict pfy = st.fy;
    double* __restrict pft = st.ft;
    std::size_t bonds = 0;
    for (std::size_t q = 0; q < count; ++q) {
        const std::int32_t m = list[q];
        if (holds[q] == 0.0) {  // broken: the kernel's contact force, spring and rolling moment stand
            neck[m] = 0.0;
            roll[m] = 0.0;
            if (!rolling) moment[m] = 0.0;
            continue;
        }
        roll[m] = ophi[q];
        moment[m] = omom[q];
        spring[m] = oxi[q];
        pfx[m] = ofx[q];
        pfy[m] = ofy[q];
        pft[m] = oft[q];
        ++bonds;
    }
    bonds_by_share_[std::size_t(share)] = bonds;
}

// The pass in a 3-D slab, over the bonded pairs that before_kernel listed (the times in touch with z):
// each bond's law (bond_law_3d, dem/sintering.hpp) in place of the kernel's force,
// torque and rolling moment; a broken bond (s = 0, its rotation and twist reset) leaves the kernel's. Scalar
// over the bonded pairs, each pair's result depending on that pair only (bit-identical for any thread count).
void SinteringPart::bond_pass_3d(const Particles& p, const PairStep& st, std::size_t begin, std::size_t end,
                                 int share) {
    const SinteringModel& s = model_;
    const double dt = st.dt;
    const std::int32_t* __restrict row_of = st.row_of;
    const std::int32_t* __restrict partner = st.partner;
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict z = p.z.data();
    const double* __restrict radius = p.radius.data();
    const std::int32_t* __restrict list = bonded_.data() + begin;  // the thread's own slots (before_kernel)
    const std::size_t count = listed_by_share_[std::size_t(share)];
    const double* kept = spring_before_.data() + begin;  // packed in the list's order
    const double* kept_y = spring_before_y_.data() + begin;
    const double* kept_z = spring_before_z_.data() + begin;
    // the bonds' moments replace the contact's rolling resistance; without it the kernel writes none (zero
    // from the rebuild on), so a bond that breaks sets its own back to zero
    const ContactModel& model = *st.model;
    double* __restrict mx = st.roll_x;
    double* __restrict my = st.roll_y;
    double* __restrict mz = st.roll;
    const double cap = bond_spring_cap(3, dt);
    const bool hertz = normal_law_is_hertzian(model.normal);
    double* __restrict neck = neck_->data();
    double* __restrict bend_x = roll_angle_x_->data();
    double* __restrict bend_y = roll_angle_y_->data();
    double* __restrict bend_z = roll_angle_->data();
    double* __restrict twist = twist_angle_->data();
    double* __restrict pfx = st.fx;
    double* __restrict pfy = st.fy;
    double* __restrict pfz = st.fz;
    double* __restrict ptx = st.tx;
    double* __restrict pty = st.ty;
    double* __restrict ptz = st.ft;
    std::size_t bonds = 0;
    for (std::size_t q = 0; q < count; ++q) {
        const std::int32_t m = list[q];
        const std::int32_t i = row_of[m], j = partner[m];
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i], d2 = dx * dx + dy * dy + dz * dz;
        const double d = std::sqrt(d2), ri = radius[i], rj = radius[j], contact = ri + rj;
        Bond3Input in;
        in.n = {dx / d, dy / d, dz / d};
        in.gap = d - contact;
        in.touching = d2 < contact * contact;
        in.contact_f_n = -(pfx[m] * in.n.x + pfy[m] * in.n.y + pfz[m] * in.n.z);  // the kernel's, in contact
        in.v_rel = {p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]};
        in.w_i = {p.omega_x[i], p.omega_y[i], p.omega[i]};
        in.w_j = {p.omega_x[j], p.omega_y[j], p.omega[j]};
        in.r_i = ri, in.r_j = rj;
        in.spring = {kept[q], kept_y[q], kept_z[q]};
        in.bend = {bend_x[m], bend_y[m], bend_z[m]};
        in.twist = twist[m];
        in.neck = neck[m];
        in.m_eff = effective(p.mass[i], p.mass[j]);
        in.r_eff = effective(ri, rj);
        in.i_i = p.inertia[i], in.i_j = p.inertia[j];
        const Bond3Result b = bond_law_3d(model.pair, hertz, s, dt, cap, in);
        if (!b.holds) {  // broken: the kernel's contact force, spring and rolling moment stand
            neck[m] = 0.0;
            bend_x[m] = bend_y[m] = bend_z[m] = twist[m] = 0.0;
            if (!model.rolling) mx[m] = my[m] = mz[m] = 0.0;
            continue;
        }
        st.spring[m] = b.spring.x, st.spring_y[m] = b.spring.y, st.spring_z[m] = b.spring.z;
        bend_x[m] = b.bend.x, bend_y[m] = b.bend.y, bend_z[m] = b.bend.z;
        twist[m] = b.twist;
        pfx[m] = b.force.x, pfy[m] = b.force.y, pfz[m] = b.force.z;
        // n x F_t: each particle's torque is its radius times it (the kernel's convention)
        const Vec3 n = in.n, f = b.f_t;
        ptx[m] = n.y * f.z - n.z * f.y, pty[m] = n.z * f.x - n.x * f.z, ptz[m] = n.x * f.y - n.y * f.x;
        mx[m] = b.moment.x, my[m] = b.moment.y, mz[m] = b.moment.z;
        ++bonds;
    }
    bonds_by_share_[std::size_t(share)] = bonds;
}

}  // namespace hotbed
