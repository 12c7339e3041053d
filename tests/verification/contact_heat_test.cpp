// Verification of the heat part of the contact model (dem/contact_heat.hpp, issue 14) against closed forms:
// two spheres at a fixed contact radius, the conductance's independence of the simulated spring (static and
// impact), a chain between walls, a simple-cubic block, the gas lens's integral, and the energy bookkeeping
// (conduction between particles sums to zero; a hotter wall's heat is what the bed stores).
#include <gtest/gtest.h>

#include "support/heat_beds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>

#include "hotbed/core/derived.hpp"
#include "hotbed/dem/contact_heat.hpp"
#include "hotbed/simulation.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

ContactModel linear_model(double stiffness, double restitution = 0.9) {
    ContactModel m;
    m.normal = NormalModel::linear;
    m.pair.stiffness = m.pair.tangential_stiffness = stiffness;
    m.pair.damping = damping_eta(restitution);
    m.pair.friction = 0.3;
    m.wall = m.pair;
    m.front_back = m.pair;
    return m;
}

// The settings of a conduction run: particles of conductivity k_p, the paper's soft spring (or another)
// corrected to a real modulus (PP, 1.5 GPa, nu 0.4; steel walls).
ContactHeatSettings conduction_settings(const ContactModel& model, double kp, double cp) {
    ContactHeatSettings s;
    s.conduction = true;
    s.particle_conductivity = kp;
    s.wall_conductivity = 16.0;
    s.specific_heat = cp;
    s.pair = {model.normal, model.pair.stiffness, effective_modulus(1.5e9, 0.4, 1.5e9, 0.4)};
    s.wall = {model.normal, model.wall.stiffness, effective_modulus(1.5e9, 0.4, 2.0e11, 0.3)};
    return s;
}

double total_heat(const Particles& p, double cp) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * cp * p.temperature[i];
    return e;
}

TEST(ContactHeat, CubeRootAndImpactRadiusMatchTheirLibraryForms) {
    for (const double x : {1e-30, 3.7e-19, 0.125, 1.0, 2.0, 27.0, 9.9e20}) EXPECT_NEAR(cube_root(x), std::cbrt(x), 4e-16 * std::cbrt(x));
    // the impact radius's one power against the two of the closed forms
    const ConductionContact c{NormalModel::linear, 800.0, effective_modulus(1.5e9, 0.4, 1.5e9, 0.4)};
    const double m = 1.75e-7, r = 2.5e-4, overlap = 1e-6, v_n = 0.3;
    const SimulatedImpact s = simulated_impact(c.normal, c.stiffness, overlap, v_n, m, r);
    const double expected = std::sqrt(r * hertz_max_overlap(m, r, c.real_modulus, s.v0) * overlap / s.max_overlap) *
                            hertz_contact_duration(m, r, c.real_modulus, s.v0) / s.duration;
    EXPECT_NEAR(corrected_contact_radius(c, overlap, v_n, m, r, 0.0), expected, 1e-12 * expected);
}

TEST(ContactHeat, InverseRootsReachRoundOff) {
    // the pair kernel's x^(-1/3) and x^(-1/20) (no division, no libm) over float's range
    for (double x = 1.1e-30; x < 1e30; x *= 1.37) {
        EXPECT_NEAR((inverse_root<3, 5>(x, 1e-30, 1e30)) * std::cbrt(x), 1.0, 4e-15) << x;
        EXPECT_NEAR((inverse_root<20, 7>(x, 1e-30, 1e30)) * std::pow(x, 0.05), 1.0, 4e-15) << x;
    }
}

TEST(ContactHeat, VectorizedLogMatchesTheLibrary) {
    // the lens pass's ln x (no libm): absolute error against std::log over double's range
    double worst = 0;
    for (double x = 1.3e-300; x < 1e300; x *= 1.0137) {
        const double err = std::fabs(log_positive(x, 1e-300, 1e300) - std::log(x)) / std::max(1.0, std::fabs(std::log(x)));
        worst = std::max(worst, err);
    }
    for (double x = 0.5; x < 2.0; x += 1.1e-4) worst = std::max(worst, std::fabs(log_positive(x, 1e-300, 1e300) - std::log(x)));
    std::printf("[ report ] log_positive: largest error %.2g (absolute, relative above e)\n", worst);
    EXPECT_LT(worst, 4e-16);
}

// The pass over the pairs computes the gas lens without a branch (vectorized), alone or inside the contact
// kernel; both must give the lens of gas_lens_pair_conductance, the numbered closed form, at every distance:
// overlapping, touching, apart, beyond the lens; equal and unequal spheres.
TEST(ContactHeat, LensPassEqualsTheClosedForm) {
    const double kg = 0.03, f = 0.2;
    for (const double s : {1e-5, 2e-3})  // a cut-off within the lens, and one above the centre distance
    for (const double r2 : {0.5e-3, 0.35e-3}) {
        const double r1 = 0.5e-3, r_lens = 2.0 * r1 * r2 / (r1 + r2);
        double worst = 0, largest = 0;
        for (double gap = -0.08 * r_lens; gap < 0.45 * r_lens; gap += 0.0013 * r_lens) {
            Particles p;
            p.resize(2);
            p.set_spheres(r1, 900.0);
            p.radius[1] = r2;
            p.mass[1] = 900.0 * 4.0 / 3.0 * kPi * r2 * r2 * r2;
            p.inertia[1] = 0.4 * p.mass[1] * r2 * r2;
            const double d = r1 + r2 + gap;
            p.x = {0.005 - 0.5 * d, 0.005 + 0.5 * d};
            p.y = {0.005, 0.005};
            p.temperature = {350.0, 340.0};
            const ContactModel model = linear_model(800.0);
            DemSolver dem(model, Box{0.01, 0.01}, 1e-6, 0.0, 0.3e-3, 1);
            dem.initialise(p);
            ContactHeatSettings settings = conduction_settings(model, 0.2, 1670.0);
            settings.conduction = false;
            settings.gas_lens = true;
            settings.gas_conductivity = kg, settings.lens_thickness = f, settings.min_gap = s;
            ContactHeat heat(settings, dem);
            heat.step(p, dem, 1e-6);
            ASSERT_EQ(heat.pair_conductance().size(), 1u);
            const double expected = gas_lens_pair_conductance(r_lens, d, kg, f, s);
            worst = std::max(worst, std::fabs(heat.pair_conductance()[0] - expected));
            largest = std::max(largest, expected);
            // with contact conduction the kernel adds the lens itself: contact + lens, the same lens
            settings.conduction = true;
            ContactHeat both(settings, dem);
            both.step(p, dem, 1e-6);
            settings.gas_lens = false;
            ContactHeat contact(settings, dem);
            contact.step(p, dem, 1e-6);
            worst = std::max(worst, std::fabs(both.pair_conductance()[0] - contact.pair_conductance()[0] - expected));
        }
        std::printf("[ report ] lens pass, radii %.2g and %.2g mm, S = %.2g m: largest difference %.2g of "
                    "%.4g W/K\n",
                    1e3 * r1, 1e3 * r2, s, worst, largest);
        ASSERT_GT(largest, 0.0);
        EXPECT_LT(worst, 1e-13 * largest);
    }
}

TEST(ContactHeat, TwoSpheresAtAFixedRadiusRelaxWithTheClosedFormTime) {
    // R = 1 mm, k = 0.4 W/m/K, rho = 950 kg/m^3, c = 2000 J/kg/K, a = 50 um: H = 2 a k = 4.0e-5 W/K and
    // the difference decays as exp(-t/tau), tau = m c / (2 H) = 99.5 s (issue 14).
    const double r = 1e-3, kp = 0.4, cp = 2000.0, a = 50e-6;
    EXPECT_NEAR(contact_conductance(a, kp, kp), 4.0e-5, 1e-15);
    Particles p;
    p.resize(2);
    p.set_spheres(r, 950.0);
    p.x = {0.05 - r + 1e-9, 0.05 + r - 1e-9};
    p.y = {0.05, 0.05};
    p.temperature = {350.0, 340.0};
    DemSolver dem(linear_model(800.0), Box{0.1, 0.1}, 1e-5, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeatSettings s = conduction_settings(dem.model(), kp, cp);
    s.contact_radius = a;
    ContactHeat heat(s, dem);
    const double tau = p.mass[0] * cp / (2.0 * 4.0e-5);
    EXPECT_NEAR(tau, 99.5, 0.05);
    const double before = total_heat(p, cp), dt = 0.01, t_end = 100.0;
    for (int k = 0; k < int(t_end / dt); ++k) heat.step(p, dem, dt);  // the particles held in place
    ASSERT_EQ(heat.pair_conductance().size(), 1u);
    EXPECT_NEAR(heat.pair_conductance()[0], 4.0e-5, 1e-15);
    const double ratio = (p.temperature[index_of(p, 0)] - p.temperature[index_of(p, 1)]) / 10.0;
    const double tau_measured = -t_end / std::log(ratio);
    std::printf("[ report ] two spheres: tau %.4f s (closed form %.4f s)\n", tau_measured, tau);
    EXPECT_NEAR(tau_measured, tau, 0.01 * tau);
    EXPECT_NEAR(total_heat(p, cp), before, 1e-13 * before);  // an exchange
}

TEST(ContactHeat, SinteringNeckConductsWithItsRadius) {
    // Two PP spheres of r = 0.5 mm pressed together at 450 K, 20 K above the softening point, with a melt of
    // 0.01 Pa s: the neck reaches its cap x = 0.3 r = 150 um within a few steps. Then held in place, the pair
    // conducts through the neck, far wider than the soft spring's corrected contact (a few um):
    // H = 2 k_p x = 6e-5 W/K (k_p = 0.2 W/m/K), and the difference decays as exp(-t/tau), tau = m c / (2 H).
    const double r = 0.5e-3, kp = 0.2, cp = 1670.0, k = 800.0, hold = 1e-5, dt = 1e-6;
    Particles p;
    p.resize(2);
    p.set_spheres(r, 667.0);
    p.x = {0.05 - r + 0.5 * hold / k, 0.05 + r - 0.5 * hold / k};
    p.y = {0.05, 0.05};
    p.temperature = {460.0, 450.0};
    DemSolver dem(linear_model(k), Box{0.1, 0.1}, dt, 0.0, 0.2e-3, 1);
    SinteringModel melt;
    melt.reference_viscosity = 1e-2;
    melt.reference_temperature = 450.0;
    melt.softening_temperature = 430.0;
    melt.bridge_length = 0.05 * 2.0 * r;
    melt.enduring_time = contact_duration(0.9, 0.5 * p.mass[0], k);
    SinteringPart bonds(melt);
    dem.attach_pair_part(bonds);
    dem.add_gas_force(true);
    p.gas_fx = {hold, -hold};
    dem.initialise(p);
    for (int s = 0; s < 200; ++s) dem.step(p);
    ASSERT_EQ(bonds.necks().size(), 1u);
    const double x = std::sqrt(bonds.necks()[0]);
    EXPECT_DOUBLE_EQ(x, 0.3 * r);
    const double h = contact_conductance(x, kp, kp);
    EXPECT_NEAR(h, 6e-5, 1e-15);
    ContactHeat heat(conduction_settings(dem.model(), kp, cp), dem);
    const double tau = p.mass[0] * cp / (2.0 * h);
    const double before = total_heat(p, cp), t_end = 5.0, step = 1e-3;
    for (int s = 0; s < int(t_end / step); ++s) heat.step(p, dem, step);  // held in place
    EXPECT_NEAR(heat.pair_conductance()[0], h, 1e-15);
    const double ratio = (p.temperature[index_of(p, 0)] - p.temperature[index_of(p, 1)]) / 10.0;
    const double tau_measured = -t_end / std::log(ratio);
    std::printf("[ report ] sintered pair: neck x = %.4g m, H = %.4g W/K, tau %.4f s (closed form %.4f s)\n", x, h,
                tau_measured, tau);
    EXPECT_NEAR(tau_measured, tau, 0.01 * tau);
    EXPECT_NEAR(total_heat(p, cp), before, 1e-13 * before);
}

// Two PP spheres stacked on the plate under gravity, settled: the conductance of their (enduring) contact.
double static_pair_conductance(double stiffness) {
    const double r = 0.5e-3;
    Particles p;
    p.resize(2);
    p.set_spheres(r, 667.0);
    p.x = {0.005, 0.005};
    p.y = {r, 3.0 * r};
    p.temperature = {343.0, 343.0};
    const ContactModel model = linear_model(stiffness);
    const double dt = 2e-6;
    DemSolver dem(model, Box{0.01, 0.01}, dt, kGravity, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeat heat(conduction_settings(model, 0.2, 1670.0), dem);
    for (int k = 0; k < int(0.5 / dt); ++k) {
        dem.step(p);
        heat.step(p, dem, dt);
    }
    return heat.pair_conductance()[0];
}

TEST(ContactHeat, StaticConductanceDoesNotDependOnTheSpring) {
    // The enduring contact carries the particle's weight with any spring: its radius is the real material's
    // Hertz radius for that force.
    const double stiff = static_pair_conductance(800.0), soft = static_pair_conductance(0.8);
    const double m = 667.0 * kPi * 1e-9 / 6.0;
    const double expected =
        contact_conductance(hertz_radius_for_force(m * kGravity, 0.25e-3, effective_modulus(1.5e9, 0.4, 1.5e9, 0.4)),
                            0.2, 0.2);
    std::printf("[ report ] static contact: H %.5g W/K (800 N/m), %.5g W/K (0.8 N/m), Hertz %.5g W/K\n", stiff, soft,
                expected);
    EXPECT_NEAR(stiff, expected, 0.01 * expected);
    EXPECT_NEAR(soft, stiff, 0.01 * stiff);
}

// Two PP spheres meeting head-on at 0.5 m/s relative speed, 10 K apart: the heat that passes in the impact.
// The heat passed from the hotter to the colder sphere in one head-on impact at 0.5 m/s, with the
// conduction pass every `interval`-th step over that many steps' time, the first at step `phase`.
double impact_heat(double stiffness, double steps_per_contact = 200.0, int interval = 1, int phase = 0) {
    const double r = 0.5e-3, v = 0.25;
    Particles p;
    p.resize(2);
    p.set_spheres(r, 667.0);
    p.x = {0.005 - r - 2e-6, 0.005 + r + 2e-6};
    p.y = {0.005, 0.005};
    p.vx = {v, -v};
    p.temperature = {350.0, 340.0};
    const ContactModel model = linear_model(stiffness);
    const double t_c = contact_duration(0.9, 0.5 * p.mass[0], stiffness), dt = t_c / steps_per_contact;
    DemSolver dem(model, Box{0.01, 0.01}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeat heat(conduction_settings(model, 0.2, 1670.0), dem);
    double passed = 0;
    const int steps = int((2.0 * t_c + 1e-5 / v) / dt);
    for (int k = 0; k < steps; ++k) {
        dem.step(p);
        heat.follow_list(p, dem);
        if ((k - phase) % interval != 0) continue;
        heat.step(p, dem, dt * interval);
        passed -= heat.heat_flow()[index_of(p, 0)] * dt * interval;
    }
    return passed;
}

TEST(ContactHeat, ImpactHeatDoesNotDependOnTheSpring) {
    // A softer spring makes the contact wider and longer; the correction gives the real material's contact
    // at the same phase over the real duration, so the heat passed stays that of the real impact.
    const double stiff = impact_heat(800.0), soft = impact_heat(0.8);
    // The real (Hertz) impact at 0.5 m/s: H(t) = 2 k_p sqrt(R* delta(t)) over t_r; with delta ~ delta_max sin,
    // the mean of sqrt(sin) over a half period is 2.3963 / pi.
    const double m_eff = 0.5 * 667.0 * kPi * 1e-9 / 6.0, r_eff = 0.25e-3, e_star = effective_modulus(1.5e9, 0.4, 1.5e9, 0.4);
    const double d_max = hertz_max_overlap(m_eff, r_eff, e_star, 0.5), t_r = hertz_contact_duration(m_eff, r_eff, e_star, 0.5);
    const double hertz = 2.0 * 0.2 * std::sqrt(r_eff * d_max) * t_r * (2.3963 / kPi) * 10.0;
    std::printf("[ report ] impact at 0.5 m/s: heat %.4g J (800 N/m), %.4g J (0.8 N/m), sine-Hertz estimate %.4g J\n",
                stiff, soft, hertz);
    EXPECT_NEAR(soft, stiff, 0.05 * stiff);
    EXPECT_NEAR(stiff, hertz, 0.10 * hertz);  // damping (e = 0.9) and the sine shape of the linear contact
}

// heat.step_interval = 5: an impact is seen every 5th step at a phase set by when it began, each look
// weighted 5 dt. The heat of one impact then depends on the phase, but its mean over the five phases is the
// heat of the every-step pass: the sampling is unbiased. At the paper's step (3.6 steps per contact) an
// impact is seen once or not at all; at 20 steps per contact four times.
TEST(ContactHeat, ImpactSampledEveryFifthStepPassesItsHeatOnAverage) {
    for (const double resolution : {20.0, 3.6}) {
        const double every = impact_heat(800.0, resolution);
        double mean = 0, lo = 1e300, hi = 0;
        for (int phase = 0; phase < 5; ++phase) {
            const double q = impact_heat(800.0, resolution, 5, phase);
            mean += q / 5.0, lo = std::min(lo, q), hi = std::max(hi, q);
        }
        std::printf("[ report ] impact, %.1f steps per contact: %.5g J every step; every 5th: mean %.5g J over the "
                    "phases (%.3g to %.3g J)\n",
                    resolution, every, mean, lo, hi);
        ASSERT_GT(every, 0.0);
        EXPECT_GT(hi - lo, 0.01 * every);              // the phases differ: the test samples something
        EXPECT_NEAR(mean, every, 1e-6 * every);        // and their mean is the every-step heat
    }
}

TEST(ContactHeat, ChainBetweenWallsCarriesTheSeriesHeatFlow) {
    // N spheres in a row between a wall at 350 K and one at 340 K, each contact at 50 um: the steady flow is
    // Q = dT / ((N - 1)/H_pp + 2/H_pw), and the profile is linear with a jump at each contact.
    const int n = 5;
    const double r = 0.5e-3, eps = 1e-9, a = 50e-6, kp = 0.4, cp = 1.0;
    Particles p;
    p.resize(n);
    p.set_spheres(r, 667.0);
    for (int k = 0; k < n; ++k) p.x[std::size_t(k)] = r - eps + k * (2.0 * r - eps), p.y[std::size_t(k)] = 0.005;
    const double width = p.x[std::size_t(n - 1)] + r - eps;
    for (int k = 0; k < n; ++k) p.temperature[std::size_t(k)] = 345.0;
    DemSolver dem(linear_model(800.0), Box{width, 0.01}, 1e-5, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeatSettings s = conduction_settings(dem.model(), kp, cp);
    s.contact_radius = a;
    s.walls[kWallLeft] = {WallHeatKind::fixed, 350.0, 0, 0};
    s.walls[kWallRight] = {WallHeatKind::fixed, 340.0, 0, 0};
    ContactHeat heat(s, dem);
    for (int k = 0; k < 40000; ++k) heat.step(p, dem, 5e-4);
    const double h_pp = contact_conductance(a, kp, kp), h_pw = contact_conductance(a, kp, 16.0);
    const double q = 10.0 / ((n - 1) / h_pp + 2.0 / h_pw);
    std::printf("[ report ] chain of %d: heat to the cold wall %.6g W, closed form %.6g W\n", n,
                heat.wall_heat_rate()[kWallRight], q);
    EXPECT_NEAR(heat.wall_heat_rate()[kWallRight], q, 1e-6 * q);
    EXPECT_NEAR(heat.wall_heat_rate()[kWallLeft], -q, 1e-6 * q);
    for (int k = 0; k < n; ++k) {
        const double expected = 350.0 - q * (1.0 / h_pw + k / h_pp);
        EXPECT_NEAR(p.temperature[index_of(p, k)], expected, 1e-5) << "sphere " << k;
    }
}

TEST(ContactHeat, SimpleCubicBlockConductsWithHOverTwoR) {
    // A simple-cubic (square, one layer deep) block of 6 x 3 spheres of pitch 2R between a hot and a cold
    // wall, contact conduction only: the effective conductivity q'' / (dT/dx) is H / (2R).
    const int nx = 6, ny = 3;
    const double r = 0.5e-3, eps = 1e-9, a = 50e-6, kp = 0.4;
    Particles p;
    p.resize(nx * ny);
    p.set_spheres(r, 667.0);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t k = std::size_t(j * nx + i);
            p.x[k] = r - eps + i * (2.0 * r - eps);
            p.y[k] = r + j * (2.0 * r - eps);
            p.temperature[k] = 345.0;
        }
    const double width = p.x[std::size_t(nx - 1)] + r - eps;
    DemSolver dem(linear_model(800.0), Box{width, 0.01}, 1e-5, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeatSettings s = conduction_settings(dem.model(), kp, 1.0);
    s.contact_radius = a;
    s.walls[kWallLeft] = {WallHeatKind::fixed, 350.0, 0, 0};
    s.walls[kWallRight] = {WallHeatKind::fixed, 340.0, 0, 0};
    ContactHeat heat(s, dem);
    for (int k = 0; k < 60000; ++k) heat.step(p, dem, 5e-4);
    double t_first = 0, t_last = 0;
    for (int j = 0; j < ny; ++j) {
        t_first += p.temperature[index_of(p, j * nx + 1)] / ny;
        t_last += p.temperature[index_of(p, j * nx + nx - 2)] / ny;
    }
    const double pitch = 2.0 * r - eps;
    const double flux = heat.wall_heat_rate()[kWallRight] / (ny * pitch * pitch);  // W/m^2 through a face
    const double k_eff = flux / ((t_first - t_last) / ((nx - 3) * pitch));
    const double expected = contact_conductance(a, kp, kp) / (2.0 * r);
    std::printf("[ report ] simple cubic: k_eff %.6g W/m/K, H/(2R) %.6g W/m/K\n", k_eff, expected);
    EXPECT_NEAR(k_eff, expected, 1e-5 * expected);
}

// The lens integral by the midpoint rule, for comparison with the closed forms.
double lens_by_quadrature(bool wall, double r, double d, double kg, double f, double s) {
    const double lens = (1.0 + f) * r;
    const double along = wall ? d : 0.5 * d;
    if (!(along < lens)) return 0.0;
    const double r_out = std::sqrt(std::min(r * r, lens * lens - along * along));
    const double r_in = along < r ? std::sqrt(r * r - along * along) : 0.0;
    const int steps = 2000000;
    double h = 0.0;
    for (int k = 0; k < steps; ++k) {
        const double x = r_in + (k + 0.5) * (r_out - r_in) / steps;
        const double gap = wall ? d - std::sqrt(r * r - x * x) : d - 2.0 * std::sqrt(r * r - x * x);
        h += 2.0 * kPi * x * kg / std::max(s, gap) * (r_out - r_in) / steps;
    }
    return h;
}

TEST(ContactHeat, GasLensMatchesItsIntegral) {
    const double r = 0.5e-3, kg = 2.09e-2, f = 0.2, s = 1e-5;
    for (const double gap : {-2e-6, 0.0, 5e-6, 2e-5, 1e-4, 1.9e-4}) {
        const double pair = gas_lens_pair_conductance(r, 2.0 * r + gap, kg, f, s);
        const double wall = gas_lens_wall_conductance(r, r + gap, kg, f, s);
        EXPECT_NEAR(pair, lens_by_quadrature(false, r, 2.0 * r + gap, kg, f, s), 1e-5 * pair) << "gap " << gap;
        EXPECT_NEAR(wall, lens_by_quadrature(true, r, r + gap, kg, f, s), 1e-5 * wall) << "gap " << gap;
    }
    EXPECT_EQ(gas_lens_pair_conductance(r, 2.0 * r + 2.01 * f * r, kg, f, s), 0.0);  // the lenses do not meet
    std::printf("[ report ] gas lens of touching 1 mm spheres: %.4g W/K (PP gas, S = 10 um)\n",
                gas_lens_pair_conductance(r, 2.0 * r, kg, f, s));
}

// A cut-off S above every gap of the lens: the gas conducts across S over the whole lens, H = pi k_g
// (r_out^2 - r_in^2) / S, between two spheres as at a wall (the quadrature agrees). The pair's formula once
// lacked the wall's clamp of u_s = (d - S) / 2 at 0: a cut-off above the centre distance gave the lens
// without any cut-off (S = 1 m the same as S = 1e-30 m).
TEST(ContactHeat, GasLensCutOffAboveEveryGapFlattensTheLens) {
    const double r = 0.5e-3, kg = 2.09e-2, f = 0.2, lens = (1.0 + f) * r;
    for (const double gap : {-2e-6, 0.0, 2e-5, 6e-5}) {  // (the wall's lens reaches 1e-4 = f r)
        const double d = 2.0 * r + gap, h = r + gap;
        // r_out^2 - r_in^2 of each lens
        const double pair_area =
            std::min(r * r, lens * lens - 0.25 * d * d) - std::max(r * r - 0.25 * d * d, 0.0);
        const double wall_area = std::min(r * r, lens * lens - h * h) - std::max(r * r - h * h, 0.0);
        for (const double s : {2e-3, 1.0}) {  // above d: no gap of the lens is wider
            const double pair = gas_lens_pair_conductance(r, d, kg, f, s);
            const double wall = gas_lens_wall_conductance(r, h, kg, f, s);
            EXPECT_NEAR(pair, kPi * kg * pair_area / s, 1e-12 * pair) << "gap " << gap << ", S " << s;
            EXPECT_NEAR(wall, kPi * kg * wall_area / s, 1e-12 * wall) << "gap " << gap << ", S " << s;
            EXPECT_NEAR(pair, lens_by_quadrature(false, r, d, kg, f, s), 1e-5 * pair) << "gap " << gap;
        }
        // the cut-off lowers the conductance as it grows, for the pair as for the wall
        EXPECT_LT(gas_lens_pair_conductance(r, d, kg, f, 1.0), gas_lens_pair_conductance(r, d, kg, f, 1e-5));
        EXPECT_LT(gas_lens_wall_conductance(r, h, kg, f, 1.0), gas_lens_wall_conductance(r, h, kg, f, 1e-5));
    }
}

using hotbed::test::resting_bed;

TEST(ContactHeat, ConductionBetweenParticlesSumsToZero) {
    Case c = resting_bed();
    c.heat.gas_lens = true;
    Simulation sim(c, 2);
    Particles& p = sim.particles();
    for (std::size_t k = 0; k < p.size(); ++k) p.temperature[k] = 330.0 + double((p.id[k] * 7919) % 41);
    sim.run_until(0.01);
    double sum = 0, size = 0;
    for (const double q : sim.contact_heat()->heat_flow()) sum += q, size += std::fabs(q);
    std::printf("[ report ] conduction in a resting bed: sum %.3g W of sum |q| %.3g W\n", sum, size);
    ASSERT_GT(size, 0.0);
    EXPECT_LT(std::fabs(sum), 1e-13 * size);
}

// heat.step_interval = n: conduction every n-th step over n steps' time. Heat does not move the particles, so
// the runs with n = 1 and 5 follow the same trajectories, and any difference in their temperatures is the
// sampling: an impact shorter than n steps is seen at a random phase, weighted n dt (the paper's step
// resolves a collision with 3.6 steps: most impacts are seen once or not at all). Over the many impacts of
// an agitated bed the heat passed is the same (unbiased), and the exchange still sums to zero.
TEST(ContactHeat, ConductionEveryFifthStepPassesTheSameHeatAsEveryStep) {
    Case c = resting_bed();
    c.heat.youngs_modulus = 1.0e7;  // a soft material: wider contacts, so that impacts carry a visible share
    auto run = [&](int interval) {
        Case ci = c;
        ci.heat.step_interval = interval;
        Simulation sim(ci, 1);
        Particles& p = sim.particles();
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::uint64_t h = p.id[k] * 2654435761u;
            p.temperature[k] = 330.0 + double(p.id[k] % 2) * 20.0;  // hot and cold neighbours
            p.vx[k] = 0.6 * (double(h % 1000) / 500.0 - 1.0);        // agitated: impacts everywhere
            p.vy[k] = 0.6 * (double((h / 1000) % 1000) / 500.0 - 1.0);
        }
        const std::vector<double> start(p.temperature.begin(), p.temperature.end());
        sim.run_until(0.03);
        struct Result {
            double passed, sum, x0;
        } r{0, 0, p.x[0]};
        const double mc = p.mass[0] * ci.particles.specific_heat;
        for (std::size_t k = 0; k < p.size(); ++k) {
            const double dq = (p.temperature[k] - start[k]) * mc;  // same particle order: same trajectories
            r.passed += std::fabs(dq), r.sum += dq;
        }
        return r;
    };
    const auto every = run(1), fifth = run(5);
    std::printf("[ report ] agitated bed, 0.03 s: heat passed %.9g J every step, %.9g J every 5th (%+.4f %%)\n",
                every.passed, fifth.passed, 100.0 * (fifth.passed / every.passed - 1.0));
    ASSERT_EQ(every.x0, fifth.x0);  // the same trajectories
    ASSERT_GT(every.passed, 0.0);
    EXPECT_NEAR(fifth.passed, every.passed, 1e-3 * every.passed);  // not 5x, nor 1/5: n dt per pass
    EXPECT_LT(std::fabs(every.sum), 1e-12 * every.passed);
    EXPECT_LT(std::fabs(fifth.sum), 1e-12 * fifth.passed);
}

TEST(ContactHeat, HeatFromAHotterWallIsStoredToRoundOff) {
    Case c = resting_bed();
    c.heat.plate = "fixed";
    c.heat.side_walls = "fixed";
    c.heat.wall_temperature = 380.0;
    c.heat.contact_radius = 50e-6;
    Simulation sim(c, 2);
    const double cp = c.particles.specific_heat;
    const double before = total_heat(sim.particles(), cp);
    sim.run_until(0.05);
    const double stored = total_heat(sim.particles(), cp) - before;
    const double entered = -sim.energy_totals().to_walls;
    std::printf("[ report ] hotter walls: %.6g J entered, %.6g J stored (difference %.2g J)\n", entered, stored,
                stored - entered);
    ASSERT_GT(entered, 0.0);
    EXPECT_NEAR(stored, entered, 1e-9 * entered);
    EXPECT_NEAR(sim.energy_totals().particle_stored, stored, 1e-9 * entered);
}

// A small reacting bed (3 x 8 cm) whose walls are cooled (coolant at 320 K) and exchange heat with the gas.
Case reacting_bed_with_cooled_walls(int particles, double settle_time) {
    Case c;
    c.particles.count = particles;
    c.bed.width = 0.03;
    c.bed.height = 0.08;
    c.grid.nx = 8;
    c.grid.ny = 21;
    c.reaction.enabled = true;
    c.reaction.catalyst_mass = 7.0e-9;
    c.initial.settle_time = settle_time;
    c.time.step = 1.298e-5;
    c.heat.walls = "cooled";
    c.heat.coolant_coefficient = 200.0;
    c.heat.coolant_temperature = 320.0;
    c.heat.gas_wall_coefficient = 100.0;
    return c;
}

TEST(ContactHeat, ReactingBedWithCooledWallsClosesItsEnergyBalance) {
    Case c = reacting_bed_with_cooled_walls(600, 0.02);
    c.heat.contact_conduction = true;
    c.heat.gas_lens = true;
    Simulation sim(c, 2);
    sim.run_until(0.05);
    const BedObservations o = sim.observe();
    std::printf("[ report ] reacting bed, cooled walls: heat to walls %.4g W, %.4g J since t = 0, imbalance %.2e\n",
                o.heat_to_walls, sim.energy_totals().to_walls, o.energy_imbalance);
    EXPECT_GT(sim.energy_totals().to_walls, 0.0);
    EXPECT_GT(o.heat_to_walls, 0.0);
    EXPECT_LT(std::fabs(o.energy_imbalance), 1e-10);
}

// Walls that only float against the gas (no conduction, no lens) update their surfaces every step:
// heat.step_interval spaces conduction alone, so a run with it set is the run without it, bit for bit.
TEST(ContactHeat, CooledWallsWithoutConductionIgnoreTheHeatInterval) {
    auto run = [](int interval) {
        Case c = reacting_bed_with_cooled_walls(300, 0.01);
        c.heat.step_interval = interval;
        c.time.energy_interval = 7;  // the energy updates that set the walls' gas side fall between heat steps
        Simulation sim(c, 1);
        sim.run_until(0.01);
        return std::pair(std::vector<double>(sim.particles().temperature.begin(), sim.particles().temperature.end()),
                         std::vector<double>(sim.gas_temperature().begin(), sim.gas_temperature().end()));
    };
    const auto every = run(1), tenth = run(10);
    EXPECT_EQ(every.first, tenth.first);
    EXPECT_EQ(every.second, tenth.second);
    const auto [coolest, hottest] = std::minmax_element(every.first.begin(), every.first.end());
    EXPECT_GT(*hottest - *coolest, 1e-6);  // the temperatures moved: the comparison is not of two idle beds
}

}  // namespace
}  // namespace hotbed::test
