#pragma once
// The gas flow as one part (issue 26): the staggered grid over the bed, the gas fields, the SIMPLE solver
// (Eqs. A.1-A.2), the gas-particle coupling (Appendix B, Eqs. A.9-A.16) and the distributor's inlet profile,
// with the last step's reports and the gas-step counter. It exists only when the case has a gas phase
// (gas.enabled), translates the case's gas keys (grid, drag law, density, viscosity, distributor), owns its
// checkpoint section (GAS_) and is called by Simulation::step every gas.step_interval particle steps as
// three timed stages:
//   deposit     the voidage from the particles (Appendix B) and the exchange coefficients;
//   solve       SIMPLE over gas.step_interval particle steps;
//   gas_forces  the gas force on every particle (held by the DEM until the next gas step);
// then count_step() once the gas energy of the same step (which reads steps() before it) is done.
// The gas energy (Eq. 1) and the particle energy read its grid, fields and inlet through const accessors.
//
// With grid.nz > 1 (a 3-D bed, issue 27) the gas is resolved through the depth: the 3-D staggered grid, fields,
// SIMPLE solver (gas/simple_solver_3d.hpp, hypre's pressure solve) and coupling (coupling/
// gas_particle_coupling_3d.hpp) replace the depth-averaged ones, chosen once at construction. grid() and
// fields() then give the x-y grid and the depth average of the 3-D fields (each cell's mean over its column of
// nz cells; the u_x and u_y faces alike), refreshed after each solve: what the pictures, profiles, bubbles and
// the pressure drop read. The 3-D grid and fields are grid_3d() and fields_3d(). The inlet is then nx nz
// values (index i + nx k): the distributor on the 2-D plate (gas/distributor.hpp); inlet_ keeps its depth
// average per column. A cylinder (bed.shape = "cylinder") is the 3-D gas over its bounding box with cut cells:
// each cell and face counts its part inside the circle, the plate's flow goes through the circle, and the
// x-y view averages each column over its open part.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/coupling/gas_particle_coupling_3d.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/gas/gas_state.hpp"
#include "hotbed/gas/cut_cells_3d.hpp"
#include "hotbed/gas/gas_state_3d.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"
#include "hotbed/gas/staggered_grid.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class GasPart {
public:
    // The gas at t = 0: voidage from the (settled) particles, hydrostatic pressure of a bed carried by the
    // gas, the distributor's flow up each column (u_mf: Wen-Yu's for the case, coupling/umf.hpp). Throws
    // hotbed::Error on a grid or distributor the case cannot have.
    GasPart(const Case& c, const Particles& particles, double umf, int threads);
    GasPart(const GasPart&) = delete;
    GasPart& operator=(const GasPart&) = delete;

    // Whether particle step `steps` is a gas step (every gas.step_interval-th).
    bool due(std::int64_t steps) const { return steps % interval_ == 0; }
    int interval() const { return interval_; }
    // The stages of a gas step, in this order.
    void deposit(const Particles& p);
    void solve(double dt_particle);  // SIMPLE over interval() particle steps of dt_particle
    void gas_forces(Particles& p);
    void count_step() { ++steps_; }

    // The per-particle scratch of the coupling for another number of particles (feed and withdrawal).
    void resize_particles(std::size_t particles);
    // Feed and withdrawal after the last deposit: the exchanged particles' solid volume per cell (m^3, zeroed)
    // taken into eps^n (GasParticleCoupling::add_exchanged_voidage).
    void take_exchanged_solid(std::span<double> solid_change);
    // The cells' solid volume (m^3 per cell, zeros) that take_exchanged_solid takes, and sign x a sphere's
    // volume (centre x, y, z m, radius r m) split over them as the deposit splits it.
    std::vector<double> exchanged_solid_cells() const;
    void add_particle_volume(double x, double y, double z, double r, double sign, std::span<double> solid) const;
    // Changes the distributor's superficial velocity per bottom cell from now on: grid.nx values (m/s), each
    // through the depth with the 3-D gas.
    void set_inlet_superficial_velocity(std::span<const double> u);

    // The gas resolved through the depth (grid.nz > 1).
    bool resolved_depth() const { return resolved_ != nullptr; }
    // The x-y grid and its fields; with the 3-D gas the depth average (see above).
    const StaggeredGrid& grid() const { return grid_; }
    const GasFields& fields() const { return fields_; }
    // The 3-D grid and fields (resolved_depth() only).
    const StaggeredGrid3d& grid_3d() const { return resolved_->grid; }
    const GasFields3d& fields_3d() const { return resolved_->fields; }
    // A cylinder's open fractions of the 3-D cells and faces (gas/cut_cells_3d.hpp); empty for a box.
    const OpenFractions3d& open_fractions() const { return resolved_->open; }
    // The cells of the gas that moves (the 3-D ones with resolved_depth()): their count and voidage.
    std::size_t cell_count() const { return resolved_ ? resolved_->grid.cell_count() : grid_.cell_count(); }
    std::span<const double> cell_voidage() const { return resolved_ ? resolved_->fields.voidage : fields_.voidage; }
    std::span<const double> cell_voidage_old() const {
        return resolved_ ? resolved_->fields.voidage_old : fields_.voidage_old;
    }
    // Whether the last deposit found every particle of the case's diameter.
    bool equal_sizes() const { return resolved_ ? resolved_->coupling->equal_sizes() : coupling_->equal_sizes(); }
    // Per bottom cell of the gas that moves: nx values, or nx nz (index i + nx k) with the 3-D gas.
    std::span<const double> inlet_superficial_velocity() const { return resolved_ ? resolved_->inlet : inlet_; }
    const GasStepReport& last_report() const { return report_; }
    const CouplingTotals& last_coupling() const { return coupling_totals_; }
    double umf() const { return umf_; }
    std::int64_t steps() const { return steps_; }
    // Pa, distributor minus outlet less the gas's own head
    double pressure_drop() const;
    // A deposit's voidage outside (0, 1] before its clamp, or a SIMPLE step that did not converge: what,
    // where and when (time, s; step: the particle step); empty when healthy or before the first gas step.
    std::string health_problem(double time, std::int64_t step) const;

    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    int interval_ = 1;
    double gas_density_ = 0;
    double umf_ = 0;
    StaggeredGrid grid_;
    GasFields fields_;
    std::unique_ptr<SimpleSolver> solver_;
    std::unique_ptr<GasParticleCoupling> coupling_;
    std::vector<double> inlet_;
    GasStepReport report_;
    CouplingTotals coupling_totals_;
    std::int64_t steps_ = 0;
    // The gas through the depth (grid.nz > 1), null with the depth-averaged gas.
    struct Resolved {
        StaggeredGrid3d grid;
        GasFields3d fields;
        std::unique_ptr<SimpleSolver3d> solver;
        std::unique_ptr<GasParticleCoupling3d> coupling;
        std::vector<double> inlet;  // nx nz
        GasStepReport3d report;
        OpenFractions3d open;  // a cylinder's cut cells (bed.shape = "cylinder"); empty for a box
        double diameter = 0;   // m, the cylinder's
    };
    std::unique_ptr<Resolved> resolved_;
    void depth_average();  // fields_ from resolved_->fields
    void cut_to_cylinder(const Case& c);
    std::string resolved_health_problem(double time, std::int64_t step) const;
    void save_resolved(StateWriter& w) const;
    void load_resolved(StateReader& r);
};

}  // namespace hotbed
