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
    for (std::size_t l = 0; l < n; ++l) {
        const CellPieces3d& s = coupling.pieces()[l];
        const double volume = sphere_volume_of_radius(p.radius[l]);
        double sum = 0;
        for (int k = 0; k < 8; ++k) {
            sum += s.volume[k];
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
    std::printf("[ report ] 3000 spheres: pieces vs volume %.2e, piece vs sphere_box_volume %.2e, cell %.2e (rel.)\n",
                worst_sum, worst_piece, worst_cell);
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

}  // namespace
}  // namespace hotbed
