#include "hotbed/parts/particle_energy_part.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "hotbed/chem/growth.hpp"
#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/coupling/heat_transfer.hpp"
#include "hotbed/coupling/particle_energy.hpp"
#include "hotbed/coupling/voidage.hpp"

namespace hotbed {

ParticleEnergyPart::ParticleEnergyPart(const Case& c, std::size_t n) : case_(c) {
    conductance_.assign(n, 0.0);
    reaction_heat_.assign(n, 0.0);
    heat_to_gas_.assign(n, 0.0);
    particle_cell_.assign(n, 0);
    energy_partials_.assign(4 * ((n + 1023) / 1024), 0.0);
}

void ParticleEnergyPart::resize(std::size_t n) {
    for (auto* v : {&conductance_, &reaction_heat_, &heat_to_gas_, &heat_capacity_}) v->resize(n);
    particle_cell_.resize(n);
    energy_partials_.resize(4 * ((n + 1023) / 1024));
}

// Eq. (7) for every particle over the next dt_energy, with the gas temperature of its cell held: the
// Ranz-Marshall coefficient (Eqs. 3-4) from the particle's own slip and diameter, the Arrhenius heat (Eq. 5),
// m c_p,p and S_p = pi d^2 per particle. The heat each particle gives off is handed to its cell's gas as a
// constant source over the same interval, so the two phases exchange exactly the same energy. Equal
// particles of the case's diameter (the paper's beds) take the case's m (the DEM's) and d once; mixed sizes
// each particle's p.mass and 2 r (one division more per particle).
namespace {
// A particle's gas: the cell of its centre (clamped into the grid; int() of a value >= 0 floors, no floor call)
// and the gas velocity there (Eqs. A.13-A.14), on the x-y grid (uz = 0: no gas velocity through a slab's
// depth) or the 3-D one.
struct ParticleGas {
    int cell;
    double ux, uy, uz;
};
struct LocateInGrid {
    const StaggeredGrid& grid;
    const GasFields& fields;
    const Particles& p;
    const double inv_dx = 1.0 / grid.dx, inv_dy = 1.0 / grid.dy;
    ParticleGas operator()(std::size_t k) const {
        const int i = std::min(int(std::max(p.x[k] * inv_dx, 0.0)), grid.nx - 1);
        const int j = std::min(int(std::max(p.y[k] * inv_dy, 0.0)), grid.ny - 1);
        const CellVelocity u = cell_gas_velocity(fields, grid, i, j);
        return {grid.cell(i, j), u.x, u.y, 0.0};
    }
};
struct LocateInGrid3d {
    const StaggeredGrid3d& grid;
    const GasFields3d& fields;
    const Particles& p;
    const double inv_dx = 1.0 / grid.dx, inv_dy = 1.0 / grid.dy, inv_dz = 1.0 / grid.dz;
    ParticleGas operator()(std::size_t k) const {
        const int i = std::min(int(std::max(p.x[k] * inv_dx, 0.0)), grid.nx - 1);
        const int j = std::min(int(std::max(p.y[k] * inv_dy, 0.0)), grid.ny - 1);
        const int l = std::min(int(std::max(p.z[k] * inv_dz, 0.0)), grid.nz - 1);
        const CellVelocity3d u = cell_gas_velocity(fields, grid, i, j, l);
        return {grid.cell(i, j, l), u.x, u.y, u.z};
    }
};
}  // namespace

ParticleEnergyResult ParticleEnergyPart::update(Particles& particles, const GasPart& gas_part,
                                                std::span<const double> gas_temperature, std::span<double> exchange_a,
                                                std::span<double> cell_heat_b, const GrowthPart* growth, int threads,
                                                double dt_energy) {
    const bool deposit_equal_sizes = gas_part.equal_sizes();
    const Case& c = case_;
    const std::size_t n = particles.size();
    const double cp = c.particles.specific_heat;
    const double mc = particle_mass(c) * cp;  // equal particles
    const RanzMarshallGas gas = ranz_marshall_gas(c.gas.density, c.gas.viscosity, c.gas.specific_heat,
                                                  c.gas.thermal_conductivity);
    const RanzMarshallParticle case_particle = ranz_marshall_particle(gas, c.particles.diameter);
    const bool react = c.reaction.enabled;
    const ArrheniusHeat arrhenius = arrhenius_heat(c.reaction.rate_constant, c.reaction.activation_energy,
                                                   c.gas.pressure, c.reaction.heat_of_polymerization);
    // of the deposit of this gas step (same particles, same order); growing particles are never the case's
    const bool growth_on = growth != nullptr;
    const bool equal = !growth_on && deposit_equal_sizes;
    if (!equal) heat_capacity_.resize(n);
    // growth: the growth clock's interval, the law, the monomer's specific heat and concentration
    const GrowthLaw law = growth_on ? growth->law() : GrowthLaw{};
    const double dtau = c.growth.time_scale * dt_energy, phi = decay_average(law.deactivation_rate * dtau);
    const double inv_dh = react ? 1.0 / c.reaction.heat_of_polymerization : 0.0;
    const double dh_over_dtau = react ? c.reaction.heat_of_polymerization / dtau : 0.0;
    const double monomer_cp_over_dt = c.gas.specific_heat / dt_energy;
    const bool thiele = growth_on && growth->thiele();
    const double diffusivity = c.growth.monomer_diffusivity, monomer_concentration = c.gas.density;
    // Per particle on the run's threads, in fixed chunks whose partial sums are added in chunk order (the
    // totals do not depend on the number of threads).
    constexpr std::size_t chunk = 1024;
    const int chunks = int((n + chunk - 1) / chunk);
    double* partial = energy_partials_.data();  // per chunk: generated, polymer, sum (m c) T before, after
    const double inv_hr = react ? dt_energy / c.reaction.heat_of_polymerization : 0.0;
    const bool slab = particles.dimension == 3;
    // particle k's part of the stored heat: T (equal particles: times m c below) or m_k c T (mixed)
    auto stored = [&](auto equal_sizes, std::size_t k) {
        if constexpr (decltype(equal_sizes)::value) return particles.temperature[k];
        else return heat_capacity_[k] * particles.temperature[k];
    };
    auto exchange = [&](auto equal_sizes, auto growing, const auto& locate) {
        constexpr bool kEqual = decltype(equal_sizes)::value;
        constexpr bool kGrowth = decltype(growing)::value;
#pragma omp parallel for schedule(static) num_threads(threads)
        for (int q = 0; q < chunks; ++q) {
            const std::size_t begin = std::size_t(q) * chunk, end = std::min(n, begin + chunk);
            double generated = 0, polymer = 0, t_sum = 0;
            for (std::size_t k = begin; k < end; ++k) {
                const ParticleGas u = locate(k);
                particle_cell_[k] = u.cell;
                const double sx = u.ux - particles.vx[k], sy = u.uy - particles.vy[k];
                const double sz = slab ? particles.vz[k] - u.uz : 0.0;
                if constexpr (!kEqual) heat_capacity_[k] = particles.mass[k] * cp;
                const RanzMarshallParticle own =
                    kEqual ? case_particle : ranz_marshall_particle(gas, 2.0 * particles.radius[k]);
                conductance_[k] = ranz_marshall_conductance(gas, own, std::sqrt(sx * sx + sy * sy + sz * sz));  // (3)-(4)
                t_sum += stored(equal_sizes, k);
                if constexpr (kGrowth) {
                    // Eq. (5) per particle: its catalyst, its activity exp(-k_d age), the effectiveness factor;
                    // the polymer of the growth clock's interval integrated exactly (chem/growth.hpp)
                    const double w_c = particles.catalyst_mass[k], age = particles.age[k];
                    const double k_rate = arrhenius(particles.temperature[k], 1.0) * inv_dh;  // kg/s per kg cat
                    const double activity = catalyst_activity(law.deactivation_rate, age);
                    double eta = 1.0;
                    if (thiele) {
                        const double r = particles.radius[k];
                        const double intrinsic = k_rate * w_c * activity;
                        eta = sphere_effectiveness(thiele_modulus(r, intrinsic, sphere_volume_of_radius(r),
                                                                  monomer_concentration, diffusivity));
                    }
                    const double dm = polymer_increment_of(eta * k_rate, w_c, activity, dtau, phi);
                    const double qr = dm * dh_over_dtau;  // W, the heat release of the real clock
                    reaction_heat_[k] = qr;
                    generated += qr;
                    particles.polymer_mass[k] += dm;
                    particles.age[k] = age + dtau;
                    polymer += dm;
                    // the monomer arrives at the gas temperature: m c dT/dt gains dm/dt c_p,g (T_g - T_p), an
                    // added conductance to the cell's gas (the gas gives that heat)
                    conductance_[k] += dm * monomer_cp_over_dt;
                } else {
                    const double qr = react ? arrhenius(particles.temperature[k], particles.catalyst_mass[k])
                                            : 0.0;  // Eq. (5) x (-dH_r)
                    reaction_heat_[k] = qr;
                    generated += qr;
                    if (react) {
                        const double rate = qr * inv_hr;
                        particles.polymer_mass[k] += rate;
                        polymer += rate;
                    }
                }
            }
            partial[4 * q] = generated;
            partial[4 * q + 1] = polymer;
            partial[4 * q + 2] = t_sum;
        }
        auto advance = [&](const auto& heat_capacity) {
            return advance_particle_temperatures_in_cells(particles.temperature, particle_cell_, conductance_,
                                                          reaction_heat_, heat_capacity, dt_energy, gas_temperature,
                                                          heat_to_gas_, exchange_a, cell_heat_b);
        };
        const double heat = kEqual ? advance(EqualHeatCapacity(mc, dt_energy))
                                   : advance(ParticleHeatCapacities{heat_capacity_, dt_energy});
#pragma omp parallel for schedule(static) num_threads(threads)
        for (int q = 0; q < chunks; ++q) {
            const std::size_t begin = std::size_t(q) * chunk, end = std::min(n, begin + chunk);
            double t_sum = 0;
            for (std::size_t k = begin; k < end; ++k) t_sum += stored(equal_sizes, k);
            partial[4 * q + 3] = t_sum;
        }
        return heat;
    };
    auto over = [&](const auto& locate) {
        return growth_on ? exchange(std::false_type{}, std::true_type{}, locate)
               : equal   ? exchange(std::true_type{}, std::false_type{}, locate)
                         : exchange(std::false_type{}, std::false_type{}, locate);
    };
    const double heat = gas_part.resolved_depth()
                            ? over(LocateInGrid3d{gas_part.grid_3d(), gas_part.fields_3d(), particles})
                            : over(LocateInGrid{gas_part.grid(), gas_part.fields(), particles});
    double generated = 0, polymer = 0, stored_before = 0, stored_after = 0;
    for (int q = 0; q < chunks; ++q) {
        generated += partial[4 * q];
        polymer += partial[4 * q + 1];
        stored_before += partial[4 * q + 2];
        stored_after += partial[4 * q + 3];
    }
    ParticleEnergyResult r;
    r.heat = heat;
    r.generated = generated;
    r.polymer = polymer;
    r.stored_change = equal ? mc * (stored_after - stored_before) : stored_after - stored_before;
    return r;
}

// (Simulation's ENER section writes these after its per-cell arrays, in this order.)
void ParticleEnergyPart::save_state(StateWriter& w) const {
    for (const auto* v : {&conductance_, &reaction_heat_, &heat_to_gas_}) w.vec(*v);
    w.vec(particle_cell_);
}

void ParticleEnergyPart::load_state(StateReader& r, std::size_t n) {
    for (auto* v : {&conductance_, &reaction_heat_, &heat_to_gas_}) r.vec_exact(*v, n, "a per-particle energy array");
    r.vec_exact(particle_cell_, n, "the particle cells");
}

}  // namespace hotbed
