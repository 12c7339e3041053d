#include "hotbed/parts/gas_part.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/coupling/voidage.hpp"
#include "hotbed/gas/distributor.hpp"

namespace hotbed {

namespace {
// The case's gas keys as the coupling's properties (gas.drag_law read once into the enum).
CouplingProperties coupling_properties(const Case& c, int threads) {
    CouplingProperties props;
    props.gas_density = c.gas.density;
    props.gas_viscosity = c.gas.viscosity;
    props.diameter = c.particles.diameter;
    props.drag_law = c.gas.drag_law == "paper"      ? DragLaw::paper
                     : c.gas.drag_law == "beetstra" ? DragLaw::beetstra
                                                    : DragLaw::gidaspow;
    props.threads = threads;
    return props;
}

void write_gas_report(StateWriter& w, const GasStepReport& g) {
    w.i32(g.outer_iterations);
    w.i32(g.linear_iterations);
    w.boolean(g.refactored);
    w.boolean(g.converged);
    for (double v : {g.initial_residual, g.continuity_residual, g.mass_in, g.mass_out, g.mass_accumulation,
                     g.relative_mass_imbalance})
        w.f64(v);
}
void read_gas_report(StateReader& r, GasStepReport& g) {
    g.outer_iterations = r.i32();
    g.linear_iterations = r.i32();
    g.refactored = r.boolean();
    g.converged = r.boolean();
    for (double* v : {&g.initial_residual, &g.continuity_residual, &g.mass_in, &g.mass_out, &g.mass_accumulation,
                      &g.relative_mass_imbalance})
        *v = r.f64();
}
}  // namespace

GasPart::GasPart(const Case& c, const Particles& particles, double umf, int threads)
    : interval_(c.gas.step_interval), gas_density_(c.gas.density), umf_(umf) {
    grid_ = StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, slab_depth(c));
    fields_ = GasFields::for_grid(grid_, 1.0);
    SimpleSettings gas_settings;
    gas_settings.threads = threads;
    solver_ = std::make_unique<SimpleSolver>(grid_, c.gas.density, gas_settings);
    coupling_ = std::make_unique<GasParticleCoupling>(grid_, coupling_properties(c, threads), particles.size());
    inlet_ = inlet_superficial_velocities(c, grid_, umf_);
    coupling_->deposit(particles, fields_);
    solver_->initialise_hydrostatic(fields_, inlet_, c.particles.density);
}

void GasPart::deposit(const Particles& p) {
    coupling_->deposit(p, fields_);
    coupling_->exchange_coefficients(p, fields_);
}

void GasPart::solve(double dt_particle) {
    report_ = solver_->step(fields_, coupling_->beta(), coupling_->drag_solid_vx(), coupling_->drag_solid_vy(), inlet_,
                            dt_particle * interval_);
}

void GasPart::gas_forces(Particles& p) { coupling_totals_ = coupling_->particle_forces(p, fields_); }

void GasPart::resize_particles(std::size_t particles) { coupling_->resize_particles(particles); }

void GasPart::take_exchanged_solid(std::span<double> solid_change) {
    coupling_->add_exchanged_voidage(solid_change, fields_.voidage_old);
}

void GasPart::set_inlet_superficial_velocity(std::span<const double> u) {
    if (u.size() != inlet_.size())
        throw Error(fmt::format("inlet profile has {} values, the grid has {} bottom cells", u.size(), inlet_.size()));
    std::copy(u.begin(), u.end(), inlet_.begin());
}

double GasPart::pressure_drop() const { return distributor_pressure_drop(fields_, grid_, gas_density_); }

std::string GasPart::health_problem(double time, std::int64_t step) const {
    if (steps_ == 0) return {};
    // The voidage 1 - V_s / V_cell of the last deposit, before its clamp at the case's minimum: more solid
    // than a cell holds (soft spheres pressed together, particles clamped into an edge cell) or not a
    // number leaves (0, 1]; the clamp would hide it from the gas.
    const std::span<const double> solid = coupling_->solid_volume();
    const int c = first_cell_without_voidage(solid, grid_);
    if (c >= 0) {
        const int i = c % grid_.nx, j = c / grid_.nx;
        return fmt::format("the voidage of cell ({}, {}) at ({:.6g}, {:.6g}) m left (0, 1]: {:.6g} (solid volume "
                           "{:.6g} m^3 in a cell of {:.6g} m^3) at t = {:.6g} s (step {})",
                           i, j, (i + 0.5) * grid_.dx, (j + 0.5) * grid_.dy,
                           1.0 - solid[std::size_t(c)] / grid_.cell_volume(), solid[std::size_t(c)],
                           grid_.cell_volume(), time, step);
    }
    if (!report_.converged)
        return fmt::format("the gas solve did not converge at t = {:.6g} s (step {}): continuity residual {:.3g} "
                           "after {} SIMPLE iterations",
                           time, step, report_.continuity_residual, report_.outer_iterations);
    return {};
}

// The GAS_ section: the fields, the solver's warm start and frozen factor, the inlet, the last reports and
// the gas-step counter.
void GasPart::save_state(StateWriter& w) const {
    w.tag("GAS_");
    for (const auto* f : {&fields_.voidage, &fields_.voidage_old, &fields_.pressure, &fields_.ux, &fields_.uy})
        w.vec(*f);
    solver_->save_state(w);
    w.vec(inlet_);
    write_gas_report(w, report_);
    for (const double v : {coupling_totals_.drag_x, coupling_totals_.drag_y, coupling_totals_.pressure_x,
                           coupling_totals_.pressure_y})
        w.f64(v);
    w.i64(steps_);
}

void GasPart::load_state(StateReader& r) {
    r.expect_tag("GAS_");
    const std::size_t cells = grid_.cell_count();
    r.vec_exact(fields_.voidage, cells, "the voidage");
    r.vec_exact(fields_.voidage_old, cells, "the voidage");
    r.vec_exact(fields_.pressure, cells, "the pressure");
    r.vec_exact(fields_.ux, grid_.face_x_count(), "the gas velocity");
    r.vec_exact(fields_.uy, grid_.face_y_count(), "the gas velocity");
    solver_->load_state(r);
    r.vec_exact(inlet_, std::size_t(grid_.nx), "the inlet velocity");
    read_gas_report(r, report_);
    for (double* v : {&coupling_totals_.drag_x, &coupling_totals_.drag_y, &coupling_totals_.pressure_x,
                      &coupling_totals_.pressure_y})
        *v = r.f64();
    steps_ = r.i64();
}

}  // namespace hotbed
