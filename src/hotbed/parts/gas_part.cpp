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
    inlet_ = inlet_superficial_velocities(c, grid_, umf_);
    if (c.grid.nz > 1) {
        resolved_ = std::make_unique<Resolved>();
        Resolved& g = *resolved_;
        g.grid = StaggeredGrid3d::over_bed(c.grid.nx, c.grid.ny, c.grid.nz, c.bed.width, c.bed.height, slab_depth(c));
        g.fields = GasFields3d::for_grid(g.grid, 1.0);
        // The continuity residual to 1e-13 of the flow scale: the gas volume balance of each step then closes
        // to 1e-12 (issue 27's target; the 2-D solver's 1e-10 leaves ~1e-11), at a CG iteration or two more.
        SimpleSettings3d settings;
        settings.continuity_tolerance = 1e-13;
        g.solver = std::make_unique<SimpleSolver3d>(g.grid, c.gas.density, settings);
        g.coupling = std::make_unique<GasParticleCoupling3d>(g.grid, coupling_properties(c, threads), particles.size());
        g.inlet = inlet_superficial_velocities(c, g.grid, umf_);  // the 2-D plate: nx nz values
        if (c.bed.shape == "cylinder") cut_to_cylinder(c);
        g.coupling->deposit(particles, g.fields);
        g.solver->initialise_hydrostatic(g.fields, g.inlet, c.particles.density);
        depth_average();
        return;
    }
    SimpleSettings gas_settings;
    gas_settings.threads = threads;
    solver_ = std::make_unique<SimpleSolver>(grid_, c.gas.density, gas_settings);
    coupling_ = std::make_unique<GasParticleCoupling>(grid_, coupling_properties(c, threads), particles.size());
    coupling_->deposit(particles, fields_);
    solver_->initialise_hydrostatic(fields_, inlet_, c.particles.density);
}

// A cylinder's cut cells on the solver and the coupling (before the first deposit and solve), and its plate
// put through the circle at the case's mean superficial velocity.
void GasPart::cut_to_cylinder(const Case& c) {
    Resolved& g = *resolved_;
    g.diameter = c.bed.diameter.value_or(c.bed.width);
    g.open = cylinder_open_fractions(g.grid, g.diameter);
    g.solver->set_open_fractions(g.open);
    g.coupling->set_open_fractions(g.open);
    if (!put_plate_through_circle(g.grid, g.open, g.diameter, mean_superficial_velocity(c, umf_), g.inlet))
        throw Error(fmt::format("{}: the distributor passes no gas through the cylinder's plate (every open part of "
                                "the plate lies outside the circle of bed.diameter = {} m)",
                                where_key(c, "distributor.type"), g.diameter));
}

void GasPart::deposit(const Particles& p) {
    if (resolved_) {
        resolved_->coupling->deposit(p, resolved_->fields);
        resolved_->coupling->exchange_coefficients(p, resolved_->fields);
        return;
    }
    coupling_->deposit(p, fields_);
    coupling_->exchange_coefficients(p, fields_);
}

namespace {
// The 3-D step's report in the 2-D report's terms (the time series and the summary read those).
GasStepReport report_of(const GasStepReport3d& g) {
    GasStepReport r;
    r.outer_iterations = g.outer_iterations;
    r.linear_iterations = g.linear_iterations;
    r.refactored = false;
    r.converged = g.converged;
    r.initial_residual = g.initial_residual;
    r.continuity_residual = g.continuity_residual;
    r.mass_in = g.mass_in;
    r.mass_out = g.mass_out;
    r.mass_accumulation = g.mass_accumulation;
    r.relative_mass_imbalance = g.relative_mass_imbalance;
    return r;
}
}  // namespace

void GasPart::solve(double dt_particle) {
    if (resolved_) {
        Resolved& g = *resolved_;
        const GasParticleCoupling3d& k = *g.coupling;
        g.report = g.solver->step(g.fields, k.beta(), k.drag_solid_vx(), k.drag_solid_vy(), k.drag_solid_vz(),
                                  g.inlet, dt_particle * interval_);
        report_ = report_of(g.report);
        depth_average();
        return;
    }
    report_ = solver_->step(fields_, coupling_->beta(), coupling_->drag_solid_vx(), coupling_->drag_solid_vy(), inlet_,
                            dt_particle * interval_);
}

void GasPart::gas_forces(Particles& p) {
    coupling_totals_ = resolved_ ? resolved_->coupling->particle_forces(p, resolved_->fields)
                                 : coupling_->particle_forces(p, fields_);
}

void GasPart::resize_particles(std::size_t particles) {
    if (resolved_)
        resolved_->coupling->resize_particles(particles);
    else
        coupling_->resize_particles(particles);
}

std::vector<double> GasPart::exchanged_solid_cells() const { return std::vector<double>(cell_count(), 0.0); }

void GasPart::add_particle_volume(double x, double y, double z, double r, double sign, std::span<double> solid) const {
    if (resolved_)
        add_sphere_volume(x, y, z, r, sign, resolved_->grid, solid);
    else
        add_sphere_volume(x, y, r, sign, grid_, solid);
}

void GasPart::take_exchanged_solid(std::span<double> solid_change) {
    if (!resolved_) {
        coupling_->add_exchanged_voidage(solid_change, fields_.voidage_old);
        return;
    }
    resolved_->coupling->add_exchanged_voidage(solid_change, resolved_->fields.voidage_old);
    depth_average();
}

// With the 3-D gas: each of the nx values through the depth (the plate's pattern in z is replaced), through
// the circle in a cylinder.
void GasPart::set_inlet_superficial_velocity(std::span<const double> u) {
    if (u.size() != inlet_.size())
        throw Error(fmt::format("inlet profile has {} values, the grid has {} bottom cells across", u.size(),
                                inlet_.size()));
    std::copy(u.begin(), u.end(), inlet_.begin());
    if (!resolved_) return;
    Resolved& g = *resolved_;
    const std::size_t nx = inlet_.size();
    for (std::size_t k = 0; k < g.inlet.size() / nx; ++k)
        std::copy(u.begin(), u.end(), g.inlet.begin() + std::ptrdiff_t(k * nx));
    // a cylinder: through the circle at the profile's mean (the u_mf sweep's uniform U: U pi R^2)
    double mean = 0.0;
    for (const double v : u) mean += v;
    if (!put_plate_through_circle(g.grid, g.open, g.diameter, mean / double(nx), g.inlet))
        throw Error("the inlet profile passes no gas through the cylinder's plate");
}

// The depth average of the 3-D fields onto the x-y grid: each cell and x or y face the mean of its nz; in a
// cylinder the mean over the column's open part, weighted by the open fractions (a column wholly outside keeps
// the plain mean: voidage 1, no flow).
void GasPart::depth_average() {
    const Resolved& g = *resolved_;
    const int nz = g.grid.nz;
    auto average = [&](const std::vector<double>& from, const std::vector<double>& open, std::vector<double>& to) {
        const std::size_t layer = to.size();
        for (std::size_t c = 0; c < layer; ++c) {
            double sum = 0.0, weight = 0.0, plain = 0.0;
            for (int k = 0; k < nz; ++k) {
                const std::size_t at = c + layer * std::size_t(k);
                const double w = open.empty() ? 1.0 : open[at];
                sum += w * from[at];
                weight += w;
                plain += from[at];
            }
            to[c] = weight > 0.0 ? sum / weight : plain / nz;
        }
    };
    average(g.fields.voidage, g.open.cell, fields_.voidage);
    average(g.fields.voidage_old, g.open.cell, fields_.voidage_old);
    average(g.fields.pressure, g.open.cell, fields_.pressure);
    average(g.fields.ux, g.open.face_x, fields_.ux);
    average(g.fields.uy, g.open.face_y, fields_.uy);
}

double GasPart::pressure_drop() const { return distributor_pressure_drop(fields_, grid_, gas_density_); }

std::string GasPart::health_problem(double time, std::int64_t step) const {
    if (steps_ == 0) return {};
    if (resolved_) return resolved_health_problem(time, step);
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

// The 3-D gas's health_problem: the voidage as in 2-D, with the cell's (i, j, k); a pressure correction that
// did not converge named with its residual.
std::string GasPart::resolved_health_problem(double time, std::int64_t step) const {
    const Resolved& g = *resolved_;
    const std::span<const double> solid = g.coupling->solid_volume();
    const int c = g.open.empty() ? first_cell_without_voidage(solid, g.grid)
                                 : first_cell_without_voidage(solid, g.grid, g.open);
    if (c >= 0) {
        const int i = c % g.grid.nx, j = (c / g.grid.nx) % g.grid.ny, k = c / (g.grid.nx * g.grid.ny);
        // the gas's volume of the cell: phi V in a cylinder's cut cell
        const double volume = (g.open.empty() ? 1.0 : g.open.cell[std::size_t(c)]) * g.grid.cell_volume();
        return fmt::format("the voidage of cell ({}, {}, {}) at ({:.6g}, {:.6g}, {:.6g}) m left (0, 1]: {:.6g} (solid "
                           "volume {:.6g} m^3 in {:.6g} m^3 of the cell) at t = {:.6g} s (step {})",
                           i, j, k, (i + 0.5) * g.grid.dx, (j + 0.5) * g.grid.dy, (k + 0.5) * g.grid.dz,
                           1.0 - solid[std::size_t(c)] / volume, solid[std::size_t(c)], volume, time, step);
    }
    if (!g.report.pressure_converged)
        return fmt::format("the 3-D pressure correction did not converge in gas step {} at t = {:.6g} s (step {}): "
                           "relative residual {:.3g} after {} iterations",
                           steps_, time, step, g.report.last_pressure.relative_residual,
                           g.report.last_pressure.iterations);
    if (!g.report.converged)
        return fmt::format("the gas solve did not converge in gas step {} at t = {:.6g} s (step {}): continuity "
                           "residual {:.3g} after {} SIMPLE iterations",
                           steps_, time, step, g.report.continuity_residual, g.report.outer_iterations);
    return {};
}

// The GAS_ section of the 3-D gas: its fields, the solver's warm start, the inlet, the 3-D report, the
// totals with their z parts, the gas-step counter.
void GasPart::save_resolved(StateWriter& w) const {
    const Resolved& g = *resolved_;
    w.tag("GAS3");
    for (const auto* f : {&g.fields.voidage, &g.fields.voidage_old, &g.fields.pressure, &g.fields.ux, &g.fields.uy,
                          &g.fields.uz})
        w.vec(*f);
    g.solver->save_state(w);
    w.vec(g.inlet);
    w.vec(inlet_);
    write_gas_report(w, report_);
    w.boolean(g.report.pressure_converged);
    w.i32(g.report.last_pressure.iterations);
    w.f64(g.report.last_pressure.relative_residual);
    for (const double v : {coupling_totals_.drag_x, coupling_totals_.drag_y, coupling_totals_.drag_z,
                           coupling_totals_.pressure_x, coupling_totals_.pressure_y, coupling_totals_.pressure_z})
        w.f64(v);
    w.i64(steps_);
}

void GasPart::load_resolved(StateReader& r) {
    Resolved& g = *resolved_;
    r.expect_tag("GAS3");
    const std::size_t cells = g.grid.cell_count();
    r.vec_exact(g.fields.voidage, cells, "the voidage");
    r.vec_exact(g.fields.voidage_old, cells, "the voidage");
    r.vec_exact(g.fields.pressure, cells, "the pressure");
    r.vec_exact(g.fields.ux, g.grid.face_x_count(), "the gas velocity");
    r.vec_exact(g.fields.uy, g.grid.face_y_count(), "the gas velocity");
    r.vec_exact(g.fields.uz, g.grid.face_z_count(), "the gas velocity");
    g.solver->load_state(r);
    r.vec_exact(g.inlet, g.inlet.size(), "the inlet velocity");
    r.vec_exact(inlet_, inlet_.size(), "the inlet velocity");
    read_gas_report(r, report_);
    g.report = GasStepReport3d{};
    g.report.converged = report_.converged;
    g.report.continuity_residual = report_.continuity_residual;
    g.report.outer_iterations = report_.outer_iterations;
    g.report.pressure_converged = r.boolean();
    g.report.last_pressure.iterations = r.i32();
    g.report.last_pressure.relative_residual = r.f64();
    for (double* v : {&coupling_totals_.drag_x, &coupling_totals_.drag_y, &coupling_totals_.drag_z,
                      &coupling_totals_.pressure_x, &coupling_totals_.pressure_y, &coupling_totals_.pressure_z})
        *v = r.f64();
    steps_ = r.i64();
    depth_average();
}

// The GAS_ section: the fields, the solver's warm start and frozen factor, the inlet, the last reports and
// the gas-step counter (GAS3 with the 3-D gas).
void GasPart::save_state(StateWriter& w) const {
    if (resolved_) {
        save_resolved(w);
        return;
    }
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
    if (resolved_) {
        load_resolved(r);
        return;
    }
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
