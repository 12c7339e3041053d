#pragma once
// The Simulation owns the particles, the DEM and the parts the case turns on (parts/: the gas flow with its
// grid, the gas and particle energy, growth, sintering; dem/contact_heat.hpp), what their stages share (time,
// counters, the energy bookkeeping) and the order of the step (docs/architecture.md); nothing else knows that
// order. Each stage is timed into a StageProfile.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hotbed/chem/growth.hpp"
#include "hotbed/core/case.hpp"
#include "hotbed/dem/contact_heat.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/core/random.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/parts/gas_energy_part.hpp"
#include "hotbed/parts/gas_part.hpp"
#include "hotbed/parts/growth_part.hpp"
#include "hotbed/parts/particle_energy_part.hpp"
#include "hotbed/parts/sintering_part.hpp"
#include "hotbed/setup/parts_for_case.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

enum Stage : int {
    kStageDrift = 0,   // half kick, drift, neighbour list
    kStageDeposit,     // voidage and exchange coefficients
    kStageGas,         // SIMPLE
    kStageGasForces,   // gas force on each particle
    kStageEnergy,      // particle and gas energy balances
    kStageContacts,    // contact forces, walls, gravity, the gas force, second half kick
    kStageGrowth,      // sizes from the polymer made (growth on)
    kStageHeat,        // conduction through contacts and walls (dem/contact_heat.hpp; 0 when off)
    kStageCount
};
inline constexpr std::array<const char*, kStageCount> kStageNames = {"drift+list", "deposit", "gas",    "gas_forces",
                                                                     "energy",     "contacts", "growth", "heat"};

struct StageProfile {
    std::array<double, kStageCount> seconds{};
};

// energy_imbalance's smallest scale: the heat that warms the gas that entered the bed since t = 0 by this
// much (K). Below the gas's rise of every reacting paper's case (Eq. 6's design: 2 K and more), so their
// figures keep the heat generated as the scale; an isothermal bed without reaction gets this one.
inline constexpr double kImbalanceFloorKelvin = 0.1;

struct BedObservations {
    double bed_height = 0;        // m, see bed_surface_height()
    double kinetic_energy = 0;    // J, translational + rotational
    double max_overlap_ratio = 0; // largest overlap this step over the smaller diameter of the pair
    double pressure_drop = 0;     // Pa, distributor minus outlet less the gas's own head (0 without gas)
    double mass_imbalance = 0;    // relative gas volume imbalance of the last gas step
    // energy (gas phase on)
    double mean_particle_temperature = 0;  // K
    double max_particle_temperature = 0;   // K, the hottest particle ...
    double max_particle_x = 0, max_particle_y = 0;  // ... and where it is, m
    double max_particle_z = 0;                      // m (a 3-D bed; 0 in 2-D)
    std::int32_t max_particle_id = -1;
    double mean_gas_temperature = 0;    // K, weighted by the gas volume eps V of each cell
    double outlet_gas_temperature = 0;  // K, flux-weighted over the top faces
    double heat_generated = 0;          // W, polymerization heat of all particles (Eq. 5 x -dH_r)
    double heat_removed = 0;            // W, rho c_p,g Q_out (T_out - T_in): heat the gas carries away
    double energy_imbalance = 0;        // relative: (generated - carried out - stored) since t = 0 over the
                                        // largest of generated, stored, to the walls and the gas's throughput
                                        // warmed by kImbalanceFloorKelvin
    // the population (growth on; docs/growth.md; the time-series columns of run_outputs.cpp's table)
    double particle_count = 0;     // particles in the bed
    double bed_mass = 0;           // kg, sum of m_p (catalyst + polymer)
    double mean_diameter = 0;      // m, number mean
    double sauter_diameter = 0;    // m, sum d^3 / sum d^2
    double polymer_produced = 0;   // kg since t = 0, on the growth clock
    double polymer_withdrawn = 0;  // kg since t = 0: the polymer of the withdrawn particles
    double mass_fed = 0;           // kg since t = 0: catalyst + polymer of the fed particles
    double mass_withdrawn = 0;     // kg since t = 0: catalyst + polymer of the withdrawn particles
    // heat through the walls (heat.walls; 0 when adiabatic), W, positive when the bed loses heat: particle-wall
    // conduction of the last step plus the gas's convection of the last energy update
    double heat_to_walls = 0;
    std::array<double, 6> heat_to_wall{};  // per wall: left, right, plate, top (always 0), front, back
};

// Energy bookkeeping since t = 0, J (Eqs. 1, 7): generated = net carried out + stored in particles and gas.
struct EnergyTotals {
    double generated = 0;         // polymerization heat
    double carried_in = 0;        // enthalpy brought by the inlet gas (rho c T per volume)
    double carried_out = 0;       // enthalpy leaving at the outlet
    double particle_stored = 0;   // m c sum (T - T_0)
    double gas_stored = 0;        // rho c sum V (eps T - eps_0 T_0)
    double continuity_defect = 0; // the gas step's T r_c term (round-off of continuity)
    double in_transit = 0;        // heat the particles gave, not yet delivered to the gas (held source)
    double polymer = 0;           // kg of polymer produced
    double to_walls = 0;          // heat that left the bed through the walls (particles and gas; heat.walls)
};

class Simulation {
public:
    // Builds the initial state: particles placed on a jittered lattice (reproducible for the seed), then
    // settled under gravity for initial.settle_time. Throws hotbed::Error on impossible input.
    explicit Simulation(const Case& c, int threads = 0);
    // The same, calling settling(t, settle_time) every 100 settling steps (t: the settled time so far, s),
    // for a progress line while a large bed settles.
    using SettlingProgress = std::function<void(double, double)>;
    Simulation(const Case& c, int threads, const SettlingProgress& settling);
    // A simulation continued from a checkpoint: the case's set-up without the settling, then the state
    // written by save_state() (which must come from the same physical case). Throws hotbed::Error on a state
    // that does not fit the case.
    static std::unique_ptr<Simulation> from_state(const Case& c, int threads, std::string_view state,
                                                  const std::string& what);
    // Every check that `hotbed run` makes before t = 0, without running: check_case_physics (the case's
    // numbers) and the set-up itself (placement, grid, distributor, contact parts, growth, feed and
    // withdrawal), built once on one thread without the settling and dropped. `hotbed validate` and
    // `hotbed sweep` call this, so that neither can say "ok" where the run then refuses. Returns the
    // warnings; throws hotbed::Error as the run would.
    static std::vector<std::string> check_before_run(const Case& c);
    // Warnings of the set-up that only the built bed shows (e.g. a withdrawal region that the settled bed
    // does not reach): the run prints them before t = 0.
    const std::vector<std::string>& setup_warnings() const { return setup_warnings_; }

    // Checkpoints: everything the step reads (particles in their order, the pair list, time and counters,
    // each part's own section: the gas fields and temperature, the solvers' warm starts; the energy
    // bookkeeping). The stage profile is not part of it.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);
    // Adds earlier wall time per stage (a restarted run's summary covers the whole run).
    void add_profile(const StageProfile& earlier);

    void step();
    void run_until(double t_end);

    double time() const { return time_; }
    std::int64_t steps() const { return steps_; }
    double dt() const { return dt_; }
    const Case& config() const { return case_; }
    const Particles& particles() const { return particles_; }
    Particles& particles() { return particles_; }
    const DemSolver& dem() const { return dem_; }
    // The sintering part (parts/sintering_part.hpp: the bonds, their necks and rotations), or null when off.
    const SinteringPart* sintering() const { return sintering_.get(); }
    // The contact and wall heat part, or null when the case has none (heat.*).
    const ContactHeat* contact_heat() const { return heat_.get(); }
    const StageProfile& profile() const { return profile_; }
    int threads() const { return dem_.threads(); }
    // The gas flow (parts/gas_part.hpp), or null when the case has no gas phase. The accessors below forward
    // to it; without gas they give an empty grid and fields, empty reports and no inlet.
    const GasPart* gas_part() const { return gas_part_.get(); }
    bool has_gas() const { return gas_part_ != nullptr; }
    const StaggeredGrid& grid() const;
    const GasFields& gas() const;
    const GasStepReport& last_gas_report() const;
    const CouplingTotals& last_coupling() const;
    std::span<const double> inlet_superficial_velocity() const;
    // Changes the distributor's superficial velocity per bottom cell (grid.nx values, m/s) from now on.
    void set_inlet_superficial_velocity(std::span<const double> u);
    // u_mf by Wen-Yu for the case's particles and gas, m/s (with or without a gas phase)
    double wen_yu_umf() const;
    std::int64_t gas_steps() const { return gas_part_ ? gas_part_->steps() : 0; }
    // The gas energy (parts/gas_energy_part.hpp, with the gas phase), or null; the accessors forward to it
    // (without it: no cells and an empty report).
    const GasEnergyPart* gas_energy_part() const { return gas_energy_.get(); }
    bool has_energy() const { return gas_energy_ != nullptr; }
    std::span<const double> gas_temperature() const;
    const EnergyTotals& energy_totals() const { return energy_totals_; }
    const GasEnergyReport& last_energy_report() const;
    double catalyst_mass() const { return catalyst_mass_; }
    bool has_growth() const { return growth_on_; }
    // the growth part (parts/growth_part.hpp), or null when the case does not grow its particles
    const GrowthPart* growth() const { return growth_part_.get(); }
    const std::string& catalyst_mass_source() const { return catalyst_source_; }
    // [population]: the fractions of the drawn catalyst and heat release that its cut left out (0 without one).
    std::array<double, 2> population_cut() const { return growth_on_ ? growth_part_->population_cut() : std::array<double, 2>{}; }
    // Continuous operation (feed.*, withdrawal.*): whether either is on, and what came and went since t = 0.
    bool has_exchange() const { return exchange_on_; }
    const ExchangeTotals& exchange_totals() const {
        static const ExchangeTotals kNone{};
        return exchange_on_ ? growth_part_->totals() : kNone;
    }
    // Whole particles the feed owes and could not place yet (no free place in its disc): 0 while it keeps up.
    double feed_backlog() const { return exchange_on_ ? growth_part_->feed_backlog() : 0.0; }
    // kg the rate withdrawal carries to the next update (less than the next particle in line's mass)
    double withdrawal_owed() const { return exchange_on_ ? growth_part_->withdrawal_owed() : 0.0; }
    // Particle steps since t = 0: steps x count, or with feed and withdrawal the sum of each step's count.
    double particle_steps() const {
        return exchange_on_ ? growth_part_->particle_steps() : double(steps_) * double(particles_.size());
    }

    BedObservations observe() const;

    // Checks the state for a blow-up (non-finite values, a particle outside the bed, a cell voidage outside
    // (0, 1] before the clamp, a gas solve that did not converge, overlap beyond `max_overlap_ratio`). Returns an empty string when healthy, else what, where and when.
    std::string health_problem(double max_overlap_ratio) const;
    // The gas-free settling before t = 0 checked for energy it cannot have had (settling_energy_problem):
    // empty when its end's kinetic energy is within what the placed bed could release; empty for a
    // simulation that did not settle (a restart).
    std::string settling_problem() const;

private:
    Simulation(const Case& c, int threads, bool settle, const SettlingProgress& settling = {});
    std::vector<std::string> setup_warnings_;
    void check_catalyst_fits() const;
    Case case_;
    double dt_;
    Particles particles_;
    std::unique_ptr<SinteringPart> sintering_;  // attached to dem_ (declared before it: it outlives the DEM)
    DemSolver dem_;
    double settle_releasable_ = 0, settled_kinetic_ = 0;  // J: releasable_energy placed, kinetic at t = 0
    std::unique_ptr<ContactHeat> heat_;  // heat through contacts and walls; null when off
    double time_ = 0;
    std::int64_t steps_ = 0;
    StageProfile profile_;
    int heat_interval_ = 1;  // heat.step_interval
    // the gas flow (parts/gas_part.hpp): null without a gas phase
    std::unique_ptr<GasPart> gas_part_;
    // energy: the gas's (parts/gas_energy_part.hpp) and the particles' (parts/particle_energy_part.hpp)
    // parts, null without the gas phase; what they share with the growth and the contact heat: the catalyst
    // per particle, the bed's energy bookkeeping, the last update's heat release
    std::unique_ptr<GasEnergyPart> gas_energy_;
    std::unique_ptr<ParticleEnergyPart> particle_energy_;
    double catalyst_mass_ = 0;
    std::string catalyst_source_ = "none";
    EnergyTotals energy_totals_;
    double heat_rate_generated_ = 0;
    // growth with feed and withdrawal (parts/growth_part.hpp): null when off
    bool growth_on_ = false;
    bool exchange_on_ = false;  // growth with feed or withdrawal
    std::unique_ptr<GrowthPart> growth_part_;
    void fit_particle_count();  // the per-particle scratch of the energy step and the coupling for size()
    template <class Stage_>
    void timed(Stage stage, Stage_&& run);
    // the stages of step()
    void gas_step();
    void energy_stage();
    void particle_energy_update(double dt_energy);
    void growth_stage();
    void heat_stage();
};


// The bed's free surface: the width is cut into columns five (largest) particle diameters wide; in each the
// top of the highest particle is taken, and the bed height is the median of these, so that a few particles
// thrown above the surface do not count.
double bed_surface_height(const Particles& p, double width, double diameter);

// Translational plus rotational kinetic energy, J.
double kinetic_energy(const Particles& p);
// The most energy the gas-free settling can give the particles, J: their kinetic energy and their weight's
// height above the plate, sum m g (y - r) (g along -y); the contacts only store or dissipate energy.
double releasable_energy(const Particles& p, double g);
// A settling whose particles end with more kinetic energy than releasable_energy() of the placed bed gained
// it from the contact law (a blow-up that stays within the bed and the overlap limit, as the rolling stop
// of several contacts once did): what, with both numbers; empty when within.
std::string settling_energy_problem(double kinetic, double releasable);

}  // namespace hotbed
