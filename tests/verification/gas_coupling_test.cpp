// Verification of the gas-particle coupling (Appendix A-B) against closed forms and conservation laws:
// terminal velocity (Wen-Yu at eps -> 1), a fixed packed bed's Ergun pressure drop, the pressure drop of a
// fluidized bed equal to its buoyant weight, gas mass conservation, and momentum exchange.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "hotbed/core/derived.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/simulation.hpp"

namespace hotbed::test {
namespace {

Case pp_gas_case() {
    Case c;  // defaults: PP at 3.1 MPa (Table 2)
    c.name = "coupling_test";
    c.time.step = 1.298e-5;
    return c;
}

TEST(GasCoupling, SingleParticleReachesWenYuTerminalVelocity) {
    // One particle falls through still gas in a closed column (no distributor). Cells of 10 x 10 diameters
    // keep the voidage near 1 (1 - eps ~ 0.005, a 0.4 % effect on the terminal speed); the slip between
    // the particle and the gas of its cell reaches the Wen-Yu terminal velocity (0.4850 m/s,
    // docs/paper-numbers.md 2.6).
    Case c = pp_gas_case();
    c.particles.count = 1;
    c.bed.width = 0.05;
    c.bed.height = 0.6;
    c.grid.nx = 5;
    c.grid.ny = 60;
    c.distributor.type = "none";
    Simulation sim(c, 1);
    Particles& p = sim.particles();
    p.x[0] = 0.025;
    p.y[0] = 0.58;
    const double v_t = terminal_velocity(c.gas.density, c.particles.density, c.gas.viscosity, c.particles.diameter);
    EXPECT_NEAR(v_t, 0.4850, 0.0005);
    sim.run_until(0.5);  // ~10 relaxation times m / gamma
    const StaggeredGrid& g = sim.grid();
    const int i = g.column_of(p.x[0]), j = g.row_of(p.y[0]);
    const CellVelocity u = cell_gas_velocity(sim.gas(), g, i, j);
    const double slip = u.y - p.vy[0];
    std::printf("[ report ] terminal: particle %.4f m/s, gas in its cell %.4f m/s, slip %.4f m/s, Wen-Yu %.4f m/s\n",
                p.vy[0], u.y, slip, v_t);
    EXPECT_NEAR(slip, v_t, 0.02 * v_t);
    EXPECT_NEAR(-p.vy[0], v_t, 0.05 * v_t);  // the gas it drags along is a small correction
}

// A fixed packed bed on a square lattice of pitch 1 mm in 4 x 4-site cells (the lower 10 rows of cells),
// each site's sphere of radius radius_of(site), gas at U through a porous plate: the measured pressure
// gradient inside the bed (less the gas head) after the gas has settled.
struct PackedBed {
    static constexpr double kPitch = 1e-3, kRho = 74.84, kMu = 1e-5, kU = 0.1;
    static constexpr int kNx = 10, kNy = 20, kRows = 10;
    StaggeredGrid g = StaggeredGrid::over_bed(kNx, kNy, kNx * 4 * kPitch, kNy * 4 * kPitch, kPitch);
    Particles p;
    template <class RadiusOf>
    PackedBed(RadiusOf radius_of) {
        p.resize(std::size_t(kNx * 4) * kRows * 4);
        std::size_t n = 0;
        for (int a = 0; a < kRows * 4; ++a)
            for (int b = 0; b < kNx * 4; ++b, ++n) {
                p.x[n] = (b + 0.5) * kPitch;
                p.y[n] = (a + 0.5) * kPitch;
                p.set_sphere(n, radius_of(a, b), 667.0);
            }
    }
    // Runs the gas to steady state with `law`; returns the pressure gradient and leaves the coupling's state.
    double gradient(GasParticleCoupling& coupling, GasFields& f) const {
        SimpleSolver solver(g, kRho);
        std::vector<double> inlet(kNx, kU);
        coupling.deposit(p, f);
        solver.initialise_hydrostatic(f, inlet);
        for (int s = 0; s < 3000; ++s) {
            coupling.deposit(p, f);
            coupling.exchange_coefficients(p, f);
            solver.step(f, coupling.beta(), coupling.drag_solid_vx(), coupling.drag_solid_vy(), inlet, 1e-4);
        }
        auto row_mean = [&](int j) {
            double sum = 0;
            for (int i = 0; i < kNx; ++i) sum += f.pressure[g.cell(i, j)];
            return sum / kNx;
        };
        return (row_mean(1) - row_mean(8)) / (7 * g.dy) - kRho * kGravity;
    }
};

double ergun_gradient(double eps, double d, double rho, double mu, double u) {
    return 150 * (1 - eps) * (1 - eps) * mu * u / (eps * eps * eps * d * d) +
           1.75 * (1 - eps) * rho * u * u / (eps * eps * eps * d);
}

TEST(GasCoupling, BidisperseFixedPackedBedGivesErgunWithTheSauterMeanDiameter) {
    // A checkerboard of 1 mm and 0.6 mm spheres: every cell holds 8 of each, so eps = 1 - 8 (V_1 + V_2) /
    // V_cell and the Sauter mean is d_32 = (d_1^3 + d_2^3) / (d_1^2 + d_2^2) = 0.8941 mm in every cell. The
    // cell's Ergun law with d_32 gives Ergun's pressure drop for that diameter (and not for 1 mm).
    const double d1 = 1e-3, d2 = 0.6e-3;
    const PackedBed bed([&](int a, int b) { return (a + b) % 2 == 0 ? 0.5 * d1 : 0.5 * d2; });
    CouplingProperties props{PackedBed::kRho, PackedBed::kMu, d1, DragLaw::gidaspow, 0.2};
    GasParticleCoupling coupling(bed.g, props, bed.p.size());
    GasFields f = GasFields::for_grid(bed.g, 1.0);
    const double measured = bed.gradient(coupling, f);
    const double v1 = kPi * d1 * d1 * d1 / 6.0, v2 = kPi * d2 * d2 * d2 / 6.0;
    const double eps = 1.0 - 8.0 * (v1 + v2) / bed.g.cell_volume();
    const double d32 = (d1 * d1 * d1 + d2 * d2 * d2) / (d1 * d1 + d2 * d2);
    EXPECT_FALSE(coupling.equal_sizes());
    EXPECT_NEAR(f.voidage[bed.g.cell(3, 4)], eps, 1e-12);
    EXPECT_NEAR(coupling.cell_diameter(bed.g.cell(3, 4)), d32, 1e-12 * d32);
    EXPECT_EQ(coupling.cell_diameter(bed.g.cell(3, 15)), d1);  // empty: the case's diameter
    const double expected = ergun_gradient(eps, d32, PackedBed::kRho, PackedBed::kMu, PackedBed::kU);
    std::printf("[ report ] bidisperse packed bed eps %.4f, d_32 %.4g m: gradient %.1f Pa/m, Ergun(d_32) %.1f Pa/m, "
                "Ergun(1 mm) %.1f Pa/m\n",
                eps, d32, measured, expected, ergun_gradient(eps, d1, PackedBed::kRho, PackedBed::kMu, PackedBed::kU));
    EXPECT_NEAR(measured, expected, 0.02 * expected);
    // The particles feel it: drag and pressure gradient less each particle's own buoyancy, about Ergun's force.
    const CouplingTotals t = coupling.particle_forces(const_cast<Particles&>(bed.p), f);
    double buoyancy = 0;
    for (double r : bed.p.radius) buoyancy += 4.0 / 3.0 * kPi * r * r * r * PackedBed::kRho * kGravity;
    const double ergun_force = expected * PackedBed::kRows * bed.g.dy * bed.g.width() * bed.g.depth;
    EXPECT_LT(t.drag_y + t.pressure_y - buoyancy, ergun_force);
    EXPECT_GT(t.drag_y + t.pressure_y - buoyancy, (1.0 - 0.5 / PackedBed::kRows) * ergun_force);
}

TEST(GasCoupling, ExchangedVoidageIsTheDepositOfTheNewSet) {
    // Issue 30: the voidage of a deposit, moved by the volumes of particles withdrawn (every 37th of the
    // bidisperse bed) and fed (20 of 1 mm into one packed cell, beyond the clamp at 0.2, and 5 into the empty
    // gas above), is the deposit of the particles there are now, to round-off, clamp included.
    const double d1 = 1e-3, d2 = 0.6e-3;
    const PackedBed bed([&](int a, int b) { return (a + b) % 2 == 0 ? 0.5 * d1 : 0.5 * d2; });
    const StaggeredGrid& g = bed.g;
    CouplingProperties props{PackedBed::kRho, PackedBed::kMu, d1, DragLaw::gidaspow, 0.2};
    GasParticleCoupling before(g, props, bed.p.size());
    GasFields moved = GasFields::for_grid(g, 1.0);
    before.deposit(bed.p, moved);
    std::vector<double> change(g.cell_count(), 0.0);
    std::vector<std::int32_t> keep;
    for (std::size_t k = 0; k < bed.p.size(); ++k) {
        if (k % 37 == 0) add_sphere_volume(bed.p.x[k], bed.p.y[k], bed.p.radius[k], -1.0, g, change);
        else keep.push_back(std::int32_t(k));
    }
    Particles now = bed.p;
    now.keep_only(keep);
    const double packed_x = 3.3 * g.dx, packed_y = 4.6 * g.dy, gas_x = 6.5 * g.dx, gas_y = 15.5 * g.dy;
    for (int k = 0; k < 25; ++k) {
        const std::size_t n = now.size();
        now.resize(n + 1);
        now.x[n] = k < 20 ? packed_x : gas_x;
        now.y[n] = k < 20 ? packed_y : gas_y;
        now.set_sphere(n, 0.5 * d1, 667.0);
        add_sphere_volume(now.x[n], now.y[n], now.radius[n], 1.0, g, change);
    }
    before.add_exchanged_voidage(change, moved.voidage);
    GasParticleCoupling after(g, props, now.size());
    GasFields deposited = GasFields::for_grid(g, 1.0);
    after.deposit(now, deposited);
    double worst = 0;
    for (std::size_t c = 0; c < g.cell_count(); ++c) {
        worst = std::max(worst, std::fabs(moved.voidage[c] - deposited.voidage[c]));
        EXPECT_EQ(change[c], 0.0);  // handed over
    }
    const int packed = g.cell(3, 4), gas = g.cell(6, 15);
    std::printf("[ report ] exchanged voidage against the deposit of the new set: largest difference %.2e; "
                "the packed cell fed 20 %.3f (clamped), the gas cell fed 5 %.4f\n",
                worst, moved.voidage[packed], moved.voidage[gas]);
    EXPECT_LT(worst, 1e-14);
    EXPECT_EQ(moved.voidage[packed], props.min_voidage);
    EXPECT_EQ(deposited.voidage[packed], props.min_voidage);
    EXPECT_NEAR(moved.voidage[gas], 1.0 - 5.0 * kPi * d1 * d1 * d1 / 6.0 / g.cell_volume(), 1e-14);
}

TEST(GasCoupling, FixedPackedBedGivesBeetstraPressureDrop) {
    // The monodisperse lattice with gas.drag_law = "beetstra": per particle gamma = 3 pi mu d eps F (1 + 0.064
    // eps) at Re = rho U d / mu, so -dp/dz = n gamma (U / eps) / eps, n = (1 - eps) / V_p.
    const double d = 1e-3, rho = PackedBed::kRho, mu = PackedBed::kMu, u = PackedBed::kU;
    const PackedBed bed([&](int, int) { return 0.5 * d; });
    CouplingProperties props{rho, mu, d, DragLaw::beetstra, 0.2};
    GasParticleCoupling coupling(bed.g, props, bed.p.size());
    GasFields f = GasFields::for_grid(bed.g, 1.0);
    const double measured = bed.gradient(coupling, f);
    const double eps = 1.0 - kPi / 6.0;
    const double gamma = beetstra_particle_coefficient(eps, u / eps, rho, mu, d, d);
    const double expected = (1.0 - eps) / (kPi * d * d * d / 6.0) * gamma * (u / eps) / eps;
    std::printf("[ report ] packed bed, Beetstra: gradient %.1f Pa/m, closed form %.1f Pa/m (Ergun %.1f)\n", measured,
                expected, ergun_gradient(eps, d, rho, mu, u));
    EXPECT_NEAR(measured, expected, 0.02 * expected);
}

TEST(GasCoupling, FixedPackedBedGivesErgunPressureDrop) {
    // Particles held still on a square lattice of pitch d_p, each 4 d x 4 d cell holding 16 of them:
    // eps = 1 - pi/6 exactly in the lower 10 rows of cells, empty above. Gas at U = 0.1 m/s through a porous
    // plate. Ergun: dp/dz = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho U^2 / (eps^3 d).
    const double d = 1e-3, rho = 74.84, mu = 1e-5, U = 0.1;
    const int nx = 10, ny = 20, rows = 10;
    const StaggeredGrid g = StaggeredGrid::over_bed(nx, ny, nx * 4 * d, ny * 4 * d, d);
    Particles p;
    p.resize(std::size_t(nx * 4) * rows * 4);
    p.set_spheres(0.5 * d, 667.0);
    std::size_t n = 0;
    for (int a = 0; a < rows * 4; ++a)
        for (int b = 0; b < nx * 4; ++b, ++n) {
            p.x[n] = (b + 0.5) * d;
            p.y[n] = (a + 0.5) * d;
        }
    CouplingProperties props{rho, mu, d, DragLaw::gidaspow, 0.2};
    GasParticleCoupling coupling(g, props, p.size());
    GasFields f = GasFields::for_grid(g, 1.0);
    SimpleSolver solver(g, rho);
    std::vector<double> inlet(nx, U);
    coupling.deposit(p, f);
    const double eps = 1.0 - kPi / 6.0;
    EXPECT_NEAR(f.voidage[g.cell(3, 4)], eps, 1e-12);
    EXPECT_NEAR(f.voidage[g.cell(3, 15)], 1.0, 1e-12);
    solver.initialise_hydrostatic(f, inlet);
    for (int s = 0; s < 3000; ++s) {
        coupling.deposit(p, f);
        coupling.exchange_coefficients(p, f);
        solver.step(f, coupling.beta(), coupling.drag_solid_vx(), coupling.drag_solid_vy(), inlet, 1e-4);
    }
    const double gradient = 150 * (1 - eps) * (1 - eps) * mu * U / (eps * eps * eps * d * d) +
                            1.75 * (1 - eps) * rho * U * U / (eps * eps * eps * d);
    // Inside the bed (cell centres of rows 1 and 8, all packed): the gradient less the gas head is Ergun's.
    auto row_mean = [&](int j) {
        double sum = 0;
        for (int i = 0; i < nx; ++i) sum += f.pressure[g.cell(i, j)];
        return sum / nx;
    };
    const double measured = (row_mean(1) - row_mean(8)) / (7 * g.dy) - rho * kGravity;
    std::printf("[ report ] packed bed eps %.4f: pressure gradient %.1f Pa/m, Ergun %.1f Pa/m\n", eps, measured,
                gradient);
    EXPECT_NEAR(measured, gradient, 0.02 * gradient);
    // The gas force on the particles (drag and pressure gradient less buoyancy) is Ergun's over the bed, less
    // what the bed's top half cell misses: there the faces carry the mean of a packed and an empty cell's
    // drag (a 3 % deficit for this 10-cell bed, shrinking as the bed is resolved by more cells).
    const double bed = rows * g.dy;
    const CouplingTotals t = coupling.particle_forces(p, f);
    const double buoyancy = double(p.size()) * kPi * d * d * d / 6.0 * rho * kGravity;
    const double area = g.width() * g.depth;
    const double ergun_force = gradient * bed * area;
    std::printf("[ report ] packed bed: gas force on particles %.5g N, Ergun over the bed %.5g N\n",
                t.drag_y + t.pressure_y - buoyancy, ergun_force);
    EXPECT_LT(t.drag_y + t.pressure_y - buoyancy, ergun_force);
    EXPECT_GT(t.drag_y + t.pressure_y - buoyancy, (1.0 - 0.5 / rows) * ergun_force);
    EXPECT_NEAR(t.drag_x + t.pressure_x, 0.0, 1e-9 * ergun_force);
}

TEST(GasCoupling, FluidizedBedCarriesItsBuoyantWeightAndConservesGas) {
    // A 4.4 cm slice of the paper's PP bed (4,000 particles: the same bed height, so the same 276.5 Pa of
    // buoyant weight per distributor area as the 14,000-particle bed, docs/paper-numbers.md 2.4) at 3 u_mf.
    Case c = pp_gas_case();
    c.particles.count = 4000;
    c.bed.width = 0.044;
    c.grid.nx = 12;
    c.initial.settle_time = 0.15;
    Simulation sim(c, 1);
    const double m = particle_mass(c);
    const double weight = c.particles.count * m * (1 - c.gas.density / c.particles.density) * kGravity /
                          (c.bed.width * slab_depth(c));
    EXPECT_NEAR(weight, 276.5, 0.5);
    double sum = 0, worst_imbalance = 0;
    int samples = 0;
    while (sim.time() < 0.4) {
        sim.step();
        worst_imbalance = std::max(worst_imbalance, std::fabs(sim.last_gas_report().relative_mass_imbalance));
        ASSERT_TRUE(sim.last_gas_report().converged) << "t = " << sim.time();
        if (sim.time() > 0.1) {
            sum += sim.observe().pressure_drop;
            ++samples;
        }
    }
    const double mean = sum / samples;
    std::printf("[ report ] fluidized bed: mean pressure drop %.1f Pa over 0.1-0.4 s, buoyant weight %.1f Pa, "
                "worst mass imbalance %.2e\n", mean, weight, worst_imbalance);
    EXPECT_NEAR(mean, weight, 0.03 * weight);
    EXPECT_LT(worst_imbalance, 1e-6);
    // Voidage deposition conserves the particles' volume (no cell is clamped in this bed).
    double solids = 0;
    for (double e : sim.gas().voidage) solids += (1 - e) * sim.grid().cell_volume();
    EXPECT_NEAR(solids, c.particles.count * particle_volume(c), 1e-9 * c.particles.count * particle_volume(c));
}

// The mean pressure drop over 0.1-0.4 s of a fluidized bed and its buoyant weight per distributor area
// (sum of m_i (1 - rho_g / rho_p) g over width x depth), Pa.
std::pair<double, double> fluidized_pressure_drop(const Case& c, int threads) {
    Simulation sim(c, threads);
    double mass = 0;
    for (double m : sim.particles().mass) mass += m;
    const double weight = mass * (1 - c.gas.density / c.particles.density) * kGravity / (c.bed.width * slab_depth(c));
    double sum = 0;
    int samples = 0;
    while (sim.time() < 0.4) {
        sim.step();
        if (sim.time() > 0.1 && sim.steps() % 10 == 0) sum += sim.observe().pressure_drop, ++samples;
    }
    return {sum / samples, weight};
}

// Each fluidized at 3 u_mf carries its weight less buoyancy (one test each). One thread: two of these at once
// under `ctest -j2`, two threads each on two cores, ran 50 times slower than alone (600 s against 13 s).
void expect_buoyant_weight_carried(const char* name, const Case& c) {
    const auto [drop, weight] = fluidized_pressure_drop(c, 1);
    std::printf("[ report ] %s bed: mean pressure drop %.1f Pa over 0.1-0.4 s, buoyant weight %.1f Pa\n", name, drop,
                weight);
    EXPECT_NEAR(drop, weight, 0.03 * weight) << name;
}

TEST(GasCoupling, BidisperseBedCarriesItsBuoyantWeight) {
    // Half the particles of 0.8 mm and half of 1.2 mm by number (the voidage depth is the largest diameter).
    Case bidisperse = pp_gas_case();
    bidisperse.time.step.reset();  // Eq. (8) for the smallest particle
    bidisperse.particles.count = 2450;  // a 3 cm slice, about 5 cm deep
    bidisperse.bed.width = 0.03;
    bidisperse.grid.nx = 8;
    bidisperse.particles.size_distribution = "discrete";
    bidisperse.particles.diameters = {0.8e-3, 1.2e-3};
    bidisperse.particles.fractions = {0.5, 0.5};
    bidisperse.initial.settle_time = 0.15;
    expect_buoyant_weight_carried("bidisperse", bidisperse);
}

TEST(GasCoupling, SlabBedCarriesItsBuoyantWeight) {
    // A 3-D slab three diameters deep.
    Case slab = pp_gas_case();
    slab.bed.dimension = 3;
    slab.bed.depth = 3e-3;
    slab.particles.count = 4000;
    slab.bed.width = 0.015;
    slab.grid.nx = 4;
    slab.initial.settle_time = 0.15;
    expect_buoyant_weight_carried("slab", slab);
}

TEST(GasCoupling, DragOnParticlesIsMinusDragOnGas) {
    // Momentum exchange: sum over particles of their drag = sum over cells of beta V (u - v_s).
    Case c = pp_gas_case();
    c.particles.count = 1500;
    c.bed.width = 0.03;
    c.bed.height = 0.1;
    c.grid.nx = 8;
    c.grid.ny = 27;
    c.initial.settle_time = 0.05;
    Simulation sim(c, 1);
    sim.run_until(0.05);
    const GasFields& f = sim.gas();
    const StaggeredGrid& g = sim.grid();
    // The case's sizes and law, then every third particle 0.6 mm, with Gidaspow and with Beetstra.
    for (const auto& [law, mixed] : {std::pair{DragLaw::gidaspow, false}, std::pair{DragLaw::gidaspow, true},
                                     std::pair{DragLaw::beetstra, true}}) {
    CouplingProperties props{c.gas.density, c.gas.viscosity, c.particles.diameter, law, 0.2};
    GasParticleCoupling coupling(g, props, sim.particles().size());
    GasFields copy = f;
    Particles p = sim.particles();
    if (mixed)
        for (std::size_t k = 0; k < p.size(); k += 3) p.set_sphere(k, 0.3e-3, c.particles.density);
    coupling.deposit(p, copy);
    EXPECT_EQ(coupling.equal_sizes(), !mixed);
    coupling.exchange_coefficients(p, copy);
    const CouplingTotals t = coupling.particle_forces(p, copy);
    double gas_x = 0, gas_y = 0;
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
            const int cell = g.cell(i, j);
            const CellVelocity u = cell_gas_velocity(copy, g, i, j);
            gas_x += coupling.beta()[cell] * g.cell_volume() * (u.x - coupling.drag_solid_vx()[cell]);
            gas_y += coupling.beta()[cell] * g.cell_volume() * (u.y - coupling.drag_solid_vy()[cell]);
        }
    EXPECT_NEAR(t.drag_x, gas_x, 1e-9 * std::fabs(gas_y) + 1e-15);
    EXPECT_NEAR(t.drag_y, gas_y, 1e-9 * std::fabs(gas_y));
    EXPECT_GT(t.drag_y, 0.0);
    }
}

}  // namespace
}  // namespace hotbed::test

namespace hotbed::test {
namespace {

TEST(GasCoupling, PaperBedCarriesItsBuoyantWeight) {
    // The 14,000-particle PP bed of cases/fig3_pp_pressure.toml (docs/paper-numbers.md 2.4: 276.5 Pa of
    // buoyant weight per distributor area), settled for 0.15 s, fluidized at 3 u_mf; the pressure drop
    // averaged over 0.15-0.45 s, once the initial lift of the packed bed has broken up. The gas every 10th
    // particle step, as in the paper cases.
    Case c;
    c.time.step = 1.298e-5;
    c.gas.step_interval = 10;
    c.initial.settle_time = 0.15;
    Simulation sim(c, 1);
    double sum = 0;
    int samples = 0;
    while (sim.time() < 0.45) {
        sim.step();
        if (sim.time() > 0.15 && sim.steps() % 50 == 0) sum += sim.observe().pressure_drop, ++samples;
    }
    std::printf("[ report ] 14,000-particle PP bed: mean pressure drop %.1f Pa over 0.15-0.45 s (276.5 Pa)\n",
                sum / samples);
    EXPECT_NEAR(sum / samples, 276.5, 0.03 * 276.5);
}

TEST(GasCoupling, CoupledRunIsBitIdenticalForOneAndTwoThreads) {
    // The whole coupled step (deposit, exchange coefficients, SIMPLE, gas forces, particle and gas energy
    // with the reaction) on a 3 cm slice of the PP bed: the per-cell sums have a fixed order, so 1 and 2
    // threads give the same bits, particles and gas alike, after 30 gas steps.
    Case c = pp_gas_case();
    c.bed.width = 0.03;
    c.bed.height = 0.15;
    c.particles.count = 1200;
    c.grid.nx = 8;
    c.grid.ny = 41;
    c.gas.step_interval = 5;
    c.reaction.enabled = true;
    c.initial.settle_time = 0.03;
    auto run = [&](int threads) {
        Simulation sim(c, threads);
        while (sim.gas_steps() < 30) sim.step();
        std::vector<double> state;
        const Particles& p = sim.particles();  // in the sort's order: the same in both when all is
        for (const auto* v :
             {&p.x, &p.y, &p.vx, &p.vy, &p.gas_fx, &p.gas_fy, &p.temperature, &p.polymer_mass})
            state.insert(state.end(), v->begin(), v->end());
        const GasFields& g = sim.gas();
        for (const auto* f : {&g.voidage, &g.pressure, &g.ux, &g.uy})
            state.insert(state.end(), f->begin(), f->end());
        state.insert(state.end(), sim.gas_temperature().begin(), sim.gas_temperature().end());
        return state;
    };
    const std::vector<double> one = run(1), two = run(2);
    ASSERT_EQ(one.size(), two.size());
    EXPECT_TRUE(one == two) << "1 and 2 threads differ";
}

TEST(GasCoupling, HealthCheckStopsAVoidageOutsideZeroOne) {
    // Particles pressed into one cell hold more solid than the cell's volume: the deposit's clamp keeps the
    // gas going at min_voidage, the health check stops the run and names the cell and the time.
    Case c = pp_gas_case();
    c.particles.count = 200;
    c.bed.width = 0.02;
    c.bed.height = 0.05;
    c.grid.nx = 5;
    c.grid.ny = 12;
    c.initial.settle_time = 0.0;
    c.gas.step_interval = 1;
    Simulation sim(c, 1);
    sim.step();
    EXPECT_EQ(sim.health_problem(1e9), "");
    Particles& p = sim.particles();
    const double x = 2.5 * sim.grid().dx, y = 3.5 * sim.grid().dy;  // the centre of cell (2, 3)
    for (std::size_t k = 0; k < 40; ++k) {  // 40 V_p = 40 (pi/6) d^3 in a cell of 4 x 4.17 x 1 d^3
        p.x[k] = x + 2e-5 * double(k % 8);  // distinct centres (a contact needs a direction)
        p.y[k] = y + 2e-5 * double(k / 8);
        p.vx[k] = p.vy[k] = 0.0;
    }
    sim.step();  // a gas step: the deposit sees the pile (the drift uses the forces from before it)
    const std::string problem = sim.health_problem(1e9);
    EXPECT_NE(problem.find("voidage of cell (2, 3)"), std::string::npos) << problem;
    EXPECT_NE(problem.find("t = "), std::string::npos) << problem;
}

TEST(GasCoupling, MixedSizesAreBitIdenticalForOneAndTwoThreads) {
    // The per-particle paths (d_32 sums, Wen-Yu and Beetstra per particle, the gas forces) on the settled
    // 3 cm slice with every third particle 0.6 mm: the chunked sums keep 1 and 2 threads bit-identical.
    Case c = pp_gas_case();
    c.bed.width = 0.03;
    c.bed.height = 0.15;
    c.particles.count = 1200;
    c.grid.nx = 8;
    c.grid.ny = 41;
    c.initial.settle_time = 0.03;
    Simulation sim(c, 1);
    sim.run_until(0.01);
    Particles p = sim.particles();
    for (std::size_t k = 0; k < p.size(); k += 3) p.set_sphere(k, 0.3e-3, c.particles.density);
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::beetstra}) {
        auto forces = [&](int threads) {
            CouplingProperties props{c.gas.density, c.gas.viscosity, c.particles.diameter, law, 0.2, threads};
            GasParticleCoupling coupling(sim.grid(), props, p.size());
            GasFields f = sim.gas();
            Particles q = p;
            coupling.deposit(q, f);
            coupling.exchange_coefficients(q, f);
            coupling.particle_forces(q, f);
            std::vector<double> out(q.gas_fx);
            out.insert(out.end(), q.gas_fy.begin(), q.gas_fy.end());
            out.insert(out.end(), coupling.beta().begin(), coupling.beta().end());
            out.insert(out.end(), f.voidage.begin(), f.voidage.end());
            return out;
        };
        EXPECT_TRUE(forces(1) == forces(2)) << "1 and 2 threads differ";
    }
}

}  // namespace
}  // namespace hotbed::test
