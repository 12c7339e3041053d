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

std::vector<std::string> RunOutputs::columns() {
    return {"mixing_sigma_over_sigma0", "mixing_sigma_over_sigmar", "particles_above_softening",
            "fraction_above_softening", "longest_time_above_softening", "bubble_count", "mean_bubble_diameter",
            // the gas of the bubbles (eps > 0.8) and of the emulsion (eps < 0.6), below the surface and in the
            // lowest kLowBandHeight (analysis/bubbles.hpp; Figs. 5-6)
            "bubble_gas_temperature", "emulsion_gas_temperature", "bubble_gas_temperature_low",
            "emulsion_gas_temperature_low",
            // robust hot-spot measures (analysis/hot_spot_measures.hpp)
            "p999_particle_temperature", "hottest_cell_mean_temperature", "hottest_cell_x", "hottest_cell_y",
            "hottest_interior_particle_temperature", "hottest_interior_particle_x", "hottest_interior_particle_y",
            // sintering (dem/sintering.hpp)
            "bonds", "agglomerates", "largest_agglomerate_particles", "largest_agglomerate_mass",
            "largest_agglomerate_x", "largest_agglomerate_y", "largest_agglomerate_formed", "spanning_agglomerates",
            // defluidization (analysis/defluidization.hpp)
            "pressure_drop_over_weight", "defluidized"};
}

namespace {
BondGraph bond_graph(const Simulation& sim) {
    return {sim.dem().pair_row_starts(), sim.dem().pair_partners(), sim.dem().necks()};
}
ClusterParticles cluster_particles(const Particles& p) { return {p.mass, p.x, p.y, p.radius, p.id}; }
// The bed's weight less buoyancy per distributor area, Pa: sum of (m_i - rho_g V_i) g over width x depth.
double buoyant_weight(const Simulation& sim) {
    const Case& c = sim.config();
    const Particles& p = sim.particles();
    double w = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        w += p.mass[i] - c.gas.density * (4.0 / 3.0) * kPi * p.radius[i] * p.radius[i] * p.radius[i];
    return w * kGravity / (c.bed.width * slab_depth(c));
}
}  // namespace

void RunOutputs::sample_row(const Simulation& sim, double bed_height, double pressure_drop, std::vector<double>& row) {
    const Particles& p = sim.particles();
    const double t = sim.time();
    // Degree of mixing (Eqs. 9-12): tracers tagged once, by persistent id, at mixing.start_time.
    double m = NAN, m_r = NAN;
    if (case_.mixing.enabled && t >= case_.mixing.start_time - 0.5 * sim.dt()) {
        if (!tracers_.tagged()) tracers_.tag_below(p.id, p.y, case_.mixing.tracer_height);
        const MixingResult r = mixing_.evaluate(p.x, p.y, tracers_.flags(p.id));
        m = r.m;
        m_r = r.sigma_over_sigma_r;
        last_m_ = m;
    }
    // Hot spots
    const double since = first_row_ ? 0.0 : t - last_row_time_;
    first_row_ = false;
    last_row_time_ = t;
    const HotSpotState& h = hot_.update(t, since, p.temperature, p.id, p.x, p.y, case_.reaction.softening_temperature);
    row.insert(row.end(), {m, m_r, double(h.above_count), h.above_fraction, h.longest_time_above});
    BubbleStatistics b;
    if (sim.has_gas()) b = bubbles_.find(sim.gas().voidage, bed_height);
    row.insert(row.end(), {double(b.count), b.mean_diameter});
    PhaseGasTemperatures g{NAN, NAN, NAN, NAN};
    if (sim.has_gas())
        g = phase_gas_temperatures(sim.grid(), sim.gas().voidage, sim.gas_temperature(), bed_height, kLowBandHeight);
    row.insert(row.end(), {g.bubble, g.emulsion, g.bubble_low, g.emulsion_low});
    // Robust hot-spot measures: the 99.9th percentile, the hottest sampling cell (time-averaged from
    // output.average_start), the hottest particle touching no wall.
    last_p999_ = quantile(p.temperature, 0.999, quantile_scratch_);
    cell_temperature_.sample(t, p.x, p.y, p.temperature);
    const HottestCell cell = cell_temperature_.hottest();
    last_interior_ = hottest_interior_particle(p.temperature, p.id, p.x, p.y, p.radius, case_.bed.width, case_.bed.height);
    row.insert(row.end(), {last_p999_, cell.temperature, cell.x, cell.y, last_interior_.temperature, last_interior_.x,
                           last_interior_.y});
    // Sintering: the bonded clusters (zeros without sintering; the largest's place and birth NaN without one)
    const AgglomerateStatistics& ag = agglomerates_.update(t, bond_graph(sim), cluster_particles(p));
    agglomerates_time_ = t;
    const bool any = ag.agglomerates > 0;
    row.insert(row.end(), {double(ag.bonds), double(ag.agglomerates), double(ag.largest_particles), ag.largest_mass,
                           any ? ag.largest.x : NAN, any ? ag.largest.y : NAN, any ? ag.largest.formed : NAN,
                           double(ag.spanning)});
    // Defluidization: the pressure drop against the buoyant weight, or a spanning agglomerate (with gas)
    double ratio = NAN, flag = 0.0;
    if (sim.has_gas()) {
        const double weight = buoyant_weight(sim);
        ratio = pressure_drop / weight;
        flag = defluidization_.update(t, pressure_drop, weight, ag.spanning > 0).now ? 1.0 : 0.0;
    }
    row.insert(row.end(), {ratio, flag});
    // Time averages
    if (sim.has_gas()) {
        histogram_.sample(t, sim.gas().voidage);
        profiles_.sample(t, p.y, p.temperature, sim.gas_temperature());
    }
    solid_velocity_.sample(t, p.x, p.y, p.vx, p.vy,
                           sim.has_gas() ? std::span<const double>(sim.gas().voidage) : std::span<const double>());
    if (sizes_vary_) sample_sizes(sim);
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
            cell_vx_.resize(g.cell_count());
            cell_vy_.resize(g.cell_count());
            cell_centre_velocity(g, sim.gas().ux, sim.gas().uy, cell_vx_, cell_vy_);
            VtrGridFields vg;
            vg.grid = g;
            vg.cell_scalars = {{"voidage", sim.gas().voidage}, {"pressure", sim.gas().pressure},
                               {"gas_temperature", sim.gas_temperature()}};
            vg.cell_vectors = {{"gas_velocity", cell_vx_, cell_vy_}};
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
        }
    }
}

// snapshots/agglomerates_<k>.csv: every agglomerate now, heaviest first (the clusters of the row at this
// time, or found now when no row fell on it).
void RunOutputs::write_agglomerates(const Simulation& sim, int k) {
    const double t = sim.time();
    if (agglomerates_time_ != t) {
        agglomerates_.update(t, bond_graph(sim), cluster_particles(sim.particles()));
        agglomerates_time_ = t;
    }
    std::string csv = "t,rank,id,particles,mass,x,y,x_min,x_max,y_min,y_max,spans_width,formed\n";
    int rank = 0;
    for (const Agglomerate& a : agglomerates_.clusters())
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, ++rank, a.id, a.particles, a.mass, a.x, a.y,
                           a.x_min, a.x_max, a.y_min, a.y_max, a.spans_width ? 1 : 0, a.formed);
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
