// The coupled gas through the depth against the closed forms the depth-averaged gas is tested against
// (tests/verification/gas_coupling_test.cpp): a fixed packed bed gives Ergun's pressure gradient, and a
// fluidized 3-D bed carries its buoyant weight (issue 27's tests, in a box).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/coupling/gas_particle_coupling_3d.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"
#include "hotbed/simulation.hpp"

namespace hotbed::test {
namespace {

// Particles held still on a cubic lattice of pitch d_p, each 4 d x 4 d x 4 d cell holding 64 of them: eps =
// 1 - pi/6 exactly in the lower 10 rows of cells, empty above; gas at U = 0.1 m/s through a porous plate, 300
// gas steps to the steady state. Ergun: dp/dy = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho U^2 /
// (eps^3 d); measured between the cell centres of rows 1 and 8 (all packed), less the gas head.
TEST(CarriedWeight3d, FixedPackedBoxGivesErgunPressureDrop) {
    const double d = 1e-3, rho = 74.84, mu = 1e-5, U = 0.1;
    const int nx = 6, ny = 20, nz = 3, rows = 10;
    const StaggeredGrid3d g = StaggeredGrid3d::over_bed(nx, ny, nz, nx * 4 * d, ny * 4 * d, nz * 4 * d);
    Particles p;
    p.dimension = 3;
    p.resize(std::size_t(nx * 4) * rows * 4 * nz * 4);
    p.set_spheres(0.5 * d, 667.0);
    std::size_t n = 0;
    for (int a = 0; a < rows * 4; ++a)
        for (int c = 0; c < nz * 4; ++c)
            for (int b = 0; b < nx * 4; ++b, ++n) {
                p.x[n] = (b + 0.5) * d;
                p.y[n] = (a + 0.5) * d;
                p.z[n] = (c + 0.5) * d;
            }
    CouplingProperties props{rho, mu, d, DragLaw::gidaspow, 0.2};
    GasParticleCoupling3d coupling(g, props, p.size());
    GasFields3d f = GasFields3d::for_grid(g, 1.0);
    SimpleSettings3d settings;
    settings.continuity_tolerance = 1e-13;
    SimpleSolver3d solver(g, rho, settings);
    const std::vector<double> inlet(std::size_t(nx * nz), U);
    coupling.deposit(p, f);
    const double eps = 1.0 - kPi / 6.0;
    EXPECT_NEAR(f.voidage[g.cell(3, 4, 1)], eps, 1e-12);
    EXPECT_NEAR(f.voidage[g.cell(3, 15, 1)], 1.0, 1e-12);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 300; ++s) {
        coupling.deposit(p, f);
        coupling.exchange_coefficients(p, f);
        solver.step(f, coupling.beta(), coupling.drag_solid_vx(), coupling.drag_solid_vy(), coupling.drag_solid_vz(),
                    inlet, 1e-3);
    }
    const double gradient = 150 * (1 - eps) * (1 - eps) * mu * U / (eps * eps * eps * d * d) +
                            1.75 * (1 - eps) * rho * U * U / (eps * eps * eps * d);
    auto row_mean = [&](int j) {
        double sum = 0;
        for (int k = 0; k < nz; ++k)
            for (int i = 0; i < nx; ++i) sum += f.pressure[std::size_t(g.cell(i, j, k))];
        return sum / (nx * nz);
    };
    const double measured = (row_mean(1) - row_mean(8)) / (7 * g.dy) - rho * kGravity;
    std::printf("[ report ] packed box eps %.4f: pressure gradient %.2f Pa/m, Ergun %.2f Pa/m (%.2e)\n", eps, measured,
                gradient, measured / gradient - 1.0);
    EXPECT_NEAR(measured, gradient, 0.01 * gradient);
    // no flow across: u_x and u_z vanish by symmetry inside the bed
    double across = 0;
    for (const double w : f.uz) across = std::max(across, std::fabs(w));
    for (const double u : f.ux) across = std::max(across, std::fabs(u));
    EXPECT_LT(across, 1e-9 * U);
}

// A 3-D bed of the paper's PP particles at 3.1 MPa (Table 2), 12 mm wide and 6 mm deep with 4 x 2 columns of gas
// cells, fluidized at 3 u_mf through a porous plate: the pressure drop averaged over 0.1-0.4 s is the bed's
// buoyant weight per plate area within 3 % (the depth-averaged slab's test, GasCoupling.SlabBedCarries...,
// with the gas through the depth), and every gas step's volume balance closes to 1e-12.
TEST(CarriedWeight3d, FluidizedBoxCarriesItsBuoyantWeight) {
    Case c;  // defaults: PP at 3.1 MPa
    c.name = "carried_weight_3d";
    c.time.step = 1.298e-5;
    c.bed.dimension = 3;
    c.bed.depth = 6e-3;
    c.bed.width = 0.012;
    c.particles.count = 6400;  // the 2-D slice's bed height (GasCoupling.FluidizedBed...: 4,000 in 44 x 1 mm)
    c.grid.nx = 4;
    c.grid.nz = 2;
    c.initial.settle_time = 0.1;
    Simulation sim(c, 1);
    double mass = 0;
    for (const double m : sim.particles().mass) mass += m;
    const double weight = mass * (1 - c.gas.density / c.particles.density) * kGravity / (c.bed.width * c.bed.depth);
    double sum = 0, worst = 0;
    int samples = 0;
    while (sim.time() < 0.4) {
        sim.step();
        if (sim.steps() % c.gas.step_interval == 0)
            worst = std::max(worst, std::fabs(sim.last_gas_report().relative_mass_imbalance));
        if (sim.time() > 0.1 && sim.steps() % 10 == 0) sum += sim.observe().pressure_drop, ++samples;
    }
    const double drop = sum / samples;
    std::printf("[ report ] 3-D box: mean pressure drop %.1f Pa over 0.1-0.4 s, buoyant weight %.1f Pa (%.2e), worst "
                "gas volume imbalance %.1e\n",
                drop, weight, drop / weight - 1.0, worst);
    EXPECT_NEAR(drop, weight, 0.03 * weight);
    EXPECT_LT(worst, 1e-12);
    EXPECT_TRUE(sim.health_problem(0.2).empty()) << sim.health_problem(0.2);
}

}  // namespace
}  // namespace hotbed::test
