// The round wall of a cylindrical bed (Box::cylinder, bed.shape = "cylinder") against closed forms: a radial
// impact rebounds with the wall's restitution (the plane wall's, to round-off), a particle pressed on it by a
// constant force rests at the overlap F / k, one sliding round it loses speed as u0 / (1 + mu u0 t / rho) and
// rolls at 5/7 of u0, a settled bed lies inside the circle and the wall carries the imposed push.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hotbed/core/random.hpp"
#include "hotbed/dem/contact_heat.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/dem/particle_exchange.hpp"
#include "hotbed/io/case_file.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

constexpr double kD = 0.02, kR = 0.5 * kD, kHeight = 0.02;  // m: the cylinder

Box cylinder() {
    Box b{kD, kHeight, kD};
    b.cylinder = true;
    return b;
}

// One particle in 3-D at (x, y, z) with velocity v.
Particles one_particle(double x, double y, double z, double vx, double vy, double vz) {
    Particles p;
    p.dimension = 3;
    p.resize(1);
    p.set_spheres(0.5 * kDiameter, kDensity);
    p.x[0] = x, p.y[0] = y, p.z[0] = z;
    p.vx[0] = vx, p.vy[0] = vy, p.vz[0] = vz;
    return p;
}

double radial_distance(const Particles& p, std::size_t i) { return std::hypot(p.x[i] - kR, p.z[i] - kR); }

// The outward radial speed after an impact at angle a (in x-z) over the approach speed v0.
double radial_restitution(const Box& box, double a, double dt, double friction = 0.3) {
    const PpLaw law = pp_law(friction);
    const double v0 = 0.5, r = law.radius, start = kR - r - 0.2e-3;  // centre 0.2 mm from touching
    Particles p = one_particle(kR + start * std::cos(a), 0.5 * kHeight, kR + start * std::sin(a), v0 * std::cos(a),
                               0.0, v0 * std::sin(a));
    DemSolver dem(law, box, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const int steps = int(std::ceil((0.2e-3 / v0 + 2.0 * t_c) / dt));
    for (int s = 0; s < steps; ++s) dem.step(p);
    EXPECT_LT(radial_distance(p, 0) + r, kR) << "still touching";
    return -(p.vx[0] * std::cos(a) + p.vz[0] * std::sin(a)) / v0;
}

TEST(CylinderWall, RadialImpactReboundsWithTheWallRestitution) {
    const PpLaw law = pp_law();
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / 200.0;
    // straight at the wall along +x: the same law as the plane wall x = width at the same point, so the same
    // rebound to round-off; then at 30 and 135 degrees round the axis, the same again
    Box box{kD, kHeight, kD};
    const double plane = radial_restitution(box, 0.0, dt);
    for (double a : {0.0, kPi / 6.0, 0.75 * kPi}) {
        const double e = radial_restitution(cylinder(), a, dt);
        std::printf("[ report ] cylinder radial impact at %.0f deg, t_c/dt = 200: e = %.9f (plane wall %.9f, "
                    "law %.2f)\n", a * 180.0 / kPi, e, plane, kRestitution);
        EXPECT_NEAR(e, plane, 1e-9) << a;
        EXPECT_NEAR(e, kRestitution, 0.01 * kRestitution) << a;
    }
    // the discrete rebound converges to the law's e as the step is refined (first order in dt)
    const double fine = radial_restitution(cylinder(), kPi / 6.0, t_c / 20000.0);
    std::printf("[ report ] t_c/dt = 20000: e = %.9f\n", fine);
    EXPECT_NEAR(fine, kRestitution, 1e-6);
    EXPECT_LT(std::fabs(fine - kRestitution), std::fabs(radial_restitution(cylinder(), kPi / 6.0, dt) - kRestitution));
}

// A constant force F pushing the particle radially outwards (the gas force slot): it comes to rest at the
// overlap F / k of the linear law, with its centre on the push's radius.
TEST(CylinderWall, ParticleRestsAtTheOverlapOfItsPush) {
    const PpLaw law = pp_law();
    const double r = law.radius, a = 2.0, force = 2.0e-3;  // N
    const double start = kR - r - 0.05e-3;
    Particles p = one_particle(kR + start * std::cos(a), 0.5 * kHeight, kR + start * std::sin(a), 0.0, 0.0, 0.0);
    p.gas_fx[0] = force * std::cos(a), p.gas_fz[0] = force * std::sin(a);
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    DemSolver dem(law, cylinder(), t_c / 50.0, 0.0, 0.2e-3, 1);
    dem.add_gas_force(true);
    dem.initialise(p);
    for (int s = 0; s < 40000; ++s) dem.step(p);
    const double overlap = radial_distance(p, 0) + r - kR;
    std::printf("[ report ] pushed particle: overlap %.9e m, F/k %.9e m\n", overlap, force / kStiffness);
    EXPECT_NEAR(overlap, force / kStiffness, 1e-9 * force / kStiffness + 1e-15);
    EXPECT_NEAR(std::atan2(p.z[0] - kR, p.x[0] - kR), a, 1e-9);
    EXPECT_NEAR(dem.stats().max_overlap_ratio, overlap / kDiameter, 1e-12);
}

// Sliding round the wall (no gravity): the wall's normal force gives the centripetal m u^2 / rho, and the
// sliding friction mu m u^2 / rho both slows the centre (du/dt = -mu u^2 / rho: u = u0 / (1 + mu u0 t / rho))
// and spins the particle up (I dw/dt = r mu m u^2 / rho) until the contact point stops slipping at
// u = 5/7 u0 (the angular momenta about the axis and about the centre give m (u0 - u) = I w / r, w = u / r).
// Its radial distance stays at R - r + m u^2 / (rho k).
TEST(CylinderWall, SlidingRoundTheWallSlowsByFrictionAloneAndRollsAtFiveSevenths) {
    const double mu = 0.3;
    const PpLaw law = pp_law(mu);
    const double r = law.radius, m = law.mass, u0 = 0.3;
    const double rho0 = kR - r + m * u0 * u0 / ((kR - r) * kStiffness);  // in touch at the start's centripetal load
    Particles p = one_particle(kR + rho0, 0.5 * kHeight, kR, 0.0, 0.0, u0);  // moving along +z = e_theta at x = R
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / 100.0;
    DemSolver dem(law, cylinder(), dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    auto speed = [&] { return std::hypot(p.vx[0], p.vz[0]); };
    // while it slides: u = u0 / (1 + mu u0 t / rho); slipping ends at t* with u = 5/7 u0, t* = (2/5) rho / (mu u0)
    const double rho = kR - r, t_end_slip = 0.4 * rho / (mu * u0);
    const int half = int(0.5 * t_end_slip / dt);
    double worst_rho = 0.0;
    for (int s = 0; s < half; ++s) {
        dem.step(p);
        worst_rho = std::max(worst_rho, std::fabs(radial_distance(p, 0) - (kR - r)));
    }
    const double t = half * dt, u_closed = u0 / (1.0 + mu * u0 * t / rho);
    std::printf("[ report ] sliding round the wall at t = %.4g s: u = %.9f m/s, closed form %.9f\n", t, speed(),
                u_closed);
    EXPECT_NEAR(speed(), u_closed, 1e-6 * u_closed);
    EXPECT_LT(worst_rho, 2.0 * m * u0 * u0 / (rho * kStiffness));  // in touch, at about the centripetal overlap
    for (int s = 0; s < 3 * half; ++s) dem.step(p);
    const double rolling = speed();
    // rolling without slip: the contact point's speed along e_theta, u - r w_y, is zero
    const double e_theta_x = -(p.z[0] - kR) / radial_distance(p, 0), e_theta_z = (p.x[0] - kR) / radial_distance(p, 0);
    const double slip = p.vx[0] * e_theta_x + p.vz[0] * e_theta_z - r * p.omega_y[0];
    std::printf("[ report ] rolling round the wall: u / u0 = %.9f (5/7 = %.9f), slip %.3e m/s\n", rolling / u0,
                5.0 / 7.0, slip);
    EXPECT_NEAR(rolling / u0, 5.0 / 7.0, 1e-6);
    EXPECT_LT(std::fabs(slip), 1e-9 * u0);
    EXPECT_NEAR(p.vy[0], 0.0, 1e-12);
}

// Without friction nothing slows it: its kinetic energy is kept round the whole wall, at its radius.
TEST(CylinderWall, FrictionlessSlidingKeepsItsEnergyAndRadius) {
    const PpLaw law = pp_law(0.0);
    const double r = law.radius, m = law.mass, u0 = 0.3, rho = kR - r;
    const double rho0 = rho + m * u0 * u0 / (rho * kStiffness);
    Particles p = one_particle(kR + rho0, 0.5 * kHeight, kR, 0.0, 0.0, u0);
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / 100.0;
    DemSolver dem(law, cylinder(), dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    const int steps = int(2.0 * kPi * rho / u0 / dt);  // one turn
    double worst = 0.0;
    for (int s = 0; s < steps; ++s) {
        dem.step(p);
        worst = std::max(worst, std::fabs(radial_distance(p, 0) - rho0));
    }
    const double u = std::hypot(p.vx[0], p.vz[0]);
    std::printf("[ report ] frictionless turn: u / u0 - 1 = %.3e, radius drift %.3e m\n", u / u0 - 1.0, worst);
    EXPECT_NEAR(u / u0, 1.0, 1e-8);
    EXPECT_LT(worst, 1e-10);
    EXPECT_EQ(p.omega_y[0], 0.0);
}

// A bed placed by the cylinder's lattice and settled under gravity: every particle inside the circle, the
// overlaps small; then pushed along +x by a constant force on each (frictionless walls, e = 0.3): at rest the round
// wall's normal forces, k times each overlap along its normal, carry the whole push.
TEST(CylinderWall, SettledBedLiesInsideAndTheWallCarriesThePush) {
    Case c = parse_case_string(
        "[bed]\ndimension = 3\nshape = \"cylinder\"\ndiameter = 0.012\nheight = 0.03\n[particles]\ncount = 300\n",
        "cylinder.toml", {});
    ASSERT_EQ(c.bed.width, 0.012);
    ASSERT_EQ(c.bed.depth, 0.012);
    const double big_r = 0.006;
    Random rng(7);
    Particles p;
    place_particles(c, rng, p);
    for (std::size_t i = 0; i < p.size(); ++i)
        ASSERT_LE(std::hypot(p.x[i] - big_r, p.z[i] - big_r) + p.radius[i], big_r + 1e-15) << i;
    PpLaw law = pp_law(0.3, 0.3);  // well damped (e = 0.3), so that the bed comes to rest
    law.model.wall.friction = 0.0;
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    Box box{c.bed.width, c.bed.height, c.bed.depth};
    box.cylinder = true;
    DemSolver dem(law, box, t_c / 30.0, kGravity, 0.25e-3, 2);
    dem.initialise(p);
    for (int s = 0; s < 60000; ++s) dem.step(p);
    double worst = 0.0, ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        worst = std::max(worst, std::hypot(p.x[i] - big_r, p.z[i] - big_r) + p.radius[i] - big_r);
        ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    }
    std::printf("[ report ] settled bed of 300 in the cylinder: largest rho + r - R %.3e m, KE %.3e J\n", worst, ke);
    EXPECT_LT(worst, 0.01 * kDiameter);
    // the push: F on each along +x
    const double force = 0.05 * law.mass * kGravity;  // a gentle tilt of the weight: the bed does not avalanche
    for (std::size_t i = 0; i < p.size(); ++i) p.gas_fx[i] = force;
    dem.add_gas_force(true);
    for (int s = 0; s < 40000; ++s) dem.step(p);
    // the round wall's force on the bed: the particles' total force less the pushes (the pairs' forces
    // cancel, the frictionless plate pushes along y), averaged over the last steps (the bed still sways a
    // little); and its elastic part, k times each overlap along -n (the dashpot's part averages out only at
    // rest)
    double wall_x = 0.0, wall_z = 0.0, elastic_x = 0.0;
    const int averaged = 40000;
    const double push = force * double(p.size());
    for (int s = 0; s < averaged; ++s) {
        dem.step(p);
        for (std::size_t i = 0; i < p.size(); ++i) {
            wall_x += (p.fx[i] - force) / averaged;
            wall_z += p.fz[i] / averaged;
            const double rho = std::hypot(p.x[i] - big_r, p.z[i] - big_r);
            const double overlap = rho + p.radius[i] - big_r;
            if (overlap > 0.0) elastic_x -= kStiffness * overlap * (p.x[i] - big_r) / rho / averaged;
        }
    }
    ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    std::printf("[ report ] pushed bed: round wall's force x %.6e N (elastic part %.6e N), z %.3e N, push %.6e N, "
                "KE %.3e J\n", wall_x, elastic_x, wall_z, push, ke);
    EXPECT_NEAR(wall_x, -push, 1e-3 * push);
    EXPECT_NEAR(wall_z, 0.0, 1e-3 * push);
    EXPECT_NEAR(elastic_x, -push, 1e-2 * push);
}


// The round wall is the jacket: a particle held against it at a fixed contact radius a, the wall "fixed" at
// T_w (heat.side_walls), takes H = contact_conductance(a, k_p, k_w) from it, as from a plane side wall:
// explicit steps give T_k = T_w - (T_w - T_0) (1 - H dt / (m c))^k, and the heat leaving through the side
// walls' rate (kWallLeft) is -H (T_w - T).
TEST(CylinderWall, HeldParticleTakesTheJacketsContactHeat) {
    const double r = 0.5 * kDiameter, a = 50e-6, kp = 0.2, kw = 16.0, cp = 1670.0, t_wall = 350.0, t0 = 340.0;
    const double angle = 2.0, rho = kR - r + 1e-9;
    Particles p = one_particle(kR + rho * std::cos(angle), 0.5 * kHeight, kR + rho * std::sin(angle), 0.0, 0.0, 0.0);
    p.temperature[0] = t0;
    const PpLaw law = pp_law();
    DemSolver dem(law, cylinder(), 1e-6, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    ContactHeatSettings s;
    s.conduction = true;
    s.particle_conductivity = kp, s.wall_conductivity = kw, s.specific_heat = cp;
    s.pair = {law.model.normal, law.model.pair.stiffness, 1e9};
    s.wall = {law.model.normal, law.model.wall.stiffness, 1e9};
    s.contact_radius = a;
    for (int w : {int(kWallLeft), int(kWallRight), int(kWallFront), int(kWallBack)})
        s.walls[std::size_t(w)] = {WallHeatKind::fixed, t_wall, 0, 0};
    ContactHeat heat(s, dem);
    const double h = contact_conductance(a, kp, kw), m = p.mass[0], dt = 1e-2;
    const int steps = 2000;
    for (int k = 0; k < steps; ++k) heat.step(p, dem, dt);
    const double expected = t_wall - (t_wall - t0) * std::pow(1.0 - h * dt / (m * cp), steps);
    std::printf("[ report ] particle on the jacket: T = %.9f K, closed form %.9f K; side walls' rate %.6e W\n",
                p.temperature[0], expected, heat.wall_heat_rate()[kWallLeft]);
    EXPECT_NEAR(p.temperature[0], expected, 1e-9);
    // the rate of the last step, at the temperature before it
    const double before = t_wall - (t_wall - t0) * std::pow(1.0 - h * dt / (m * cp), steps - 1);
    EXPECT_NEAR(heat.wall_heat_rate()[kWallLeft], -h * (t_wall - before), 1e-9 * h * (t_wall - before));
    for (int w : {int(kWallRight), int(kWallFront), int(kWallBack)}) EXPECT_EQ(heat.wall_heat_rate()[std::size_t(w)], 0.0);
}

// The feed's places in a cylinder lie wholly inside the round wall, even for a disc wider than the bed.
TEST(CylinderWall, FeedPlacesLieInsideTheCircle) {
    Particles p = one_particle(kR, 0.5 * kHeight, kR, 0.0, 0.0, 0.0);
    FeedPoint f;
    f.x = 0.3 * kD, f.y = 0.5 * kHeight, f.z = kR, f.spread = kD;
    const double r = 0.1e-3;
    Random rng(3);
    const std::vector<std::int32_t> near{0};
    int placed = 0;
    for (int k = 0; k < 2000; ++k) {
        double at[3];
        if (!find_feed_place(p, near, f, r, cylinder(), rng, 10, at)) continue;
        ++placed;
        ASSERT_LE(std::hypot(at[0] - kR, at[2] - kR) + r, kR * (1.0 + 1e-15)) << k;
    }
    EXPECT_GT(placed, 1000);
}

// The resolved case of a cylinder reads back: width and depth are written as comments (the diameter's).
TEST(CylinderWall, ResolvedCaseReadsBack) {
    const Case c = parse_case_string("[bed]\ndimension = 3\nshape = \"cylinder\"\ndiameter = 0.05\n", "c.toml", {});
    EXPECT_EQ(c.bed.width, 0.05);
    EXPECT_EQ(c.bed.depth, 0.05);
    const Case back = parse_case_string(resolved_case_toml(c), "resolved.toml", {});
    EXPECT_EQ(back.bed.shape, "cylinder");
    EXPECT_EQ(back.bed.diameter, 0.05);
    EXPECT_EQ(back.bed.width, 0.05);
    EXPECT_EQ(back.bed.depth, 0.05);
    const Case box = parse_case_string(resolved_case_toml(Case{}), "box.toml", {});
    EXPECT_EQ(box.bed.shape, "box");
    EXPECT_FALSE(box.bed.diameter.has_value());
}

}  // namespace
}  // namespace hotbed::test
