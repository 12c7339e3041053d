#pragma once
// The particle energy balance as one part (issue 26): Eq. (7) for every particle over an energy interval,
// with the gas temperature of its cell held, the Ranz-Marshall coefficient (Eqs. 3-4) from the particle's
// own slip and diameter (its cell's gas velocity: of the x-y grid, or of the 3-D grid with the 3-D gas), the polymerization heat of Eq. (5) (with growth: the growth law's polymer, its
// activity and effectiveness, chem/growth.hpp), and the heat each particle gives off handed to its cell's gas
// as the source of Eq. (1) (coupling/particle_energy.hpp does the exact exchange). It exists with the gas
// phase's energy balance, owns the per-particle arrays of the update (conductances, heat release, heat to the
// gas, cells, heat capacities, the chunks' partial sums) and their checkpoint; Simulation's energy stage calls
// it every time.energy_interval steps and keeps the bookkeeping of the whole bed's energy.
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/gas/gas_state.hpp"
#include "hotbed/gas/staggered_grid.hpp"
#include "hotbed/parts/gas_part.hpp"
#include "hotbed/parts/growth_part.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

// What one update did, summed over the particles in a fixed order (independent of the thread count).
struct ParticleEnergyResult {
    double heat = 0;           // J, handed to the cells' gas over the interval (the exchange's total)
    double generated = 0;      // W, polymerization heat of all particles (Eq. 5 x -dH_r)
    double polymer = 0;        // kg, polymer made over the interval
    double stored_change = 0;  // J, the change of sum m c_p,p T_p
};

class ParticleEnergyPart {
public:
    ParticleEnergyPart(const Case& c, std::size_t particles);
    // The per-particle arrays for the particles there are now (feed and withdrawal change the count).
    void resize(std::size_t particles);
    // One energy update over dt_energy: the particles' temperatures (and, with growth, their polymer and
    // age) advanced; the cells' exchange terms exchange_a (J per cell over the interval, then A of Eq. 1) and
    // cell_heat_b (the implicit part) written, per cell of the gas that moves (GasPart::cell_count()). Where
    // the gas's last deposit found the case's equal spheres (the paper's beds) one m c and d serve all.
    ParticleEnergyResult update(Particles& particles, const GasPart& gas, std::span<const double> gas_temperature,
                                std::span<double> exchange_a, std::span<double> cell_heat_b, const GrowthPart* growth,
                                int threads, double dt_energy);
    std::span<const std::int32_t> particle_cells() const { return particle_cell_; }

    void save_state(StateWriter& w) const;
    void load_state(StateReader& r, std::size_t particles);

private:
    const Case case_;
    std::vector<double> conductance_, reaction_heat_, heat_to_gas_;  // per particle
    std::vector<double> heat_capacity_;  // per particle m c_p,p, J/K (mixed sizes only; refreshed every update)
    std::vector<std::int32_t> particle_cell_;
    std::vector<double> energy_partials_;  // the update's sums per chunk of particles
};

}  // namespace hotbed
