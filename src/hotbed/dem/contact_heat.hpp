#pragma once
// Heat through contacts and walls: the contact model's heat part (issue 14). The paper neglects direct
// particle-to-particle heat transfer (assumption 13) and heat loss through the walls (assumption 9); this
// part relaxes both, and is off (not built, no pass) unless the case asks for it.
//
// Conduction through a contact (Batchelor & O'Brien 1977): H = 4 a k1 k2 / (k1 + k2), a the contact
// radius. A soft-sphere run's spring (the paper's 800 N/m) is orders of magnitude softer than polyolefin, so
// the radius of the simulated overlap, sqrt(R* delta), overstates conduction, and a softer spring also makes
// each impact last longer. The radius is therefore taken from the REAL material (heat.youngs_modulus, not the
// spring), in two regimes (docs/physics.md, "Contact conduction"):
//   - an enduring contact (in touch longer than 1.5 simulated impacts): the simulated contact carries the
//     same load as the real one, so a = (3 F R* / (4 E*))^(1/3) (Hertz, Johnson 1985 Eq. 4.22) with the
//     elastic force F of the contact: the static conductance does not depend on the spring at all;
//   - an impact (younger): the state (delta, v_n) gives the approach speed v0 the contact had when it touched
//     (its elastic energy), hence the simulated impact's largest overlap delta_s and duration t_s; the real
//     material's impact at v0 has delta_r and t_r (Hertz). The contact is given the real radius at the same
//     phase, a = sqrt(R* delta_r delta / delta_s), and its conductance is scaled by t_r / t_s, so that the
//     heat passed in the impact, the integral of H over the contact, is the real one. This undoes both the
//     wider and the longer contact of the soft spring: the correction of Zhou, Yu & Zulli (2009) corrects
//     the radius only (a factor (E_s/E)^(1/5)), and Morris et al. (2016) showed that the duration must be
//     corrected as well.
// Conduction through the gas lens (Rong & Horio 1999, as MFiX's DES conduction): between two spheres (or a
// sphere and a wall) the gas in the lens reaching (1 + f) R from the centres conducts across the local gap,
// no thinner than a minimum gap S; the integral over the lens is in closed form (gas_lens_* below).
//
// The pass (ContactHeat::step, once per DEM step, after the forces): every pair of the DEM's half list gets
// its conductance and the heat flow q = H (T_j - T_i), stored per pair (one flat loop over the pairs, as the
// force kernel; the radius maths only for pairs in touch, without a power for enduring contacts); then each
// particle sums its pairs in a fixed order (its own row, then the pairs where it is the partner, as the force
// gather does), adds its walls (only the particles the DEM marked near one), and its temperature advances by
// Q dt / (m c_p,p) (explicit: H dt / (m c) is ~1e-7). Each pair's flow enters one particle and leaves the
// other: conduction between particles sums to zero to round-off. Results do not depend on the number of
// threads (no shared sums; per-wall totals in fixed chunks). The time in touch of each pair is a row of the
// DEM's pair field table (dem/pair_fields.hpp), which carries it through every rebuild and compaction and
// checkpoints it; nothing is allocated once the buffers have grown.
//
// Walls (left, right, plate, top, front, back; the top is the outlet and stays adiabatic): "fixed" holds the
// wall's surface at its temperature; "cooled" lets the surface float: its temperature is the one at which
// what the bed gives it (particle contacts, gas convection) equals what it gives the coolant, U A (T_s - T_c),
// from the last step's sums (the surface holds no heat).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

// Batchelor & O'Brien (1977), Eq. (4.10) for a contact small against the spheres: conductance (W/K) of a
// contact of radius a between bodies of conductivity k1 and k2.
inline double contact_conductance(double contact_radius, double k1, double k2) {
    return 4.0 * contact_radius * k1 * k2 / (k1 + k2);
}

// Effective modulus of two bodies (Johnson 1985, Eq. 4.17): 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
inline double effective_modulus(double e1, double nu1, double e2, double nu2) {
    return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

// The cube root of x > 0 to round-off (a few ulp), without libm's cbrt (which costs as much as the rest of
// the pass): Kahan's exponent estimate (3 % off), then three Halley steps (cubic convergence).
inline double cube_root(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits = bits / 3 + 0x2A9F7893782DA1CEull;
    double y;
    std::memcpy(&y, &bits, sizeof y);
    for (int k = 0; k < 3; ++k) {
        const double y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    return y;
}

// x^(-1/n) for x > 0 in a vectorized loop, without a division, a libm call or a branch: the float exponent
// estimate (under 9 % off for n = 3 to 20), then Newton steps y (n + 1 - x y^n) / n, each squaring the
// error: kSteps = 5 (n = 3) and 7 (n = 20) reach round-off (2e-15 over 1e-30..1e30, checked in
// contact_heat_test). The argument is clamped to [lo, hi] (1e-30, 1e30: float's range), passed in at run
// time (as constants the compiler splits the loop into branches, which keeps it from vectorizing).
template <int kN, int kSteps>
[[gnu::always_inline]] inline double inverse_root(double x, double lo, double hi) {
    constexpr float kMagic = float((1.0 + 1.0 / kN) * 127.0 * 8388608.0);  // (1 + 1/n) of the bias, in bits
    const double xc = std::min(std::max(x, lo), hi);
    const float guess_bits = kMagic - float(std::bit_cast<std::int32_t>(float(xc))) * float(1.0 / kN);
    double y = double(std::bit_cast<float>(std::int32_t(guess_bits)));
#pragma GCC unroll 8
    for (int k = 0; k < kSteps; ++k) {
        double yn;
        if constexpr (kN == 3) {
            yn = y * y * y;
        } else {
            static_assert(kN == 20);
            const double y2 = y * y, y5 = y2 * y2 * y, y10 = y5 * y5;
            yn = y10 * y10;
        }
        y = y * (double(kN + 1) - xc * yn) * (1.0 / kN);
    }
    return y;
}

// ln x for x > 0 in a vectorized loop, without a libm call or a branch: x = 2^e m with m in [sqrt(1/2),
// sqrt(2)), ln m = 2 atanh(z) = 2 (z + z^3/3 + ... + z^23/23), z = (m - 1)/(m + 1), |z| < 0.172 (the series'
// remainder under 2e-19): within 3e-16 absolute of std::log over 1e-300..1e300 (contact_heat_test). The
// argument is clamped to [lo, hi] (run-time values, as in inverse_root).
[[gnu::always_inline]] inline double log_positive(double x, double lo, double hi) {
    const double xc = std::min(std::max(x, lo), hi);
    const std::int64_t bits = std::bit_cast<std::int64_t>(xc);
    // the exponent of x / sqrt(1/2): m = x 2^-e in [sqrt(1/2), sqrt(2))
    const std::int64_t shifted = bits - std::bit_cast<std::int64_t>(0.70710678118654752440);
    const std::int64_t e = shifted >> 52;
    const double m = std::bit_cast<double>(bits - (e << 52));
    const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
    // (written out: a loop here, even unrolled, keeps the caller's loop from vectorizing)
    double series = 1.0 / 23.0;
    series = series * z2 + 1.0 / 21.0;
    series = series * z2 + 1.0 / 19.0;
    series = series * z2 + 1.0 / 17.0;
    series = series * z2 + 1.0 / 15.0;
    series = series * z2 + 1.0 / 13.0;
    series = series * z2 + 1.0 / 11.0;
    series = series * z2 + 1.0 / 9.0;
    series = series * z2 + 1.0 / 7.0;
    series = series * z2 + 1.0 / 5.0;
    series = series * z2 + 1.0 / 3.0;
    series = series * z2 + 1.0;
    return double(e) * 0.69314718055994530942 + 2.0 * z * series;
}

// Hertz contact radius under a normal force (Johnson 1985, Eq. 4.22): a = (3 F R* / (4 E*))^(1/3).
inline double hertz_radius_for_force(double force, double r_eff, double e_star) {
    return force > 0.0 ? cube_root(0.75 * force * r_eff / e_star) : 0.0;
}

// Largest overlap of an undamped Hertz impact at normal speed v (Johnson 1985, Eq. 11.23):
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
inline double hertz_max_overlap(double m_eff, double r_eff, double e_star, double v) {
    return std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
}

// The simulated contact seen as an impact: from its overlap and approach speed now, the speed v0 it had when
// it touched (elastic energy, undamped), its largest overlap and its (undamped) duration. Linear part:
// k delta^2 / 2 of energy, omega = sqrt(k / m*), delta_max = v0 / omega, t = pi / omega. Hertz part
// (stiffness = 4/3 E*): 2/5 K sqrt(R*) delta^(5/2), delta_max from the same energy, t from Johnson's Eq. 11.24.
struct SimulatedImpact {
    double v0, max_overlap, duration;
};
inline SimulatedImpact simulated_impact(NormalModel normal, double stiffness, double overlap, double v_n,
                                        double m_eff, double r_eff) {
    if (normal == NormalModel::linear) {
        const double omega = std::sqrt(stiffness / m_eff);
        const double v0 = std::sqrt(v_n * v_n + omega * omega * overlap * overlap);
        return {v0, v0 / omega, kPi / omega};
    }
    const double energy = 0.4 * stiffness * std::sqrt(r_eff) * overlap * overlap * std::sqrt(overlap);
    const double v0 = std::sqrt(v_n * v_n + 2.0 * energy / m_eff);
    const double max_overlap = std::pow(1.25 * m_eff * v0 * v0 / (stiffness * std::sqrt(r_eff)), 0.4);
    return {v0, max_overlap, hertz_contact_duration(m_eff, r_eff, 0.75 * stiffness, v0)};
}

// The simulated normal part and the real material of one kind of contact (particle-particle or -wall).
struct ConductionContact {
    NormalModel normal = NormalModel::linear;
    double stiffness = 0;     // the simulated part's: linear k (N/m), Hertz 4/3 E*_sim (Pa)
    double real_modulus = 0;  // E* of the real materials, Pa
};

// The effective radius a of a touching contact for contact_conductance (see the rationale above): enduring
// contacts (age > 1.5 simulated impact durations) the real Hertz radius of their elastic force; impacts the
// real radius at the same phase times the real over the simulated duration. overlap > 0; v_n > 0 approaching;
// age: time the contact has touched before this step, s.
inline double corrected_contact_radius(const ConductionContact& c, double overlap, double v_n, double m_eff,
                                       double r_eff, double age) {
    const SimulatedImpact s = simulated_impact(c.normal, c.stiffness, overlap, v_n, m_eff, r_eff);
    if (age > 1.5 * s.duration) {
        const double force = c.normal == NormalModel::linear ? c.stiffness * overlap
                                                             : c.stiffness * std::sqrt(r_eff * overlap) * overlap;
        return hertz_radius_for_force(force, r_eff, c.real_modulus);
    }
    if (!(s.v0 > 0.0)) return 0.0;
    // sqrt(R* delta_r phase) t_r / t_s with delta_r = X^(2/5) v0^(4/5) (hertz_max_overlap) and t_r =
    // 2.868 Y^(1/5) v0^(-1/5) (hertz_contact_duration), X = 15 m* / (16 E* sqrt R*), Y = m*^2 / (R* E*^2):
    // one power, 2.868 (X Y v0)^(1/5).
    const double e = c.real_modulus;
    const double xy = 15.0 * m_eff / (16.0 * e * std::sqrt(r_eff)) * (m_eff * m_eff / (r_eff * e * e));
    const double phase = std::min(1.0, overlap / s.max_overlap);
    return std::sqrt(r_eff * phase) * 2.868 * std::pow(xy * s.v0, 0.2) / s.duration;
}

// Gas lens between two equal spheres of radius R, centres `distance` apart (Rong & Horio 1999; MFiX's DES
// conduction): the gas of conductivity k_g in the lens out to r_out = min(R, sqrt(((1 + f) R)^2 - d^2/4))
// from the axis conducts across the local gap L(r) = d - 2 sqrt(R^2 - r^2), never less than min_gap S:
//   H = int_{r_in}^{r_out} 2 pi r k_g / max(S, L(r)) dr,
// r_in the radius of the overlap circle (0 apart). With u = sqrt(R^2 - r^2) the part where L > S is
//   2 pi k_g [(u_out - u_lo)/2 + d/4 ln((d - 2 u_out)/(d - 2 u_lo))],
// and where L <= S it is pi k_g (r^2 difference) / S. Unequal spheres use R = 2 r_i r_j / (r_i + r_j).
double gas_lens_pair_conductance(double radius, double distance, double k_gas, double lens_thickness,
                                 double min_gap);
// The same between a sphere and a plane wall, its centre `height` from the wall: L(r) = h - sqrt(R^2 - r^2),
// r_out = min(R, sqrt(((1 + f) R)^2 - h^2)), the curved part 2 pi k_g [(u_out - u_lo) + h ln((h - u_out)/(h - u_lo))].
double gas_lens_wall_conductance(double radius, double height, double k_gas, double lens_thickness, double min_gap);

enum class WallHeatKind { adiabatic, fixed, cooled };

struct WallHeat {
    WallHeatKind kind = WallHeatKind::adiabatic;
    double temperature = 0;          // K: fixed, the surface; cooled, the coolant
    double coolant_coefficient = 0;  // U, W/m^2/K (cooled)
    double area = 0;                 // m^2, the wall's surface (cooled: U A)
};
inline constexpr int kHeatWalls = 6;  // Wall and SlabWall: left, right, bottom (plate), top, front, back

struct ContactHeatSettings {
    bool conduction = false;  // contact conduction
    bool gas_lens = false;
    double particle_conductivity = 0.2, wall_conductivity = 16.0, gas_conductivity = 0.0;  // W/m/K
    ConductionContact pair, wall;             // the simulated parts and the real moduli
    std::optional<double> contact_radius{};   // every contact held at this radius (tests)
    double lens_thickness = 0.2, min_gap = 1e-5;
    double specific_heat = 0;  // c_p,p, J/kg/K
    std::array<WallHeat, kHeatWalls> walls{};
};

class StateReader;
class StateWriter;

class ContactHeat {
public:
    // Its pairs' times in touch (with conduction or the gas lens) are a row of dem's pair field table: make
    // it before the DEM's state is restored. Runs on the DEM's threads.
    ContactHeat(const ContactHeatSettings& settings, DemSolver& dem);
    ContactHeat(const ContactHeat&) = delete;
    ContactHeat& operator=(const ContactHeat&) = delete;

    // Conduction through every contact and through the walls over dt (one DEM step, or heat.step_interval of
    // them), temperatures advanced. Call after DemSolver::finish_step (positions, velocities and the list of
    // this step).
    void step(Particles& p, const DemSolver& dem, double dt);
    // The wall contacts' history carried through a list rebuild (step does it too). With heat.step_interval
    // > 1, call after every DEM step, so that no rebuild passes unseen.
    void follow_list(const Particles& p, const DemSolver& dem);

    // Heat leaving the bed through each wall in the last step, W (positive: the bed loses heat), and in all.
    const std::array<double, kHeatWalls>& wall_heat_rate() const { return wall_rate_; }
    double heat_to_walls_rate() const;
    // Per particle: the heat flowing in during the last step, W (contacts and walls).
    std::span<const double> heat_flow() const { return heat_flow_; }
    // Per pair of the DEM list: the conductance in the last step, W/K.
    std::span<const double> pair_conductance() const { return pair_h_; }
    // Per pair of the DEM list: how long it has been in touch, s (0: apart).
    std::span<const double> pair_ages() const {
        return pair_age_ ? std::span<const double>(*pair_age_) : std::span<const double>();
    }
    // The surface temperature of each wall (fixed: its temperature; cooled: from the last step's balance).
    double surface_temperature(int wall) const { return surface_t_[std::size_t(wall)]; }
    const ContactHeatSettings& settings() const { return s_; }
    bool walls_exchange() const;  // some wall is not adiabatic
    // The gas's convection to wall w (sum of h A and of h A T_g over its cells), for a cooled wall's balance.
    void set_gas_convection(int wall, double h_area, double h_area_t);

    void save_state(StateWriter& w) const;
    void load_state(StateReader& r, const DemSolver& dem, std::size_t particles);

private:
    void carry_history(const Particles& p, const DemSolver& dem);
    // step's parts (contact_heat.cpp): its arrays, constants and kernels, the per-wall partials and the
    // wall history sized (heat_pass, before the parallel region); pass 1, the thread's share of the pairs
    // (pair_flows); pass 2, the particles of chunk c (particle_heat); the walls' totals after them
    // (wall_totals). Without conduction and lens, only the cooled walls' surfaces (surfaces_from_gas).
    struct HeatPass;
    HeatPass heat_pass(Particles& p, const DemSolver& dem, double dt);
    static void pair_flows(const HeatPass& pass, std::size_t me, std::size_t team);
    void particle_heat(const HeatPass& pass, std::size_t c);
    void wall_totals(std::size_t chunks);
    void surfaces_from_gas();

    ContactHeatSettings s_;
    int threads_;
    std::int64_t seen_rebuilds_ = -1;  // the DEM's rebuild count that wall_age_ belongs to
    // per pair: time in touch, s (the DEM's pair field row; null without conduction and lens); heat flow
    // into row i, W; H, W/K
    std::vector<double>* pair_age_ = nullptr;
    std::vector<double> pair_q_, pair_h_;
    std::vector<double> wall_age_;                    // per particle x kHeatWalls, s
    std::vector<double> heat_flow_;                   // per particle, W
    std::vector<double> wall_age_next_;  // the wall history's carry after a rebuild (reused)
    std::vector<double> partials_;  // per chunk of particles x (heat out, sum H, sum H T) per wall
    std::array<double, kHeatWalls> wall_rate_{}, surface_t_{}, particle_h_{}, particle_ht_{}, gas_ha_{}, gas_hat_{};
};

}  // namespace hotbed
