// Verification of the 3-D slab DEM (particles moving in x, y and z, spinning about every axis) against the
// closed forms of the 2-D tests, in directions that no 2-D bed has: oblique impacts whose tangential
// velocity is tilted out of the x-y plane (gross sliding and sticking), on the plate and the front and
// back walls, a head-on collision along a tilted line of centres, and 1 vs 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "hotbed/dem/packing.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

constexpr double kDepth = 0.01;  // m

Particles slab_particles(std::size_t n) {
    Particles p;
    p.dimension = 3;
    p.resize(n);
    p.set_spheres(0.5 * kDiameter, kDensity);
    return p;
}

struct Impact3 {
    Vec3 v, w;
};

// A particle hits the wall with normal `n_wall` (outward) at normal speed vn and tangential velocity vt along
// the unit vector `along` (no spin, no gravity).
Impact3 wall_impact(const PpLaw& law, Vec3 n_wall, Vec3 along, double vn, double vt, int steps_per_collision) {
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / steps_per_collision, r = 0.5 * kDiameter;
    Particles p = slab_particles(1);
    // start just off the wall, moving into it
    const double centre[3] = {0.05, 0.05, 0.5 * kDepth};
    double pos[3] = {centre[0], centre[1], centre[2]};
    const double nv[3] = {n_wall.x, n_wall.y, n_wall.z};
    const double box[3] = {0.1, 0.1, kDepth};
    for (int a = 0; a < 3; ++a)
        if (nv[a] != 0.0) pos[a] = nv[a] < 0 ? r + 0.5 * vn * dt : box[a] - r - 0.5 * vn * dt;
    p.x[0] = pos[0], p.y[0] = pos[1], p.z[0] = pos[2];
    p.vx[0] = vn * n_wall.x + vt * along.x;
    p.vy[0] = vn * n_wall.y + vt * along.y;
    p.vz[0] = vn * n_wall.z + vt * along.z;
    DemSolver dem(law, Box{0.1, 0.1, kDepth}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    for (int s = 0; s < 3 * steps_per_collision; ++s) dem.step(p);
    return {{p.vx[0], p.vy[0], p.vz[0]}, {p.omega_x[0], p.omega_y[0], p.omega[0]}};
}

double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

PpLaw slab_law(double friction) {
    PpLaw law = pp_law(friction);
    law.model.front_back = law.model.wall;
    return law;
}

TEST(SlabDem, ObliqueImpactGrossSlidingOnATiltedAxis) {
    // As the 2-D test: v_t' = v_t - mu (1 + e) v_n along the tangential direction, and the spin about
    // n x t: |omega'| = 5/2 mu (1 + e) v_n / r, here with t tilted 30 degrees out of the x-y plane.
    const double mu = 0.3, vn = 0.5, vt = 2.0, r = 0.5 * kDiameter;
    const double dvt = mu * (1 + kRestitution) * vn;
    struct Case {
        Vec3 n, t;
    };
    const double c30 = std::cos(kPi / 6), s30 = std::sin(kPi / 6);
    // the plate, the front wall and the back wall (the last two in their own vectorized loop, slab_walls_3d)
    for (const Case& k :
         {Case{{0, -1, 0}, {c30, 0, s30}}, Case{{0, 0, -1}, {c30, s30, 0}}, Case{{0, 0, 1}, {-s30, c30, 0}}}) {
        const Impact3 out = wall_impact(slab_law(mu), k.n, k.t, vn, vt, 200);
        EXPECT_NEAR(-dot(out.v, k.n), kRestitution * vn, 0.01 * kRestitution * vn);
        EXPECT_NEAR(dot(out.v, k.t), vt - dvt, 0.01 * dvt);
        const Vec3 side = cross(k.n, k.t);  // velocity across the impact plane stays zero
        EXPECT_NEAR(dot(out.v, side), 0.0, 1e-9);
        // friction on the contact point (at r n) acts along -t: torque r n x (-F t) = -r F (n x t)
        EXPECT_NEAR(dot(out.w, cross(k.n, k.t)), -2.5 * dvt / r, 0.01 * 2.5 * dvt / r);
    }
}

TEST(SlabDem, ObliqueImpactStickingOnATiltedAxis) {
    // No sliding: the contact point's tangential velocity u = v . t + (omega x r n) . t follows the damped
    // oscillator m_t u'' + c u' + k u = 0, m_t = 2 m / 7, over the normal contact time (the 2-D test's form).
    const double vn = 0.5, vt = 0.05, r = 0.5 * kDiameter;
    const PpLaw law = slab_law(1.0e6);
    const double m = law.mass;
    const auto [m_t, u_end] = sticking_impact(law, vt);
    const double c30 = std::cos(kPi / 6), s30 = std::sin(kPi / 6);
    const double impulse = m_t * (u_end - vt);
    // on the plate and on the back wall
    using Wall = std::pair<Vec3, Vec3>;  // outward normal, tangential direction
    for (const auto& [n, t] : {Wall{{0, -1, 0}, {c30, 0, s30}}, Wall{{0, 0, 1}, {c30, s30, 0}}}) {
        const Impact3 out = wall_impact(law, n, t, vn, vt, 400);
        EXPECT_NEAR(dot(out.v, t), vt + impulse / m, 0.01 * vt);
        const Vec3 wxn = cross(out.w, n);
        EXPECT_NEAR((dot(out.v, t) + r * dot(wxn, t)) / vt, u_end / vt, 0.02);
    }
}

TEST(SlabDem, HeadOnAlongATiltedLineOfCentres) {
    const PpLaw law = pp_law();
    const double t_c = contact_duration(kRestitution, 0.5 * law.mass, law.stiffness);
    const double dt = t_c / 200, v0 = 0.5, r = 0.5 * kDiameter;
    const Vec3 n{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
    Particles p = slab_particles(2);
    const double half = r + 0.5e-6;
    const double c[3] = {0.05, 0.05, 0.5 * kDepth};
    p.x[0] = c[0] - half * n.x, p.y[0] = c[1] - half * n.y, p.z[0] = c[2] - half * n.z;
    p.x[1] = c[0] + half * n.x, p.y[1] = c[1] + half * n.y, p.z[1] = c[2] + half * n.z;
    p.vx[0] = v0 * n.x, p.vy[0] = v0 * n.y, p.vz[0] = v0 * n.z;
    p.vx[1] = -v0 * n.x, p.vy[1] = -v0 * n.y, p.vz[1] = -v0 * n.z;
    DemSolver dem(law, Box{0.1, 0.1, kDepth}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    for (int s = 0; s < 600; ++s) dem.step(p);
    const std::size_t a = index_of(p, 0), b = index_of(p, 1);
    const Vec3 dv{p.vx[b] - p.vx[a], p.vy[b] - p.vy[a], p.vz[b] - p.vz[a]};
    EXPECT_NEAR(dot(dv, n) / (2 * v0), kRestitution, 0.01 * kRestitution);
    EXPECT_NEAR(std::sqrt(dot(cross(dv, n), cross(dv, n))), 0.0, 1e-9) << "no tangential motion from a head-on impact";
}

TEST(SlabDem, SlabIsTheSameOnOneAndTwoThreads) {
    // A polydisperse slab falling into a heap with friction and rolling resistance, 5 diameters deep.
    Random rng(9);
    const std::size_t n = 1500;
    Particles a = slab_particles(n);
    const double pitch = 1.25e-3, width = 0.03, depth = 5e-3;
    const int nx = int(width / pitch), nz = int(depth / pitch);
    for (std::size_t i = 0; i < n; ++i) {
        a.set_sphere(i, rng.uniform(0.35e-3, 0.6e-3), kDensity);
        a.x[i] = pitch * (0.5 + double(i % std::size_t(nx)));
        a.z[i] = pitch * (0.5 + double((i / std::size_t(nx)) % std::size_t(nz))) + 0.1e-3;
        a.y[i] = pitch * (0.5 + double(i / std::size_t(nx * nz)));
        a.vx[i] = rng.uniform(-0.3, 0.3), a.vy[i] = rng.uniform(-0.3, 0.3), a.vz[i] = rng.uniform(-0.3, 0.3);
    }
    Particles b = a;
    PpLaw law = slab_law(0.3);
    law.model.rolling = true;
    law.model.pair.rolling_friction = law.model.wall.rolling_friction = law.model.front_back.rolling_friction = 0.02;
    const Box box{width, 0.05, depth};
    DemSolver one(law, box, 2e-6, 9.81, 0.2e-3, 1), two(law, box, 2e-6, 9.81, 0.2e-3, 2);
    one.initialise(a);
    two.initialise(b);
    std::size_t contact_steps = 0;  // contacts summed over the steps: the run exercises the contact law
    for (int s = 0; s < 3000; ++s) {
        one.step(a);
        two.step(b);
        contact_steps += one.contact_count();
    }
    EXPECT_GT(one.rebuild_count(), 1);
    EXPECT_GT(contact_steps, 20 * n);
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(a.id[i], b.id[i]);
        ASSERT_EQ(a.x[i], b.x[i]) << "particle " << a.id[i];
        ASSERT_EQ(a.z[i], b.z[i]);
        ASSERT_EQ(a.omega_x[i], b.omega_x[i]);
        ASSERT_GE(a.z[i], 0.0);
        ASSERT_LE(a.z[i], depth);
    }
}

}  // namespace
}  // namespace hotbed::test

#include "hotbed/simulation.hpp"

namespace hotbed::test {
namespace {

// A bidisperse slab of the paper's PP material (0.8 and 1.2 mm, half each by number), five large diameters
// deep, settled without gas from the placement lattice.
Case bidisperse_slab(int count) {
    Case c;
    c.bed.dimension = 3;
    c.bed.width = 0.02;
    c.bed.height = 0.12;
    c.bed.depth = 0.006;
    c.particles.count = count;
    c.particles.size_distribution = "discrete";
    c.particles.diameters = {0.8e-3, 1.2e-3};
    c.particles.fractions = {0.5, 0.5};
    c.gas.enabled = false;
    c.mixing.enabled = false;
    c.initial.settle_time = 0.0;
    return c;
}

TEST(SlabDem, PolydisperseSlabSettlesToARandomPacking) {
    const Case c = bidisperse_slab(4000);
    Simulation sim(c, 1);
    sim.run_until(0.4);
    const Particles& p = sim.particles();
    double volume = 0.0, top = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_GE(p.x[i], 0.0);
        ASSERT_LE(p.x[i], c.bed.width);
        ASSERT_GE(p.z[i], 0.0);
        ASSERT_LE(p.z[i], c.bed.depth);
        ASSERT_GE(p.y[i], 0.0);
        top = std::max(top, p.y[i]);
    }
    EXPECT_LT(sim.dem().stats().max_overlap_ratio, 0.01) << "overlap over the smaller diameter";
    // bulk solid fraction: centres in a band away from the plate and the surface (as LIGGGHTS' phi_bulk)
    const double surface = bed_surface_height(p, c.bed.width, 1.2e-3);
    const double y0 = 6e-3, y1 = surface - 6e-3;
    ASSERT_GT(y1 - y0, 0.01) << "a bed of 4,000 particles is ~2.5 cm deep";
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.y[i] > y0 && p.y[i] < y1) volume += p.mass[i] / c.particles.density;
    const double solid_fraction = volume / (c.bed.width * c.bed.depth * (y1 - y0));
    std::printf("[ report ] bidisperse slab: solid fraction %.4f, surface %.4f m, kinetic energy %.3g J\n",
                solid_fraction, surface, kinetic_energy(p));
    EXPECT_GT(solid_fraction, 0.55);
    EXPECT_LT(solid_fraction, 0.62);
    EXPECT_LT(kinetic_energy(p), 1e-9) << "at rest";
}

}  // namespace
}  // namespace hotbed::test
