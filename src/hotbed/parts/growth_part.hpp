#pragma once
// Growing particles with continuous operation as one part (issue 26; chem/growth.hpp, dem/particle_exchange.hpp,
// dem/population.hpp, docs/growth.md). It exists only when the case grows its particles (growth.enabled with
// the reaction and the gas's energy balance), owns the growth law, the feed and the withdrawal with their
// totals, ids, random stream and scratch, and its checkpoint sections (GROW, FEED). Simulation calls it as
// the stage "growth" after the particle energy update has added polymer (polymer_added):
//   grow      each particle's size, mass and inertia from its catalyst and polymer; the DEM told;
//   exchange  product withdrawn from the outlet region, fresh particles fed into the feed disc; the DEM
//             rebuilds its list for the new set (the pair histories of the kept pairs carried over).
// The particle energy update reads law() and thiele() for Eq. (5)'s polymer and the particles' new masses.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hotbed/chem/growth.hpp"
#include "hotbed/core/case.hpp"
#include "hotbed/core/random.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/parts/gas_part.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

// What continuous operation brought and took since t = 0.
struct ExchangeTotals {
    double mass_fed = 0;           // kg, catalyst + polymer of the fed particles
    double mass_withdrawn = 0;     // kg, catalyst + polymer of the withdrawn particles
    double polymer_withdrawn = 0;  // kg, the polymer of the withdrawn particles
    double catalyst_fed = 0;       // kg
    double fed = 0, withdrawn = 0; // particles
};

class GrowthPart {
public:
    // dt: the particle time step (the exchange acts once per energy update, time.energy_interval steps)
    GrowthPart(const Case& c, double dt);
    GrowthPart(const GrowthPart&) = delete;
    GrowthPart& operator=(const GrowthPart&) = delete;

    // t = 0: each placed particle its catalyst w_c and the polymer that fills its diameter (or, with
    // [population], its drawn grain, polymer and age, which replace catalyst_mass and its source); the DEM
    // takes the new masses. Refused, naming the key: a catalyst larger than its particle.
    void start(Particles& p, DemSolver& dem, double& catalyst_mass, std::string& catalyst_source);
    // t = 0 of feed and withdrawal (`fresh`: not a restart): ids, the feed's stream, the controller's
    // reference; refused: a fed particle that does not fit the slab or a cell; said: an empty outlet.
    void start_exchange(const Particles& p, const GasPart& gas, bool fresh, std::vector<std::string>& warnings);

    const GrowthLaw& law() const { return law_; }
    bool thiele() const { return thiele_; }
    // The energy update added polymer: the next growth stage gives the sizes.
    void polymer_added() { sizes_pending_ = true; }
    bool sizes_pending() const { return sizes_pending_; }
    // The growth stage (sizes from the polymer, at `time` for the refusals' messages).
    void grow(Particles& p, DemSolver& dem, const GasPart& gas, double time);
    // Feed and withdrawal after grow(): true when the set of particles changed (the DEM has rebuilt for it);
    // then exchanged_solid() holds per cell the solid volume that came (+) and went (-), m^3, for the gas to
    // take (and clear: GasParticleCoupling::add_exchanged_voidage).
    bool exchange(Particles& p, DemSolver& dem, const GasPart& gas);
    std::vector<double>& exchanged_solid() { return exchange_solid_; }

    bool has_exchange() const { return exchange_on_; }
    const ExchangeTotals& totals() const { return exchange_; }
    double feed_backlog() const { return std::floor(feed_owed_); }
    double withdrawal_owed() const { return withdraw_owed_; }
    // Particle steps since t = 0 with feed and withdrawal (the count changes): each step adds its count.
    void count_step(std::size_t particles) { particle_steps_ += double(particles); }
    double particle_steps() const { return particle_steps_; }
    std::array<double, 2> population_cut() const { return population_cut_; }

    void save_state(StateWriter& w) const;
    // steps_times_count: the particle-step counter of a checkpoint older than it
    void load_state(StateReader& r, double steps_times_count);

private:
    const Case case_;
    double dt_;
    GrowthLaw law_;
    bool thiele_ = false;
    bool sizes_pending_ = false;  // the last energy update added polymer that the sizes do not show yet
    std::array<double, 2> population_cut_{};
    // continuous operation: ids never reused; the scratch keeps its capacity
    bool exchange_on_ = false;
    ExchangeTotals exchange_;
    std::int32_t next_id_ = 0;
    double feed_owed_ = 0;       // particles the feed owes (fraction carried)
    double withdraw_owed_ = 0;   // kg the rate withdrawal owes
    double particle_steps_ = 0;  // particle steps since t = 0 (the count changes)
    double reference_mass_ = 0;  // kg, the bed-mass controller's reference
    double target_mass_ = 0;     // kg
    Random feed_rng_{0};
    std::vector<std::int32_t> near_, keep_, from_, outlet_;
    std::vector<double> exchange_solid_;  // per cell, m^3: the exchanged particles' volumes (0 in between)
    std::vector<double> grown_radius_;    // the growth stage's new radii
    double lightest_ = 0;  // kg, the bed's lightest particle after the growth stage (0: unknown)
};

}  // namespace hotbed
