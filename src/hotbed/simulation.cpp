#include "hotbed/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/gas/distributor.hpp"

namespace hotbed {

ContactLaw contact_law_for(const Case& c) {
    ContactLaw law;
    law.radius = particle_radius(c);
    law.mass = particle_mass(c);
    law.inertia = 0.4 * law.mass * law.radius * law.radius;
    law.stiffness = c.particles.spring_constant;
    law.damping_pair = dashpot_coefficient(c.particles.restitution, 0.5 * law.mass, law.stiffness);
    law.damping_wall = dashpot_coefficient(c.particles.wall_restitution, law.mass, law.stiffness);
    law.friction_pair = c.particles.friction;
    law.friction_wall = c.particles.wall_friction;
    return law;
}

namespace {
Box box_for(const Case& c) { return Box{c.bed.width, c.bed.height}; }

// Verlet skin: a tenth of a diameter; the list is rebuilt when a particle has moved half of it.
double skin_for(const Case& c) { return 0.1 * c.particles.diameter; }

Particles placed(const Case& c) {
    Random rng(c.random.seed);
    Particles p;
    place_particles(c, rng, p);
    return p;
}
}  // namespace

Simulation::Simulation(const Case& c, int threads)
    : case_(c),
      dt_(time_step(c)),
      particles_(placed(c)),
      dem_(contact_law_for(c), box_for(c), dt_, kGravity, skin_for(c), threads) {
    dem_.initialise(particles_);
    // Settle the placed particles under gravity (no gas); t = 0 is the end of settling.
    const auto n_settle = std::int64_t(std::ceil(c.initial.settle_time / dt_ - 1e-9));
    for (std::int64_t s = 0; s < n_settle; ++s) dem_.step(particles_);
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        particles_.temperature[i] = c.particles.initial_temperature;
    }
    gas_on_ = c.gas.enabled;
    umf_ = case_wen_yu_umf(c);
    if (!gas_on_) return;
    // The gas at t = 0: voidage from the packed bed, hydrostatic pressure of a bed carried by the gas, the
    // distributor's flow up each column.
    gas_interval_ = c.gas.step_interval;
    grid_ = StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, slab_depth(c));
    gas_ = GasFields::for_grid(grid_, 1.0);
    solver_ = std::make_unique<SimpleSolver>(grid_, c.gas.density);
    CouplingProperties props;
    props.gas_density = c.gas.density;
    props.gas_viscosity = c.gas.viscosity;
    props.diameter = c.particles.diameter;
    props.drag_law = c.gas.drag_law == "paper" ? DragLaw::paper : DragLaw::gidaspow;
    coupling_ = std::make_unique<GasParticleCoupling>(grid_, props, particles_.size());
    inlet_ = inlet_superficial_velocities(c, grid_);
    coupling_->deposit(particles_, gas_);
    solver_->initialise_hydrostatic(gas_, inlet_, c.particles.density);
}

void Simulation::set_inlet_superficial_velocity(std::span<const double> u) {
    if (!gas_on_) throw Error("the case has no gas phase (gas.enabled = false)");
    if (u.size() != inlet_.size())
        throw Error(fmt::format("inlet profile has {} values, the grid has {} bottom cells", u.size(), inlet_.size()));
    std::copy(u.begin(), u.end(), inlet_.begin());
}

void Simulation::gas_step() {
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    coupling_->deposit(particles_, gas_);
    coupling_->exchange_coefficients(particles_, gas_);
    auto t1 = clock::now();
    gas_report_ = solver_->step(gas_, coupling_->beta(), coupling_->drag_solid_vx(), coupling_->drag_solid_vy(),
                                inlet_, dt_ * gas_interval_);
    auto t2 = clock::now();
    coupling_totals_ = coupling_->particle_forces(particles_, gas_);
    auto t3 = clock::now();
    ++gas_steps_;
    profile_.seconds[kStageDeposit] += std::chrono::duration<double>(t1 - t0).count();
    profile_.seconds[kStageGas] += std::chrono::duration<double>(t2 - t1).count();
    profile_.seconds[kStageGasForces] += std::chrono::duration<double>(t3 - t2).count();
}

void Simulation::step() {
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    dem_.begin_step(particles_);
    auto t1 = clock::now();
    if (gas_on_ && steps_ % gas_interval_ == 0) gas_step();
    auto t2 = clock::now();
    dem_.compute_forces(particles_);
    if (gas_on_) {
        const std::size_t n = particles_.size();
        for (std::size_t i = 0; i < n; ++i) {
            particles_.fx[i] += particles_.gas_fx[i];
            particles_.fy[i] += particles_.gas_fy[i];
        }
    }
    auto t3 = clock::now();
    dem_.end_step(particles_);
    auto t4 = clock::now();
    profile_.seconds[kStageDrift] += std::chrono::duration<double>(t1 - t0).count();
    profile_.seconds[kStageContacts] += std::chrono::duration<double>(t3 - t2).count();
    profile_.seconds[kStageKick] += std::chrono::duration<double>(t4 - t3).count();
    ++steps_;
    time_ = double(steps_) * dt_;
}

void Simulation::run_until(double t_end) {
    while (time_ < t_end - 0.5 * dt_) step();
}

double bed_surface_height(const Particles& p, double width, double diameter) {
    const int columns = std::max(1, int(width / (5.0 * diameter)));
    std::vector<double> top(columns, 0.0);
    const double r = 0.5 * diameter;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const int c = std::clamp(int(p.x[i] / width * columns), 0, columns - 1);
        top[c] = std::max(top[c], p.y[i] + r);
    }
    std::nth_element(top.begin(), top.begin() + columns / 2, top.end());
    return top[columns / 2];
}

double kinetic_energy(const Particles& p, double mass, double inertia) {
    double translational = 0, rotational = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        translational += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
        rotational += p.omega[i] * p.omega[i];
    }
    return 0.5 * mass * translational + 0.5 * inertia * rotational;
}

BedObservations Simulation::observe() const {
    const ContactLaw& law = dem_.law();
    BedObservations o;
    o.bed_height = bed_surface_height(particles_, case_.bed.width, case_.particles.diameter);
    o.kinetic_energy = kinetic_energy(particles_, law.mass, law.inertia);
    o.max_overlap_ratio = dem_.stats().max_overlap / case_.particles.diameter;
    if (gas_on_) {
        o.pressure_drop = distributor_pressure_drop(gas_, grid_, case_.gas.density);
        o.mass_imbalance = gas_report_.relative_mass_imbalance;
    }
    return o;
}

std::string Simulation::health_problem(double max_overlap_ratio) const {
    const Particles& p = particles_;
    const double r = 0.5 * case_.particles.diameter;
    const double w = case_.bed.width, h = case_.bed.height;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double vals[] = {p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i], p.temperature[i]};
        for (double v : vals)
            if (!std::isfinite(v))
                return fmt::format("particle {} has a non-finite state (x={}, y={}, vx={}, vy={}) at t = {:.6g} s "
                                   "(step {})",
                                   p.id[i], p.x[i], p.y[i], p.vx[i], p.vy[i], time_, steps_);
        if (p.x[i] < -r || p.x[i] > w + r || p.y[i] < -r || p.y[i] > h + r)
            return fmt::format("particle {} left the bed: at ({:.6g}, {:.6g}) m at t = {:.6g} s (step {})", p.id[i],
                               p.x[i], p.y[i], time_, steps_);
    }
    if (gas_on_ && gas_steps_ > 0 && !gas_report_.converged)
        return fmt::format("the gas solve did not converge at t = {:.6g} s (step {}): continuity residual {:.3g} "
                           "after {} SIMPLE iterations",
                           time_, steps_, gas_report_.continuity_residual, gas_report_.outer_iterations);
    const double ratio = dem_.stats().max_overlap / case_.particles.diameter;
    if (ratio > max_overlap_ratio)
        return fmt::format("overlap of {:.3g} particle diameters (limit {:.3g}) at t = {:.6g} s (step {}): the "
                           "time step {:.4g} s is too large for the contact stiffness",
                           ratio, max_overlap_ratio, time_, steps_, dt_);
    return {};
}

}  // namespace hotbed
