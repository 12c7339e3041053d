// Growing polymer particles (issue 13, chem/growth.hpp, docs/growth.md) against closed forms: the growth
// integrator alone (a grain of 50 um at a constant rate, with and without deactivation), the steady
// overheating of a catalyst grain at rest (Nu = 2), the mass balance of a growing bed, a packed box whose
// particles grow by 10 % (no energy put in), and a growing bed that is bit-identical for 1 and 2 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "hotbed/chem/growth.hpp"
#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/coupling/heat_transfer.hpp"
#include "hotbed/coupling/particle_energy.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/io/checkpoint.hpp"
#include "hotbed/simulation.hpp"
#include "support/growing_bed.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {
namespace {


constexpr double kGrain = 50e-6;                      // m, catalyst grain
constexpr double kRate = 10.0 / 1e-3 / 3600.0;        // 10 kg polymer per g catalyst per hour, 1/s
constexpr double kHour = 3600.0;

GrowthLaw issue_law(double k_d) { return GrowthLaw{1500.0, 950.0, k_d, 1.0}; }

// Diameter after t (s) at a constant rate from the grain, stepping the growth integrator by dt.
double integrated_diameter(const GrowthLaw& g, double t, double dt) {
    const double w_c = g.catalyst_density * sphere_volume(kGrain);
    double m = 0, age = 0;
    const long steps = std::lround(t / dt);
    for (long s = 0; s < steps; ++s) {
        m += polymer_increment(kRate, w_c, g.deactivation_rate, age, dt);
        age += dt;
    }
    return 2.0 * radius_of_volume(grown_volume(g, w_c, m));
}

// The closed form: V = V_0 (1 + rho_cat / rho_pol k (1 - exp(-k_d t)) / k_d).
double closed_form_diameter(const GrowthLaw& g, double t) {
    const double made = g.deactivation_rate > 0 ? kRate * -std::expm1(-g.deactivation_rate * t) / g.deactivation_rate
                                                : kRate * t;  // kg polymer per kg catalyst
    return kGrain * std::cbrt(1.0 + g.catalyst_density / g.polymer_density * made);
}

TEST(GrowthIntegrator, ConstantRateGivesTheIssuesDiameters) {
    const GrowthLaw g = issue_law(0.0);
    const double expected[][2] = {{600.0, 0.690e-3}, {kHour, 1.254e-3}, {2 * kHour, 1.580e-3}};
    for (const auto& [t, d] : expected) {
        for (const double dt : {1.0, 60.0}) {
            const double got = integrated_diameter(g, t, dt);
            std::printf("[ report ] k_d = 0, t = %.0f s, step %.0f s: d = %.4f mm (issue %.3f mm)\n", t, dt,
                        got * 1e3, d * 1e3);
            EXPECT_NEAR(got, d, 0.005 * d);
            EXPECT_NEAR(got, closed_form_diameter(g, t), 1e-12 * d);
        }
    }
}

TEST(GrowthIntegrator, DeactivationGivesTheIssuesDiameters) {
    const GrowthLaw g = issue_law(1.0 / kHour);
    const double expected[][2] = {{kHour, 1.077e-3}, {2 * kHour, 1.195e-3}};
    for (const auto& [t, d] : expected) {
        for (const double dt : {1.0, 60.0, 900.0}) {  // the exact integral: any step
            const double got = integrated_diameter(g, t, dt);
            std::printf("[ report ] k_d = 1/h, t = %.0f s, step %.0f s: d = %.4f mm (issue %.3f mm)\n", t, dt,
                        got * 1e3, d * 1e3);
            EXPECT_NEAR(got, d, 0.005 * d);
            EXPECT_NEAR(got, closed_form_diameter(g, t), 1e-12 * d);
        }
    }
    EXPECT_DOUBLE_EQ(catalyst_activity(1.0 / kHour, kHour), std::exp(-1.0));
}

TEST(GrowthIntegrator, SphericalEffectivenessFactor) {
    // eta = 3 / phi^2 (phi coth phi - 1): against the formula in long double from phi = 0.05 (its
    // cancellation is then below 1e-15), on both sides of the series and large-phi branches; below, against
    // the series 1 - phi^2/15 + 2 phi^4/315; the limit 3 / phi
    const auto reference = [](long double phi) { return 3.0L / (phi * phi) * (phi / std::tanh(phi) - 1.0L); };
    for (const double phi : {0.05, 0.0999, 0.1001, 0.3, 1.0, 10.0, 19.999, 20.001, 100.0})
        EXPECT_NEAR(sphere_effectiveness(phi), double(reference(phi)), 5e-14) << phi;  // cancellation above 0.1
    for (const double phi : {1e-4, 1e-3, 1e-2})
        EXPECT_NEAR(sphere_effectiveness(phi), 1.0 - phi * phi / 15.0 + 2.0 * std::pow(phi, 4) / 315.0, 1e-15) << phi;
    EXPECT_NEAR(sphere_effectiveness(1.0), 0.939106, 1e-6);  // 3 (coth 1 - 1)
    EXPECT_NEAR(sphere_effectiveness(1e3), 3e-3 * (1.0 - 1e-3), 1e-15);  // 3 / phi (1 - 1 / phi): coth = 1
    // phi = r sqrt(k_v / D), k_v = R / (V C)
    const double r = 0.5e-3, v = sphere_volume(1e-3);
    EXPECT_NEAR(thiele_modulus(r, 2e-9, v, 20.0, 1e-10), r * std::sqrt(2e-9 / (v * 20.0 * 1e-10)), 1e-15);
}

TEST(GrowthIntegrator, HalleyStepFromTheLastRadiusIsTheCubeRootToRoundOff) {
    // The growth stage's radius from the last one (radius_near): against the cube root in long double for
    // volumes that moved by e = 1e-14 ... 1e-5 (the step's limit) either way, from 50 um to 2 mm; its error
    // (2/81) e^3 is then below 3e-17, so what is left is the double arithmetic's: a few ulp. Just beyond the
    // limit the step is flagged (radius_step_exact), where (2/81) e^3 is still no more than round-off, and
    // the flag holds where the error would show: e = 1e-3 gives (2/81) 1e-9.
    for (const double r0 : {25e-6, 0.2e-3, 1e-3}) {
        const double v0 = 4.0 / 3.0 * kPi * r0 * r0 * r0;
        for (const double e : {1e-14, 1e-10, 1e-8, 1e-6, 9.9e-6, -1e-8, -9.9e-6}) {
            const double v = v0 * (1.0 + e);
            ASSERT_TRUE(radius_step_exact(v, r0)) << r0 << " " << e;
            const long double exact = std::cbrt((long double)v * 3.0L / (4.0L * 3.14159265358979323846264338327950288L));
            EXPECT_NEAR(radius_near(v, r0), double(exact), 4e-16 * r0) << r0 << " " << e;
            EXPECT_NEAR(radius_near(v, r0), radius_of_volume(v), 4e-16 * r0) << r0 << " " << e;
        }
        for (const double e : {1.1e-5, -1.1e-5, 1e-3}) EXPECT_FALSE(radius_step_exact(v0 * (1.0 + e), r0)) << e;
        const double v = v0 * 1.001;  // outside the limit: the step's error is the closed form (2/81) e^3
        EXPECT_NEAR(radius_of_volume(v) - radius_near(v, r0), 2.0 / 81.0 * 1e-9 * r0, 0.01 * 2.0 / 81.0 * 1e-9 * r0);
    }
}

TEST(GrowthEnergy, CatalystGrainAtRestSettlesAtTheClosedFormOverheating) {
    // A 50 um grain of catalyst (growth off, diameter fixed) at rest in gas held at T_g: Nu = 2, the rate
    // 10 kg/g/h held (E = 0): dT = (-dH) R rho_cat d^2 / (12 lambda_g) = 89.3 K. Through the run's functions:
    // the Ranz-Marshall conductance (Eqs. 3-4), the Arrhenius heat (Eq. 5) and the Eq. (7) step.
    const double lambda = 0.035, dh = 3.6e6, rho_cat = 1500.0, t_gas = 363.0, pressure = 2.1e6;
    const RanzMarshallGas gas = ranz_marshall_gas(20.44, 1e-5, 1.8e3, lambda);
    const double hs = ranz_marshall_conductance(gas, ranz_marshall_particle(gas, kGrain), 0.0);
    EXPECT_NEAR(hs, 2.0 * lambda * kPi * kGrain, 1e-12 * hs);  // Nu = 2
    const ArrheniusHeat heat = arrhenius_heat(kRate / pressure, 0.0, pressure, dh);
    const double w_c = rho_cat * sphere_volume(kGrain);
    const double mc = w_c * 2.3e3;
    double t = t_gas;
    const double dt = 1e-3;  // s; the grain's time constant m c / (h S) is 0.02 s
    for (int s = 0; s < 4000; ++s) t = particle_heat_step(t, t_gas, hs, heat(t, w_c), mc, dt).temperature;
    const double closed = dh * kRate * rho_cat * kGrain * kGrain / (12.0 * lambda);
    std::printf("[ report ] 50 um grain at rest: dT = %.3f K (closed form %.3f K, issue 89.3 K)\n", t - t_gas, closed);
    EXPECT_NEAR(closed, 89.3, 0.01 * 89.3);
    EXPECT_NEAR(t - t_gas, closed, 1e-9 * closed);
}

double bed_mass(const Particles& p) {
    double m = 0;
    for (const double v : p.mass) m += v;
    return m;
}

TEST(GrowingBed, MassBalanceClosesAndTheParticlesGrow) {
    const Case c = growing_bed();
    Simulation sim(c, 1);
    const double m0 = bed_mass(sim.particles());
    double d0 = 0;
    for (const double r : sim.particles().radius) d0 += 2 * r;
    d0 /= double(c.particles.count);
    sim.run_until(0.05);
    const double m1 = bed_mass(sim.particles());
    double d1 = 0;
    for (const double r : sim.particles().radius) d1 += 2 * r;
    d1 /= double(c.particles.count);
    const double made = sim.energy_totals().polymer;
    const BedObservations o = sim.observe();
    std::printf("[ report ] growing bed 0.05 s (growth clock x%.0f): polymer %.4e kg, bed mass change %.4e kg "
                "(difference %.2e), mean diameter %.5f -> %.5f mm, energy imbalance %.2e, overlap %.2e d\n",
                c.growth.time_scale, made, m1 - m0, m1 - m0 - made, d0 * 1e3, d1 * 1e3, o.energy_imbalance,
                o.max_overlap_ratio);
    EXPECT_GT(made, 0.0);
    EXPECT_NEAR(m1 - m0, made, 1e-12 * m1);  // to round-off of the sums
    EXPECT_GT(d1, d0);
    expect_sizes_follow_the_polymer(sim);
    EXPECT_LT(std::fabs(o.energy_imbalance), 0.005);
    EXPECT_LT(o.max_overlap_ratio, 0.01);
}

TEST(GrowingBed, TwoDimensionalGrowthWithoutADepthIsRefusedNamingTheKey) {
    // In 2-D, bed.depth = 0 means the largest diameter at the start: the first growth update outgrows it.
    // Refused before the run, naming the file, the line of growth.enabled and bed.depth; with a depth it runs.
    const std::string text = "[bed]\nwidth = 0.02\nheight = 0.08\n[particles]\ncount = 600\n[grid]\nnx = 5\n"
                             "ny = 20\n[reaction]\nenabled = true\ncatalyst_mass = 7e-10\n[growth]\nenabled = true\n";
    try {
        parse_case_string(text, "cases/flat.toml");
        ADD_FAILURE() << "2-D growth without bed.depth was accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("cases/flat.toml:13:", 0), 0u) << what;
        EXPECT_NE(what.find("bed.depth"), std::string::npos) << what;
    }
    const Case c = parse_case_string(text, "cases/flat.toml", {"bed.depth=1.2e-3"});
    EXPECT_EQ(c.bed.depth, 1.2e-3);
}

TEST(GrowingBed, BitIdenticalOnOneAndTwoThreads) {
    Case c = growing_bed();
    c.growth.effectiveness = "thiele";
    c.growth.monomer_diffusivity = 1e-11;
    Simulation one(c, 1), two(c, 2);
    one.run_until(0.02);
    two.run_until(0.02);
    expect_same_particles(one, two);
}

TEST(GrowingBox, PackedParticlesGrowTenPercentWithoutBeingLaunched) {
    // A settled box of 300 particles of two sizes (0.8 and 1.2 mm: a random packing, no rows that jam
    // across the box) without gas, at Table 1's step (the runs'), whose particles all grow by 10 % in
    // diameter over 4 s, in increments every 10 steps as the energy step makes them; the DEM is told after
    // each. The bed must rise quasi-statically: kinetic energy below 10 times the settled bed's (its largest
    // over 0.2 s at rest), overlaps below 1 % of d.
    Case c;
    c.particles.count = 300;
    c.bed.width = 0.02;
    c.bed.height = 0.05;
    c.gas.enabled = false;
    c.particles.size_distribution = "discrete";
    c.particles.diameters = {0.8e-3, 1.2e-3};
    c.particles.fractions = {0.5, 0.5};
    c.time.step = 1.298e-5;
    c.initial.settle_time = 0.6;
    Simulation sim(c, 1);
    Particles p = sim.particles();
    const double dt = sim.dt(), skin = c.particles.neighbour_skin * largest_diameter(c);
    DemSolver dem(contact_model_for(c), Box{c.bed.width, c.bed.height, 0.0}, dt, kGravity, skin, 1);
    dem.initialise(p);
    double settled = 0;
    for (int s = 0; s < int(0.2 / dt); ++s) {
        dem.step(p);
        settled = std::max(settled, kinetic_energy(p));
    }
    std::vector<double> start_radius(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) start_radius[std::size_t(p.id[k])] = p.radius[k];
    const int grow_steps = 10 * int(0.4 / dt);  // about 4 s, a whole number of increments
    double worst_ke = 0, worst_overlap = 0;
    const long rebuilds0 = long(dem.rebuild_count());
    for (int s = 1; s <= grow_steps + int(0.1 / dt); ++s) {
        if (s % 10 == 0 && s <= grow_steps) {
            const double f = 1.0 + 0.1 * double(s) / grow_steps;
            double grown = 0;
            for (std::size_t k = 0; k < p.size(); ++k) {
                const double r = start_radius[std::size_t(p.id[k])] * f;
                grown = std::max(grown, r - p.radius[k]);
                p.set_sphere(k, r, c.particles.density);
            }
            dem.sizes_changed(p, grown);
        }
        dem.step(p);
        worst_ke = std::max(worst_ke, kinetic_energy(p));
        worst_overlap = std::max(worst_overlap, dem.stats().max_overlap_ratio);
    }
    std::printf("[ report ] growing box (0.8/1.2 mm, +10 %% over 4 s): KE max %.3g J (settled %.3g J, ratio %.2f), "
                "overlap max %.2e d, %ld rebuilds while growing\n",
                worst_ke, settled, worst_ke / settled, worst_overlap, long(dem.rebuild_count()) - rebuilds0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        ASSERT_NEAR(p.radius[k], 1.1 * start_radius[std::size_t(p.id[k])], 1e-15);
        EXPECT_GE(p.y[k], 0.99 * p.radius[k]);  // inside the box
        EXPECT_LE(p.x[k], c.bed.width - 0.99 * p.radius[k]);
    }
    EXPECT_LT(worst_ke, 10.0 * settled);
    EXPECT_LT(worst_overlap, 0.01);
}

TEST(GrowingBed, RestartIsBitIdenticalAndTheColumnsAreWritten) {
    // Through the binary, as tests/verification/restart_test.cpp: a run of 0.04 s straight and one of 0.02 s
    // restarted to 0.04 s give the same timeseries.csv (with the population's columns) and final state.
    std::string ts;
    expect_restart_matches_straight_run(growing_bed_run_arguments(667), "hotbed_growth", ts);
    const std::string header = ts.substr(0, ts.find('\n'));
    EXPECT_NE(header.find(",particle_count,bed_mass,mean_diameter,sauter_diameter,polymer_produced,polymer_withdrawn"),
              std::string::npos)
        << header;
}

}  // namespace
}  // namespace hotbed::test
