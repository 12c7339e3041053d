// Verification of the contact model's parts (dem/contact_model.hpp) against closed forms, for spheres of
// unequal sizes: head-on restitution and contact time of the linear and Hertz normal parts (radius ratios 2
// and 4), Hertz's undamped contact time, a sphere rolling to rest against a constant rolling-resistance
// torque, rolling stops that never raise the energy of particles with many contacts, and the neighbour list
// and thread independence of a polydisperse bed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "hotbed/dem/packing.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

constexpr double kYoungsModulus = 1.0e7;  // Pa: a soft Hertz contact, so that a collision takes many steps
constexpr double kPoisson = 0.3;

ContactModel hertz_model(double restitution, double friction = 0.3) {
    ContactModel m;
    m.normal = NormalModel::hertz;
    m.pair.stiffness = 4.0 / 3.0 * hertz_effective_modulus(kYoungsModulus, kPoisson);
    m.pair.tangential_stiffness = 8.0 * mindlin_effective_shear_modulus(kYoungsModulus, kPoisson);
    m.pair.damping = hertz_damping_for_restitution(restitution);
    m.pair.friction = friction;
    m.wall = m.pair;
    return m;
}

struct Collision {
    double restitution;   // separation speed over approach speed
    double contact_time;  // s, from the first step with overlap to the step where it returns to zero
};

// Two spheres of radii r1 and r2 = ratio r1 (PP density) approach head-on along x at v0 each.
Collision head_on(const ContactModel& model, double ratio, double v0, double dt) {
    const double r1 = 0.5 * kDiameter, r2 = ratio * r1;
    const double gap = 1e-6;
    Particles p = particles_at({{0.05 - r1 - 0.5 * gap, 0.05, v0, 0.0}, {0.05 + r2 + 0.5 * gap, 0.05, -v0, 0.0}});
    p.set_sphere(0, r1, kDensity);
    p.set_sphere(1, r2, kDensity);
    DemSolver dem(model, Box{0.1, 0.1}, dt, 0.0, 0.5 * r1, 1);
    dem.initialise(p);
    double first = -1, last = -1;
    for (int s = 1; s < 2000000; ++s) {
        dem.step(p);
        const std::size_t a = index_of(p, 0), b = index_of(p, 1);
        const bool touching = p.x[b] - p.x[a] < r1 + r2;
        if (touching && first < 0) first = s * dt;
        if (touching) last = s * dt;
        if (!touching && first >= 0) break;
    }
    const std::size_t a = index_of(p, 0), b = index_of(p, 1);
    return {(p.vx[b] - p.vx[a]) / (2.0 * v0), last - first};
}

double pair_mass(double ratio) {
    const double m1 = pp_mass(), m2 = m1 * ratio * ratio * ratio;
    return effective(m1, m2);
}

TEST(ContactParts, LinearUnequalSpheresHeadOn) {
    const PpLaw law = pp_law();
    for (double ratio : {2.0, 4.0}) {
        const double m_eff = pair_mass(ratio), k = law.stiffness;
        const double c = dashpot_coefficient(kRestitution, m_eff, k);
        const double expected_time = kPi / std::sqrt(k / m_eff - (c / (2 * m_eff)) * (c / (2 * m_eff)));
        const Collision out = head_on(law, ratio, 0.5, expected_time / 400);
        EXPECT_NEAR(out.restitution, kRestitution, 0.01 * kRestitution) << "radius ratio " << ratio;
        EXPECT_NEAR(out.contact_time, expected_time, 0.01 * expected_time) << "radius ratio " << ratio;
    }
}

TEST(ContactParts, HertzUnequalSpheresHeadOn) {
    const double e_star = hertz_effective_modulus(kYoungsModulus, kPoisson), v0 = 0.5;
    for (double ratio : {2.0, 4.0}) {
        const double r1 = 0.5 * kDiameter, r_eff = effective(r1, ratio * r1), m_eff = pair_mass(ratio);
        const double t_hertz = hertz_contact_duration(m_eff, r_eff, e_star, 2.0 * v0);
        // undamped: Hertz's contact time (Johnson 1985)
        const Collision elastic = head_on(hertz_model(1.0), ratio, v0, t_hertz / 400);
        EXPECT_NEAR(elastic.restitution, 1.0, 0.01) << "radius ratio " << ratio;
        EXPECT_NEAR(elastic.contact_time, t_hertz, 0.01 * t_hertz) << "radius ratio " << ratio;
        // damped: the restitution asked for, at two impact speeds (it does not depend on the speed)
        for (double v : {0.1, 1.0}) {
            const Collision damped = head_on(hertz_model(kRestitution), ratio, v, t_hertz / 400);
            EXPECT_NEAR(damped.restitution, kRestitution, 0.01 * kRestitution) << "ratio " << ratio << ", v " << v;
        }
    }
}

TEST(ContactParts, HertzDampingGivesTheRestitutionAtAnyLevel) {
    EXPECT_EQ(hertz_damping_for_restitution(1.0), 0.0);
    double previous = 0.0;
    for (double e : {0.95, 0.9, 0.7, 0.5, 0.3}) {
        const double alpha = hertz_damping_for_restitution(e);
        EXPECT_GT(alpha, previous) << "less restitution needs more damping";
        previous = alpha;
    }
    // LIGGGHTS' form 2 sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2) is close to exact (within ~10 %) at e = 0.9.
    const double l = std::log(0.9), liggghts = 2.0 * std::sqrt(5.0 / 6.0) * -l / std::sqrt(l * l + kPi * kPi);
    EXPECT_NEAR(hertz_damping_for_restitution(0.9), liggghts, 0.1 * liggghts);
}

TEST(ContactParts, RollingResistanceStopsASphereAfterItsDistance) {
    // A sphere rolling without slip on the plate under gravity against a constant rolling torque
    // mu_r R F_n (R* = r at a wall): (m + I/r^2) dv/dt = -mu_r m g, so it stops after 7 v0^2 / (10 mu_r g).
    const double mu_r = 0.05, v0 = 0.1, g = 9.81, r = 0.5 * kDiameter;
    PpLaw law = pp_law(0.5);
    law.model.rolling = true;
    law.model.pair.rolling_friction = law.model.wall.rolling_friction = mu_r;
    const double t_c = contact_duration(kRestitution, law.mass, law.stiffness);
    const double dt = t_c / 40;
    const double x0 = 0.02;
    Particles p = particles_at({{x0, r - law.mass * g / law.stiffness, v0, 0.0}});
    p.omega[0] = -v0 / r;  // rolling to the right: the contact point at rest
    DemSolver dem(law, Box{0.1, 0.1}, dt, g, 0.2e-3, 1);
    dem.initialise(p);
    const double expected = 7.0 * v0 * v0 / (10.0 * mu_r * g);
    const int steps = int(1.5 * (v0 / (5.0 / 7.0 * mu_r * g)) / dt);
    for (int s = 0; s < steps; ++s) dem.step(p);
    EXPECT_NEAR(p.x[0] - x0, expected, 0.01 * expected);
    EXPECT_NEAR(p.vx[0], 0.0, 1e-3 * v0) << "at rest";
}

// The spin update of a cluster under rolling torques alone (no other force), in the solver's time stepping:
// the half-step spins take dt times each particle's summed torques over its inertia (velocity Verlet's two
// half kicks with the same torque). pairs: the touching pairs; walls: the particles touching a wall. Returns
// the largest ratio of the rotational kinetic energy to the one before over `steps` steps.
double spin_energy_growth(int dimension, std::vector<Vec3> w, const std::vector<double>& inertia,
                          const std::vector<std::pair<int, int>>& pairs, const std::vector<Vec3>& pair_n,
                          const std::vector<int>& walls, double stop_time, double dt, int steps) {
    const double huge = 1e6, f_n = 1.0, r = 0.5e-3;  // mu_r R* |F_n| far above any stop: each contact stops
    auto energy = [&] {
        double e = 0.0;
        for (std::size_t i = 0; i < w.size(); ++i)
            e += 0.5 * inertia[i] * (w[i].x * w[i].x + w[i].y * w[i].y + w[i].z * w[i].z);
        return e;
    };
    double worst = 0.0, before = energy();
    for (int s = 0; s < steps; ++s) {
        std::vector<Vec3> t(w.size(), Vec3{0.0, 0.0, 0.0});
        for (std::size_t m = 0; m < pairs.size(); ++m) {
            const auto [i, j] = pairs[m];
            const double i_rel = effective(inertia[std::size_t(i)], inertia[std::size_t(j)]);
            const Vec3& a = w[std::size_t(i)];
            const Vec3& b = w[std::size_t(j)];
            Vec3 roll{0.0, 0.0, 0.0};
            if (dimension == 3) {
                roll = rolling_torque(Vec3{a.x - b.x, a.y - b.y, a.z - b.z}, pair_n[m], f_n, 0.5 * r, huge,
                                      i_rel, stop_time);
            } else {
                roll.z = rolling_torque(a.z - b.z, f_n, 0.5 * r, huge, i_rel, stop_time);
            }
            t[std::size_t(i)] = {t[std::size_t(i)].x + roll.x, t[std::size_t(i)].y + roll.y,
                                 t[std::size_t(i)].z + roll.z};
            t[std::size_t(j)] = {t[std::size_t(j)].x - roll.x, t[std::size_t(j)].y - roll.y,
                                 t[std::size_t(j)].z - roll.z};
        }
        for (const int i : walls) {
            const Vec3& a = w[std::size_t(i)];
            Vec3 roll{0.0, 0.0, 0.0};
            if (dimension == 3)
                roll =
                    rolling_torque(a, Vec3{0.0, -1.0, 0.0}, f_n, r, huge, inertia[std::size_t(i)], stop_time);
            else
                roll.z = rolling_torque(a.z, f_n, r, huge, inertia[std::size_t(i)], stop_time);
            t[std::size_t(i)] = {t[std::size_t(i)].x + roll.x, t[std::size_t(i)].y + roll.y,
                                 t[std::size_t(i)].z + roll.z};
        }
        for (std::size_t i = 0; i < w.size(); ++i) {
            const double k = dt / inertia[i];
            w[i] = {w[i].x + k * t[i].x, w[i].y + k * t[i].y, w[i].z + k * t[i].z};
        }
        const double now = energy();
        worst = std::max(worst, now / before);
        before = now;
    }
    return worst;
}

TEST(ContactParts, RollingStopsOfManyContactsNeverRaiseTheSpinEnergy) {
    // Equal spheres on a close-packed lattice, each inner one touching its 6 (2-D, triangular) or 12 (3-D,
    // face-centred cubic) neighbours, the bottom row on a wall, with random spins and a rolling resistance so
    // large that every contact applies its stop. A stop in one step per contact overshoots: the spins of a
    // particle with n contacts are updated by 1 - n/2 for the alternating mode (eigenvalues of the graph
    // Laplacian), so the energy grows ~ (n/2 - 1)^2 per step. The stop over rolling_stop_steps() steps never
    // raises it (docs/physics.md).
    const double dt = 1e-5, r = 0.5e-3, inertia = 0.4 * pp_mass() * r * r;
    for (int dimension : {2, 3}) {
        std::vector<std::array<double, 3>> centres;
        const int n_side = dimension == 2 ? 9 : 5;
        for (int k = 0; k < (dimension == 3 ? n_side : 1); ++k)
            for (int j = 0; j < n_side; ++j)
                for (int i = 0; i < n_side; ++i) {
                    if (dimension == 2)
                        centres.push_back({(i + 0.5 * (j % 2)) * 2 * r, j * std::sqrt(3.0) * r, 0.0});
                    else if ((i + j + k) % 2 == 0)
                        centres.push_back(
                            {i * std::sqrt(2.0) * r, j * std::sqrt(2.0) * r, k * std::sqrt(2.0) * r});  // fcc
                }
        std::vector<std::pair<int, int>> pairs;
        std::vector<Vec3> normals;
        std::vector<int> walls;
        int most = 0;
        std::vector<int> contacts(centres.size(), 0);
        for (std::size_t i = 0; i < centres.size(); ++i) {
            if (centres[i][1] < r) walls.push_back(int(i));
            for (std::size_t j = i + 1; j < centres.size(); ++j) {
                const double dx = centres[j][0] - centres[i][0], dy = centres[j][1] - centres[i][1],
                             dz = centres[j][2] - centres[i][2], d = std::sqrt(dx * dx + dy * dy + dz * dz);
                if (d > 2.0001 * r) continue;
                pairs.emplace_back(int(i), int(j));
                normals.push_back({dx / d, dy / d, dz / d});
                most = std::max({most, ++contacts[i], ++contacts[j]});
            }
        }
        ASSERT_EQ(most, dimension == 2 ? 6 : 12);
        Random rng(11);
        std::vector<Vec3> w(centres.size());
        for (Vec3& v : w)
            v = {dimension == 3 ? rng.uniform(-50, 50) : 0.0, dimension == 3 ? rng.uniform(-50, 50) : 0.0,
                 rng.uniform(-50, 50)};
        const std::vector<double> inertias(centres.size(), inertia);
        const double steps = rolling_stop_steps(dimension, r, r, inertia, inertia);
        EXPECT_EQ(steps, dimension == 2 ? 5.0 : 12.0);  // q n_p + n_w / 2: 6/2 + 4/2 and 18/2 + 6/2
        const double capped =
            spin_energy_growth(dimension, w, inertias, pairs, normals, walls, steps * dt, dt, 200);
        EXPECT_LE(capped, 1.0 + 1e-12) << dimension << "-D";
        const double one_step =
            spin_energy_growth(dimension, w, inertias, pairs, normals, walls, dt, dt, 200);
        EXPECT_GT(one_step, 2.0) << dimension << "-D: the stop within one step per contact overshoots";
    }
}

// Total mechanical energy of a bed under gravity g: translational and rotational kinetic energy plus m g y.
double mechanical_energy(const Particles& p, double g) {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
             0.5 * p.inertia[i] * p.omega[i] * p.omega[i] + p.mass[i] * g * p.y[i];
        if (p.dimension == 3)
            e += 0.5 * p.mass[i] * p.vz[i] * p.vz[i] +
                 0.5 * p.inertia[i] * (p.omega_x[i] * p.omega_x[i] + p.omega_y[i] * p.omega_y[i]);
    }
    return e;
}

// A bed dropped from a lattice into a packed column under gravity, with random spins and a huge rolling
// resistance (every contact applies its stop): its energy (kinetic, translational and rotational, plus
// m g y) can only be lost to the dashpots and to sliding, or stored in the springs, never grow. The issue's
// bed gained 1e3 J from 4e-8 J while settling, from particles with several contacts each applying a full
// stop. Equal spheres and radii 0.3-0.7 mm, in 2-D and in a 3-D slab. Returns the largest E(t) / E(0) - 1.
double packed_column_energy_gain(int dimension, bool mixed) {
    const double width = 7.5e-3, depth = 3e-3, pitch = 1.5e-3, g = 9.81;
    const std::size_t n = dimension == 3 ? 80 : 60;
    Random rng(21);
    Particles p;
    p.dimension = dimension;
    p.resize(n);
    const int nx = int(width / pitch), nz = dimension == 3 ? int(depth / pitch) : 1;
    for (std::size_t i = 0; i < n; ++i) {
        p.set_sphere(i, mixed ? rng.uniform(0.3e-3, 0.7e-3) : 0.5e-3, kDensity);
        p.x[i] = pitch * (0.5 + double(i % std::size_t(nx))) + rng.uniform(-0.05e-3, 0.05e-3);
        p.y[i] = pitch * (0.5 + double(i / std::size_t(nx * nz)));
        if (dimension == 3) p.z[i] = pitch * (0.5 + double((i / std::size_t(nx)) % std::size_t(nz)));
        p.omega[i] = rng.uniform(-200, 200);
        if (dimension == 3) p.omega_x[i] = rng.uniform(-200, 200), p.omega_y[i] = rng.uniform(-200, 200);
    }
    PpLaw law = pp_law(0.3);
    law.model.rolling = true;
    law.model.front_back = law.model.wall;
    law.model.pair.rolling_friction = law.model.wall.rolling_friction =
        law.model.front_back.rolling_friction = 1e6;
    const double dt =
        contact_duration(kRestitution, 0.5 * pp_mass() * 0.216, kStiffness) / 20;  // 0.3 mm radii
    DemSolver dem(law, Box{width, 0.05, dimension == 3 ? depth : 0.0}, dt, g, 0.2e-3, 1);
    dem.initialise(p);
    const double e0 = mechanical_energy(p, g);
    double worst = 0.0;
    std::size_t contacts = 0;
    for (int s = 0; s < int(0.12 / dt); ++s) {
        dem.step(p);
        worst = std::max(worst, mechanical_energy(p, g) / e0 - 1.0);
        contacts = dem.contact_count();
    }
    EXPECT_GT(contacts, n) << "a packed column: on average more than two particles touch each";
    return worst;
}

TEST(ContactParts, AHugeRollingResistanceNeverRaisesAPackedColumnsEnergy) {
    for (int dimension : {2, 3})
        for (bool mixed : {false, true})
            EXPECT_LT(packed_column_energy_gain(dimension, mixed), 1e-4)
                << dimension << "-D, " << (mixed ? "radii 0.3-0.7 mm" : "equal spheres");
}

// A bed of spheres of radii between 0.3 and 0.7 mm, scattered without overlap on a lattice.
Particles mixed_bed(std::size_t n, double width, std::uint64_t seed) {
    Random rng(seed);
    Particles p;
    p.resize(n);
    const double pitch = 1.5e-3;
    const int columns = int(width / pitch);
    for (std::size_t i = 0; i < n; ++i) {
        p.set_sphere(i, rng.uniform(0.3e-3, 0.7e-3), kDensity);
        p.x[i] = pitch * (0.5 + double(i % std::size_t(columns))) + rng.uniform(-0.05e-3, 0.05e-3);
        p.y[i] = pitch * (0.5 + double(i / std::size_t(columns)));
        p.vx[i] = rng.uniform(-0.2, 0.2);
        p.vy[i] = rng.uniform(-0.2, 0.2);
    }
    return p;
}

TEST(ContactParts, PolydisperseListHoldsThePairsWithinTheirReach) {
    const double width = 0.03, skin = 0.2e-3;
    Particles p = mixed_bed(600, width, 3);
    for (std::size_t i = 0; i < p.size(); ++i) p.y[i] *= 0.75;  // closer rows: some pairs within reach
    DemSolver dem(pp_law(), Box{width, 0.05}, 1e-6, 0.0, skin, 2);
    dem.initialise(p);
    EXPECT_FALSE(dem.uniform_sizes());
    std::size_t expected = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], reach = p.radius[i] + p.radius[j] + skin;
            expected += dx * dx + dy * dy < reach * reach ? 1 : 0;
        }
    EXPECT_GT(expected, 200u);
    EXPECT_EQ(dem.pair_count(), expected);
}

TEST(ContactParts, PolydisperseBedIsTheSameOnOneAndTwoThreads) {
    for (bool hertz : {false, true}) {
        Particles a = mixed_bed(800, 0.03, 5), b = a;
        ContactModel model = hertz ? hertz_model(0.9) : ContactModel(pp_law());
        model.rolling = true;
        model.pair.rolling_friction = model.wall.rolling_friction = 0.02;
        DemSolver one(model, Box{0.03, 0.06}, 2e-6, 9.81, 0.2e-3, 1), two(model, Box{0.03, 0.06}, 2e-6, 9.81, 0.2e-3, 2);
        one.initialise(a);
        two.initialise(b);
        for (int s = 0; s < 3000; ++s) {
            one.step(a);
            two.step(b);
        }
        EXPECT_GT(one.rebuild_count(), 1);
        for (std::size_t i = 0; i < a.size(); ++i) {
            ASSERT_EQ(a.id[i], b.id[i]);
            ASSERT_EQ(a.x[i], b.x[i]) << (hertz ? "hertz" : "linear") << ", particle " << a.id[i];
            ASSERT_EQ(a.vy[i], b.vy[i]);
            ASSERT_EQ(a.omega[i], b.omega[i]);
        }
    }
}

}  // namespace
}  // namespace hotbed::test
