// Verification of the sintering bond in a 3-D slab (dem/sintering.hpp, bond_law_3d; issue 26) against
// closed forms: the law itself (tension, shear, bending and twisting against the parallel bond's stiffnesses
// and strengths, along a line of centres out of the x-y plane), bonded pairs in the DEM (pulled apart, they
// break at F_max; sheared, bent and twisted, they swing with the half-periods of those stiffnesses), a pair
// in the x-y plane moving in it that gives the 2-D law's forces to round-off, and a small reacting slab that
// sinters: it bonds, closes its mass and energy balances, is bit-identical on 1 and 2 threads and across a
// restart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hotbed/core/state_io.hpp"
#include "hotbed/simulation.hpp"
#include "support/dem_fixtures.hpp"
#include "support/simulation_state.hpp"

namespace hotbed::test {
namespace {

constexpr double kSoftening = 430.0;  // K
constexpr double kDepth = 0.01;       // m, the pairs' slab (the front and back walls far from them)

SinteringModel melt(double viscosity) {
    SinteringModel s;
    s.reference_viscosity = viscosity;
    s.reference_temperature = 450.0;
    s.softening_temperature = kSoftening;
    s.surface_tension = 0.03;
    s.bridge_strength = 1.0e5;
    s.bridge_length = 0.05 * kDiameter;
    s.neck_cap = 0.3;
    s.enduring_time = contact_duration(kRestitution, 0.5 * pp_mass(), kStiffness);
    return s;
}

Vec3 unit(Vec3 a) {
    const double l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return {a.x / l, a.y / l, a.z / l};
}
Vec3 scaled(Vec3 a, double f) { return {a.x * f, a.y * f, a.z * f}; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// ---- The law alone ----

// A bonded pair of PP particles at rest along the tilted line of centres n, its neck x = 0.1 a.
struct LawPair {
    PpLaw law = pp_law();
    SinteringModel s = melt(1e2);
    double dt = s.enduring_time / 20.0;
    double cap = bond_spring_cap(3, dt);
    Vec3 n = unit({0.3, -0.5, 0.8});
    Bond3Input in{};
    LawPair() {
        const double a = 0.5 * kDiameter, x = 0.1 * a;
        in.n = n;
        in.gap = 0.0;
        in.r_i = in.r_j = a;
        in.neck = x * x;
        in.m_eff = 0.5 * law.mass;
        in.r_eff = 0.5 * a;
        in.i_i = in.i_j = law.inertia;
        s.bridge_length = 10.0 * kDiameter;  // the strengths alone decide
    }
    Bond3Result evaluate() const { return bond_law_3d(law.model.pair, false, s, dt, cap, in); }
};

TEST(Sintering3d, LawTensionIsTheNormalSpringAndBreaksAtTheBridgeStrength) {
    LawPair pair;
    const double f_max = bridge_force_limit(pair.s, pair.in.neck);
    pair.in.gap = 0.5 * f_max / kStiffness;  // apart, at rest: F_n = -k gap, on i towards j
    Bond3Result b = pair.evaluate();
    EXPECT_TRUE(b.holds);
    EXPECT_NEAR(b.f_n, -0.5 * f_max, 1e-12 * f_max);
    EXPECT_NEAR(b.force.x, 0.5 * f_max * pair.n.x, 1e-12 * f_max);
    EXPECT_NEAR(b.force.y, 0.5 * f_max * pair.n.y, 1e-12 * f_max);
    EXPECT_NEAR(b.force.z, 0.5 * f_max * pair.n.z, 1e-12 * f_max);
    pair.in.gap = 0.999 * f_max / kStiffness;
    EXPECT_TRUE(pair.evaluate().holds);
    pair.in.gap = 1.001 * f_max / kStiffness;
    EXPECT_FALSE(pair.evaluate().holds);
    // the dashpot c_b = eta sqrt(m* k) against the approach speed
    pair.in.gap = 0.0;
    pair.in.v_rel = scaled(pair.n, 1e-3);
    b = pair.evaluate();
    EXPECT_NEAR(b.f_n, damping_eta(kRestitution) * std::sqrt(0.5 * pp_mass() * kStiffness) * 1e-3, 1e-15);
    // Hertz: the flat punch 2 E* x of the neck (k.stiffness = 4/3 E*)
    ContactCoefficients hertz = pair.law.model.pair;
    hertz.stiffness = 4.0 / 3.0 * 1e8;
    pair.in.v_rel = {0.0, 0.0, 0.0};
    pair.in.gap = 1e-7;
    b = bond_law_3d(hertz, true, pair.s, pair.dt, pair.cap, pair.in);
    EXPECT_NEAR(b.f_n, -2.0 * 1e8 * std::sqrt(pair.in.neck) * 1e-7, 1e-12);
}

TEST(Sintering3d, LawShearIsTheTangentialSpringTurnedIntoThePlane) {
    LawPair pair;
    const Vec3 t = unit(cross(pair.n, {0.0, 0.0, 1.0}));  // a tangent
    const double f_max = bridge_force_limit(pair.s, pair.in.neck);
    // the last step's spring, 0.4 F_max / k long, tilted out of the tangent plane by 0.01 rad (the pair
    // turned): it comes back into the plane with its length
    const Vec3 tilted = unit({t.x + 0.01 * pair.n.x, t.y + 0.01 * pair.n.y, t.z + 0.01 * pair.n.z});
    pair.in.spring = scaled(tilted, 0.4 * f_max / kStiffness);
    Bond3Result b = pair.evaluate();
    EXPECT_TRUE(b.holds);
    EXPECT_NEAR(b.f_t.x, -0.4 * f_max * t.x, 1e-12 * f_max);
    EXPECT_NEAR(b.f_t.y, -0.4 * f_max * t.y, 1e-12 * f_max);
    EXPECT_NEAR(b.f_t.z, -0.4 * f_max * t.z, 1e-12 * f_max);
    EXPECT_NEAR(b.f_t.x * pair.n.x + b.f_t.y * pair.n.y + b.f_t.z * pair.n.z, 0.0, 1e-15 * f_max);
    // the shear strength: F_max apart, plus Coulomb's mu F_n in compression
    pair.in.spring = scaled(t, 0.999 * f_max / kStiffness);
    EXPECT_TRUE(pair.evaluate().holds);
    pair.in.spring = scaled(t, 1.001 * f_max / kStiffness);
    EXPECT_FALSE(pair.evaluate().holds);
    pair.in.touching = true;
    pair.in.contact_f_n = 0.1 * f_max / 0.3;  // mu = 0.3: Coulomb's share 0.1 F_max
    pair.in.spring = scaled(t, 1.099 * f_max / kStiffness);
    EXPECT_TRUE(pair.evaluate().holds);
    pair.in.spring = scaled(t, 1.101 * f_max / kStiffness);
    EXPECT_FALSE(pair.evaluate().holds);
}

TEST(Sintering3d, LawBendingAndTwistingAreTheParallelBondsMoments) {
    LawPair pair;
    const double s = pair.in.neck, x = std::sqrt(s);
    const double k_r = kStiffness * s / 4.0, k_tw = kStiffness * s / 2.0;  // k_n I and k_s J
    const double m_max = pair.s.bridge_strength * kPi * x * x * x / 4.0;
    const double m_tw_max = pair.s.bridge_strength * kPi * x * x * x / 2.0;
    const Vec3 b_axis = unit(cross(pair.n, {1.0, 0.0, 0.0}));  // perpendicular to n
    // bending about b_axis and twisting about n at once: M = -k_r phi_b - k_tw theta n
    pair.in.bend = scaled(b_axis, 0.5 * m_max / k_r);
    pair.in.twist = 0.5 * m_tw_max / k_tw;
    Bond3Result b = pair.evaluate();
    EXPECT_TRUE(b.holds);
    const Vec3 expected{-0.5 * m_max * b_axis.x - 0.5 * m_tw_max * pair.n.x,
                        -0.5 * m_max * b_axis.y - 0.5 * m_tw_max * pair.n.y,
                        -0.5 * m_max * b_axis.z - 0.5 * m_tw_max * pair.n.z};
    EXPECT_NEAR(b.moment.x, expected.x, 1e-12 * m_max);
    EXPECT_NEAR(b.moment.y, expected.y, 1e-12 * m_max);
    EXPECT_NEAR(b.moment.z, expected.z, 1e-12 * m_max);
    // the relative rotation integrates omega_i - omega_j, split by n
    pair.in.bend = {0.0, 0.0, 0.0};
    pair.in.twist = 0.0;
    const Vec3 w = {3.0 * b_axis.x + 2.0 * pair.n.x, 3.0 * b_axis.y + 2.0 * pair.n.y, 3.0 * b_axis.z + 2.0 * pair.n.z};
    pair.in.w_i = w;
    b = pair.evaluate();
    EXPECT_NEAR(b.twist, 2.0 * pair.dt, 1e-15);
    EXPECT_NEAR(b.bend.x, 3.0 * pair.dt * b_axis.x, 1e-15);
    EXPECT_NEAR(b.bend.z, 3.0 * pair.dt * b_axis.z, 1e-15);
    pair.in.w_i = {0.0, 0.0, 0.0};
    // the strengths: M_max in bending, sigma_b pi x^3 / 2 in twisting
    pair.in.bend = scaled(b_axis, 0.999 * m_max / k_r);
    EXPECT_TRUE(pair.evaluate().holds);
    pair.in.bend = scaled(b_axis, 1.001 * m_max / k_r);
    EXPECT_FALSE(pair.evaluate().holds);
    pair.in.bend = {0.0, 0.0, 0.0};
    pair.in.twist = 0.999 * m_tw_max / k_tw;
    EXPECT_TRUE(pair.evaluate().holds);
    pair.in.twist = 1.001 * m_tw_max / k_tw;
    EXPECT_FALSE(pair.evaluate().holds);
}

// ---- Bonded pairs in the DEM ----

// Two PP particles in a slab, along the unit vector n through the slab's middle, pressed together by an
// external force `hold` (N, the solver's gas force) at the overlap that balances it, no gravity; bonded at
// 450 K for 3 ms and then cooled below the softening point (the neck stays).
struct SlabPair {
    Particles p;
    SinteringPart bonds;
    DemSolver dem;
    double dt;
    Vec3 n;
    SlabPair(const SinteringModel& s, Vec3 along, int dimension = 3, double steps_per_collision = 20.0)
        : bonds(s),
          dem(pp_law(), Box{0.1, 0.1, dimension == 3 ? kDepth : 0.0}, s.enduring_time / steps_per_collision, 0.0,
              0.25 * kDiameter, 1),
          dt(s.enduring_time / steps_per_collision), n(unit(along)) {
        const double hold = 1e-5;
        p.dimension = dimension;
        p.resize(2);
        p.set_spheres(0.5 * kDiameter, kDensity);
        const double half = 0.5 * kDiameter - 0.5 * hold / kStiffness;
        const Vec3 c{0.05, 0.05, 0.5 * kDepth};
        for (int k = 0; k < 2; ++k) {
            const double sign = k == 0 ? -1.0 : 1.0;
            p.x[k] = c.x + sign * half * n.x;
            p.y[k] = c.y + sign * half * n.y;
            if (dimension == 3) p.z[k] = c.z + sign * half * n.z;
            p.temperature[k] = 450.0;
        }
        dem.attach_pair_part(bonds);
        dem.add_gas_force(true);
        push(hold);
        dem.initialise(p);
        run(0.003);
        for (std::size_t i = 0; i < 2; ++i) p.temperature[i] = 400.0;
    }
    // an external force along n on the pair: > 0 presses them together, < 0 pulls them apart
    void push(double f) {
        const std::size_t a = index_of(p, 0), b = index_of(p, 1);
        p.gas_fx[a] = f * n.x, p.gas_fx[b] = -f * n.x;
        p.gas_fy[a] = f * n.y, p.gas_fy[b] = -f * n.y;
        if (p.dimension == 3) p.gas_fz[a] = f * n.z, p.gas_fz[b] = -f * n.z;
    }
    double neck() const { return bonds.necks().empty() ? 0.0 : bonds.necks()[0]; }
    void run(double seconds) {
        const auto steps = std::int64_t(std::llround(seconds / dt));
        for (std::int64_t s = 0; s < steps; ++s) dem.step(p);
    }
    std::size_t first() const { return index_of(p, 0); }
    std::size_t second() const { return index_of(p, 1); }
    Vec3 omega(std::size_t i) const { return {p.omega_x[i], p.omega_y[i], p.omega[i]}; }
};

const Vec3 kTilted{0.4, 0.3, 0.6};  // a line of centres out of the x-y plane

TEST(Sintering3d, BondPulledApartBreaksAtTheBridgeStrength) {
    for (const double peak : {1.2, 0.95}) {
        SlabPair pair(melt(1e2), kTilted);
        const double f_max = bridge_force_limit(melt(1e2), pair.neck());
        ASSERT_GT(f_max, 0.0);
        const double ramp = 0.05, hold = peak < 1.0 ? 0.05 : 0.0;
        const auto steps = std::int64_t((ramp + hold) / pair.dt);
        double broke = 0.0;
        for (std::int64_t s = 0; s < steps && broke == 0.0; ++s) {
            const double f = peak * f_max * std::min(1.0, double(s) * pair.dt / ramp);
            pair.push(-f);
            pair.dem.step(pair.p);
            if (pair.bonds.bond_count() == 0) broke = f / f_max;
        }
        std::printf("[ report ] 3-D bond pulled to %.2f F_max along a tilted axis: %s %.5f F_max\n", peak,
                    broke > 0 ? "broke at" : "held,", broke);
        if (peak > 1.0) EXPECT_NEAR(broke, 1.0, 0.01);
        else EXPECT_EQ(broke, 0.0);
    }
}

// Times the half-period of a bonded pair's swing from the sign changes of `signal` (a step's value, sampled
// after it), over four half-periods.
template <class Signal>
double half_period(SlabPair& pair, Signal signal) {
    std::vector<double> crossings;
    double last = signal();
    for (int s = 0; s < 400000 && crossings.size() < 5; ++s) {
        pair.dem.step(pair.p);
        const double v = signal();
        if ((v > 0) != (last > 0)) crossings.push_back((s + 1 - v / (v - last)) * pair.dt);
        last = v;
    }
    EXPECT_EQ(crossings.size(), 5u);
    return crossings.size() == 5 ? (crossings[4] - crossings[0]) / 4.0 : 0.0;
}

// The damped half-period pi / (omega sqrt(1 - zeta^2)) of a spring k on the inertia `inertia`, its dashpot
// eta sqrt(inertia_dashpot k) (zeta = c / (2 sqrt(k inertia))).
double damped_half_period(double k, double inertia, double inertia_dashpot) {
    const double c = damping_eta(kRestitution) * std::sqrt(inertia_dashpot * k);
    const double zeta = c / (2.0 * std::sqrt(k * inertia));
    return kPi / (std::sqrt(k / inertia) * std::sqrt(1.0 - zeta * zeta));
}

// Spun against each other about an axis perpendicular to n (no slip at the contact: no shear), the pair bends
// the bond: k_r = k x^2 / 4 on I* = I / 2. Spun against each other about n, it twists it: k_tw = k x^2 / 2.
TEST(Sintering3d, BondResistsBendingAndTwistingWithTheParallelBondsStiffnesses) {
    const Vec3 n = unit(kTilted);
    const Vec3 b_axis = unit(cross(n, {0.0, 0.0, 1.0}));
    for (const bool twist : {false, true}) {
        SlabPair pair(melt(1e2), kTilted);
        const Vec3 axis = twist ? n : b_axis;
        const std::size_t i = pair.first(), j = pair.second();
        pair.p.omega_x[i] = axis.x, pair.p.omega_y[i] = axis.y, pair.p.omega[i] = axis.z;
        pair.p.omega_x[j] = -axis.x, pair.p.omega_y[j] = -axis.y, pair.p.omega[j] = -axis.z;
        const double s = pair.neck(), i_eff = 0.5 * pair.p.inertia[i];
        const double k = twist ? 0.5 * kStiffness * s : 0.25 * kStiffness * s;
        const double expected = damped_half_period(k, i_eff, i_eff);
        const double measured = half_period(pair, [&] {
            const Vec3 wi = pair.omega(i), wj = pair.omega(j);
            return (wi.x - wj.x) * axis.x + (wi.y - wj.y) * axis.y + (wi.z - wj.z) * axis.z;
        });
        std::printf("[ report ] 3-D bond %s: half-period %.6g s (closed form %.6g s)\n", twist ? "twisted" : "bent",
                    measured, expected);
        EXPECT_NEAR(measured, expected, 0.01 * expected);
        EXPECT_EQ(pair.bonds.bond_count(), 1u);
    }
}

// Sheared: the particles given opposite velocities along a tangent t. The tangential spring pulls the
// contact points back together; the torque r n x F_t spins both particles alike (no bending), so the
// contact points' relative displacement u swings with u'' = -k_t (1/m* + 2 r^2 / I) u, an inertia
// m / 7 for equal PP spheres, and the dashpot eta sqrt(m* k_t).
TEST(Sintering3d, BondResistsShearWithTheTangentialSpring) {
    SlabPair pair(melt(1e2), kTilted, 3, 100.0);  // the shear swing is sqrt(3.5) times faster than a collision
    const Vec3 n = unit(kTilted);
    const Vec3 t = unit(cross(n, {1.0, 0.0, 0.0}));
    const std::size_t i = pair.first(), j = pair.second();
    const double v = 1e-4;  // m/s
    pair.p.vx[i] = v * t.x, pair.p.vy[i] = v * t.y, pair.p.vz[i] = v * t.z;
    pair.p.vx[j] = -v * t.x, pair.p.vy[j] = -v * t.y, pair.p.vz[j] = -v * t.z;
    const double m = pair.p.mass[i];
    const double expected = damped_half_period(kStiffness, m / 7.0, 0.5 * m);
    const double r = pair.p.radius[i];
    const double measured = half_period(pair, [&] {
        // the contact points' relative velocity along t: v_i - v_j + r (w_i + w_j) x n
        const Vec3 ws = {r * (pair.p.omega_x[i] + pair.p.omega_x[j]), r * (pair.p.omega_y[i] + pair.p.omega_y[j]),
                         r * (pair.p.omega[i] + pair.p.omega[j])};
        const Vec3 spin = cross(ws, n);
        return (pair.p.vx[i] - pair.p.vx[j] + spin.x) * t.x + (pair.p.vy[i] - pair.p.vy[j] + spin.y) * t.y +
               (pair.p.vz[i] - pair.p.vz[j] + spin.z) * t.z;
    });
    std::printf("[ report ] 3-D bond sheared: half-period %.6g s (closed form %.6g s)\n", measured, expected);
    EXPECT_NEAR(measured, expected, 0.01 * expected);
    EXPECT_EQ(pair.bonds.bond_count(), 1u);
}

// The 2-D law is the 3-D law in the x-y plane: the same bonded pair in a 2-D bed and in a slab (in its x-y
// mid-plane, far from the front and back walls), driven together and sideways and spinning about z, so that
// the bond is compressed, sheared, bent and pulled (and the line of centres turns), keeps the same forces,
// positions and spins to round-off, and its motion stays in the plane exactly.
TEST(Sintering3d, PairInThePlaneGivesTheTwoDimensionalLaw) {
    const Vec3 along{0.8, 0.6, 0.0};
    SlabPair flat(melt(1e2), along, 2), slab(melt(1e2), along, 3);
    ASSERT_GT(flat.neck(), 0.0);
    ASSERT_EQ(flat.neck(), slab.neck());  // the same growth
    for (SlabPair* pair : {&flat, &slab}) {
        Particles& p = pair->p;
        const std::size_t i = pair->first(), j = pair->second();
        pair->push(0.0);  // free: a held pair turning would be spun up by the holding forces
        p.vx[i] = 0.01, p.vy[i] = 0.004, p.omega[i] = 8.0;
        p.vx[j] = -0.006, p.omega[j] = -3.0;
    }
    double worst_force = 0.0, worst_state = 0.0, scale_force = 0.0;
    bool broke = false;
    for (int s = 0; s < 20000; ++s) {
        flat.dem.step(flat.p);
        slab.dem.step(slab.p);
        for (int id = 0; id < 2; ++id) {
            const std::size_t a = index_of(flat.p, id), b = index_of(slab.p, id);
            const double f = std::hypot(flat.p.fx[a], flat.p.fy[a]);
            scale_force = std::max(scale_force, f);
            worst_force = std::max({worst_force, std::fabs(flat.p.fx[a] - slab.p.fx[b]),
                                    std::fabs(flat.p.fy[a] - slab.p.fy[b]),
                                    std::fabs(flat.p.torque[a] - slab.p.torque[b]) / (0.5 * kDiameter)});
            worst_state = std::max({worst_state, std::fabs(flat.p.x[a] - slab.p.x[b]) / kDiameter,
                                    std::fabs(flat.p.y[a] - slab.p.y[b]) / kDiameter,
                                    std::fabs(flat.p.omega[a] - slab.p.omega[b]) / 8.0});
            ASSERT_EQ(slab.p.z[b], 0.5 * kDepth);
            ASSERT_EQ(slab.p.vz[b], 0.0);
            ASSERT_EQ(slab.p.omega_x[b], 0.0);
            ASSERT_EQ(slab.p.omega_y[b], 0.0);
        }
        ASSERT_EQ(flat.bonds.bond_count(), slab.bonds.bond_count()) << "step " << s;
        broke = broke || flat.bonds.bond_count() == 0;
    }
    std::printf("[ report ] bonded pair in the x-y plane, 2-D vs 3-D over 20000 steps: largest force difference "
                "%.2e of the largest force (torques over r included), positions and spins %.2e of d and "
                "8 rad/s; the bond %s\n",
                worst_force / scale_force, worst_state, broke ? "broke" : "held");
    EXPECT_LT(worst_force, 1e-12 * scale_force);
    EXPECT_LT(worst_state, 1e-12);
}

// ---- A sintering slab ----

// A small reacting slab (2 x 0.4 x 6 cm, 4 mm cells) of 600 PP particles, held 13 K above a softening point
// of 330 K (eta = 100 Pa s there): enduring contacts bond within milliseconds.
Case sintering_slab() {
    Case c;
    c.bed.dimension = 3;
    c.bed.width = 0.02;
    c.bed.height = 0.06;
    c.bed.depth = 0.004;
    c.particles.count = 600;
    c.grid.nx = 5;
    c.grid.ny = 15;
    c.reaction.enabled = true;
    c.reaction.catalyst_mass = 7.0e-9;
    c.reaction.softening_temperature = 330.0;
    c.initial.settle_time = 0.05;  // (bonds form while it settles, and go on forming)
    c.time.step = 1.298e-5;
    c.sintering.enabled = true;
    c.sintering.reference_temperature = 343.0;
    c.sintering.reference_viscosity = 1e2;
    return c;
}

TEST(Sintering3d, SlabBondsAndClosesItsBalances) {
    const Case c = sintering_slab();
    Simulation sim(c, 1);
    sim.run_until(0.05);
    const BedObservations o = sim.observe();
    std::printf("[ report ] sintering slab at 0.05 s: %zu bonds among %zu particles, gas mass imbalance %.2e, "
                "energy imbalance %.2e, largest overlap %.3g d\n",
                sim.sintering()->bond_count(), sim.particles().size(), o.mass_imbalance, o.energy_imbalance,
                o.max_overlap_ratio);
    EXPECT_GT(sim.sintering()->bond_count(), sim.particles().size() / 4);
    EXPECT_LT(std::fabs(o.mass_imbalance), 1e-9);
    EXPECT_LT(std::fabs(o.energy_imbalance), 1e-9);
    EXPECT_LT(o.max_overlap_ratio, 0.05);
    // every bond out of the plane too: some bond's rotation has an x or y part
    double out_of_plane = 0.0;
    for (std::size_t m = 0; m < sim.sintering()->bond_rotations_x().size(); ++m)
        out_of_plane = std::max(out_of_plane, std::fabs(sim.sintering()->bond_rotations_x()[m]));
    EXPECT_GT(out_of_plane, 0.0);
}

TEST(Sintering3d, SlabIsBitIdenticalForOneAndTwoThreadsAndAcrossARestart) {
    const Case c = sintering_slab();
    Simulation one(c, 1), two(c, 2);
    one.run_until(0.02);
    two.run_until(0.02);
    ASSERT_GT(one.sintering()->bond_count(), 0u);
    EXPECT_EQ(state_of(one), state_of(two));
    const std::string at = state_of(one);
    const std::size_t bonds_then = one.sintering()->bond_count();
    one.run_until(0.04);
    EXPECT_NE(one.sintering()->bond_count(), bonds_then);  // the bonds changed after the checkpoint
    Simulation restarted(c, 1);
    StateReader r(at, "the checkpoint");
    restarted.load_state(r);
    restarted.run_until(0.04);
    EXPECT_EQ(state_of(restarted), state_of(one));
}

}  // namespace
}  // namespace hotbed::test
