// The gas-particle coupling on the 3-D gas grid (coupling/gas_particle_coupling_3d.hpp) against closed
// forms, the exact sphere-box volume, the 2-D coupling on a one-cell-deep grid, momentum conservation, the
// x <-> z symmetry, and the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/coupling/gas_particle_coupling_3d.hpp"
#include "hotbed/coupling/sphere_box_volume.hpp"

namespace hotbed {
namespace {

constexpr double kRho = 1.2, kMu = 1.8e-5;

Particles particles_3d(std::size_t n) {
    Particles p;
    p.dimension = 3;
    p.resize(n);
    return p;
}

// n particles over the box of g: a fraction `dense` of them in its lower half, the rest above; radii r0 or,
// with r_hi > r0, uniform in [r0, r_hi]; random velocities; sorted by height (as the DEM sorts them) when
// `sorted`. Some spheres reach past the grid's edges.
Particles scatter(const StaggeredGrid3d& g, std::size_t n, double dense, double r0, double r_hi,
                  std::uint64_t seed, bool sorted = true) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Particles p = particles_3d(n);
    std::vector<double> ys(n);
    for (std::size_t l = 0; l < n; ++l)
        ys[l] = double(l) < dense * double(n) ? 0.5 * g.height() * unit(rng) : 0.5 * g.height() * (1.0 + unit(rng));
    if (sorted) std::sort(ys.begin(), ys.end());
    for (std::size_t l = 0; l < n; ++l) {
        p.x[l] = g.width() * unit(rng);
        p.y[l] = ys[l];
        p.z[l] = g.depth() * unit(rng);
        p.vx[l] = 0.2 * (unit(rng) - 0.5);
        p.vy[l] = 0.4 * (unit(rng) - 0.5);
        p.vz[l] = 0.2 * (unit(rng) - 0.5);
        p.set_sphere(l, r_hi > r0 ? r0 + (r_hi - r0) * unit(rng) : r0, 900.0);
    }
    return p;
}

void random_gas(GasFields3d& f, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (double& u : f.ux) u = unit(rng) - 0.5;
    for (double& u : f.uy) u = 1.5 * unit(rng);
    for (double& u : f.uz) u = unit(rng) - 0.5;
}

CouplingProperties properties(DragLaw law, double d, int threads = 1) {
    return CouplingProperties{kRho, kMu, d, law, 0.2, threads};
}

double max_abs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

TEST(GasParticleCoupling3d, PiecesAreTheExactSphereVolumeInEachCell) {
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(6, 7, 5, 0.024, 0.021, 0.02);  // 4 x 3 x 4 mm cells
    const std::size_t n = 3000;
    const Particles p = scatter(g, n, 0.5, 0.3e-3, 1.5e-3, 11, false);
    GasParticleCoupling3d coupling(g, properties(DragLaw::gidaspow, 1.5e-3), n);
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    coupling.deposit(p, f);
    // the cell (i, j, k)'s box, the edge cells reaching far beyond the grid (to "infinity")
    auto box = [&](int c, std::array<double, 3>& lo, std::array<double, 3>& hi) {
        const int i = c % g.nx, j = (c / g.nx) % g.ny, k = c / (g.nx * g.ny);
        const int idx[3] = {i, j, k}, cells[3] = {g.nx, g.ny, g.nz};
        const double h[3] = {g.dx, g.dy, g.dz};
        for (int a = 0; a < 3; ++a) {
            lo[a] = idx[a] == 0 ? -1.0 : idx[a] * h[a];
            hi[a] = idx[a] == cells[a] - 1 ? 1.0 : (idx[a] + 1) * h[a];
        }
    };
    std::vector<double> expected(g.cell_count(), 0.0);
    double worst_sum = 0, worst_piece = 0;
    int cells_met[9] = {};  // spheres meeting 1, 2, 4 and 8 cells: every case of the split
    for (std::size_t l = 0; l < n; ++l) {
        const CellPieces3d& s = coupling.pieces()[l];
        const double volume = sphere_volume_of_radius(p.radius[l]);
        double sum = 0;
        int met = 0;
        for (int k = 0; k < 8; ++k) {
            sum += s.volume[k];
            met += s.volume[k] > 0.0;
            ASSERT_GE(s.cell[k], 0);
            ASSERT_LT(s.cell[k], int(g.cell_count()));
            for (int m = 0; m < k; ++m)  // a cell appears once among the used pieces
                if (s.volume[k] > 0 && s.volume[m] > 0) {
                    ASSERT_NE(s.cell[k], s.cell[m]);
                }
            if (s.volume[k] == 0.0) continue;
            std::array<double, 3> lo, hi;
            box(s.cell[k], lo, hi);
            const double exact = sphere_box_volume({p.x[l], p.y[l], p.z[l]}, p.radius[l], lo, hi);
            worst_piece = std::max(worst_piece, std::abs(s.volume[k] - exact) / volume);
        }
        worst_sum = std::max(worst_sum, std::abs(sum - volume) / volume);
        ++cells_met[met];
        for (int c = 0; c < int(g.cell_count()); ++c) {  // every cell's exact share, also those not named
            std::array<double, 3> lo, hi;
            box(c, lo, hi);
            expected[std::size_t(c)] += sphere_box_volume({p.x[l], p.y[l], p.z[l]}, p.radius[l], lo, hi);
        }
    }
    double worst_cell = 0;
    const double v_ref = sphere_volume_of_radius(1.5e-3);
    for (std::size_t c = 0; c < g.cell_count(); ++c) {
        worst_cell = std::max(worst_cell, std::abs(coupling.solid_volume()[c] - expected[c]) / std::max(expected[c], v_ref));
        EXPECT_NEAR(f.voidage[c], std::max(0.2, 1.0 - coupling.solid_volume()[c] / g.cell_volume()), 1e-15);
    }
    std::printf("[ report ] 3000 spheres (%d in 1 cell, %d in 2, %d in 4, %d in 8): pieces vs volume %.2e, piece vs "
                "sphere_box_volume %.2e, cell %.2e (rel.)\n", cells_met[1], cells_met[2], cells_met[4], cells_met[8],
                worst_sum, worst_piece, worst_cell);
    for (const int m : {1, 2, 4, 8}) EXPECT_GT(cells_met[m], 20);
    EXPECT_LT(worst_sum, 1e-14);
    EXPECT_LT(worst_piece, 1e-13);
    EXPECT_LT(worst_cell, 1e-13);
    EXPECT_FALSE(coupling.equal_sizes());
}

// The same bed on the 2-D grid of depth dz and the 3-D grid with nz = 1.
struct SlabPair {
    StaggeredGrid g2 = StaggeredGrid::over_bed(8, 12, 0.032, 0.048, 0.002);
    StaggeredGrid3d g3 = StaggeredGrid3d::over_bed(8, 12, 1, 0.032, 0.048, 0.002);
    Particles p3, p2;
    GasFields3d f3 = GasFields3d::for_grid(g3, 1.0);
    GasFields f2 = GasFields::for_grid(g2, 1.0);
    SlabPair(double r0, double r_hi) {
        p3 = scatter(g3, 700, 0.85, r0, r_hi, 5);
        for (double& v : p3.vz) v = 0.0;  // the 2-D gas has no w
        p2.resize(p3.size());
        for (std::size_t l = 0; l < p3.size(); ++l) {
            p2.x[l] = p3.x[l];
            p2.y[l] = p3.y[l];
            p2.vx[l] = p3.vx[l];
            p2.vy[l] = p3.vy[l];
            p2.set_sphere(l, p3.radius[l], 900.0);
        }
        random_gas(f3, 17);
        f2.ux = f3.ux;  // the layouts of layer 0 and the 2-D grid agree
        f2.uy = f3.uy;
        std::fill(f3.uz.begin(), f3.uz.end(), 0.0);
    }
};

double worst_relative(std::span<const double> a, std::span<const double> b, double floor) {
    double w = 0;
    for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), floor));
    return w;
}

TEST(GasParticleCoupling3d, OneCellDeepEqualsTheTwoDimensionalCoupling) {
    const double d = 1.5e-3;
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::paper, DragLaw::beetstra}) {
        for (const bool mixed : {false, true}) {
            SCOPED_TRACE(testing::Message() << "law " << int(law) << (mixed ? " mixed" : " equal"));
            SlabPair s(mixed ? 0.5e-3 : 0.5 * d, mixed ? 1.0e-3 : 0.0);
            GasParticleCoupling c2(s.g2, properties(law, d), s.p2.size());
            GasParticleCoupling3d c3(s.g3, properties(law, d), s.p3.size());
            c2.deposit(s.p2, s.f2);
            c3.deposit(s.p3, s.f3);
            c2.exchange_coefficients(s.p2, s.f2);
            c3.exchange_coefficients(s.p3, s.f3);
            const CouplingTotals t2 = c2.particle_forces(s.p2, s.f2);
            const CouplingTotals t3 = c3.particle_forces(s.p3, s.f3);
            EXPECT_EQ(c3.equal_sizes(), !mixed);
            int ergun = 0;
            for (double eps : s.f3.voidage) ergun += eps < 0.8;
            if (law != DragLaw::beetstra) {  // both laws are exercised
                EXPECT_GT(ergun, 10);
                EXPECT_LT(ergun, int(s.f3.voidage.size()) - 10);
            }
            const double eps_err = worst_relative(s.f3.voidage, s.f2.voidage, 1.0);
            const double beta_err = worst_relative(c3.beta(), c2.beta(), 1e-3 * max_abs({c2.beta().begin(), c2.beta().end()}));
            const double v_err = std::max(worst_relative(c3.drag_solid_vx(), c2.drag_solid_vx(), 0.1),
                                          worst_relative(c3.drag_solid_vy(), c2.drag_solid_vy(), 0.1));
            const double f_floor = 1e-3 * std::max(max_abs(s.p2.gas_fx), max_abs(s.p2.gas_fy));
            const double f_err = std::max(worst_relative(s.p3.gas_fx, s.p2.gas_fx, f_floor),
                                          worst_relative(s.p3.gas_fy, s.p2.gas_fy, f_floor));
            std::printf("[ report ] nz = 1 vs 2-D, law %d %s: %d Ergun cells; eps %.1e, beta %.1e, v_s %.1e, "
                        "forces %.1e (rel.)\n", int(law), mixed ? "mixed" : "equal", ergun, eps_err, beta_err,
                        v_err, f_err);
            EXPECT_LT(eps_err, 1e-13);
            EXPECT_LT(beta_err, 1e-12);
            EXPECT_LT(v_err, 1e-12);
            EXPECT_LT(f_err, 1e-12);
            EXPECT_NEAR(t3.drag_x, t2.drag_x, 1e-12 * std::abs(t2.drag_x) + 1e-18);
            EXPECT_NEAR(t3.drag_y, t2.drag_y, 1e-12 * std::abs(t2.drag_y));
            EXPECT_NEAR(t3.pressure_y, t2.pressure_y, 1e-12 * std::abs(t2.pressure_y));
            // no w and no v_z: no force through the depth
            EXPECT_EQ(max_abs(s.p3.gas_fz), 0.0);
            EXPECT_EQ(t3.drag_z, 0.0);
            EXPECT_EQ(t3.pressure_z, 0.0);
            if (mixed) {
                double d_err = 0;
                for (int c = 0; c < int(s.g3.cell_count()); ++c)
                    d_err = std::max(d_err, std::abs(c3.cell_diameter(c) - c2.cell_diameter(c)) / d);
                EXPECT_LT(d_err, 1e-12);
            }
        }
    }
}


// A 3-D bed with dense and dilute cells, random gas in all three components.
struct Bed3d {
    StaggeredGrid3d g = StaggeredGrid3d::over_bed(6, 10, 5, 0.024, 0.04, 0.02);  // 4 mm cells
    Particles p;
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    Bed3d(std::size_t n, double r0, double r_hi, bool sorted = true) {
        p = scatter(g, n, 0.9, r0, r_hi, 23, sorted);
        random_gas(f, 29);
    }
};

TEST(GasParticleCoupling3d, DragOnTheParticlesIsWhatTheGasLoses) {
    // sum over particles of the drag = sum over cells of V beta (u_c - v_s): the gas receives the opposite
    // (momentum exchange), in x, y and z; and the pressure-gradient force of Eq. (A.16) sums to
    // sum_c V_s,c beta (u_c - v_s) / eps_c plus the buoyancy.
    const double d = 1.5e-3;
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::paper, DragLaw::beetstra}) {
        for (const bool mixed : {false, true}) {
            SCOPED_TRACE(testing::Message() << "law " << int(law) << (mixed ? " mixed" : " equal"));
            Bed3d b(2500, mixed ? 0.5e-3 : 0.5 * d, mixed ? 1.0e-3 : 0.0);
            GasParticleCoupling3d c(b.g, properties(law, d, 2), b.p.size());
            c.deposit(b.p, b.f);
            c.exchange_coefficients(b.p, b.f);
            const CouplingTotals t = c.particle_forces(b.p, b.f);
            double gas[3] = {0, 0, 0}, scale[3] = {0, 0, 0}, press[3] = {0, 0, 0};
            for (int k = 0; k < b.g.nz; ++k)
                for (int j = 0; j < b.g.ny; ++j)
                    for (int i = 0; i < b.g.nx; ++i) {
                        const int cell = b.g.cell(i, j, k);
                        const CellVelocity3d u = cell_gas_velocity(b.f, b.g, i, j, k);
                        const double vb = b.g.cell_volume() * c.beta()[cell];
                        const double w[3] = {u.x - c.drag_solid_vx()[cell], u.y - c.drag_solid_vy()[cell],
                                             u.z - c.drag_solid_vz()[cell]};
                        for (int a = 0; a < 3; ++a) {
                            gas[a] -= vb * w[a];  // what the gas receives
                            scale[a] += std::abs(vb * w[a]);
                            press[a] += c.solid_volume()[cell] * c.beta()[cell] * w[a] / b.f.voidage[cell];
                        }
                    }
            double buoyancy = 0, sum_f[3] = {0, 0, 0};
            for (std::size_t l = 0; l < b.p.size(); ++l) {
                buoyancy += sphere_volume_of_radius(b.p.radius[l]) * kRho * kGravity;
                sum_f[0] += b.p.gas_fx[l];
                sum_f[1] += b.p.gas_fy[l];
                sum_f[2] += b.p.gas_fz[l];
            }
            press[1] += buoyancy;
            const double drag[3] = {t.drag_x, t.drag_y, t.drag_z}, pressure[3] = {t.pressure_x, t.pressure_y, t.pressure_z};
            double worst = 0;
            for (int a = 0; a < 3; ++a) {
                worst = std::max(worst, std::abs(drag[a] + gas[a]) / scale[a]);
                EXPECT_NEAR(drag[a], -gas[a], 1e-13 * scale[a]) << "axis " << a;
                EXPECT_NEAR(pressure[a], press[a], 1e-12 * (std::abs(press[a]) + scale[a])) << "axis " << a;
                EXPECT_NEAR(sum_f[a], drag[a] + pressure[a], 1e-12 * (std::abs(press[a]) + scale[a])) << "axis " << a;
            }
            std::printf("[ report ] momentum exchange, law %d %s: drag %.3e %.3e %.3e N, |sum F + gas| / sum |.| %.1e\n",
                        int(law), mixed ? "mixed" : "equal", drag[0], drag[1], drag[2], worst);
        }
    }
}

TEST(GasParticleCoupling3d, PackedBedGivesErgunsBeta) {
    // 27 spheres of 1 mm on a lattice of pitch 4/3 mm inside every 4 mm cell (wholly inside it): eps =
    // 1 - 27 pi d^3 / (6 h^3) = 0.779 < 0.8, Ergun (Eq. A.9) with the slip |u - v| in three components.
    const double d = 1e-3, h = 4e-3, pitch = h / 3;
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(3, 3, 3, 3 * h, 3 * h, 3 * h);
    Particles p = particles_3d(27 * 27);
    std::size_t n = 0;
    for (int a = 0; a < 9; ++a)  // y-major, as the DEM sorts them
        for (int c = 0; c < 9; ++c)
            for (int b = 0; b < 9; ++b, ++n) {
                p.x[n] = (b + 0.5) * pitch;
                p.y[n] = (a + 0.5) * pitch;
                p.z[n] = (c + 0.5) * pitch;
                p.vx[n] = 0.01;
                p.vy[n] = -0.02;
                p.vz[n] = 0.03;
                p.set_sphere(n, 0.5 * d, 900.0);
            }
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    std::fill(f.ux.begin(), f.ux.end(), 0.1);
    std::fill(f.uy.begin(), f.uy.end(), 0.5);
    std::fill(f.uz.begin(), f.uz.end(), -0.2);
    const double w[3] = {0.1 - 0.01, 0.5 + 0.02, -0.2 - 0.03};
    const double slip = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double vp = kPi * d * d * d / 6.0, eps = 1.0 - 27.0 * vp / (h * h * h);
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::paper}) {
        GasParticleCoupling3d c(g, properties(law, d), p.size());
        c.deposit(p, f);
        c.exchange_coefficients(p, f);
        c.particle_forces(p, f);
        // Eq. (A.9): 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u - v| / d, /eps more as printed
        double beta = 150.0 * (1 - eps) * (1 - eps) * kMu / (eps * d * d) + 1.75 * (1 - eps) * kRho * slip / d;
        if (law == DragLaw::paper) beta /= eps;
        double worst = 0;
        for (std::size_t cell = 0; cell < g.cell_count(); ++cell) {
            EXPECT_NEAR(f.voidage[cell], eps, 1e-15);
            worst = std::max(worst, std::abs(c.beta()[cell] - beta) / beta);
        }
        // each particle: a 27th of the cell's drag beta V (u - v), plus V_p beta (u - v) / eps (Eq. A.16) and
        // the buoyancy V_p rho_g g
        const double share = beta * h * h * h / 27.0 + vp * beta / eps;
        const double expected[3] = {share * w[0], share * w[1] + vp * kRho * kGravity, share * w[2]};
        double worst_f = 0;
        for (std::size_t l = 0; l < p.size(); ++l) {
            const double got[3] = {p.gas_fx[l], p.gas_fy[l], p.gas_fz[l]};
            for (int a = 0; a < 3; ++a) worst_f = std::max(worst_f, std::abs(got[a] - expected[a]) / std::abs(expected[a]));
        }
        std::printf("[ report ] packed bed eps %.4f, law %d: beta %.6e kg/m^3/s, worst rel. error beta %.1e, forces %.1e\n",
                    eps, int(law), beta, worst, worst_f);
        EXPECT_LT(worst, 1e-14);
        EXPECT_LT(worst_f, 1e-13);
    }
}

TEST(GasParticleCoupling3d, SingleParticleFeelsWenYu) {
    // One 1 mm sphere in the middle of a 10 mm cell (eps = 1 - V_p / V_cell), uniform gas: Eqs. (A.10)-(A.12)
    // gamma = 3 pi mu d / eps (1 + 0.15 Re^0.687) eps^-1.65 (Re < 1000) or (pi/8) d^2 rho 0.44 |w| eps^-1.65,
    // Re = rho eps d |w| / mu; the force gamma w (1 + V_p / (eps V_cell)) + V_p rho g on y (Eq. A.16).
    const double d = 1e-3, h = 1e-2;
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(3, 3, 3, 3 * h, 3 * h, 3 * h);
    Particles p = particles_3d(1);
    p.x[0] = 1.4 * h;
    p.y[0] = 1.55 * h;
    p.z[0] = 1.6 * h;
    p.vx[0] = 0.05;
    p.vy[0] = -0.1;
    p.vz[0] = 0.2;
    p.set_sphere(0, 0.5 * d, 900.0);
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    std::fill(f.ux.begin(), f.ux.end(), 0.3);
    std::fill(f.uy.begin(), f.uy.end(), 1.2);
    std::fill(f.uz.begin(), f.uz.end(), -0.4);
    const double w[3] = {0.3 - 0.05, 1.2 + 0.1, -0.4 - 0.2};
    const double slip = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double vp = kPi * d * d * d / 6.0, eps = 1.0 - vp / (h * h * h);
    for (const double rho : {kRho, 20.0}) {  // Re ~ 100 and ~ 1500: both branches of Eq. (A.11)-(A.12)
        CouplingProperties props = properties(DragLaw::gidaspow, d);
        props.gas_density = rho;
        GasParticleCoupling3d c(g, props, 1);
        c.deposit(p, f);
        c.exchange_coefficients(p, f);
        c.particle_forces(p, f);
        const double re = rho * eps * d * slip / kMu;
        const double gamma = re < 1000 ? 3 * kPi * kMu * d / eps * (1 + 0.15 * std::pow(re, 0.687)) * std::pow(eps, -1.65)
                                       : kPi / 8 * d * d * rho * 0.44 * slip * std::pow(eps, -1.65);
        const int cell = g.cell(1, 1, 1);
        EXPECT_NEAR(c.beta()[std::size_t(cell)], gamma / (h * h * h), 1e-14 * gamma / (h * h * h));
        EXPECT_NEAR(c.drag_solid_vz()[std::size_t(cell)], 0.2, 1e-15);
        const double k = gamma * (1.0 + vp / (eps * h * h * h));
        const double expected[3] = {k * w[0], k * w[1] + vp * rho * kGravity, k * w[2]};
        const double got[3] = {p.gas_fx[0], p.gas_fy[0], p.gas_fz[0]};
        double worst = 0;
        for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(got[a] - expected[a]) / std::abs(expected[a]));
        std::printf("[ report ] single particle Re %.1f: gamma %.6e kg/s, force (%.6e, %.6e, %.6e) N, rel. error %.1e\n",
                    re, gamma, got[0], got[1], got[2], worst);
        EXPECT_LT(worst, 1e-13);
    }
}


TEST(GasParticleCoupling3d, ExchangingXAndZExchangesTheForces) {
    // The bed mirrored in the plane x = z (grid, positions, velocities, gas faces): gravity is along y, so the
    // coupling must give the same voidage and beta in the mirrored cells and the forces with x and z exchanged.
    const double d = 1.5e-3;
    const StaggeredGrid3d ga = StaggeredGrid3d::over_bed(5, 7, 4, 0.020, 0.021, 0.020);  // 4 x 3 x 5 mm
    const StaggeredGrid3d gb = StaggeredGrid3d::over_bed(4, 7, 5, 0.020, 0.021, 0.020);  // 5 x 3 x 4 mm
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::beetstra}) {
        for (const bool mixed : {false, true}) {
            SCOPED_TRACE(testing::Message() << "law " << int(law) << (mixed ? " mixed" : " equal"));
            Particles pa = scatter(ga, 1500, 0.8, mixed ? 0.4e-3 : 0.5 * d, mixed ? 1.0e-3 : 0.0, 31);
            Particles pb = pa;
            pb.x = pa.z;
            pb.z = pa.x;
            pb.vx = pa.vz;
            pb.vz = pa.vx;
            GasFields3d fa = GasFields3d::for_grid(ga, 1.0), fb = GasFields3d::for_grid(gb, 1.0);
            random_gas(fa, 37);
            for (int k = 0; k < ga.nz; ++k)
                for (int j = 0; j < ga.ny; ++j)
                    for (int i = 0; i <= ga.nx; ++i) fb.uz[gb.face_z(k, j, i)] = fa.ux[ga.face_x(i, j, k)];
            for (int k = 0; k <= ga.nz; ++k)
                for (int j = 0; j < ga.ny; ++j)
                    for (int i = 0; i < ga.nx; ++i) fb.ux[gb.face_x(k, j, i)] = fa.uz[ga.face_z(i, j, k)];
            for (int k = 0; k < ga.nz; ++k)
                for (int j = 0; j <= ga.ny; ++j)
                    for (int i = 0; i < ga.nx; ++i) fb.uy[gb.face_y(k, j, i)] = fa.uy[ga.face_y(i, j, k)];
            GasParticleCoupling3d ca(ga, properties(law, d), pa.size()), cb(gb, properties(law, d), pb.size());
            ca.deposit(pa, fa);
            cb.deposit(pb, fb);
            ca.exchange_coefficients(pa, fa);
            cb.exchange_coefficients(pb, fb);
            ca.particle_forces(pa, fa);
            cb.particle_forces(pb, fb);
            double eps_err = 0, beta_err = 0;
            const double beta_floor = 1e-3 * max_abs({ca.beta().begin(), ca.beta().end()});
            for (int k = 0; k < ga.nz; ++k)
                for (int j = 0; j < ga.ny; ++j)
                    for (int i = 0; i < ga.nx; ++i) {
                        const std::size_t a = std::size_t(ga.cell(i, j, k)), b = std::size_t(gb.cell(k, j, i));
                        eps_err = std::max(eps_err, std::abs(fa.voidage[a] - fb.voidage[b]));
                        beta_err = std::max(beta_err, std::abs(ca.beta()[a] - cb.beta()[b]) / std::max(ca.beta()[a], beta_floor));
                    }
            const double f_floor = 1e-3 * std::max({max_abs(pa.gas_fx), max_abs(pa.gas_fy), max_abs(pa.gas_fz)});
            const double f_err = std::max({worst_relative(pb.gas_fx, pa.gas_fz, f_floor),
                                           worst_relative(pb.gas_fy, pa.gas_fy, f_floor),
                                           worst_relative(pb.gas_fz, pa.gas_fx, f_floor)});
            std::printf("[ report ] x <-> z, law %d %s: eps %.1e, beta %.1e, forces %.1e (rel.)\n", int(law),
                        mixed ? "mixed" : "equal", eps_err, beta_err, f_err);
            EXPECT_LT(eps_err, 1e-14);
            EXPECT_LT(beta_err, 1e-12);
            EXPECT_LT(f_err, 1e-12);
        }
    }
}

TEST(GasParticleCoupling3d, SameBitsForOneAndTwoThreads) {
    const double d = 1.5e-3;
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::beetstra}) {
        for (const bool mixed : {false, true}) {
            for (const bool sorted : {true, false}) {  // unsorted: every chunk's window spans the grid
                SCOPED_TRACE(testing::Message() << "law " << int(law) << (mixed ? " mixed" : " equal")
                                                << (sorted ? " sorted" : " unsorted"));
                Bed3d one(5000, mixed ? 0.5e-3 : 0.5 * d, mixed ? 1.0e-3 : 0.0, sorted), two = one;
                GasParticleCoupling3d c1(one.g, properties(law, d, 1), one.p.size());
                GasParticleCoupling3d c2(two.g, properties(law, d, 2), two.p.size());
                for (int step = 0; step < 2; ++step) {  // a second step reuses the zeroed windows
                    c1.deposit(one.p, one.f);
                    c2.deposit(two.p, two.f);
                    c1.exchange_coefficients(one.p, one.f);
                    c2.exchange_coefficients(two.p, two.f);
                    const CouplingTotals t1 = c1.particle_forces(one.p, one.f);
                    const CouplingTotals t2 = c2.particle_forces(two.p, two.f);
                    EXPECT_EQ(one.f.voidage, two.f.voidage);
                    auto same = [](std::span<const double> a, std::span<const double> b) {
                        return std::equal(a.begin(), a.end(), b.begin(), b.end());
                    };
                    EXPECT_TRUE(same(c1.beta(), c2.beta()));
                    EXPECT_TRUE(same(c1.drag_solid_vx(), c2.drag_solid_vx()));
                    EXPECT_TRUE(same(c1.drag_solid_vy(), c2.drag_solid_vy()));
                    EXPECT_TRUE(same(c1.drag_solid_vz(), c2.drag_solid_vz()));
                    EXPECT_TRUE(same(c1.solid_vz(), c2.solid_vz()));
                    EXPECT_EQ(one.p.gas_fx, two.p.gas_fx);
                    EXPECT_EQ(one.p.gas_fy, two.p.gas_fy);
                    EXPECT_EQ(one.p.gas_fz, two.p.gas_fz);
                    EXPECT_EQ(t1.drag_x, t2.drag_x);
                    EXPECT_EQ(t1.drag_z, t2.drag_z);
                    EXPECT_EQ(t1.pressure_y, t2.pressure_y);
                    EXPECT_EQ(t1.pressure_z, t2.pressure_z);
                    for (int c = 0; c < int(one.g.cell_count()); ++c)
                        ASSERT_EQ(c1.cell_diameter(c), c2.cell_diameter(c));
                }
            }
        }
    }
}

TEST(GasParticleCoupling3d, FeedingAndWithdrawingASphereMovesTheVoidageAsADeposit) {
    // A sphere added after the deposit (add_sphere_volume + add_exchanged_voidage) gives the voidage a new
    // deposit with it would give; withdrawing it again restores the voidage of the deposit without it.
    const double d = 1.5e-3;
    Bed3d b(1200, 0.5 * d, 0.0);
    GasParticleCoupling3d c(b.g, properties(DragLaw::gidaspow, d), b.p.size());
    c.deposit(b.p, b.f);
    const std::vector<double> before = b.f.voidage;
    std::vector<double> change(b.g.cell_count(), 0.0), voidage = before;
    const double x = 0.0121, y = 0.0159, z = 0.0081, r = 0.5 * d;  // on a node: 8 pieces
    add_sphere_volume(x, y, z, r, +1.0, b.g, change);
    double added = 0;
    int touched = 0;
    for (double v : change) {
        added += v;
        touched += v != 0.0;
    }
    EXPECT_EQ(touched, 8);
    EXPECT_NEAR(added, sphere_volume_of_radius(r), 1e-15 * sphere_volume_of_radius(r));
    c.add_exchanged_voidage(change, voidage);
    EXPECT_EQ(max_abs(change), 0.0);
    Particles more = b.p;
    more.resize(b.p.size() + 1);
    const std::size_t last = b.p.size();
    more.x[last] = x;
    more.y[last] = y;
    more.z[last] = z;
    more.set_sphere(last, r, 900.0);
    GasFields3d f_more = b.f;
    c.resize_particles(more.size());
    c.deposit(more, f_more);
    double worst = 0;
    for (std::size_t cell = 0; cell < voidage.size(); ++cell) worst = std::max(worst, std::abs(voidage[cell] - f_more.voidage[cell]));
    // and withdrawn again, from the deposit with it
    add_sphere_volume(x, y, z, r, -1.0, b.g, change);
    std::vector<double> back = f_more.voidage;
    c.add_exchanged_voidage(change, back);
    double worst_back = 0;
    for (std::size_t cell = 0; cell < back.size(); ++cell) worst_back = std::max(worst_back, std::abs(back[cell] - before[cell]));
    std::printf("[ report ] fed sphere vs deposit %.1e, withdrawn vs before %.1e (voidage)\n", worst, worst_back);
    EXPECT_LT(worst, 1e-15);
    EXPECT_LT(worst_back, 1e-15);
}

TEST(GasParticleCoupling3d, FirstCellWithoutVoidage) {
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(3, 4, 2, 0.03, 0.04, 0.02);
    std::vector<double> solid(g.cell_count(), 0.25 * g.cell_volume());
    EXPECT_EQ(first_cell_without_voidage(solid, g), -1);
    solid[17] = 1.5 * g.cell_volume();
    solid[20] = std::nan("");
    EXPECT_EQ(first_cell_without_voidage(solid, g), 17);
    solid[17] = g.cell_volume();  // eps = 0: none left
    EXPECT_EQ(first_cell_without_voidage(solid, g), 17);
    solid[17] = 0.0;
    EXPECT_EQ(first_cell_without_voidage(solid, g), 20);
}


TEST(GasParticleCoupling3d, ResizedCouplingEqualsAFreshOne) {
    // Continuous operation: the per-particle arrays and the chunks follow the particle count (1000 -> 2100 ->
    // 700: one, three and one chunk); each deposit and exchange gives the bits of a coupling made for the count.
    const double d = 1.5e-3;
    Bed3d b(2100, 0.5e-3, 1.0e-3);
    GasParticleCoupling3d resized(b.g, properties(DragLaw::gidaspow, d, 2), 1000);
    for (const std::size_t n : {std::size_t(1000), std::size_t(2100), std::size_t(700)}) {
        Particles p = b.p;
        p.resize(n);
        GasFields3d f1 = b.f, f2 = b.f;
        resized.resize_particles(n);
        GasParticleCoupling3d fresh(b.g, properties(DragLaw::gidaspow, d, 2), n);
        resized.deposit(p, f1);
        fresh.deposit(p, f2);
        resized.exchange_coefficients(p, f1);
        fresh.exchange_coefficients(p, f2);
        EXPECT_EQ(f1.voidage, f2.voidage) << n;
        EXPECT_TRUE(std::equal(resized.beta().begin(), resized.beta().end(), fresh.beta().begin())) << n;
        EXPECT_TRUE(std::equal(resized.drag_solid_vz().begin(), resized.drag_solid_vz().end(),
                               fresh.drag_solid_vz().begin())) << n;
    }
}

}  // namespace
}  // namespace hotbed
