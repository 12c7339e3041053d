#include "hotbed/parts/growth_part.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "hotbed/chem/growth.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/dem/particle_exchange.hpp"
#include "hotbed/dem/population.hpp"

namespace hotbed {

double bed_surface_height(const Particles& p, double width, double diameter);  // simulation.hpp

namespace {
FeedPoint feed_point(const Case& c) {
    const std::vector<double>& at = c.feed.position;
    FeedPoint f;
    f.x = at.empty() ? 0.5 * c.bed.width : at[0];
    f.y = at.empty() ? 0.1 * c.bed.height : at[1];
    f.z = at.size() > 2 ? at[2] : 0.5 * slab_depth(c);
    f.spread = c.feed.spread;
    return f;
}

std::array<double, 4> withdrawal_region(const Case& c) {
    const std::vector<double>& g = c.withdrawal.region;
    if (g.empty()) return {0.0, 0.0, c.bed.width, 0.2 * c.bed.height};
    return {g[0], g[1], g[2], g[3]};
}

constexpr int kFeedTries = 20;  // points drawn for a fresh particle per exchange before it waits
constexpr std::uint64_t kFeedStream = 0x6665656473747265ull;  // the feed's random stream, apart from the placement's
}  // namespace

GrowthPart::GrowthPart(const Case& c, double dt)
    : case_(c),
      dt_(dt),
      law_{c.growth.catalyst_density, c.growth.polymer_density, c.growth.deactivation_rate, c.growth.time_scale},
      thiele_(c.growth.effectiveness == "thiele"),
      exchange_on_(c.feed.enabled || c.withdrawal.enabled) {}

// Growing particles at t = 0 (chem/growth.hpp): each placed particle is its catalyst w_c and the polymer
// that fills its diameter, m_pol = rho_pol (V_p - w_c / rho_cat); its mass becomes w_c + m_pol (its size
// is kept). The DEM takes the new masses.
void GrowthPart::start(Particles& p, DemSolver& dem, double& catalyst_mass, std::string& catalyst_source) {
    const Case& c = case_;
    if (c.population.enabled) {
        // the population wins (dem/population.hpp): each particle its grain, polymer and age, drawn as the
        // placement drew its size (particle id = draw index); reaction.catalyst_mass and Eq. (6) are unused
        const PopulationSample s = draw_population(population_law(c), c.particles.count, c.random.seed);
        population_cut_ = {s.catalyst_cut_fraction, s.heat_cut_fraction};
        double catalyst = 0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::size_t i = std::size_t(p.id[k]);
            p.catalyst_mass[k] = s.catalyst_mass[i];
            p.polymer_mass[k] = s.polymer_mass[i];
            p.age[k] = s.age[i];
            p.mass[k] = p.catalyst_mass[k] + p.polymer_mass[k];
            p.inertia[k] = 0.4 * p.mass[k] * p.radius[k] * p.radius[k];
            catalyst += p.catalyst_mass[k];
        }
        catalyst_mass = p.size() ? catalyst / double(p.size()) : 0.0;
        catalyst_source = "population (population.*; the mean per particle)";
        dem.sizes_changed(p, 0.0);
        return;
    }
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double volume = sphere_volume_of_radius(p.radius[k]);
        const double catalyst_volume = p.catalyst_mass[k] / law_.catalyst_density;
        if (!(catalyst_volume <= volume)) {
            const auto at = c.given.find("growth.catalyst_density");
            throw Error(fmt::format(
                "{}: particle {} holds {:.4g} kg of catalyst (w_c, {}), {:.4g} m^3 at growth.catalyst_density = {} "
                "kg/m^3: more than its volume {:.4g} m^3 (d = {:.4g} m); lower reaction.catalyst_mass or raise the "
                "catalyst density",
                at != c.given.end() ? at->second : c.source, p.id[k], p.catalyst_mass[k], catalyst_source,
                catalyst_volume, law_.catalyst_density, volume, 2.0 * p.radius[k]));
        }
        p.polymer_mass[k] = law_.polymer_density * (volume - catalyst_volume);
        p.mass[k] = p.catalyst_mass[k] + p.polymer_mass[k];
        p.inertia[k] = 0.4 * p.mass[k] * p.radius[k] * p.radius[k];
        p.age[k] = c.growth.initial_age;
    }
    dem.sizes_changed(p, 0.0);
}

namespace {
// The smallest size of a gas cell (m): dx, dy, and dz with the 3-D gas; and the depth for a message.
double smallest_cell_size(const GasPart& gas) {
    const double xy = std::min(gas.grid().dx, gas.grid().dy);
    return gas.resolved_depth() ? std::min(xy, gas.grid_3d().dz) : xy;
}
std::string cell_depth_text(const GasPart& gas) {
    return gas.resolved_depth() ? fmt::format(" x {:.4g} m deep", gas.grid_3d().dz) : std::string();
}
}  // namespace

// Continuous operation at t = 0 (dem/particle_exchange.hpp): new ids from one past the largest, the feed's
// own random stream, the bed-mass controller's reference at the bed's mass. Refused before the run, naming the
// key: a fed particle that does not fit the slab or a gas cell, a withdrawal region that holds no particle of
// the settled bed (`fresh`: not for a restart, whose state comes from the checkpoint).
void GrowthPart::start_exchange(const Particles& p, const GasPart& gas, bool fresh,
                                std::vector<std::string>& warnings) {
    const Case& c = case_;
    next_id_ = p.size() ? *std::max_element(p.id.begin(), p.id.end()) + 1 : 0;
    feed_rng_.set_state(c.random.seed ^ kFeedStream);
    double bed = 0;
    for (const double m : p.mass) bed += m;
    reference_mass_ = bed;
    target_mass_ = c.withdrawal.target_bed_mass.value_or(bed);
    const StaggeredGrid& grid = gas.grid();
    exchange_solid_ = gas.exchanged_solid_cells();
    if (c.feed.enabled) {
        const double d = c.feed.diameter, depth = slab_depth(c);
        if (d > depth)
            throw Error(fmt::format("{}: feed.diameter = {} m is thicker than the bed's depth {:.4g} m (bed.depth; 0 = "
                                    "the largest diameter at the start)",
                                    where_key(c, "feed.diameter"), d, depth));
        if (d > smallest_cell_size(gas))
            throw Error(fmt::format("{}: feed.diameter = {} m is larger than a gas cell ({:.4g} x {:.4g} m{})",
                                    where_key(c, "feed.diameter"), d, grid.dx, grid.dy, cell_depth_text(gas)));
    }
    // (a region that no placed particle reaches is refused by check_case_physics; one that the settled bed
    // has sunk below takes nothing until the bed rises to it: said, not refused, since only the settling shows it)
    if (c.withdrawal.enabled && fresh) {
        const std::array<double, 4> g = withdrawal_region(c);
        particles_in_region(p, g.data(), outlet_);
        if (outlet_.empty())
            warnings.push_back(fmt::format(
                "{}: withdrawal.region = [{}, {}, {}, {}] (m) holds no particle of the settled bed at t = 0 (bed "
                "height {:.4g} m): nothing is withdrawn until the bed reaches it; lower the region to where the bed is",
                where_key(c, "withdrawal.region"), g[0], g[1], g[2], g[3],
                bed_surface_height(p, c.bed.width, 2.0 * p.max_radius())));
    }
}

// The growth stage: each particle's size, mass and inertia from its catalyst and polymer (chem/growth.hpp),
// after the energy update added polymer. The DEM is told (kernel, cells, and the list rebuilt before the
// growth can close a pair's skin). Refused with the numbers: a particle that grows by more than a tenth
// of the skin in one energy update (the growth clock is too fast for the DEM), or that outgrows the
// voidage depth or a gas cell. The time step's resolution of the smallest collision only improves as
// particles grow (the smallest mass rises), so it is checked once, before the run (setup/case_checks.cpp).
void GrowthPart::grow(Particles& p, DemSolver& dem, const GasPart& gas, double time) {
    const StaggeredGrid& grid = gas.grid();
    const std::size_t n = p.size();
    const GrowthLaw law = law_;
    // The new radii, from the last ones (chem/growth.hpp radius_near: a Halley step, exact to round-off while
    // the volume moved by less than 1e-5 of itself; a division instead of a cube root, so the loop
    // vectorizes). Where any particle's volume moved farther (a fast growth clock, a particle just fed), every
    // radius takes the cube root, as the growth law writes it.
    grown_radius_.resize(n);
    double* __restrict r_new = grown_radius_.data();
    const double* __restrict r_old = p.radius.data();
    const double* __restrict w_c = p.catalyst_mass.data();
    const double* __restrict m_pol = p.polymer_mass.data();
    double grown = 0, r_max = 0;
    int far = 0;
#pragma omp simd reduction(max : grown, r_max) reduction(+ : far)
    for (std::size_t k = 0; k < n; ++k) {
        const double v = grown_volume(law, w_c[k], m_pol[k]);
        const double r = radius_near(v, r_old[k]);
        far += radius_step_exact(v, r_old[k]) ? 0 : 1;
        r_new[k] = r;
        grown = std::max(grown, r - r_old[k]);
        r_max = std::max(r_max, r);
    }
    if (far > 0) {
        grown = 0, r_max = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double r = radius_of_volume(grown_volume(law, w_c[k], m_pol[k]));
            r_new[k] = r;
            grown = std::max(grown, r - r_old[k]);
            r_max = std::max(r_max, r);
        }
    }
    // which particles the refusals below name (found only when they are due)
    auto fastest = [&] {
        std::size_t f = 0;
        for (std::size_t k = 1; k < n; ++k)
            if (r_new[k] - r_old[k] > r_new[f] - r_old[f]) f = k;
        return f;
    };
    auto largest = [&] { return std::size_t(std::max_element(r_new, r_new + n) - r_new); };
    sizes_pending_ = false;
    const Case& c = case_;
    const double skin = neighbour_skin(c);
    if (grown > 0.1 * skin)
        throw Error(fmt::format("particle {} grew by {:.4g} m in one energy update ({} steps) at t = {:.6g} s, more "
                                "than a tenth of the neighbour skin ({:.4g} m): the growth is too fast for the DEM. "
                                "The volume grows as growth.time_scale ({}) times the polymer made (Eq. 5) over "
                                "growth.polymer_density ({} kg/m^3): lower the time scale or time.energy_interval, "
                                "or check the polymer density",
                                p.id[fastest()], grown, c.time.energy_interval, time, skin, c.growth.time_scale,
                                c.growth.polymer_density));
    const double d_max = 2.0 * r_max, depth = slab_depth(c);
    if (d_max > depth)
        throw Error(fmt::format("particle {} grew to {:.4g} m at t = {:.6g} s, beyond the bed's depth {:.4g} m (bed.depth; "
                                "0 = the largest diameter at the start): set bed.depth to the largest size the run "
                                "reaches",
                                p.id[largest()], d_max, time, depth));
    if (d_max > smallest_cell_size(gas))
        throw Error(fmt::format("particle {} grew to {:.4g} m at t = {:.6g} s, larger than a gas cell ({:.4g} x {:.4g} "
                                "m{}): the voidage needs cells of at least one diameter; lower {}",
                                p.id[largest()], d_max, time, grid.dx, grid.dy, cell_depth_text(gas),
                                gas.resolved_depth() ? "grid.nx, grid.ny or grid.nz" : "grid.nx or grid.ny"));
    double* __restrict radius = p.radius.data();
    double* __restrict mass = p.mass.data();
    double* __restrict inertia = p.inertia.data();
    double lightest = std::numeric_limits<double>::infinity();
#pragma omp simd reduction(min : lightest)
    for (std::size_t k = 0; k < n; ++k) {
        const double r = r_new[k], m = w_c[k] + m_pol[k];
        radius[k] = r;
        mass[k] = m;
        inertia[k] = 0.4 * m * r * r;
        lightest = std::min(lightest, m);
    }
    lightest_ = lightest;  // for the withdrawal that follows (exchange_particles)
    dem.sizes_changed(p, grown);
}

// Continuous operation, after the growth stage of an energy update (dem/particle_exchange.hpp): product
// withdrawn through the outlet region (oldest id first; at withdrawal.rate, or down to the controller's
// reference, which approaches the target as exp(-t / time_constant)), then fresh particles fed at free places
// of the feed disc. The DEM rebuilds its list for the new set at once (every pair history of the kept pairs
// carried over: springs, sintering bonds, contact heat's times in touch); new particles get new ids. Nothing
// allocates beyond the arrays' amortized growth.
bool GrowthPart::exchange(Particles& p, DemSolver& dem, const GasPart& gas) {
    const Case& c = case_;
    const double dt_event = double(c.time.energy_interval) * dt_;
    const std::size_t n0 = p.size();
    from_.resize(n0);
    std::iota(from_.begin(), from_.end(), 0);
    bool changed = false;
    if (c.withdrawal.enabled) {
        double allowance = 0;
        if (c.withdrawal.mode == "rate") {
            withdraw_owed_ += c.withdrawal.rate * dt_event;
            allowance = withdraw_owed_;
        } else {
            reference_mass_ = target_mass_ + (reference_mass_ - target_mass_) * std::exp(-dt_event / c.withdrawal.time_constant);
            double bed = 0;
            for (const double m : p.mass) bed += m;
            allowance = bed - reference_mass_;
        }
        // an allowance below the bed's lightest particle takes nothing: no pass over the bed for it
        if (allowance > 0 && allowance >= lightest_) {
            const std::array<double, 4> g = withdrawal_region(c);
            particles_in_region(p, g.data(), outlet_);
            double taken = 0;
            const std::size_t used = take_oldest(p, outlet_, allowance, taken);
            for (std::size_t q = 0; q < used; ++q) {
                const std::size_t k = std::size_t(outlet_[q]);
                exchange_.mass_withdrawn += p.mass[k];
                exchange_.polymer_withdrawn += p.polymer_mass[k];
                exchange_.withdrawn += 1;
                gas.add_particle_volume(p.x[k], p.y[k], p.dimension == 3 ? p.z[k] : 0.0, p.radius[k], -1.0,
                                        exchange_solid_);
            }
            // the rate withdrawal carries what the next particle in line exceeds (less than one particle); what
            // an outlet that ran out (or held nothing) could not give is dropped, not owed: no burst when
            // particles come back
            if (c.withdrawal.mode == "rate") withdraw_owed_ = used < outlet_.size() ? withdraw_owed_ - taken : 0.0;
            outlet_.resize(used);
            if (used > 0) {
                std::sort(outlet_.begin(), outlet_.end());
                keep_.clear();
                std::size_t q = 0;
                for (std::int32_t k = 0; k < std::int32_t(n0); ++k) {
                    if (q < outlet_.size() && outlet_[q] == k) {
                        ++q;
                        continue;
                    }
                    keep_.push_back(k);
                }
                p.keep_only(keep_);
                from_.assign(keep_.begin(), keep_.end());
                changed = true;
            }
        }
    }
    if (c.feed.enabled) {
        feed_owed_ += c.feed.rate * dt_event;
        if (feed_owed_ >= 1.0) {
            const FeedPoint f = feed_point(c);
            const double r = 0.5 * c.feed.diameter;
            const double w_c = law_.catalyst_density * sphere_volume(c.feed.catalyst_diameter);
            const double polymer = law_.polymer_density * (sphere_volume(c.feed.diameter) - w_c / law_.catalyst_density);
            const double mass = w_c + polymer;
            const double temperature = c.feed.temperature.value_or(c.gas.inlet_temperature);
            gather_near_feed(p, f, r, near_);
            double at[3];
            while (feed_owed_ >= 1.0 && find_feed_place(p, near_, f, r, dem.box(), feed_rng_, kFeedTries, at)) {
                const std::size_t k = p.size();
                p.resize(k + 1);  // zeros: at rest, no spring history, no force
                p.x[k] = at[0];
                p.y[k] = at[1];
                if (p.dimension == 3) p.z[k] = at[2];
                p.radius[k] = r;
                p.mass[k] = mass;
                p.inertia[k] = 0.4 * mass * r * r;
                p.temperature[k] = temperature;
                p.catalyst_mass[k] = w_c;
                p.polymer_mass[k] = polymer;
                p.age[k] = 0.0;
                p.id[k] = next_id_++;
                gas.add_particle_volume(at[0], at[1], p.dimension == 3 ? at[2] : 0.0, r, 1.0, exchange_solid_);
                near_.push_back(std::int32_t(k));
                from_.push_back(-1);
                feed_owed_ -= 1.0;
                exchange_.mass_fed += mass;
                exchange_.catalyst_fed += w_c;
                exchange_.fed += 1;
                changed = true;
            }
        }
    }
    if (changed) dem.particles_replaced(p, from_);
    return changed;
}

void GrowthPart::save_state(StateWriter& w) const {
    w.tag("GROW");
    w.boolean(sizes_pending_);
    if (!exchange_on_) return;  // the format without feed and withdrawal is the one before them
    w.tag("FEED");
    static_assert(sizeof(ExchangeTotals) == 6 * sizeof(double));  // every member below
    for (const double v : {exchange_.mass_fed, exchange_.mass_withdrawn, exchange_.polymer_withdrawn,
                           exchange_.catalyst_fed, exchange_.fed, exchange_.withdrawn})  // the struct's order
        w.f64(v);
    w.i32(next_id_);
    for (const double v : {feed_owed_, withdraw_owed_, reference_mass_, target_mass_}) w.f64(v);
    w.u64(feed_rng_.state());
    w.f64(particle_steps_);  // last: a checkpoint written before the counter ends here (load_state)
}

void GrowthPart::load_state(StateReader& r, double steps_times_count) {
    r.expect_tag("GROW");
    sizes_pending_ = r.boolean();
    if (!exchange_on_) return;
    r.expect_tag("FEED");
    for (double* v : {&exchange_.mass_fed, &exchange_.mass_withdrawn, &exchange_.polymer_withdrawn,
                      &exchange_.catalyst_fed, &exchange_.fed, &exchange_.withdrawn})
        *v = r.f64();
    next_id_ = r.i32();
    for (double* v : {&feed_owed_, &withdraw_owed_, &reference_mass_, &target_mass_}) *v = r.f64();
    feed_rng_.set_state(r.u64());
    // the counter came later: an older checkpoint takes steps x the count at the restart
    particle_steps_ = r.at_end() ? steps_times_count : r.f64();
}

}  // namespace hotbed
