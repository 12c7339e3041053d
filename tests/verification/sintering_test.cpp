// Verification of sintering (dem/sintering.hpp; issue 15) against closed forms: Frenkel's neck growth in a
// pair held in contact above the softening point (and none below it), a bond pulled apart breaking at its
// strength F_max = sigma_b pi x^2 (and holding below it), a bonded pair set spinning and colliding never
// gaining energy (the bond's elastic energy counted), and beds: bit-identical with sintering on and off below
// the softening point, across a restart with bonds, and for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hotbed/analysis/agglomerates.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/simulation.hpp"
#include "support/dem_fixtures.hpp"
#include "support/simulation_state.hpp"

namespace hotbed::test {
namespace {

constexpr double kSoftening = 430.0;  // K
constexpr double kGamma = 0.03;       // N/m

SinteringModel melt(double viscosity) {
    SinteringModel s;
    s.reference_viscosity = viscosity;
    s.reference_temperature = 450.0;
    s.activation_energy = 4.0e4;
    s.softening_temperature = kSoftening;
    s.surface_tension = kGamma;
    s.bridge_strength = 1.0e5;
    s.bridge_length = 0.05 * kDiameter;
    s.neck_cap = 0.3;
    s.enduring_time = contact_duration(kRestitution, 0.5 * pp_mass(), kStiffness);
    return s;
}

// Two PP particles of radius a = 0.5 mm side by side, pressed together by an external force `hold` (N, the
// solver's gas force) at the overlap that balances it, at rest, no gravity.
struct HeldPair {
    Particles p;
    SinteringPart bonds;
    DemSolver dem;
    double dt;
    HeldPair(const SinteringModel& s, double temperature, double hold = 1e-5)
        : p(particles_at({{0.05 - 0.5 * kDiameter + 0.5 * hold / kStiffness, 0.05, 0.0, 0.0},
                          {0.05 + 0.5 * kDiameter - 0.5 * hold / kStiffness, 0.05, 0.0, 0.0}})),
          bonds(s),
          dem(pp_law(), Box{0.1, 0.1}, s.enduring_time / 20.0, 0.0, 0.25 * kDiameter, 1),
          dt(s.enduring_time / 20.0) {
        dem.attach_pair_part(bonds);
        dem.add_gas_force(true);
        for (std::size_t i = 0; i < 2; ++i) p.temperature[i] = temperature;
        push(hold);
        dem.initialise(p);
    }
    // an external force along x on the pair: > 0 presses them together, < 0 pulls them apart
    void push(double f) {
        const std::size_t left = index_of(p, 0), right = index_of(p, 1);
        p.gas_fx[left] = f;
        p.gas_fx[right] = -f;
    }
    double neck() const { return bonds.necks().empty() ? 0.0 : bonds.necks()[0]; }
    void run(double seconds) {
        const auto steps = std::int64_t(std::llround(seconds / dt));
        for (std::int64_t s = 0; s < steps; ++s) dem.step(p);
    }
};

TEST(Sintering, FrenkelNeckInAHeldPair) {
    const double a = 0.5 * kDiameter;
    // The DEM pair at 1e4 Pa s: x/a = 0.1 after 1.11 s.
    HeldPair pair(melt(1e4), 450.0);
    pair.run(1.11);
    const double expected = std::sqrt(3.0 * kGamma * 1.11 / (2.0 * 1e4 * a));
    const double x_over_a = std::sqrt(pair.neck()) / a;
    std::printf("[ report ] Frenkel, eta 1e4 Pa s, 1.11 s: x/a = %.5f (closed form %.5f, error %.2e)\n", x_over_a,
                expected, x_over_a / expected - 1.0);
    EXPECT_NEAR(x_over_a, expected, 0.01 * expected);
    EXPECT_NEAR(x_over_a, 0.1, 0.001);
    // The neck alone at 1e6 Pa s (a held pair's neck grows on its own): x/a = 0.1 after 111 s; then capped.
    const SinteringModel slow = melt(1e6);
    double s = 0.0;
    const double step = 1e-3;
    for (int k = 0; k < 111000; ++k) s = grown_neck(slow, s, a, 450.0, step);
    std::printf("[ report ] Frenkel, eta 1e6 Pa s, 111 s: x/a = %.5f\n", std::sqrt(s) / a);
    EXPECT_NEAR(std::sqrt(s) / a, 0.1, 0.001);
    for (int k = 0; k < 2000000; ++k) s = grown_neck(slow, s, a, 450.0, step);
    EXPECT_DOUBLE_EQ(std::sqrt(s) / a, 0.3);  // the cap
    // Arrhenius: the viscosity at the reference temperature is the reference, lower above it.
    EXPECT_DOUBLE_EQ(melt_viscosity(slow, 450.0), 1e6);
    EXPECT_LT(melt_viscosity(slow, 470.0), 1e6);
}

TEST(Sintering, NoNeckBelowTheSofteningPointAndItPersists) {
    HeldPair cold(melt(1e2), kSoftening - 1.0);
    cold.run(0.01);
    EXPECT_EQ(cold.neck(), 0.0);
    EXPECT_EQ(cold.bonds.bond_count(), 0u);
    HeldPair hot(melt(1e2), 450.0);
    hot.run(0.003);
    const double grown = hot.neck();
    EXPECT_GT(grown, 0.0);
    for (std::size_t i = 0; i < 2; ++i) hot.p.temperature[i] = kSoftening - 1.0;
    hot.run(0.01);
    EXPECT_EQ(hot.neck(), grown);  // cooled: it neither grows nor goes
}

// A pair bonded at 450 K, cooled below the softening point (the neck stays), then pulled apart by a force
// that ramps from 0 to `peak` times F_max over `ramp` s and is held there for `hold` s. Returns the pull
// (over F_max) at which the bond broke, or 0 if it held.
double pull_apart(double peak, double ramp, double hold) {
    HeldPair pair(melt(1e2), 450.0);
    pair.run(0.003);
    for (std::size_t i = 0; i < 2; ++i) pair.p.temperature[i] = 400.0;
    const double f_max = bridge_force_limit(melt(1e2), pair.neck());
    EXPECT_GT(f_max, 0.0);
    const auto steps = std::int64_t((ramp + hold) / pair.dt);
    for (std::int64_t s = 0; s < steps; ++s) {
        const double f = peak * f_max * std::min(1.0, double(s) * pair.dt / ramp);
        pair.push(-f);
        pair.dem.step(pair.p);
        if (pair.bonds.bond_count() == 0) return f / f_max;
    }
    return 0.0;
}

TEST(Sintering, BondBreaksAtTheBridgeStrength) {
    const double broke = pull_apart(1.2, 0.05, 0.0);
    std::printf("[ report ] bond pulled apart: broke at %.5f F_max\n", broke);
    EXPECT_NEAR(broke, 1.0, 0.01);
}

TEST(Sintering, BondBelowTheBridgeStrengthHolds) { EXPECT_EQ(pull_apart(0.95, 0.05, 0.05), 0.0); }

// A bonded pair, cooled, its particles set spinning against each other (omega_0 and -omega_0: no slip at the
// contact, so no shear, only the bond's bending): the relative rotation oscillates as a damped spring of
// stiffness k_r = k x^2 / 4 on the pair's effective inertia, omega_r = sqrt(k_r / I*), damped by the dashpot
// ratio zeta = eta / 2 of the linear part. Its half-period, timed between the sign changes of
// omega_1 - omega_2, matches pi / (omega_r sqrt(1 - zeta^2)) within 1 %, and the bond holds.
TEST(Sintering, BondResistsRollingAsABendingSpring) {
    HeldPair pair(melt(1e2), 450.0);
    pair.run(0.003);
    for (std::size_t i = 0; i < 2; ++i) pair.p.temperature[i] = 400.0;
    const std::size_t left = index_of(pair.p, 0), right = index_of(pair.p, 1);
    pair.p.omega[left] = 1.0;
    pair.p.omega[right] = -1.0;
    const double neck = pair.neck(), inertia = pair.p.inertia[left];
    const double k_r = 0.25 * kStiffness * neck, i_eff = 0.5 * inertia;
    const double zeta = 0.5 * damping_eta(kRestitution);
    const double half_period = kPi / (std::sqrt(k_r / i_eff) * std::sqrt(1.0 - zeta * zeta));
    std::vector<double> crossings;
    double last = 2.0;
    for (int s = 0; s < 200000 && crossings.size() < 5; ++s) {
        pair.dem.step(pair.p);
        const double dw = pair.p.omega[left] - pair.p.omega[right];
        if ((dw > 0) != (last > 0) && s > 0) {
            // the step's time, less the fraction of the step past the zero (linear between the two samples)
            crossings.push_back((s + 1 - dw / (dw - last)) * pair.dt);
        }
        last = dw;
    }
    ASSERT_EQ(crossings.size(), 5u);
    const double measured = (crossings[4] - crossings[0]) / 4.0;
    std::printf("[ report ] bonded pair counter-spinning: half-period %.6g s (closed form %.6g s), k_r %.4g N m\n",
                measured, half_period, k_r);
    EXPECT_NEAR(measured, half_period, 0.01 * half_period);
    EXPECT_EQ(pair.bonds.bond_count(), 1u);
    EXPECT_LT(std::fabs(pair.p.omega[left]), 0.5);  // damped
}

// A bonded pair, cooled, set spinning and driven together at `speed` (m/s each) and sideways: its energy
// (kinetic, rotational, the normal spring's in contact and in the bond's tension, the tangential spring's)
// may only fall. Returns the largest rise over the lowest energy so far, relative to the start.
double energy_rise(double speed, double spin, bool expect_break) {
    HeldPair pair(melt(1e2), 450.0);
    pair.run(0.003);
    for (std::size_t i = 0; i < 2; ++i) pair.p.temperature[i] = 400.0;
    pair.push(0.0);
    const std::size_t left = index_of(pair.p, 0), right = index_of(pair.p, 1);
    // spin one, drive them together and sideways (a collision within the bond)
    pair.p.omega[left] = spin;
    pair.p.vx[left] = speed, pair.p.vy[left] = 0.3 * speed;
    pair.p.vx[right] = -speed;
    const PpLaw law = pp_law();
    auto energy = [&] {
        const Particles& p = pair.p;
        double e = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + 0.5 * p.inertia[i] * p.omega[i] * p.omega[i];
        const double d = std::hypot(p.x[1] - p.x[0], p.y[1] - p.y[0]), overlap = kDiameter - d;
        const bool bonded = pair.bonds.bond_count() > 0;
        if (bonded || overlap > 0) e += 0.5 * law.stiffness * overlap * overlap;  // the bond's, or the contact's
        const double xi = pair.dem.springs().empty() ? 0.0 : pair.dem.springs()[0];
        e += 0.5 * law.stiffness * xi * xi;
        if (bonded) {  // the bond's bending spring, k_r = k x^2 / 4
            const double phi = pair.bonds.bond_rotations()[0];
            e += 0.5 * 0.25 * law.stiffness * pair.bonds.necks()[0] * phi * phi;
        }
        return e;
    };
    const double e0 = energy();
    double lowest = e0, worst = 0.0;
    bool broke = false;
    for (int s = 0; s < 40000; ++s) {
        pair.dem.step(pair.p);
        const double e = energy();
        worst = std::max(worst, (e - lowest) / e0);
        lowest = std::min(lowest, e);
        broke = broke || pair.bonds.bond_count() == 0;
    }
    std::printf("[ report ] bonded pair spinning at %.0f rad/s, driven at %.2g m/s: energy %.4g -> %.4g J, largest rise %.2e of the start, "
                "%s\n", spin, speed, e0, energy(), worst, broke ? "the bond broke" : "the bond held");
    EXPECT_EQ(broke, expect_break);
    EXPECT_LT(energy(), e0);
    return worst;
}

TEST(Sintering, BondedSpinningCollidingPairNeverGainsEnergy) {
    // (40 rad/s bends the young neck beyond M_max = sigma_b pi x^3 / 4; 10 rad/s does not)
    EXPECT_LT(energy_rise(0.01, 10.0, false), 1e-9);  // the bond holds through the collision
    EXPECT_LT(energy_rise(0.1, 40.0, true), 1e-9);    // the rebound tears it
}

// A small bed of 600 PP particles, particles only, settling from its lattice.
Case small_bed() {
    Case c;
    c.bed.width = 0.03;
    c.bed.height = 0.1;
    c.particles.count = 600;
    c.gas.enabled = false;
    c.time.step = 1.298e-5;
    c.reaction.softening_temperature = kSoftening;
    c.sintering.reference_temperature = 450.0;
    c.sintering.reference_viscosity = 1e2;
    return c;
}

TEST(Sintering, BedBelowTheSofteningPointIsBitIdenticalOnAndOff) {
    Case c = small_bed();  // the particles at 343 K
    Simulation off(c, 1);
    c.sintering.enabled = true;
    Simulation on(c, 1);
    off.run_until(0.05);
    on.run_until(0.05);
    EXPECT_EQ(on.sintering()->bond_count(), 0u);
    EXPECT_EQ(on.particles().x, off.particles().x);
    EXPECT_EQ(on.particles().y, off.particles().y);
    EXPECT_EQ(on.particles().omega, off.particles().omega);
}

// The bed above the softening point: softening at 330 K, the particles at 343 K.
Case sintering_bed() {
    Case c = small_bed();
    c.sintering.enabled = true;
    c.reaction.softening_temperature = 330.0;
    c.sintering.reference_temperature = 343.0;
    return c;
}

TEST(Sintering, RestartWithBondsIsBitIdentical) {
    const Case c = sintering_bed();
    Simulation straight(c, 1);
    straight.run_until(0.03);
    const std::string at_half = state_of(straight);
    const std::size_t bonds_half = straight.sintering()->bond_count();
    EXPECT_GT(bonds_half, 0u);
    straight.run_until(0.06);
    Simulation restarted(c, 1);
    StateReader r(at_half, "the checkpoint");
    restarted.load_state(r);
    restarted.run_until(0.06);
    std::printf("[ report ] sintering bed: %zu bonds at 0.03 s, %zu at 0.06 s\n", bonds_half,
                straight.sintering()->bond_count());
    EXPECT_GT(straight.sintering()->bond_count(), 0u);
    EXPECT_EQ(state_of(restarted), state_of(straight));
}

// A bed settling above its softening point at the paper's step (3.6 steps per collision): its particles rest
// on others in enduring contacts, so the bed bonds into one agglomerate of all but a few rattlers (at most
// 1 %: particles caged without a lasting contact). (With the
// bond's shear spring as stiff as the contact's, the bonded cluster's gear-like rotation was unstable at
// this step: the bonds kept tearing and clusters stayed below ~15 particles.)
TEST(Sintering, SettledBedAboveTheSofteningPointBondsIntoOneAgglomerate) {
    const Case c = sintering_bed();
    Simulation sim(c, 1);
    sim.run_until(0.15);
    const Particles& p = sim.particles();
    std::vector<std::int32_t> scratch;
    const AgglomerateStatistics a =
        find_agglomerates({sim.dem().pair_row_starts(), sim.dem().pair_partners(), sim.sintering()->necks()},
                          {p.mass, p.x, p.y, p.radius, p.id}, c.bed.width, scratch);
    double kinetic = 0.0, potential_scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        kinetic += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
        potential_scale += p.mass[i] * kGravity * p.radius[i];
    }
    std::printf("[ report ] settled sintering bed at 0.15 s: %zu bonds, %zu agglomerates, the largest of %zu "
                "particles; kinetic energy %.3g of m g r summed\n", a.bonds, a.agglomerates, a.largest_particles,
                kinetic / potential_scale);
    EXPECT_GE(double(a.largest_particles), 0.99 * double(p.size()));
    EXPECT_EQ(a.spanning, 1u);
    EXPECT_LT(kinetic, 1e-3 * potential_scale);  // at rest: the bonds put no energy into it
}

TEST(Sintering, BedIsBitIdenticalForOneAndTwoThreads) {
    const Case c = sintering_bed();
    Simulation one(c, 1), two(c, 2);
    one.run_until(0.03);
    two.run_until(0.03);
    EXPECT_GT(one.sintering()->bond_count(), 0u);
    EXPECT_EQ(one.particles().x, two.particles().x);
    EXPECT_EQ(one.particles().y, two.particles().y);
    EXPECT_EQ(one.particles().omega, two.particles().omega);
    const std::vector<double> a(one.sintering()->necks().begin(), one.sintering()->necks().end()),
        b(two.sintering()->necks().begin(), two.sintering()->necks().end());
    EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace hotbed::test
