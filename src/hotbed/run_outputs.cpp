#include "hotbed/run_outputs.hpp"

#include "hotbed/core/derived.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "hotbed/core/state_io.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/io/png_writer.hpp"
#include "hotbed/io/run_directory.hpp"

namespace hotbed {

namespace fs = std::filesystem;

namespace {
MixingIndexConfig mixing_config(const Case& c) {
    MixingIndexConfig m;
    m.width = c.bed.width;
    m.height = c.bed.height;
    m.columns = c.mixing.columns;
    m.rows = c.mixing.rows;
    m.min_count = c.mixing.min_count;
    return m;
}
TimeWindow averaging(const Case& c) { return TimeWindow{c.output.average_start, std::numeric_limits<double>::infinity()}; }
StaggeredGrid grid_or_default(const Simulation& sim) {
    if (sim.has_gas()) return sim.grid();
    const Case& c = sim.config();
    return StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, slab_depth(c));
}
}  // namespace

RunOutputs::RunOutputs(const Simulation& sim, fs::path dir)
    : dir_(std::move(dir)),
      case_(sim.config()),
      mixing_(mixing_config(sim.config())),
      hot_(sim.particles().size()),
      bubbles_(grid_or_default(sim)),
      cell_temperature_(mixing_config(sim.config()), averaging(sim.config())),
      histogram_(0.025, 0.9, averaging(sim.config())),
      profiles_(grid_or_default(sim), 0, averaging(sim.config())),
      solid_velocity_(grid_or_default(sim), averaging(sim.config())),
      agglomerates_(sim.config().bed.width),
      defluidization_(DefluidizationCriteria{sim.config().sintering.defluidization_fraction,
                                             sim.config().sintering.defluidization_time}) {
    quantile_scratch_.reserve(sim.particles().size());
    // Sizes vary with growth (and feed, which needs it) or in a polydisperse bed; otherwise nothing of the
    // size classes runs. On a restart load_state replaces the edges with those of t = 0.
    const std::vector<double>& r = sim.particles().radius;
    if (!r.empty()) {
        const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
        sizes_vary_ = sim.has_growth() || *hi > *lo;
        if (sizes_vary_) {
            size_edges_ = size_class_edges_for_bed(2.0 * *lo, 2.0 * *hi, case_.feed.enabled ? case_.feed.diameter : 0.0);
            size_file_.emplace(dir_ / "size_distribution.csv",
                               std::vector<std::string>{"t", "d_lower", "d_upper", "count", "mass_fraction",
                                                        "mean_temperature", "max_temperature", "hottest_id"});
        }
    }
    if (case_.output.snapshot_interval > 0) {
        fs::create_directories(dir_ / "snapshots");
        fs::create_directories(dir_ / "pictures");
    }
}

namespace {
// The columns of timeseries.csv, in the file's order. Each value is taken as it was before the table (the
// paper's files are byte-identical): counts as doubles, NaN where a model has nothing to report.
using V = const RowValues&;
constexpr TimeSeriesColumn kColumns[] = {
    {"t", "s", "simulated time", ColumnWhen::kAlways, [](V v) { return v.sim.time(); }},
    {"bed_height", "m", "bed surface height (Simulation::observe)", ColumnWhen::kAlways,
     [](V v) { return v.bed.bed_height; }},
    {"kinetic_energy", "J", "translational + rotational kinetic energy of the particles", ColumnWhen::kAlways,
     [](V v) { return v.bed.kinetic_energy; }},
    {"max_overlap_ratio", "-", "largest overlap this step over the smaller diameter of the pair",
     ColumnWhen::kAlways, [](V v) { return v.bed.max_overlap_ratio; }},
    {"pressure_drop", "Pa", "distributor minus outlet less the gas's own head (0 without gas)",
     ColumnWhen::kAlways, [](V v) { return v.bed.pressure_drop; }},
    {"mass_imbalance", "-", "relative gas volume imbalance (in - out - accumulation) of the last gas step",
     ColumnWhen::kAlways, [](V v) { return v.bed.mass_imbalance; }},
    {"mean_particle_temperature", "K", "mean particle temperature", ColumnWhen::kAlways,
     [](V v) { return v.bed.mean_particle_temperature; }},
    {"max_particle_temperature", "K", "temperature of the hottest particle", ColumnWhen::kAlways,
     [](V v) { return v.bed.max_particle_temperature; }},
    {"max_particle_x", "m", "x of the hottest particle", ColumnWhen::kAlways,
     [](V v) { return v.bed.max_particle_x; }},
    {"max_particle_y", "m", "y of the hottest particle", ColumnWhen::kAlways,
     [](V v) { return v.bed.max_particle_y; }},
    {"max_particle_id", "-", "persistent id of the hottest particle", ColumnWhen::kAlways,
     [](V v) { return double(v.bed.max_particle_id); }},
    {"mean_gas_temperature", "K", "gas temperature weighted by the gas volume eps V of each cell",
     ColumnWhen::kAlways, [](V v) { return v.bed.mean_gas_temperature; }},
    {"outlet_gas_temperature", "K", "gas temperature at the outlet, flux-weighted over the top faces",
     ColumnWhen::kAlways, [](V v) { return v.bed.outlet_gas_temperature; }},
    {"heat_generated", "W", "polymerization heat of all particles (Eq. 5 x -dH_r)", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_generated; }},
    {"heat_removed", "W", "heat the gas carries away, rho c_p,g Q_out (T_out - T_in)", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_removed; }},
    {"energy_imbalance", "-", "energy balance since t = 0 over its largest term (docs/physics.md)",
     ColumnWhen::kAlways, [](V v) { return v.bed.energy_imbalance; }},
    {"heat_to_walls", "W", "heat through all walls, positive when the bed loses heat (0 when adiabatic)",
     ColumnWhen::kAlways, [](V v) { return v.bed.heat_to_walls; }},
    {"heat_to_left_wall", "W", "heat through the left wall", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_to_wall[kWallLeft]; }},
    {"heat_to_right_wall", "W", "heat through the right wall", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_to_wall[kWallRight]; }},
    {"heat_to_plate", "W", "heat through the distributor plate", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_to_wall[kWallBottom]; }},
    {"heat_to_front_back", "W", "heat through the front and back walls of a 3-D slab", ColumnWhen::kAlways,
     [](V v) { return v.bed.heat_to_wall[kWallFront] + v.bed.heat_to_wall[kWallBack]; }},
    {"mixing_sigma_over_sigma0", "-", "degree of mixing sigma/sigma_0 (Eqs. 9-12; NaN before mixing.start_time)",
     ColumnWhen::kAlways, [](V v) { return v.analysis.mixing; }},
    {"mixing_sigma_over_sigmar", "-", "degree of mixing sigma/sigma_r (Eqs. 9-12)", ColumnWhen::kAlways,
     [](V v) { return v.analysis.mixing_r; }},
    {"particles_above_softening", "-", "particles above reaction.softening_temperature", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.hot.above_count); }},
    {"fraction_above_softening", "-", "their fraction of the bed", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hot.above_fraction; }},
    {"longest_time_above_softening", "s", "the longest time a particle has spent above softening",
     ColumnWhen::kAlways, [](V v) { return v.analysis.hot.longest_time_above; }},
    {"bubble_count", "-", "bubbles (cells with eps > 0.8 below the surface)", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.bubbles.count); }},
    {"mean_bubble_diameter", "m", "mean equivalent bubble diameter", ColumnWhen::kAlways,
     [](V v) { return v.analysis.bubbles.mean_diameter; }},
    // the gas of the bubbles (eps > 0.8) and of the emulsion (eps < 0.6), below the surface and in the
    // lowest RunOutputs::kLowBandHeight (analysis/bubbles.hpp; Figs. 5-6)
    {"bubble_gas_temperature", "K", "mean gas temperature of the bubble cells below the surface",
     ColumnWhen::kAlways, [](V v) { return v.analysis.phase_gas.bubble; }},
    {"emulsion_gas_temperature", "K", "mean gas temperature of the emulsion cells below the surface",
     ColumnWhen::kAlways, [](V v) { return v.analysis.phase_gas.emulsion; }},
    {"bubble_gas_temperature_low", "K", "the bubbles' gas temperature in the lowest 3 cm", ColumnWhen::kAlways,
     [](V v) { return v.analysis.phase_gas.bubble_low; }},
    {"emulsion_gas_temperature_low", "K", "the emulsion's gas temperature in the lowest 3 cm",
     ColumnWhen::kAlways, [](V v) { return v.analysis.phase_gas.emulsion_low; }},
    // robust hot-spot measures (analysis/hot_spot_measures.hpp)
    {"p999_particle_temperature", "K", "99.9th percentile of the particle temperatures", ColumnWhen::kAlways,
     [](V v) { return v.analysis.p999_temperature; }},
    {"hottest_cell_mean_temperature", "K", "the hottest sampling cell's time-averaged mean temperature",
     ColumnWhen::kAlways, [](V v) { return v.analysis.hottest_cell.temperature; }},
    {"hottest_cell_x", "m", "x of the hottest sampling cell's centre", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hottest_cell.x; }},
    {"hottest_cell_y", "m", "y of the hottest sampling cell's centre", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hottest_cell.y; }},
    {"hottest_interior_particle_temperature", "K", "the hottest particle touching no wall", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hottest_interior.temperature; }},
    {"hottest_interior_particle_x", "m", "its x", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hottest_interior.x; }},
    {"hottest_interior_particle_y", "m", "its y", ColumnWhen::kAlways,
     [](V v) { return v.analysis.hottest_interior.y; }},
    // sintering (dem/sintering.hpp; zeros without it, the largest's place and birth NaN without one)
    {"bonds", "-", "sintering bonds", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.agglomerates.bonds); }},
    {"agglomerates", "-", "bonded clusters of two or more particles", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.agglomerates.agglomerates); }},
    {"largest_agglomerate_particles", "-", "particles of the heaviest agglomerate", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.agglomerates.largest_particles); }},
    {"largest_agglomerate_mass", "kg", "mass of the heaviest agglomerate", ColumnWhen::kAlways,
     [](V v) { return v.analysis.agglomerates.largest_mass; }},
    {"largest_agglomerate_x", "m", "x of its centre of mass (NaN without one)", ColumnWhen::kAlways,
     [](V v) { return v.analysis.agglomerates.agglomerates > 0 ? v.analysis.agglomerates.largest.x : NAN; }},
    {"largest_agglomerate_y", "m", "y of its centre of mass (NaN without one)", ColumnWhen::kAlways,
     [](V v) { return v.analysis.agglomerates.agglomerates > 0 ? v.analysis.agglomerates.largest.y : NAN; }},
    {"largest_agglomerate_formed", "s", "when it formed (NaN without one)", ColumnWhen::kAlways,
     [](V v) { return v.analysis.agglomerates.agglomerates > 0 ? v.analysis.agglomerates.largest.formed : NAN; }},
    {"spanning_agglomerates", "-", "agglomerates reaching from wall to wall", ColumnWhen::kAlways,
     [](V v) { return double(v.analysis.agglomerates.spanning); }},
    // defluidization (analysis/defluidization.hpp)
    {"pressure_drop_over_weight", "-", "pressure drop over the buoyant bed weight per plate area (NaN without gas)",
     ColumnWhen::kAlways, [](V v) { return v.analysis.pressure_drop_over_weight; }},
    {"defluidized", "0/1", "1 while the bed is flagged defluidized", ColumnWhen::kAlways,
     [](V v) { return v.analysis.defluidized; }},
    // the population (docs/growth.md): bed_mass(t) - bed_mass(0) = polymer_produced + mass_fed -
    // mass_withdrawn, to round-off
    {"particle_count", "-", "particles in the bed", ColumnWhen::kGrowth, [](V v) { return v.bed.particle_count; }},
    {"bed_mass", "kg", "sum of the particle masses (catalyst + polymer)", ColumnWhen::kGrowth,
     [](V v) { return v.bed.bed_mass; }},
    {"mean_diameter", "m", "number mean diameter", ColumnWhen::kGrowth, [](V v) { return v.bed.mean_diameter; }},
    {"sauter_diameter", "m", "Sauter mean diameter, sum d^3 / sum d^2", ColumnWhen::kGrowth,
     [](V v) { return v.bed.sauter_diameter; }},
    {"polymer_produced", "kg", "polymer made since t = 0, on the growth clock", ColumnWhen::kGrowth,
     [](V v) { return v.bed.polymer_produced; }},
    {"polymer_withdrawn", "kg", "polymer of the withdrawn particles since t = 0", ColumnWhen::kGrowth,
     [](V v) { return v.bed.polymer_withdrawn; }},
    {"mass_fed", "kg", "catalyst + polymer of the fed particles since t = 0", ColumnWhen::kGrowth,
     [](V v) { return v.bed.mass_fed; }},
    {"mass_withdrawn", "kg", "catalyst + polymer of the withdrawn particles since t = 0", ColumnWhen::kGrowth,
     [](V v) { return v.bed.mass_withdrawn; }},
    {"feed_backlog", "-", "whole particles the feed owes and found no free place for", ColumnWhen::kFeed,
     [](V v) { return v.sim.feed_backlog(); }},
    {"max_particle_z", "m", "z of the hottest particle (from the front wall)", ColumnWhen::kDepth,
     [](V v) { return v.bed.max_particle_z; }},
};
}  // namespace

bool column_present(ColumnWhen when, const Simulation& sim) {
    switch (when) {
        case ColumnWhen::kAlways: return true;
        case ColumnWhen::kGrowth: return sim.has_growth();
        case ColumnWhen::kFeed: return sim.has_growth() && sim.config().feed.enabled;
        case ColumnWhen::kDepth: return sim.has_gas() && sim.gas_part()->resolved_depth();
    }
    return false;
}

std::string_view column_when_text(ColumnWhen when) {
    switch (when) {
        case ColumnWhen::kAlways: return "always";
        case ColumnWhen::kGrowth: return "with growth";
        case ColumnWhen::kFeed: return "with growth and a feed";
        case ColumnWhen::kDepth: return "with the gas resolved through the depth (grid.nz > 1)";
    }
    return "";
}

std::span<const TimeSeriesColumn> time_series_columns() { return kColumns; }

std::vector<std::string> time_series_header(const Simulation& sim) {
    std::vector<std::string> names;
    for (const TimeSeriesColumn& col : kColumns)
        if (column_present(col.when, sim)) names.emplace_back(col.name);
    return names;
}

void time_series_row(const RowValues& v, std::vector<double>& row) {
    row.clear();
    for (const TimeSeriesColumn& col : kColumns)
        if (column_present(col.when, v.sim)) row.push_back(col.value(v));
}

namespace {
BondGraph bond_graph(const Simulation& sim) {
    const std::span<const double> necks = sim.sintering() ? sim.sintering()->necks() : std::span<const double>();
    return {sim.dem().pair_row_starts(), sim.dem().pair_partners(), necks};
}
// (p.z is empty in 2-D)
ClusterParticles cluster_particles(const Particles& p) { return {p.mass, p.x, p.y, p.radius, p.id, p.z}; }
// The bed's weight less buoyancy per distributor area, Pa: sum of (m_i - rho_g V_i) g over width x depth.
double buoyant_weight(const Simulation& sim) {
    const Case& c = sim.config();
    const Particles& p = sim.particles();
    double w = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        w += p.mass[i] - c.gas.density * (4.0 / 3.0) * kPi * p.radius[i] * p.radius[i] * p.radius[i];
    return w * kGravity / plate_area(c);
}
}  // namespace

const RowAnalysis& RunOutputs::sample_row(const Simulation& sim, const BedObservations& bed) {
    const Particles& p = sim.particles();
    const double t = sim.time();
    RowAnalysis& a = row_;
    // Degree of mixing (Eqs. 9-12): tracers tagged once, by persistent id, at mixing.start_time.
    a.mixing = a.mixing_r = NAN;
    if (case_.mixing.enabled && t >= case_.mixing.start_time - 0.5 * sim.dt()) {
        if (!tracers_.tagged()) tracers_.tag_below(p.id, p.y, case_.mixing.tracer_height);
        const MixingResult r = mixing_.evaluate(p.x, p.y, tracers_.flags(p.id));
        a.mixing = r.m;
        a.mixing_r = r.sigma_over_sigma_r;
        last_m_ = r.m;
    }
    // Hot spots
    const double since = first_row_ ? 0.0 : t - last_row_time_;
    first_row_ = false;
    last_row_time_ = t;
    a.hot = hot_.update(t, since, p.temperature, p.id, p.x, p.y, case_.reaction.softening_temperature);
    a.bubbles = sim.has_gas() ? bubbles_.find(sim.gas().voidage, bed.bed_height) : BubbleStatistics{};
    a.phase_gas = sim.has_gas() ? phase_gas_temperatures(sim.grid(), sim.gas().voidage, sim.gas_temperature(),
                                                         bed.bed_height, kLowBandHeight)
                                : PhaseGasTemperatures{NAN, NAN, NAN, NAN};
    // Robust hot-spot measures: the 99.9th percentile, the hottest sampling cell (time-averaged from
    // output.average_start), the hottest particle touching no wall.
    last_p999_ = quantile(p.temperature, 0.999, quantile_scratch_);
    a.p999_temperature = last_p999_;
    cell_temperature_.sample(t, p.x, p.y, p.temperature);
    a.hottest_cell = cell_temperature_.hottest();
    last_interior_ = hottest_interior_particle(p.temperature, p.id, p.x, p.y, p.radius, case_.bed.width, case_.bed.height);
    a.hottest_interior = last_interior_;
    // Sintering: the bonded clusters
    a.agglomerates = agglomerates_.update(t, bond_graph(sim), cluster_particles(p));
    agglomerates_time_ = t;
    // Defluidization: the pressure drop against the buoyant weight, or a spanning agglomerate (with gas)
    a.pressure_drop_over_weight = NAN;
    a.defluidized = 0.0;
    if (sim.has_gas()) {
        const double weight = buoyant_weight(sim);
        a.pressure_drop_over_weight = bed.pressure_drop / weight;
        a.defluidized = defluidization_.update(t, bed.pressure_drop, weight, a.agglomerates.spanning > 0).now ? 1.0 : 0.0;
    }
    // Time averages
    if (sim.has_gas()) {
        histogram_.sample(t, sim.gas().voidage);
        profiles_.sample(t, p.y, p.temperature, sim.gas_temperature());
    }
    solid_velocity_.sample(t, p.x, p.y, p.vx, p.vy,
                           sim.has_gas() ? std::span<const double>(sim.gas().voidage) : std::span<const double>());
    if (sizes_vary_) sample_sizes(sim);
    return a;
}

// size_distribution.csv: one row per diameter class (empty classes included: NaN temperatures and id).
void RunOutputs::sample_sizes(const Simulation& sim) {
    const Particles& p = sim.particles();
    size_class_statistics(size_edges_, p.radius, p.mass, p.temperature, p.id, size_classes_);
    for (const SizeClass& s : size_classes_) {
        size_row_ = {sim.time(), s.lower, s.upper, double(s.count), s.mass_fraction, s.mean_temperature,
                     s.max_temperature, s.count > 0 ? double(s.hottest_id) : NAN};
        size_file_->append(size_row_);
    }
}

void RunOutputs::resume_size_distribution(double t) {
    const fs::path csv = dir_ / "size_distribution.csv";
    if (!size_file_) return;
    if (const std::optional<std::string> text = read_text_file(csv)) size_file_->resume(*text, t);
}

void RunOutputs::flush() {
    if (size_file_) size_file_->flush();
}

void RunOutputs::snapshot(const Simulation& sim) {
    const Particles& p = sim.particles();
    const Case& c = case_;
    const int k = snapshot_index_++;
    const double t = sim.time();
    const std::string title = fmt::format("{}  t = {:.2f} s", c.name, t);
    if (c.output.vtk) {
        VtpParticles vp;
        vp.x = p.x;
        vp.y = p.y;
        if (p.dimension == 3)
            vp.z_values = p.z;
        else
            vp.z = 0.5 * slab_depth(c);
        vp.radius = p.radius;
        // every exported field of the particle table (particles.hpp), then the observers' tracer flags
        for (const ParticleField& f : particle_fields()) {
            if (!f.exported || (f.slab_only && p.dimension != 3)) continue;
            if (const std::vector<double>* values = real_field(f, p))
                vp.scalars.push_back({std::string(f.name), *values});
            else if (f.name == "id")
                vp.integers.push_back({"id", std::span<const std::int32_t>(p.id)});
        }
        vp.integers.push_back({"tracer", tracers_.flags(p.id)});  // in the current order
        vp.vectors = {{"velocity", p.vx, p.vy, p.dimension == 3 ? std::span<const double>(p.vz) : std::span<const double>()}};
        const std::string name = fmt::format("particles_{:05}.vtp", k);
        write_particles_vtp(dir_ / "snapshots" / name, vp);
        pvd_particles_.add(t, "snapshots/" + name);
        pvd_particle_entries_.emplace_back(t, "snapshots/" + name);
        pvd_particles_.write(dir_ / "particles.pvd");
        if (sim.has_gas()) {
            const StaggeredGrid& g = sim.grid();
            VtrGridFields vg;
            vg.grid = g;
            if (sim.gas_part()->resolved_depth()) {
                resolved_grid_fields(sim, vg);
            } else {
                cell_vx_.resize(g.cell_count());
                cell_vy_.resize(g.cell_count());
                cell_centre_velocity(g, sim.gas().ux, sim.gas().uy, cell_vx_, cell_vy_);
                vg.cell_scalars = {{"voidage", sim.gas().voidage}, {"pressure", sim.gas().pressure},
                                   {"gas_temperature", sim.gas_temperature()}};
                vg.cell_vectors = {{"gas_velocity", cell_vx_, cell_vy_}};
            }
            const std::string gname = fmt::format("grid_{:05}.vtr", k);
            write_grid_vtr(dir_ / "snapshots" / gname, vg);
            pvd_grid_.add(t, "snapshots/" + gname);
            pvd_grid_entries_.emplace_back(t, "snapshots/" + gname);
            pvd_grid_.write(dir_ / "grid.pvd");
        }
    }
    if (c.sintering.enabled) write_agglomerates(sim, k);
    if (c.output.pictures) {
        BedPictureOptions o;
        o.bed_width = c.bed.width;
        o.bed_height = c.bed.height;
        o.blocked_plate = c.distributor.blocked;
        o.title = title + "  particle temperature (K)";
        o.value_label = "particle temperature (K)";
        const std::span<const double> radius = p.radius;
        if (sim.has_energy()) {
            render_particles_png(dir_ / "pictures" / fmt::format("particles_T_{:05}.png", k), o, p.x, p.y, radius,
                                 p.temperature);
        } else {
            o.title = title + "  vertical particle velocity (m/s)";
            o.value_label = "vertical particle velocity (m/s)";
            o.colour_map = ColourMap::kViridis;
            render_particles_png(dir_ / "pictures" / fmt::format("particles_vy_{:05}.png", k), o, p.x, p.y, radius,
                                 p.vy);
        }
        if (sizes_vary_) {  // the bed coloured by diameter, on the classes' fixed span
            diameter_mm_.resize(p.size());
            for (std::size_t i = 0; i < p.size(); ++i) diameter_mm_[i] = 2e3 * p.radius[i];
            BedPictureOptions d = o;
            d.title = title + "  particle diameter (mm)";
            d.value_label = "particle diameter (mm)";
            d.colour_map = ColourMap::kViridis;
            d.value_min = 1e3 * size_edges_.front();
            d.value_max = 1e3 * size_edges_.back();
            render_particles_png(dir_ / "pictures" / fmt::format("particles_d_{:05}.png", k), d, p.x, p.y, radius,
                                 diameter_mm_);
        }
        if (c.sintering.enabled) {
            // each particle by its agglomerate's rank by mass (1 = the largest; 10 and beyond alike), grey
            // without a bond
            const std::vector<std::int32_t>& cluster = agglomerates_.cluster_of();
            agglomerate_rank_.assign(p.size(), NAN);
            for (std::size_t i = 0; i < p.size() && i < cluster.size(); ++i)
                if (cluster[i] >= 0) agglomerate_rank_[i] = std::min(10.0, double(cluster[i] + 1));
            BedPictureOptions a = o;
            a.title = title + "  agglomerates";
            a.value_label = "agglomerate by mass (1 = largest; grey: no bond)";
            a.colour_map = ColourMap::kJet;
            a.value_min = 1.0;
            a.value_max = 10.0;
            render_particles_png(dir_ / "pictures" / fmt::format("agglomerates_{:05}.png", k), a, p.x, p.y, radius,
                                 agglomerate_rank_);
        }
        if (sim.has_gas()) {
            const StaggeredGrid& g = sim.grid();
            o.colour_map = ColourMap::kJet;
            o.title = title + "  gas temperature (K)";
            o.value_label = "gas temperature (K)";
            render_cell_field_png(dir_ / "pictures" / fmt::format("gas_T_{:05}.png", k), o, g.nx, g.ny,
                                  sim.gas_temperature());
            o.title = title + "  voidage";
            o.value_label = "voidage (-)";
            o.colour_map = ColourMap::kViridis;
            o.value_min = 0.35;
            o.value_max = 1.0;
            render_cell_field_png(dir_ / "pictures" / fmt::format("voidage_{:05}.png", k), o, g.nx, g.ny,
                                  sim.gas().voidage);
            if (sim.gas_part()->resolved_depth()) resolved_pictures(sim, k, title);
        }
    }
}

// The 3-D gas's grid for ParaView: every cell through the depth, the gas velocity at the centres in x, y, z.
void RunOutputs::resolved_grid_fields(const Simulation& sim, VtrGridFields& vg) {
    const GasPart& gas = *sim.gas_part();
    const StaggeredGrid3d& g = gas.grid_3d();
    const GasFields3d& f = gas.fields_3d();
    for (auto* v : {&cell_vx_, &cell_vy_, &cell_vz_}) v->resize(g.cell_count());
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const CellVelocity3d u = cell_gas_velocity(f, g, i, j, k);  // Eqs. (A.13)-(A.14)
                const std::size_t c = std::size_t(g.cell(i, j, k));
                cell_vx_[c] = u.x;
                cell_vy_[c] = u.y;
                cell_vz_[c] = u.z;
            }
    vg.layers = g.nz;
    vg.dz = g.dz;
    vg.cell_scalars = {{"voidage", f.voidage}, {"pressure", f.pressure},
                       {"gas_temperature", sim.gas_energy_part()->temperature()}};
    vg.cell_vectors = {{"gas_velocity", cell_vx_, cell_vy_, cell_vz_}};
}

// The 3-D gas's slices (the pictures above are its depth average): the vertical x-y slice at mid-depth (the
// layer that holds z = depth / 2) and the horizontal x-z slice at output.slice_height (the row that holds it),
// each of the gas temperature and the voidage.
void RunOutputs::resolved_pictures(const Simulation& sim, int k, const std::string& title) {
    const GasPart& gas = *sim.gas_part();
    const StaggeredGrid3d& g = gas.grid_3d();
    const std::span<const double> t_gas = sim.gas_energy_part()->temperature(), eps = gas.fields_3d().voidage;
    // the default: half the height of the case's particles packed at a voidage of 0.4 (of the case's diameter)
    const double packed = double(case_.particles.count) * particle_volume(case_) / (0.6 * plate_area(case_));
    const double slice_height = case_.output.slice_height > 0 ? case_.output.slice_height : 0.5 * packed;
    const int mid = g.layer_of(0.5 * g.depth()), row = g.row_of(slice_height);
    const std::size_t layer = std::size_t(g.nx) * std::size_t(g.ny);
    slice_.resize(std::max(layer, std::size_t(g.nx) * std::size_t(g.nz)));
    auto vertical = [&](std::span<const double> f) {
        std::copy_n(f.begin() + std::ptrdiff_t(layer * std::size_t(mid)), layer, slice_.begin());
        return std::span<const double>(slice_.data(), layer);
    };
    auto horizontal = [&](std::span<const double> f) {
        for (int l = 0; l < g.nz; ++l)
            for (int i = 0; i < g.nx; ++i) slice_[std::size_t(i + g.nx * l)] = f[std::size_t(g.cell(i, row, l))];
        return std::span<const double>(slice_.data(), std::size_t(g.nx) * std::size_t(g.nz));
    };
    BedPictureOptions o;
    o.bed_width = g.width();
    o.bed_height = g.height();
    o.blocked_plate = case_.distributor.blocked;
    const std::string at_mid = fmt::format("  (z = {:.4g} m, layer {} of {})", (mid + 0.5) * g.dz, mid + 1, g.nz);
    o.title = title + "  gas temperature (K)" + at_mid;
    o.value_label = "gas temperature (K)";
    render_cell_field_png(dir_ / "pictures" / fmt::format("gas_T_mid_{:05}.png", k), o, g.nx, g.ny, vertical(t_gas));
    o.title = title + "  voidage" + at_mid;
    o.value_label = "voidage (-)";
    o.colour_map = ColourMap::kViridis;
    o.value_min = 0.35;
    o.value_max = 1.0;
    render_cell_field_png(dir_ / "pictures" / fmt::format("voidage_mid_{:05}.png", k), o, g.nx, g.ny, vertical(eps));
    // x across, z up the picture: the plate seen from above at one height
    BedPictureOptions h = o;
    h.bed_height = g.depth();
    h.vertical_axis_label = "z (m)";
    h.bed_height_px = std::max(120, int(860.0 * g.depth() / g.width()));
    h.blocked_plate.clear();
    const std::string at_row = fmt::format("  (horizontal slice at y = {:.4g} m)", (row + 0.5) * g.dy);
    h.title = title + "  voidage" + at_row;
    render_cell_field_png(dir_ / "pictures" / fmt::format("voidage_xz_{:05}.png", k), h, g.nx, g.nz, horizontal(eps));
    h.title = title + "  gas temperature (K)" + at_row;
    h.value_label = "gas temperature (K)";
    h.colour_map = ColourMap::kJet;
    h.value_min = h.value_max = kAutoRange;
    render_cell_field_png(dir_ / "pictures" / fmt::format("gas_T_xz_{:05}.png", k), h, g.nx, g.nz, horizontal(t_gas));
}

// snapshots/agglomerates_<k>.csv: every agglomerate now, heaviest first (the clusters of the row at this
// time, or found now when no row fell on it).
void RunOutputs::write_agglomerates(const Simulation& sim, int k) {
    const double t = sim.time();
    if (agglomerates_time_ != t) {
        agglomerates_.update(t, bond_graph(sim), cluster_particles(sim.particles()));
        agglomerates_time_ = t;
    }
    // a 3-D slab's agglomerates also have a z and an extent through the depth (columns z, z_min, z_max)
    const bool slab = sim.particles().dimension == 3;
    std::string csv = slab ? "t,rank,id,particles,mass,x,y,z,x_min,x_max,y_min,y_max,z_min,z_max,spans_width,formed\n"
                           : "t,rank,id,particles,mass,x,y,x_min,x_max,y_min,y_max,spans_width,formed\n";
    int rank = 0;
    for (const Agglomerate& a : agglomerates_.clusters())
        csv += slab ? fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, ++rank, a.id, a.particles,
                                  a.mass, a.x, a.y, a.z, a.x_min, a.x_max, a.y_min, a.y_max, a.z_min, a.z_max,
                                  a.spans_width ? 1 : 0, a.formed)
                    : fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, ++rank, a.id, a.particles, a.mass,
                                  a.x, a.y, a.x_min, a.x_max, a.y_min, a.y_max, a.spans_width ? 1 : 0, a.formed);
    write_file_atomic(dir_ / "snapshots" / fmt::format("agglomerates_{:05}.csv", k), csv);
}

namespace {
void write_entries(StateWriter& w, const std::vector<std::pair<double, std::string>>& e) {
    w.u64(e.size());
    for (const auto& [t, f] : e) {
        w.f64(t);
        w.text(f);
    }
}
void read_entries(StateReader& r, std::vector<std::pair<double, std::string>>& e, PvdCollection& pvd) {
    const std::uint64_t n = r.u64();
    if (n > r.remaining()) r.fail("too many snapshot entries");
    e.clear();
    pvd = PvdCollection();
    for (std::uint64_t k = 0; k < n; ++k) {
        const double t = r.f64();
        std::string f = r.text();
        pvd.add(t, f);
        e.emplace_back(t, std::move(f));
    }
}
}  // namespace

void RunOutputs::save_state(StateWriter& w) const {
    w.tag("OUTS");
    tracers_.save_state(w);
    hot_.save_state(w);
    w.f64(last_row_time_);
    w.boolean(first_row_);
    histogram_.save_state(w);
    profiles_.save_state(w);
    solid_velocity_.save_state(w);
    cell_temperature_.save_state(w);
    w.f64(last_p999_);
    w.f64(last_interior_.temperature);
    w.f64(last_interior_.x);
    w.f64(last_interior_.y);
    w.i32(last_interior_.id);
    write_entries(w, pvd_particle_entries_);
    write_entries(w, pvd_grid_entries_);
    w.i32(snapshot_index_);
    w.f64(last_m_);
    agglomerates_.save_state(w);
    w.f64(agglomerates_time_);
    defluidization_.save_state(w);
    if (sizes_vary_) w.vec(size_edges_);
}

void RunOutputs::load_state(StateReader& r) {
    r.expect_tag("OUTS");
    tracers_.load_state(r);
    hot_.load_state(r);
    last_row_time_ = r.f64();
    first_row_ = r.boolean();
    histogram_.load_state(r);
    profiles_.load_state(r);
    solid_velocity_.load_state(r);
    cell_temperature_.load_state(r);
    last_p999_ = r.f64();
    last_interior_.temperature = r.f64();
    last_interior_.x = r.f64();
    last_interior_.y = r.f64();
    last_interior_.id = r.i32();
    read_entries(r, pvd_particle_entries_, pvd_particles_);
    read_entries(r, pvd_grid_entries_, pvd_grid_);
    snapshot_index_ = r.i32();
    last_m_ = r.f64();
    agglomerates_.load_state(r);
    agglomerates_time_ = r.f64();
    defluidization_.load_state(r);
    if (sizes_vary_) {
        r.vec_exact(size_edges_, std::size_t(kSizeClasses) + 1, "the size classes' edges");
    }
}

namespace {
// Reads numeric columns back from the run's own CSV (for the end-of-run plots).
std::vector<std::vector<double>> read_columns(const fs::path& csv, const std::vector<std::string>& names) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream ss(line);
        std::string h;
        while (std::getline(ss, h, ',')) header.push_back(h);
    }
    std::vector<int> index;
    for (const auto& n : names) {
        int found = -1;
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == n) found = int(i);
        index.push_back(found);
    }
    std::vector<std::vector<double>> out(names.size());
    while (std::getline(in, line)) {
        std::vector<double> cells;
        std::stringstream ss(line);
        std::string v;
        while (std::getline(ss, v, ',')) cells.push_back(v.empty() ? NAN : std::strtod(v.c_str(), nullptr));
        for (std::size_t k = 0; k < names.size(); ++k)
            out[k].push_back(index[k] >= 0 && std::size_t(index[k]) < cells.size() ? cells[index[k]] : NAN);
    }
    return out;
}
}  // namespace

// The end pictures of the size classes: the mass fraction by class at the first and last rows of
// size_distribution.csv, and every particle's temperature against its diameter now (dots) with the classes'
// mean and hottest.
void RunOutputs::size_pictures(const Simulation& sim) {
    const CsvTable t = read_csv_table(dir_ / "size_distribution.csv");
    const int ct = t.column("t"), clo = t.column("d_lower"), chi = t.column("d_upper"), cf = t.column("mass_fraction");
    if (t.rows.empty() || ct < 0 || clo < 0 || chi < 0 || cf < 0) return;
    std::vector<double> mid, first, last;
    const double t0 = t.rows.front()[std::size_t(ct)], t1 = t.rows.back()[std::size_t(ct)];
    for (const std::vector<double>& row : t.rows) {
        if (row[std::size_t(ct)] == t0) {
            mid.push_back(1e3 * std::sqrt(row[std::size_t(clo)] * row[std::size_t(chi)]));
            first.push_back(row[std::size_t(cf)]);
        }
        if (row[std::size_t(ct)] == t1) last.push_back(row[std::size_t(cf)]);
    }
    last.resize(mid.size(), NAN);
    LinePlotOptions o;
    o.title = fmt::format("{}  size distribution", case_.name);
    o.x_label = "diameter (mm, class centre)";
    o.y_label = "mass fraction of the class";
    const LineSeries dist[] = {{fmt::format("t = {:.3g} s", t0), mid, first}, {fmt::format("t = {:.3g} s", t1), mid, last}};
    render_line_plot_png(dir_ / "pictures" / "size_distribution.png", o, dist);
    pictures_.push_back("pictures/size_distribution.png");

    const Particles& p = sim.particles();
    diameter_mm_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) diameter_mm_[i] = 2e3 * p.radius[i];
    size_class_statistics(size_edges_, p.radius, p.mass, p.temperature, p.id, size_classes_);
    std::vector<double> class_mid, class_mean, class_max;
    for (const SizeClass& s : size_classes_) {  // the classes holding particles, joined by lines
        if (s.count == 0) continue;
        class_mid.push_back(1e3 * std::sqrt(s.lower * s.upper));
        class_mean.push_back(s.mean_temperature);
        class_max.push_back(s.max_temperature);
    }
    o.title = fmt::format("{}  particle temperature against diameter, t = {:.3g} s", case_.name, sim.time());
    o.x_label = "particle diameter (mm)";
    o.y_label = "particle temperature (K)";
    o.x_min = 0.95e3 * size_edges_.front();  // the classes' span, a margin below the smallest
    o.x_max = 1e3 * size_edges_.back();
    LineSeries scatter{"particles", diameter_mm_, p.temperature};
    scatter.markers = true;
    const LineSeries temps[] = {scatter, {"class mean", class_mid, class_mean}, {"class hottest", class_mid, class_max}};
    render_line_plot_png(dir_ / "pictures" / "temperature_by_size.png", o, temps);
    pictures_.push_back("pictures/temperature_by_size.png");
}

void RunOutputs::finish(const Simulation& sim, const fs::path& timeseries_csv) {
    const Case& c = case_;
    if (sim.has_gas()) {
        histogram_.write_csv(dir_ / "voidage_histogram.csv");
        profiles_.write_csv(dir_ / "profiles.csv");
    }
    solid_velocity_.write_csv(dir_ / "solid_velocity.csv");
    flush();
    if (!c.output.pictures) return;
    fs::create_directories(dir_ / "pictures");
    if (sizes_vary_) size_pictures(sim);
    const auto cols = read_columns(timeseries_csv, {"t", "mean_particle_temperature", "max_particle_temperature",
                                                     "mixing_sigma_over_sigma0", "mixing_sigma_over_sigmar"});
    if (sim.has_energy()) {
        LinePlotOptions o;
        o.title = fmt::format("{}  particle temperature", c.name);
        o.y_label = "temperature (K)";
        const LineSeries series[] = {{"mean particle", cols[0], cols[1]}, {"hottest particle", cols[0], cols[2]}};
        render_line_plot_png(dir_ / "pictures" / "temperature.png", o, series);
        pictures_.push_back("pictures/temperature.png");
    }
    if (c.mixing.enabled) {
        LinePlotOptions o;
        o.title = fmt::format("{}  degree of mixing (Eqs. 9-12)", c.name);
        o.y_label = "sigma / sigma_0,  sigma / sigma_r";
        o.log_y = true;
        const LineSeries series[] = {{"sigma/sigma_0 (M)", cols[0], cols[3]}, {"sigma/sigma_r", cols[0], cols[4]}};
        render_line_plot_png(dir_ / "pictures" / "mixing.png", o, series);
        pictures_.push_back("pictures/mixing.png");
    }
    if (c.sintering.enabled) {  // the history of the largest agglomerate (report.html's Lumps section)
        const auto lumps = read_columns(timeseries_csv, {"t", "largest_agglomerate_particles", "agglomerates"});
        LinePlotOptions o;
        o.title = fmt::format("{}  agglomerates", c.name);
        o.y_label = "particles, agglomerates";
        const LineSeries series[] = {{"particles of the largest", lumps[0], lumps[1]},
                                     {"agglomerates", lumps[0], lumps[2]}};
        render_line_plot_png(dir_ / "pictures" / "lumps.png", o, series);
        pictures_.push_back("pictures/lumps.png");
    }
    if (sim.has_gas() && histogram_.cells_counted() > 0) {  // Fig. 4: the frequency of each voidage bin
        const std::vector<double> frequency = histogram_.frequencies();
        std::vector<double> centre(frequency.size());
        for (std::size_t k = 0; k < centre.size(); ++k) centre[k] = histogram_.bin_centre(int(k));
        LinePlotOptions o;
        o.title = fmt::format("{}  voidage of the cells with eps <= 0.9 from t = {:.2f} s", c.name, c.output.average_start);
        o.x_label = "voidage (-)";
        o.y_label = "frequency (-)";
        o.x_min = 0.3;
        o.x_max = 0.9;
        const LineSeries series[] = {{"frequency", centre, frequency}};
        render_line_plot_png(dir_ / "pictures" / "voidage_histogram.png", o, series);
        pictures_.push_back("pictures/voidage_histogram.png");
    }
    if (sim.has_gas() && sim.has_energy()) {  // Fig. 7: the vertical profiles, height up, temperature across
        const int bands = profiles_.band_count();
        const auto n_bands = std::size_t(bands);
        std::vector<double> height(n_bands), particle(n_bands), gas(n_bands);
        for (int b = 0; b < bands; ++b) {
            height[std::size_t(b)] = profiles_.band_centre(b);
            particle[std::size_t(b)] = profiles_.particle_temperature(b);
            gas[std::size_t(b)] = profiles_.gas_temperature(b);
        }
        LinePlotOptions o;
        o.title = fmt::format("{}  vertical temperature profiles from t = {:.2f} s", c.name, c.output.average_start);
        o.x_label = "temperature (K)";
        o.y_label = "height (m)";
        const LineSeries series[] = {{"particles", particle, height}, {"gas", gas, height}};
        render_line_plot_png(dir_ / "pictures" / "profiles.png", o, series);
        pictures_.push_back("pictures/profiles.png");
    }
    // Time-averaged solid velocity vectors (Fig. 9): blue up, red down.
    if (solid_velocity_.samples() > 0) {
        const StaggeredGrid& g = solid_velocity_.grid();
        std::vector<double> vx(g.cell_count()), vy(g.cell_count());
        for (std::size_t k = 0; k < g.cell_count(); ++k) {
            vx[k] = solid_velocity_.solid_vx(int(k));
            vy[k] = solid_velocity_.solid_vy(int(k));
            if (!std::isfinite(vx[k])) vx[k] = vy[k] = 0.0;
        }
        BedPictureOptions o;
        o.bed_width = c.bed.width;
        o.bed_height = c.bed.height;
        o.title = fmt::format("{}  mean solid velocity from t = {:.2f} s", c.name, c.output.average_start);
        CellVectors v{g.nx, g.ny, vx, vy, 0.0};
        render_vectors_png(dir_ / "pictures" / "solid_velocity.png", o, v);
        pictures_.push_back("pictures/solid_velocity.png");
    }
}

}  // namespace hotbed
