#pragma once
// The Simulation owns the state (particles; the gas grid comes with the gas phase) and the order of the
// step (DESIGN.md); nothing else knows that order. Each stage is timed into a StageProfile.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/gas/gas_state.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

enum Stage : int {
    kStageDrift = 0,   // half kick, drift, neighbour list
    kStageDeposit,     // voidage and exchange coefficients
    kStageGas,         // SIMPLE
    kStageGasForces,   // gas force on each particle
    kStageContacts,    // contact forces, walls, gravity
    kStageKick,        // second half kick
    kStageCount
};
inline constexpr std::array<const char*, kStageCount> kStageNames = {"drift+list", "deposit", "gas",
                                                                     "gas_forces", "contacts", "kick"};

struct StageProfile {
    std::array<double, kStageCount> seconds{};
};

struct BedObservations {
    double bed_height = 0;        // m, see bed_surface_height()
    double kinetic_energy = 0;    // J, translational + rotational
    double max_overlap_ratio = 0; // largest overlap this step over d_p
    double pressure_drop = 0;     // Pa, distributor minus outlet less the gas's own head (0 without gas)
    double mass_imbalance = 0;    // relative gas volume imbalance of the last gas step
};

class Simulation {
public:
    // Builds the initial state: particles placed on a jittered lattice (reproducible for the seed), then
    // settled under gravity for initial.settle_time. Throws hotbed::Error on impossible input.
    explicit Simulation(const Case& c, int threads = 0);

    void step();
    void run_until(double t_end);

    double time() const { return time_; }
    std::int64_t steps() const { return steps_; }
    double dt() const { return dt_; }
    const Case& config() const { return case_; }
    const Particles& particles() const { return particles_; }
    Particles& particles() { return particles_; }
    const DemSolver& dem() const { return dem_; }
    const StageProfile& profile() const { return profile_; }
    int threads() const { return dem_.threads(); }
    bool has_gas() const { return gas_on_; }
    const StaggeredGrid& grid() const { return grid_; }
    const GasFields& gas() const { return gas_; }
    const GasStepReport& last_gas_report() const { return gas_report_; }
    const CouplingTotals& last_coupling() const { return coupling_totals_; }
    std::span<const double> inlet_superficial_velocity() const { return inlet_; }
    // Changes the distributor's superficial velocity per bottom cell (grid.nx values, m/s) from now on.
    void set_inlet_superficial_velocity(std::span<const double> u);
    double wen_yu_umf() const { return umf_; }
    std::int64_t gas_steps() const { return gas_steps_; }

    BedObservations observe() const;

    // Checks the state for a blow-up (non-finite values, a particle outside the bed, overlap beyond
    // `max_overlap_ratio`). Returns an empty string when healthy, else what, where and when.
    std::string health_problem(double max_overlap_ratio) const;

private:
    Case case_;
    double dt_;
    Particles particles_;
    DemSolver dem_;
    double time_ = 0;
    std::int64_t steps_ = 0;
    StageProfile profile_;
    // gas phase
    bool gas_on_ = false;
    int gas_interval_ = 1;
    double umf_ = 0;
    StaggeredGrid grid_;
    GasFields gas_;
    std::unique_ptr<SimpleSolver> solver_;
    std::unique_ptr<GasParticleCoupling> coupling_;
    std::vector<double> inlet_;
    GasStepReport gas_report_;
    CouplingTotals coupling_totals_;
    std::int64_t gas_steps_ = 0;
    void gas_step();
};

ContactLaw contact_law_for(const Case& c);

// The bed's free surface: the width is cut into columns five particle diameters wide; in each the top of
// the highest particle is taken, and the bed height is the median of these, so that a few particles
// thrown above the surface do not count.
double bed_surface_height(const Particles& p, double width, double diameter);

// Translational plus rotational kinetic energy, J.
double kinetic_energy(const Particles& p, double mass, double inertia);

}  // namespace hotbed
