#include "hotbed/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <type_traits>

#include "hotbed/setup/case_checks.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/chem/growth.hpp"
#include "hotbed/chem/kinetics.hpp"
#include "hotbed/coupling/heat_transfer.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/coupling/umf.hpp"
#include "hotbed/gas/distributor.hpp"
#include "hotbed/setup/time_step.hpp"

namespace hotbed {

namespace {
Box box_for(const Case& c) {
    Box b{c.bed.width, c.bed.height, c.bed.dimension == 3 ? slab_depth(c) : 0.0};
    b.cylinder = c.bed.shape == "cylinder";  // the round wall instead of the four vertical walls
    return b;
}


Particles placed(const Case& c) {
    Random rng(c.random.seed);
    Particles p;
    place_particles(c, rng, p);
    return p;
}
}  // namespace

Simulation::Simulation(const Case& c, int threads) : Simulation(c, threads, true) {}

std::vector<std::string> Simulation::check_before_run(const Case& c) {
    std::vector<std::string> warnings = check_case_physics(c);
    const Simulation built(c, 1, false);
    warnings.insert(warnings.end(), built.setup_warnings_.begin(), built.setup_warnings_.end());
    return warnings;
}

Simulation::Simulation(const Case& c, int threads, const SettlingProgress& settling)
    : Simulation(c, threads, true, settling) {}

Simulation::Simulation(const Case& c, int threads, bool settle, const SettlingProgress& settling)
    : case_(c),
      dt_(time_step(c)),
      particles_(placed(c)),
      sintering_(c.sintering.enabled ? std::make_unique<SinteringPart>(sintering_model_for(c)) : nullptr),
      dem_(contact_model_for(c), box_for(c), dt_, kGravity, neighbour_skin(c), threads) {
    if (sintering_) dem_.attach_pair_part(*sintering_);
    dem_.initialise(particles_);
    // Settle the placed particles under gravity (no gas); t = 0 is the end of settling. The energy it may
    // give them is bounded by what they have when placed (settling_problem).
    const auto n_settle = settle ? std::int64_t(std::ceil(c.initial.settle_time / dt_ - 1e-9)) : 0;
    settle_releasable_ = releasable_energy(particles_, kGravity);
    for (std::int64_t s = 0; s < n_settle; ++s) {
        dem_.step(particles_);
        if (settling && (s + 1) % 100 == 0) settling(double(s + 1) * dt_, c.initial.settle_time);
    }
    settled_kinetic_ = kinetic_energy(particles_);
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        particles_.temperature[i] = c.particles.initial_temperature;
    }
    if (case_has_contact_heat(c)) heat_ = std::make_unique<ContactHeat>(contact_heat_for(c, dem_.model()), dem_);
    // heat.step_interval spaces conduction; walls that only float against the gas update every step
    heat_interval_ = c.heat.contact_conduction || c.heat.gas_lens ? c.heat.step_interval : 1;
    if (!c.gas.enabled) return;
    dem_.add_gas_force(true);
    // The gas at t = 0 (parts/gas_part.hpp): voidage from the packed bed, hydrostatic pressure of a bed
    // carried by the gas, the distributor's flow up each column.
    gas_part_ = std::make_unique<GasPart>(c, particles_, case_wen_yu_umf(c), dem_.threads());

    // Energy balances (Eqs. 1-7): with the gas phase (parts/gas_energy_part.hpp). The catalyst mass per
    // particle is the case's, or Eq. (6) for the design outlet temperature at the mean superficial velocity.
    gas_energy_ = std::make_unique<GasEnergyPart>(c, *gas_part_);
    if (c.reaction.enabled) {
        if (c.reaction.catalyst_mass) {
            catalyst_mass_ = *c.reaction.catalyst_mass;
            catalyst_source_ = "case file (reaction.catalyst_mass)";
        } else {
            const double gas_flow = plate_flow(c, mean_superficial_velocity(c, gas_part_->umf()));  // V_g, m^3/s
            catalyst_mass_ = design_catalyst_mass(c.particles.count, gas_flow, c.gas.density, c.gas.specific_heat,
                                                  c.reaction.design_outlet_temperature, c.gas.inlet_temperature,
                                                  c.reaction.rate_constant, c.reaction.activation_energy,
                                                  c.particles.initial_temperature, c.gas.pressure,
                                                  c.reaction.heat_of_polymerization);
            catalyst_source_ = "Eq. (6)";
        }
    }
    // Per particle: w_c for equal particles; for mixed sizes the same total n_t w_c per unit particle volume.
    if (all_equal_to(particles_.radius, particle_radius(c))) {
        std::fill(particles_.catalyst_mass.begin(), particles_.catalyst_mass.end(), catalyst_mass_);
    } else {
        double total_volume = 0;
        for (const double r : particles_.radius) total_volume += sphere_volume_of_radius(r);
        for (std::size_t k = 0; k < particles_.size(); ++k)
            particles_.catalyst_mass[k] = catalyst_mass_by_volume(catalyst_mass_, double(particles_.size()),
                                                                  sphere_volume_of_radius(particles_.radius[k]), total_volume);
    }
    if (c.reaction.enabled && !c.growth.enabled) check_catalyst_fits();  // growth: start_growth checks the volume
    particle_energy_ = std::make_unique<ParticleEnergyPart>(c, particles_.size());
    growth_on_ = c.growth.enabled && c.reaction.enabled;
    if (!growth_on_) return;
    growth_part_ = std::make_unique<GrowthPart>(c, dt_);
    growth_part_->start(particles_, dem_, catalyst_mass_, catalyst_source_);
    exchange_on_ = growth_part_->has_exchange();
    if (exchange_on_) growth_part_->start_exchange(particles_, *gas_part_, settle, setup_warnings_);
}

// A particle's catalyst is part of its mass (Eq. 6 spreads the bed's design heat over n_t particles: with one
// particle, all of it lands there, and Eq. 5 heats it to thousands of kelvin). Refused, in every mode: with
// growth the catalyst's volume is checked against the particle's in start_growth (the polymer fills the rest).
void Simulation::check_catalyst_fits() const {
    const Case& c = case_;
    const Particles& p = particles_;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (p.catalyst_mass[k] <= p.mass[k]) continue;
        const bool given = c.reaction.catalyst_mass.has_value();
        throw Error(fmt::format(
            "{}: particle {} would hold {:.4g} kg of catalyst ({}), more than its own mass {:.4g} kg (d = {:.4g} m, "
            "particles.density = {} kg/m^3): {}",
            given ? where_key(c, "reaction.catalyst_mass") : where_key(c, "particles.count"), p.id[k],
            p.catalyst_mass[k], catalyst_source_, p.mass[k], 2.0 * p.radius[k], c.particles.density,
            given ? "lower reaction.catalyst_mass"
                  : fmt::format("Eq. (6) gives each of the {} particles a share of the bed's design heat "
                                "(reaction.design_outlet_temperature); raise particles.count or give "
                                "reaction.catalyst_mass", p.size())));
    }
}

// The per-particle scratch of the energy step and the gas coupling, for the particles there are now.
void Simulation::fit_particle_count() {
    const std::size_t n = particles_.size();
    particle_energy_->resize(n);
    gas_part_->resize_particles(n);
}

// The particle energy stage (parts/particle_energy_part.hpp: Eq. 7 with Eq. 5's heat and the growth's
// polymer), then the cells' source for the gas (Eq. 1), the gas-wall convection, and the bookkeeping.
void Simulation::particle_energy_update(double dt_energy) {
    const ParticleEnergyResult e =
        particle_energy_->update(particles_, *gas_part_, gas_energy_->temperature(), gas_energy_->exchange_a(),
                                 gas_energy_->cell_heat_b(), growth_part_.get(), dem_.threads(), dt_energy);
    if (growth_on_) growth_part_->polymer_added();
    const double heat = e.heat, generated = e.generated, polymer = e.polymer;
    // Deliver the heat as a constant source (explicit in the gas).
    gas_energy_->deliver_particle_heat();
    // Convection from the gas to the walls over the same interval, taken out of the cells' source.
    const double to_walls = heat_ ? gas_energy_->wall_convection(*heat_, *gas_part_) * dt_energy : 0.0;
    heat_rate_generated_ = generated;
    energy_totals_.generated += generated * dt_energy;
    energy_totals_.particle_stored += e.stored_change;
    energy_totals_.in_transit += heat - to_walls;
    energy_totals_.to_walls += to_walls;
    energy_totals_.polymer += polymer;
}

std::unique_ptr<Simulation> Simulation::from_state(const Case& c, int threads, std::string_view state,
                                                   const std::string& what) {
    std::unique_ptr<Simulation> sim(new Simulation(c, threads, false));
    StateReader r(state, what);
    sim->load_state(r);
    if (!r.at_end()) r.fail("data after the simulation state");
    return sim;
}

namespace {
// Structs of doubles only, written member by member through their bytes.
template <class T>
void write_doubles(StateWriter& w, const T& t) {
    static_assert(sizeof(T) % sizeof(double) == 0);
    double v[sizeof(T) / sizeof(double)];
    std::memcpy(v, &t, sizeof(T));
    for (double x : v) w.f64(x);
}
template <class T>
void read_doubles(StateReader& r, T& t) {
    static_assert(sizeof(T) % sizeof(double) == 0);
    double v[sizeof(T) / sizeof(double)];
    for (double& x : v) x = r.f64();
    std::memcpy(&t, v, sizeof(T));
}
static_assert(sizeof(EnergyTotals) == 9 * sizeof(double));
}  // namespace

void Simulation::save_state(StateWriter& w) const {
    w.tag("SIMU");
    w.f64(dt_);
    w.f64(time_);
    w.i64(steps_);
    if (exchange_on_) w.u64(particles_.size());  // continuous operation: the count changes
    particles_.save_state(w);
    dem_.save_state(w);
    w.boolean(heat_ != nullptr);
    if (heat_) heat_->save_state(w);
    w.boolean(gas_part_ != nullptr);
    if (!gas_part_) return;
    gas_part_->save_state(w);
    w.boolean(gas_energy_ != nullptr);
    if (!gas_energy_) return;
    gas_energy_->save_state(w);
    w.tag("ENER");
    write_doubles(w, energy_totals_);
    particle_energy_->save_state(w);
    w.f64(catalyst_mass_);
    w.f64(heat_rate_generated_);
    w.boolean(growth_on_);
    if (growth_on_) growth_part_->save_state(w);
}

void Simulation::load_state(StateReader& r) {
    r.expect_tag("SIMU");
    if (r.f64() != dt_) r.fail("the time step differs from the case's");
    time_ = r.f64();
    steps_ = r.i64();
    const std::size_t n = exchange_on_ ? std::size_t(r.u64()) : std::size_t(case_.particles.count);
    particles_.load_state(r, n);
    dem_.load_state(r, particles_);
    if (r.boolean() != (heat_ != nullptr)) r.fail("contact heat is on in one and off in the other");
    if (heat_) heat_->load_state(r, dem_, n);
    if (r.boolean() != (gas_part_ != nullptr)) r.fail("the gas phase is on in one and off in the other");
    if (!gas_part_) return;
    gas_part_->load_state(r);
    if (r.boolean() != (gas_energy_ != nullptr)) r.fail("the energy balance is on in one and off in the other");
    if (!gas_energy_) return;
    gas_energy_->load_state(r);
    r.expect_tag("ENER");
    read_doubles(r, energy_totals_);
    particle_energy_->load_state(r, n);
    catalyst_mass_ = r.f64();
    heat_rate_generated_ = r.f64();
    if (r.boolean() != growth_on_) r.fail("growth is on in one and off in the other");
    if (!growth_on_) return;
    growth_part_->load_state(r, double(steps_) * double(n));
    if (exchange_on_) fit_particle_count();
}

void Simulation::add_profile(const StageProfile& earlier) {
    for (int s = 0; s < kStageCount; ++s) profile_.seconds[s] += earlier.seconds[s];
}

void Simulation::set_inlet_superficial_velocity(std::span<const double> u) {
    if (!gas_part_) throw Error("the case has no gas phase (gas.enabled = false)");
    gas_part_->set_inlet_superficial_velocity(u);
}

namespace {
const StaggeredGrid kNoGrid{};
const GasFields kNoFields{};
const GasStepReport kNoGasReport{};
const CouplingTotals kNoCoupling{};
}  // namespace

const StaggeredGrid& Simulation::grid() const { return gas_part_ ? gas_part_->grid() : kNoGrid; }
const GasFields& Simulation::gas() const { return gas_part_ ? gas_part_->fields() : kNoFields; }
const GasStepReport& Simulation::last_gas_report() const { return gas_part_ ? gas_part_->last_report() : kNoGasReport; }
const CouplingTotals& Simulation::last_coupling() const { return gas_part_ ? gas_part_->last_coupling() : kNoCoupling; }
std::span<const double> Simulation::inlet_superficial_velocity() const {
    return gas_part_ ? gas_part_->inlet_superficial_velocity() : std::span<const double>();
}
std::span<const double> Simulation::gas_temperature() const {
    return gas_energy_ ? gas_energy_->depth_averaged_temperature(*gas_part_) : std::span<const double>();
}
const GasEnergyReport& Simulation::last_energy_report() const {
    static const GasEnergyReport kNone{};
    return gas_energy_ ? gas_energy_->last_report() : kNone;
}
double Simulation::wen_yu_umf() const { return gas_part_ ? gas_part_->umf() : case_wen_yu_umf(case_); }

// Runs one stage and adds its wall time to its row of the profile (the one timing helper of the step).
template <class Stage_>
void Simulation::timed(Stage stage, Stage_&& run) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    profile_.seconds[stage] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The gas phase's stages, every gas.step_interval-th particle step (parts/gas_part.hpp): the deposit
// (voidage, Appendix B, and the exchange coefficients), SIMPLE (Eqs. A.1-A.2), the gas force on each
// particle, the energy balances (which read the gas-step count before this step's).
void Simulation::gas_step() {
    timed(kStageDeposit, [&] { gas_part_->deposit(particles_); });
    timed(kStageGas, [&] { gas_part_->solve(dt_); });
    timed(kStageGasForces, [&] { gas_part_->gas_forces(particles_); });
    if (gas_energy_) timed(kStageEnergy, [&] { energy_stage(); });
    gas_part_->count_step();
}

// Eq. (7) for the particles every energy interval, then Eq. (1) for the gas over this gas step, and the
// energy bookkeeping.
void Simulation::energy_stage() {
    const double dt_gas = dt_ * gas_part_->interval();
    if (gas_energy_->particle_update_due(gas_part_->steps()))
        particle_energy_update(dt_gas * gas_energy_->gas_steps_per_update());
    const GasEnergyReport& g = gas_energy_->step(*gas_part_, dt_gas);
    energy_totals_.carried_in += g.energy_in * dt_gas;
    energy_totals_.carried_out += g.energy_out * dt_gas;
    energy_totals_.gas_stored += g.stored_change * dt_gas;
    energy_totals_.continuity_defect += g.continuity_defect * dt_gas;
    energy_totals_.in_transit -= g.exchange * dt_gas;
}

// Sizes from the polymer the energy update added (the next begin_step sees them), then feed and withdrawal.
void Simulation::growth_stage() {
    growth_part_->grow(particles_, dem_, *gas_part_, time_);
    if (!exchange_on_) return;
    // contact heat sees this step's rebuild before the exchange makes another (one rebuild at a time)
    if (heat_) heat_->follow_list(particles_, dem_);
    if (!growth_part_->exchange(particles_, dem_, *gas_part_)) return;
    fit_particle_count();
    // The gas takes the exchange's own voidage change at once, in eps^n as in the next eps^{n+1} (a fed
    // particle's place is gas no more, a withdrawn one's gas at once): continuity (A.1) sees only the motion
    // and growth since the last deposit, not a volume source V_p / dt_gas that the gas would have to push
    // through the bed in one gas step (docs/physics.md). The gas energy's eps^n is the same field.
    gas_part_->take_exchanged_solid(growth_part_->exchanged_solid());
    gas_energy_->remember_voidage(gas_part_->cell_voidage_old());
}

// Conduction through contacts and walls, every heat_interval_-th step over that many steps' time; the
// contacts' history follows every rebuild.
void Simulation::heat_stage() {
    heat_->follow_list(particles_, dem_);
    if (steps_ % heat_interval_ != 0) return;
    const double dt_heat = dt_ * heat_interval_;
    heat_->step(particles_, dem_, dt_heat);
    const double to_walls = heat_->heat_to_walls_rate() * dt_heat;
    energy_totals_.to_walls += to_walls;
    energy_totals_.particle_stored -= to_walls;
}

// One particle step: the stages in their order (docs/architecture.md), each timed; a part that is off is
// not called.
void Simulation::step() {
    if (exchange_on_) growth_part_->count_step(particles_.size());  // the count this step moves
    timed(kStageDrift, [&] { dem_.begin_step(particles_); });
    if (gas_part_ && gas_part_->due(steps_)) gas_step();
    timed(kStageContacts, [&] { dem_.finish_step(particles_); });  // contacts, walls, gravity, gas force, kick
    if (growth_on_ && growth_part_->sizes_pending()) timed(kStageGrowth, [&] { growth_stage(); });
    if (heat_) timed(kStageHeat, [&] { heat_stage(); });
    ++steps_;
    time_ = double(steps_) * dt_;
}

void Simulation::run_until(double t_end) {
    while (time_ < t_end - 0.5 * dt_) step();
}

double bed_surface_height(const Particles& p, double width, double diameter) {
    const int columns = std::max(1, int(width / (5.0 * diameter)));
    std::vector<double> top(columns, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const int c = std::clamp(int(p.x[i] / width * columns), 0, columns - 1);
        top[c] = std::max(top[c], p.y[i] + p.radius[i]);
    }
    std::nth_element(top.begin(), top.begin() + columns / 2, top.end());
    return top[columns / 2];
}

double kinetic_energy(const Particles& p) {
    double energy = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        energy += p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + p.inertia[i] * p.omega[i] * p.omega[i];
    if (p.dimension == 3)
        for (std::size_t i = 0; i < p.size(); ++i)
            energy += p.mass[i] * p.vz[i] * p.vz[i] +
                      p.inertia[i] * (p.omega_x[i] * p.omega_x[i] + p.omega_y[i] * p.omega_y[i]);
    return 0.5 * energy;
}

double releasable_energy(const Particles& p, double g) {
    double potential = 0;
    for (std::size_t i = 0; i < p.size(); ++i) potential += p.mass[i] * g * (p.y[i] - p.radius[i]);
    return potential + kinetic_energy(p);
}

std::string settling_energy_problem(double kinetic, double releasable) {
    if (!(kinetic > releasable)) return {};
    return fmt::format(
        "the particles' kinetic energy at its end, {:.4g} J, is above all that gravity could give "
        "them ({:.4g} J: their kinetic energy when placed and their weight's height above the "
        "plate): the contacts injected energy (the time step too large for the contact, or a "
        "contact coefficient out of its range)",
        kinetic, releasable);
}

std::string Simulation::settling_problem() const {
    return settling_energy_problem(settled_kinetic_, settle_releasable_);
}

BedObservations Simulation::observe() const {
    BedObservations o;
    o.bed_height = bed_surface_height(particles_, case_.bed.width, 2.0 * particles_.max_radius());
    o.kinetic_energy = kinetic_energy(particles_);
    o.max_overlap_ratio = dem_.stats().max_overlap_ratio;
    if (heat_) {
        for (int w = 0; w < kHeatWalls; ++w)
            o.heat_to_wall[std::size_t(w)] = heat_->wall_heat_rate()[std::size_t(w)] +
                                             (gas_energy_ ? gas_energy_->wall_rates()[std::size_t(w)] : 0.0);
        for (const double q : o.heat_to_wall) o.heat_to_walls += q;
    }
    if (gas_part_) {
        o.pressure_drop = gas_part_->pressure_drop();
        o.mass_imbalance = gas_part_->last_report().relative_mass_imbalance;
    }
    if (gas_energy_) {
        const Particles& p = particles_;
        double sum = 0, hottest = -1;
        std::size_t where = 0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            sum += p.temperature[k];
            if (p.temperature[k] > hottest) hottest = p.temperature[k], where = k;
        }
        o.mean_particle_temperature = sum / double(p.size());
        o.max_particle_temperature = hottest;
        o.max_particle_x = p.x[where];
        o.max_particle_y = p.y[where];
        o.max_particle_z = p.dimension == 3 ? p.z[where] : 0.0;
        o.max_particle_id = p.id[where];
        const std::span<const double> voidage = gas_part_->cell_voidage();
        const GasStepReport& flow = gas_part_->last_report();
        double gas_volume = 0, gas_heat = 0;
        const std::span<const double> t_gas = gas_energy_->temperature();
        const bool cut = gas_part_->resolved_depth() && !gas_part_->open_fractions().empty();
        for (std::size_t cidx = 0; cidx < t_gas.size(); ++cidx) {
            // a cylinder's cells count their open part (phi eps V)
            const double v = cut ? gas_part_->open_fractions().cell[cidx] * voidage[cidx] : voidage[cidx];
            gas_volume += v;
            gas_heat += v * t_gas[cidx];
        }
        o.mean_gas_temperature = gas_heat / gas_volume;
        o.outlet_gas_temperature = gas_energy_->outlet_temperature(*gas_part_);
        o.heat_generated = heat_rate_generated_;
        // Heat the gas carries away, relative to the inlet enthalpy (the reactor's cooling duty).
        o.heat_removed = gas_energy_->last_report().energy_out - gas_energy_->last_report().energy_in -
                         case_.gas.density * case_.gas.specific_heat * case_.gas.inlet_temperature *
                             (flow.mass_out - flow.mass_in);
        const EnergyTotals& e = energy_totals_;
        // The gas step's stored change includes its continuity term T r_c (defect), which is not a heat source.
        const double residual = e.generated - (e.carried_out - e.carried_in) - e.particle_stored - e.gas_stored +
                                e.continuity_defect - e.in_transit - e.to_walls;
        // The scale: the largest of the heat generated, stored and sent to the walls, and never below the heat
        // that warms the gas that entered the bed by kImbalanceFloorKelvin (carried_in / T_in = rho c of the
        // volume that came in): in an isothermal bed without reaction the first three vanish and the residual,
        // the round-off of the carried enthalpies, would be divided by almost nothing (docs/physics.md).
        const double throughput = e.carried_in / case_.gas.inlet_temperature * kImbalanceFloorKelvin;
        const double scale = std::max({e.generated, std::fabs(e.particle_stored), std::fabs(e.gas_stored),
                                       std::fabs(e.to_walls), throughput, 1e-300});
        o.energy_imbalance = residual / scale;
    }
    if (growth_on_) {
        const Particles& p = particles_;
        double mass = 0, d_sum = 0, d2 = 0, d3 = 0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            const double d = 2.0 * p.radius[k];
            mass += p.mass[k];
            d_sum += d;
            d2 += d * d;
            d3 += d * d * d;
        }
        o.particle_count = double(p.size());
        o.bed_mass = mass;
        o.mean_diameter = p.size() ? d_sum / double(p.size()) : 0.0;
        o.sauter_diameter = d2 > 0 ? d3 / d2 : 0.0;
        o.polymer_produced = energy_totals_.polymer;
        const ExchangeTotals none{};
        const ExchangeTotals& e = exchange_on_ ? growth_part_->totals() : none;
        o.polymer_withdrawn = e.polymer_withdrawn;
        o.mass_fed = e.mass_fed;
        o.mass_withdrawn = e.mass_withdrawn;
    }
    return o;
}

std::string Simulation::health_problem(double max_overlap_ratio) const {
    const Particles& p = particles_;
    const double w = case_.bed.width, h = case_.bed.height;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        const bool slab = p.dimension == 3;
        const double vals[] = {p.x[i],  p.y[i], p.vx[i], p.vy[i], p.omega[i], p.temperature[i],
                               slab ? p.z[i] : 0.0, slab ? p.vz[i] : 0.0};
        for (double v : vals)
            if (!std::isfinite(v))
                return fmt::format("particle {} has a non-finite state (x={}, y={}, vx={}, vy={}) at t = {:.6g} s "
                                   "(step {})",
                                   p.id[i], p.x[i], p.y[i], p.vx[i], p.vy[i], time_, steps_);
        if (p.x[i] < -r || p.x[i] > w + r || p.y[i] < -r || p.y[i] > h + r)
            return fmt::format("particle {} left the bed: at ({:.6g}, {:.6g}) m at t = {:.6g} s (step {})", p.id[i],
                               p.x[i], p.y[i], time_, steps_);
        // A temperature at or below 0 K or above any a polymer bed reaches (kMaxTemperature, which the case's own
        // temperatures are held below) is a heat step that blew up: stopped before its row is written.
        if (!(p.temperature[i] > 0.0 && p.temperature[i] <= kMaxTemperature))
            return fmt::format("particle {} at ({:.6g}, {:.6g}) m has a temperature of {:.6g} K, outside (0, {:g}] K, at "
                               "t = {:.6g} s (step {}): the heat steps are unstable",
                               p.id[i], p.x[i], p.y[i], p.temperature[i], kMaxTemperature, time_, steps_);
    }
    // the gas the same way
    if (gas_energy_) {
        std::string gas = gas_energy_->health_problem(*gas_part_, time_, steps_);
        if (!gas.empty()) return gas;
    }
    if (gas_part_) {
        std::string gas = gas_part_->health_problem(time_, steps_);
        if (!gas.empty()) return gas;
    }
    const double ratio = dem_.stats().max_overlap_ratio;
    if (ratio > max_overlap_ratio)
        return fmt::format("overlap of {:.3g} particle diameters (limit {:.3g}) at t = {:.6g} s (step {}): the "
                           "time step {:.4g} s is too large for the contact stiffness, or the spring too soft for "
                           "the load",
                           ratio, max_overlap_ratio, time_, steps_, dt_);
    return {};
}

}  // namespace hotbed
