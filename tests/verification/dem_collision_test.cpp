// Verification of the contact law (Eqs. A.5-A.8) against closed forms: binary and wall restitution,
// the sliding and sticking regimes of an oblique impact, and free fall (Eq. A.3 without contacts).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

constexpr double kTable1Step = 1.298e-5;  // s, the paper's PP time step (Table 1)

// Two equal particles approaching head-on; returns the measured restitution (separation over approach speed).
double binary_restitution(double dt) {
    const PpLaw law = pp_law();
    const double v0 = 0.5;  // m/s each
    Particles p = particles_at({{0.05 - 0.5005e-3, 0.05, v0, 0.0}, {0.05 + 0.5005e-3, 0.05, -v0, 0.0}});
    DemSolver dem(law, Box{0.1, 0.1}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    const double t_c = contact_duration(kRestitution, 0.5 * law.mass, law.stiffness);
    const int steps = int(std::ceil((3.0 * t_c + 1e-5) / dt));
    for (int s = 0; s < steps; ++s) dem.step(p);
    const std::size_t a = index_of(p, 0), b = index_of(p, 1);
    return (p.vx[b] - p.vx[a]) / (2.0 * v0);
}

double wall_restitution(double dt) {
    const PpLaw law = pp_law();
    const double v0 = 0.5;
    Particles p = particles_at({{0.05, 0.5005e-3, 0.0, -v0}});
    DemSolver dem(law, Box{0.1, 0.1}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const int steps = int(std::ceil((3.0 * t_c + 1e-5) / dt));
    for (int s = 0; s < steps; ++s) dem.step(p);
    return p.vy[0] / v0;
}

TEST(ContactLaw, DashpotCoefficientsMatchReference) {
    const PpLaw law = pp_law();
    // docs/paper-numbers.md 2.7: 7.923e-4 N s/m (pair, m_eff = m/2), 1.1205e-3 N s/m (wall, m_eff = m), PP.
    EXPECT_NEAR(law.damping_pair, 7.923e-4, 0.0005 * 7.923e-4);
    EXPECT_NEAR(law.damping_wall, 1.1205e-3, 0.0005 * 1.1205e-3);
    EXPECT_NEAR(pp_mass(), 3.4924e-7, 1e-4 * 3.4924e-7);
}

TEST(ContactLaw, BinaryCollisionReturnsRestitution) {
    const double t_c = contact_duration(kRestitution, 0.5 * pp_mass(), kStiffness);
    for (int per_collision : {20, 50, 200}) {
        const double e = binary_restitution(t_c / per_collision);
        EXPECT_NEAR(e, kRestitution, 0.01 * kRestitution) << per_collision << " steps per collision";
    }
    // Report (not hide) what the paper's Table 1 step gives: only ~3.6 steps resolve a collision.
    const double e_table = binary_restitution(kTable1Step);
    std::printf("[ report ] Table 1 step %.4g s = t_c/%.2f: binary restitution %.4f (target %.2f)\n",
                kTable1Step, t_c / kTable1Step, e_table, kRestitution);
    ::testing::Test::RecordProperty("table1_binary_restitution", std::to_string(e_table));
    EXPECT_TRUE(std::isfinite(e_table));
}

TEST(ContactLaw, WallImpactReturnsRestitution) {
    const double t_c = contact_duration(kRestitution, pp_mass(), kStiffness);
    for (int per_collision : {20, 50, 200}) {
        const double e = wall_restitution(t_c / per_collision);
        EXPECT_NEAR(e, kRestitution, 0.01 * kRestitution) << per_collision << " steps per collision";
    }
    const double e_table = wall_restitution(kTable1Step);
    std::printf("[ report ] Table 1 step: wall restitution %.4f (target %.2f), t_c/dt = %.2f\n", e_table,
                kRestitution, t_c / kTable1Step);
    EXPECT_TRUE(std::isfinite(e_table));
}

struct Impact {
    double vx, vy, omega;
};
// A particle hits the bottom plate with normal speed vn and tangential speed vt (no spin, no gravity).
Impact oblique_impact(double friction, double vn, double vt, int steps_per_collision) {
    const PpLaw law = pp_law(friction);
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / steps_per_collision;
    Particles p = particles_at({{0.05, 0.5e-3 + 0.5 * vn * dt, vt, -vn}});
    DemSolver dem(law, Box{0.1, 0.1}, dt, 0.0, 0.2e-3, 1);
    dem.initialise(p);
    for (int s = 0; s < 3 * steps_per_collision; ++s) dem.step(p);
    return {p.vx[0], p.vy[0], p.omega[0]};
}

TEST(ContactLaw, ObliqueImpactGrossSliding) {
    // Sliding throughout the contact (v_t/v_n > 7/2 mu (1 + e)): the tangential impulse is mu times the
    // normal one, J_n = m (1 + e) v_n, so v_t' = v_t - mu (1 + e) v_n and omega' = -5/2 mu (1 + e) v_n / r.
    const double mu = 0.3, vn = 0.5, vt = 2.0, r = 0.5 * kDiameter;
    ASSERT_GT(vt / vn, 3.5 * mu * (1 + kRestitution));
    const Impact out = oblique_impact(mu, vn, vt, 200);
    EXPECT_NEAR(out.vy, kRestitution * vn, 0.01 * kRestitution * vn);
    const double dvt = mu * (1 + kRestitution) * vn;
    EXPECT_NEAR(out.vx, vt - dvt, 0.01 * dvt);
    EXPECT_NEAR(out.omega, -2.5 * dvt / r, 0.01 * 2.5 * dvt / r);
}

TEST(ContactLaw, ObliqueImpactSticking) {
    // No sliding (mu huge): the contact point's tangential velocity u = v_t + omega r is a damped oscillator
    // m_t u'' + c u' + k u = 0 with m_t = m / (1 + m r^2 / I) = 2 m / 7, during the normal contact time
    // t_c; the tangential impulse is m_t (u(t_c) - u0).
    const double vn = 0.5, vt = 0.05, r = 0.5 * kDiameter;
    const PpLaw law = pp_law(1.0e6);
    const double m = law.mass;
    const auto [m_t, u_end] = sticking_impact(law, vt);
    const double impulse = m_t * (u_end - vt);
    const Impact out = oblique_impact(1.0e6, vn, vt, 400);
    const double vx_expected = vt + impulse / m, omega_expected = r * impulse / law.inertia;
    EXPECT_NEAR(out.vx, vx_expected, 0.01 * std::fabs(vt));
    EXPECT_NEAR(out.omega * r, omega_expected * r, 0.01 * std::fabs(vt));
    // The tangential restitution of the contact point: u' / u0.
    EXPECT_NEAR((out.vx + out.omega * r) / vt, u_end / vt, 0.02);
}

TEST(Integrator, FreeFallMatchesParabola) {
    const PpLaw law = pp_law();
    const double dt = 1.0e-5, g = 9.81, y0 = 0.09;
    Particles p = particles_at({{0.05, y0, 0.0, 0.0}});
    DemSolver dem(law, Box{0.1, 0.1}, dt, g, 0.2e-3, 1);
    dem.initialise(p);
    const int steps = 10000;  // 0.1 s, falls 4.9 cm
    for (int s = 0; s < steps; ++s) dem.step(p);
    const double t = steps * dt;
    EXPECT_NEAR(p.y[0], y0 - 0.5 * g * t * t, 1e-12);
    EXPECT_NEAR(p.vy[0], -g * t, 1e-12);
}

}  // namespace
}  // namespace hotbed::test

namespace hotbed::test {
namespace {

// The neighbour list holds exactly the pairs closer than 2 r + skin (brute force over all pairs), also where
// a tight cluster gives some particles more partners than the list builder's slots (its counting fallback).
std::size_t brute_force_pairs(const Particles& p, double cutoff) {
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
            pairs += dx * dx + dy * dy < cutoff * cutoff ? 1 : 0;
        }
    return pairs;
}

Particles scattered(std::size_t n, double width, double height, std::uint64_t seed) {
    Particles p;
    p.resize(n);
    p.set_spheres(0.5 * kDiameter, kDensity);
    std::uint64_t s = seed;
    auto uniform = [&] {  // SplitMix64
        s += 0x9E3779B97F4A7C15ULL;
        std::uint64_t z = s;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    for (std::size_t i = 0; i < n; ++i) {
        p.x[i] = kDiameter * 0.5 + uniform() * (width - kDiameter);
        p.y[i] = kDiameter * 0.5 + uniform() * (height - kDiameter);
        p.id[i] = std::int32_t(i);
    }
    return p;
}

TEST(NeighbourList, HoldsExactlyThePairsWithinTheCutoff) {
    const double width = 0.02, height = 0.03, skin = 0.25 * kDiameter;
    Particles p = scattered(400, width, height, 7);
    DemSolver dem(pp_law(), Box{width, height}, 1e-6, 0.0, skin, 1);
    dem.initialise(p);
    const std::size_t expected = brute_force_pairs(p, kDiameter + skin);
    EXPECT_GT(expected, 100u);
    EXPECT_EQ(dem.pair_count(), expected);
}

// In a 3-D slab: columns through the depth when it is a few cells deep, cells through the depth too when it
// is deeper (kMinDepthCells); either way exactly the pairs within the cutoff in 3-D.
std::size_t brute_force_pairs_3d(const Particles& p, double cutoff) {
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
            pairs += dx * dx + dy * dy + dz * dz < cutoff * cutoff ? 1 : 0;
        }
    return pairs;
}

TEST(NeighbourList, HoldsExactlyThePairsWithinTheCutoffInShallowAndDeepSlabs) {
    const double width = 0.012, height = 0.015, skin = 0.25 * kDiameter;
    // 3 and 12 diameters deep: 2 and 9 cells of 2 r + skin through the depth
    for (const double depth : {3.0 * kDiameter, 12.0 * kDiameter}) {
        for (const int threads : {1, 2}) {
            Particles p = scattered(1500, width, height, 5);
            p.dimension = 3;
            p.resize(p.size());
            std::uint64_t s = 99;
            for (std::size_t i = 0; i < p.size(); ++i) {  // z: a Weyl sequence over the depth
                s += 0x9E3779B97F4A7C15ULL;
                p.z[i] = 0.5 * kDiameter + double(s >> 11) * 0x1.0p-53 * (depth - kDiameter);
            }
            DemSolver dem(pp_law(), Box{width, height, depth}, 1e-6, 0.0, skin, threads);
            dem.initialise(p);
            const std::size_t expected = brute_force_pairs_3d(p, kDiameter + skin);
            EXPECT_GT(expected, 500u) << depth;
            EXPECT_EQ(dem.pair_count(), expected) << "depth " << depth << ", threads " << threads;
        }
    }
}

TEST(NeighbourList, ClusterBeyondTheSlotsFallsBackToCounting) {
    const double width = 0.02, height = 0.03, skin = 0.25 * kDiameter;
    Particles p = scattered(200, width, height, 11);
    // 40 particles within 0.2 d of one point: each has 39 partners, more than any slot count.
    for (std::size_t i = 0; i < 40; ++i) {
        p.x[i] = 0.01 + 0.2 * kDiameter * std::cos(0.7 * double(i)) * double(i) / 40.0;
        p.y[i] = 0.015 + 0.2 * kDiameter * std::sin(0.7 * double(i)) * double(i) / 40.0;
    }
    DemSolver dem(pp_law(), Box{width, height}, 1e-6, 0.0, skin, 2);
    dem.initialise(p);
    const std::size_t expected = brute_force_pairs(p, kDiameter + skin);
    EXPECT_GE(expected, 40u * 39u / 2u);
    EXPECT_EQ(dem.pair_count(), expected);
}

}  // namespace
}  // namespace hotbed::test
