#include "hotbed/run.hpp"

#include "hotbed/dem/population.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <ostream>

#include "hotbed/analysis/umf_estimate.hpp"
#include "hotbed/setup/case_checks.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/dem/size_distribution.hpp"
#include "hotbed/coupling/umf.hpp"
#include "hotbed/gas/distributor.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/io/checkpoint.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/io/report_html.hpp"
#include "hotbed/run_outputs.hpp"
#include "hotbed/simulation.hpp"
#include "hotbed/setup/time_step.hpp"

namespace hotbed {

namespace {
// Peak resident set of this process so far (getrusage reports KiB on Linux), bytes.
long long peak_resident_bytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return (long long)usage.ru_maxrss * 1024;
}
}  // namespace

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void prepare_out_dir(const fs::path& dir, bool force) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("cannot create the output directory {}: {}", dir.string(), ec.message()));
    if (!force && (fs::exists(dir / "summary.json") || fs::exists(dir / "timeseries.csv")))
        throw Error(fmt::format("{} already holds a run (summary.json / timeseries.csv); choose another --out or "
                                "pass --force to overwrite it",
                                dir.string()));
}

}  // namespace

std::string clock_text(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const long s = std::lround(seconds);
    if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
    if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
    return fmt::format("{}s", s);
}

// The population's cut (dem/population.hpp): what the minimum diameter leaves out.
std::string population_line(const Case& c) {
    const PopulationLaw law = population_law(c);
    const PopulationSample s = draw_population(law, c.particles.count, c.random.seed);
    // the bed's heat release at the particles' initial temperature, and the inlet gas temperature whose gas
    // carries it away with the outlet at that temperature (the design of Eq. (6) the other way round)
    double active = 0;
    for (std::size_t k = 0; k < s.age.size(); ++k)
        active += s.catalyst_mass[k] * catalyst_activity(law.growth.deactivation_rate, s.age[k]);
    const double heat = law.rate_factor * active * c.reaction.heat_of_polymerization;
    const double gas_flow = c.gas.enabled ? plate_flow(c, mean_superficial_velocity(c, case_wen_yu_umf(c))) : 0.0;
    const double inlet = c.particles.initial_temperature - heat / (c.gas.density * c.gas.specific_heat * gas_flow);
    // the catalyst feed that holds this bed at steady state, and the bed's mass (dem/population.hpp)
    const PopulationFeed f = population_feed(law, s);
    const std::string fed = c.feed.enabled ? fmt::format(" (feed.rate = {} per second: {:.3g} % of it)", c.feed.rate,
                                                         100.0 * c.feed.rate / f.particles_per_second)
                                           : std::string();
    return fmt::format("population         {} of tau {:.5g} s, grains {:.4g} m (gsd {}), cut at {:.4g} m: {} draws for {} "
                       "particles; the cut leaves out {:.3g} % of the catalyst and {:.3g} % of the heat release; the bed "
                       "releases {:.4g} W at {} K (active catalyst {:.4g} kg), which an inlet gas at {:.2f} K carries "
                       "away at that outlet temperature; bed mass {:.5g} kg (catalyst + polymer), held at steady state by "
                       "a feed of {:.4g} grains per second (draws / tau; {:.4g} kg/s of catalyst){}",
                       c.population.residence, c.population.residence_time, c.population.grain_diameter,
                       c.population.grain_gsd, c.population.min_diameter, s.drawn, c.particles.count,
                       100.0 * s.catalyst_cut_fraction, 100.0 * s.heat_cut_fraction, heat,
                       c.particles.initial_temperature, active, inlet, f.bed_mass, f.particles_per_second,
                       f.catalyst_per_second, fed);
}

std::string describe_case(const Case& c) {
    SizeSummary sizes = size_summary(c);
    if (c.population.enabled) {  // the population's particles hold their catalyst (growth.catalyst_density) too
        const PopulationLaw law = population_law(c);
        sizes.bed_mass = population_feed(law, draw_population(law, c.particles.count, c.random.seed)).bed_mass;
    }
    const bool mono = c.particles.size_distribution == "mono" && !c.population.enabled;
    const double m = smallest_particle_mass(c);  // the smallest pair has the shortest contact
    const double dt = time_step(c);
    const double t_c = collision_time(c);
    const double t_pair = contact_duration(c.particles.restitution, 0.5 * m, time_step_stiffness(c));
    const LatticeFit fit = fit_lattice(c);
    std::string s;
    s += fmt::format("case {} ({})\n", c.name, c.source);
    if (c.bed.shape == "cylinder")
        s += fmt::format("  bed                a vertical cylinder {} m across, {} m tall\n", c.bed.width, c.bed.height);
    else
        s += fmt::format("  bed                {} m x {} m, {} {} m\n", c.bed.width, c.bed.height,
                         c.bed.dimension == 3 ? "a 3-D slab" : "2-D, voidage depth", slab_depth(c));
    std::string law_keys;  // the chosen normal law's keys and values
    with_normal_law(c.contact.normal, [&]<class Law>() {
        for (const NormalLawKey& k : Law::kKeys)
            law_keys += fmt::format("{}{} {:.4g}{}", law_keys.empty() ? "" : ", ", k.key, k.value(c),
                                    k.unit.empty() ? "" : fmt::format(" {}", k.unit));
    });
    s += fmt::format("  contact model      {} normal part ({}), Coulomb tangential part (mu {} / wall {}){}\n",
                     normal_law_name(c.contact.normal), law_keys,
                     c.particles.friction, c.particles.wall_friction,
                     c.contact.rolling_friction > 0 || c.contact.wall_rolling_friction > 0
                         ? fmt::format(", rolling resistance (mu_r {} / wall {})", c.contact.rolling_friction,
                                       c.contact.wall_rolling_friction)
                         : std::string());
    if (mono)
        s += fmt::format("  particles          {} of {} m, {} kg/m3, mass {:.5g} kg\n", c.particles.count,
                         c.particles.diameter, c.particles.density, m);
    else
        s += fmt::format("  particles          {}, {} kg/m3, mass {:.5g} to {:.5g} kg\n", c.particles.count,
                         c.particles.density, m, sphere_mass(sizes.largest, c.particles.density));
    s += fmt::format("  sizes              {}{}: {} particles, d_min {:.5g} m, d_max {:.5g} m, number mean {:.5g} m, "
                     "Sauter mean {:.5g} m; bed mass {:.5g} kg\n",
                     c.population.enabled ? "population" : c.particles.size_distribution,
                     mono || c.population.enabled ? "" : " by " + c.particles.fraction_basis, sizes.count,
                     sizes.smallest, sizes.largest, sizes.number_mean, sizes.sauter_mean, sizes.bed_mass);
    s += fmt::format("  time step          {:.5g} s ({}; Eq. (8) gives {:.5g} s)\n", dt,
                     c.time.step ? "time.step" : fmt::format("{} x Eq. (8)", c.time.step_fraction), eq8_time_step(c));
    s += fmt::format("  collision time     pi sqrt(m/(2k)) = {:.5g} s{}: {:.2f} steps per collision\n", t_c,
                     with_normal_law(c.contact.normal, [&]<class Law>() -> std::string {
                         if (Law::kStiffnessNote.empty()) return "";
                         return fmt::format(" (k = {:.4g} N/m at {} m/s: {})", time_step_stiffness(c),
                                            c.contact.impact_velocity, Law::kStiffnessNote);
                     }),
                     t_c / dt);
    s += fmt::format("  damped contact     {:.5g} s: {:.2f} steps per contact\n", t_pair, t_pair / dt);
    s += fmt::format("  initial lattice    {} columns x {} rows{}, up to {:.4g} m\n", fit.columns, fit.rows,
                     c.bed.dimension == 3 ? fmt::format(" x {} layers", fit.layers) : "", fit.fill_height);
    s += fmt::format("  steps to the end   {} ({} s)\n", std::llround(std::ceil(c.time.end / dt)), c.time.end);
    if (c.gas.enabled) {
        const StaggeredGrid grid = StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, slab_depth(c));
        if (c.grid.nz > 1)
            s += fmt::format("  gas grid           {} x {} x {} cells of {:.4g} x {:.4g} x {:.4g} m (the gas through the "
                             "depth, hypre's pressure solve), gas every {} particle step(s)\n",
                             c.grid.nx, c.grid.ny, c.grid.nz, grid.dx, grid.dy, slab_depth(c) / c.grid.nz,
                             c.gas.step_interval);
        else
            s += fmt::format("  gas grid           {} x {} cells of {:.4g} x {:.4g} m, gas every {} particle step(s)\n",
                             c.grid.nx, c.grid.ny, grid.dx, grid.dy, c.gas.step_interval);
        s += fmt::format("  u_mf (Wen-Yu)      {:.4g} m/s\n", case_wen_yu_umf(c));
        const std::string plate =
            c.grid.nz > 1 ? describe_distributor(c, StaggeredGrid3d::over_bed(c.grid.nx, c.grid.ny, c.grid.nz, c.bed.width,
                                                                              c.bed.height, slab_depth(c)),
                                                 case_wen_yu_umf(c))
                          : describe_distributor(c, grid, case_wen_yu_umf(c));
        s += fmt::format("  distributor        {}\n", plate);
        s += fmt::format("  bed weight         {:.4g} Pa per distributor area, {:.4g} Pa less buoyancy\n",
                         sizes.bed_mass * kGravity / plate_area(c),
                         sizes.bed_mass * (1 - c.gas.density / c.particles.density) * kGravity /
                             plate_area(c));
    }
    if (c.population.enabled) s += "  " + population_line(c) + "\n";
    if (c.sintering.enabled) {
        const SinteringModel sm = sintering_model_for(c);
        const double a = 0.5 * c.particles.diameter, t_neck = 0.01 * 2.0 * sm.reference_viscosity * a / (3.0 * sm.surface_tension);
        s += fmt::format("  sintering          above {} K; necks grow in contacts older than {:.4g} s; at {} K (eta {:.4g} Pa s) "
                         "x/a = 0.1 after {:.4g} s for a = {:.4g} m, holding {:.4g} N; bonds hold to a gap of {:.4g} m\n",
                         sm.softening_temperature, sm.enduring_time, sm.reference_temperature, sm.reference_viscosity,
                         t_neck, a, bridge_force_limit(sm, 0.01 * a * a), sm.bridge_length);
    }
    return s;
}

namespace {
// Keys a restart may change: the end time and the output settings.
bool restart_may_change(std::string_view key) { return key == "time.end" || key.substr(0, 7) == "output."; }

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw Error(fmt::format("cannot read {}", p.string()));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Steps of the simulated time between two events every `interval` s (0 = never).
std::int64_t steps_per(double interval, double dt) {
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : std::int64_t(0);
}

// What the run accumulates from t = 0 on, carried over a restart by the checkpoint (CheckpointRun).
struct RunTotals {
    long long linear_iterations = 0, gas_solves = 0;  // the pressure correction's
    double max_residual = 0, max_imbalance = 0;
    double peak_temperature = 0, peak_time = 0;  // the hottest particle ever, K, and when, s
    double worst_overlap = 0;
};

// One run of a case (run_case): its steps, in the order they happen, are the members below run().
class CaseRun {
public:
    CaseRun(const Case& c, const RunOptions& options, std::ostream& log)
        : c_(c),
          options_(options),
          log_(log),
          tty_(::isatty(STDERR_FILENO) == 1),
          progress_every_(tty_ ? c.output.progress_interval : std::max(10.0, c.output.progress_interval)) {}
    RunResult run();

private:
    const CheckpointRun& before() const { return restart_.run; }  // zeros without a restart
    void announce();
    void open_restart();
    void build_simulation();
    void open_time_series();
    void record_row();
    void warn_feed_backlog();
    template <class F>
    void timed(F&& f) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        output_seconds_ += seconds_since(t0);
    }
    void progress(bool final) const;
    void check_settling();
    bool step_once(std::int64_t s);
    void fail(std::string failure);
    Checkpoint checkpoint_now() const;
    void write_regular_checkpoint();
    void finish();
    void add_run_figures(JsonObject& j, const BedObservations& end) const;
    void add_gas_and_reaction(JsonObject& j, const BedObservations& end) const;
    void add_observers(JsonObject& j) const;
    void write_summary();
    void print_end();

    const Case& c_;
    const RunOptions& options_;
    std::ostream& log_;
    const bool tty_;
    const double progress_every_;
    std::string case_text_;  // the resolved case (time.step filled in)
    double resolved_step_ = 0;
    Checkpoint restart_;  // empty without a restart
    std::string restart_path_;
    std::chrono::steady_clock::time_point wall0_, run0_;  // the start of the set-up, of the stepping
    std::unique_ptr<Simulation> sim_;
    double setup_seconds_ = 0, output_seconds_ = 0, run_seconds_ = 0;
    std::optional<RunOutputs> outputs_;
    std::optional<TimeSeriesFile> series_;
    std::vector<double> row_;
    bool feed_warned_ = false;
    RunTotals totals_;
    std::int64_t gas_steps_seen_ = 0;
    std::int64_t steps_per_snapshot_ = 0, steps_per_checkpoint_ = 0, steps_per_row_ = 1;
    std::int64_t total_steps_ = 0, first_step_ = 0;
    double first_particle_steps_ = 0, t_start_ = 0, next_progress_ = 0;
    std::int64_t last_checkpoint_step_ = -1;
    std::string last_checkpoint_;
    RunResult result_;
};

// The case's warnings (and a population's cut), before anything runs.
void CaseRun::announce() {
    const std::vector<std::string> warnings = check_case_physics(c_);
    for (const auto& w : warnings) log_ << "warning: " << w << "\n";
    if (c_.population.enabled && !options_.quiet) log_ << population_line(c_) << "\n";
    log_.flush();  // before the settling's progress lines on stderr, also when stdout is a pipe
    Case resolved = c_;
    resolved.time.step = time_step(c_);
    resolved_step_ = resolved.time.step.value();
    case_text_ = resolved_case_toml(resolved);
}

// A restart: the checkpoint (the newest valid one of the run directory, or the one named), checked
// against the case.
void CaseRun::open_restart() {
    if (options_.restart_from.empty()) {
        FoundCheckpoint found = find_restart_checkpoint(options_.out_dir);
        for (const auto& r : found.refused) log_ << "warning: checkpoint refused: " << r << "; trying an older one\n";
        restart_ = std::move(found.checkpoint);
        restart_path_ = found.path.string();
    } else {
        restart_ = read_checkpoint(options_.restart_from);
        restart_path_ = options_.restart_from.string();
    }
    const std::vector<std::string> keys = differing_case_keys(restart_.case_text, case_text_, restart_may_change);
    if (!keys.empty()) {
        std::string list;
        for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
        throw Error(fmt::format("cannot restart from {}: the case differs from the checkpoint's in {} (a restart "
                                "may change only time.end and output.*)",
                                restart_path_, list));
    }
    if (!(c_.time.end > restart_.run.time + 0.5 * resolved_step_))
        throw Error(fmt::format("cannot restart from {}: time.end = {} s is not after the checkpoint's time {} s; "
                                "pass a later --set time.end=...",
                                restart_path_, c_.time.end, restart_.run.time));
    std::error_code ec;
    fs::create_directories(options_.out_dir, ec);
    log_ << fmt::format("restarting from {} (t = {:.6g} s, step {})\n", restart_path_, restart_.run.time,
                        restart_.run.step);
}

// The Simulation, fresh (with a progress line while the bed settles before t = 0: a large slab takes
// minutes) or from the checkpoint.
void CaseRun::build_simulation() {
    wall0_ = std::chrono::steady_clock::now();
    double next_settling_line = progress_every_;
    bool settling_shown = false;
    auto settling = [&](double t, double total) {
        if (options_.quiet) return;
        const double wall = seconds_since(wall0_);
        if (wall < next_settling_line) return;
        next_settling_line += progress_every_;
        settling_shown = true;
        const std::string line = fmt::format("settling (no gas) {:.4f} / {:.4g} s before t = 0 | wall {} | {} left", t,
                                             total, clock_text(wall), clock_text(wall * std::max(0.0, total - t) / t));
        if (tty_) std::fprintf(stderr, "\r%-100s", line.c_str());
        else std::fprintf(stderr, "%s\n", line.c_str());
        std::fflush(stderr);
    };
    sim_ = options_.restart ? Simulation::from_state(c_, options_.threads, restart_.simulation, restart_path_)
                            : std::make_unique<Simulation>(c_, options_.threads, settling);
    if (settling_shown && tty_) std::fprintf(stderr, "\n");
    for (const auto& w : sim_->setup_warnings()) log_ << "warning: " << w << "\n";
    if (options_.restart && before().stage_seconds.size() == std::size_t(kStageCount)) {
        StageProfile earlier;
        std::copy(before().stage_seconds.begin(), before().stage_seconds.end(), earlier.seconds.begin());
        sim_->add_profile(earlier);
    }
    setup_seconds_ = seconds_since(wall0_);
}

// The observers and timeseries.csv (its columns: time_series_columns()); on a restart, their state and the
// file's rows up to the checkpoint.
void CaseRun::open_time_series() {
    outputs_.emplace(*sim_, options_.out_dir);
    series_.emplace(options_.out_dir / "timeseries.csv", time_series_header(*sim_));
    if (!options_.restart) return;
    StateReader r(restart_.outputs, restart_path_);
    outputs_->load_state(r);
    if (!r.at_end()) r.fail("data after the output state");
    const fs::path csv = options_.out_dir / "timeseries.csv";
    if (!fs::exists(csv))
        throw Error(fmt::format("cannot restart: {} is missing (the rows before the checkpoint)", csv.string()));
    const double last = series_->resume(read_text(csv), sim_->time());
    if (!(last == outputs_->last_row_time()))
        throw Error(fmt::format("cannot restart: {} ends at t = {} s, but the checkpoint's last row is at t = {} "
                                "s (rows would be missing)",
                                csv.string(), last, outputs_->last_row_time()));
    outputs_->resume_size_distribution(sim_->time());
}

// One row of the time series: the observations, the observers, the columns of the table.
void CaseRun::record_row() {
    const Simulation& sim = *sim_;
    const BedObservations o = sim.observe();
    if (o.max_particle_temperature > totals_.peak_temperature)
        totals_.peak_temperature = o.max_particle_temperature, totals_.peak_time = sim.time();
    const RowAnalysis& analysis = outputs_->sample_row(sim, o);
    time_series_row(RowValues{sim, o, analysis}, row_);
    if (column_present(ColumnWhen::kFeed, sim)) warn_feed_backlog();
    series_->append(row_);
}

// A feed that falls behind: said once, when it owes more than 10 particles and a tenth of what it gave.
void CaseRun::warn_feed_backlog() {
    const double backlog = sim_->feed_backlog();
    if (feed_warned_ || !(backlog > std::max(10.0, 0.1 * sim_->exchange_totals().fed))) return;
    feed_warned_ = true;
    log_ << fmt::format("warning: at t = {:.6g} s the feed owes {:.0f} particles it found no free place "
                        "for ({:.0f} fed so far, feed.rate = {} per second): the feed disc (feed.position, "
                        "feed.spread = {} m) is full or outside the bed; the time series' feed_backlog "
                        "column follows it\n",
                        sim_->time(), backlog, sim_->exchange_totals().fed, c_.feed.rate, c_.feed.spread);
    log_.flush();
}

void CaseRun::progress(bool final) const {
    if (options_.quiet) return;
    const double wall = seconds_since(run0_);
    const double t = sim_->time();
    const double rate = wall > 0 ? (t - t_start_) / wall * 3600.0 : 0.0;  // simulated seconds per wall hour
    const double eta = final ? 0.0 : t > t_start_ ? wall * std::max(0.0, c_.time.end - t) / (t - t_start_) : NAN;
    const std::string line = fmt::format("t = {:.4f} / {:.4g} s | wall {} | {:.3g} sim-s per wall-hour | {} left",
                                         t, c_.time.end, clock_text(wall), rate, clock_text(eta));
    if (tty_) std::fprintf(stderr, "\r%-100s%s", line.c_str(), final ? "\n" : "");
    else std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
}

void CaseRun::fail(std::string failure) {
    result_.ok = false;
    result_.failure = std::move(failure);
}

// The settling before t = 0 runs unchecked: a blow-up there (a non-finite state, a particle out of the
// bed, an overlap beyond a particle radius or the run's limit if that is looser, more kinetic energy than
// the placed bed could release) stops the run at t = 0; the run's own overlap limit applies from its
// first step on.
void CaseRun::check_settling() {
    std::string problem = sim_->health_problem(std::max(options_.max_overlap_ratio, 0.5));
    if (problem.empty()) problem = sim_->settling_problem();
    if (!problem.empty())
        fail(fmt::format("after the gas-free settling before t = 0 (initial.settle_time = {} s): {}",
                         c_.initial.settle_time, problem));
}

// Step s of the run, the guards after it (the gas solve's figures, the overlap, the bed's health) and what
// falls due at it (row, snapshot, checkpoint, progress line); false when the run failed.
bool CaseRun::step_once(std::int64_t s) {
    Simulation& sim = *sim_;
    try {
        sim.step();
    } catch (const Error& e) {
        fail(fmt::format("{} (at t = {:.6g} s, step {})", e.what(), sim.time(), sim.steps()));
        return false;
    }
    if (sim.has_gas()) {
        const GasStepReport& g = sim.last_gas_report();
        totals_.max_imbalance = std::max(totals_.max_imbalance, std::fabs(g.relative_mass_imbalance));
        if (sim.gas_steps() != gas_steps_seen_) {
            gas_steps_seen_ = sim.gas_steps();
            totals_.linear_iterations += g.linear_iterations;
            ++totals_.gas_solves;
            totals_.max_residual = std::max(totals_.max_residual, g.continuity_residual);
        }
    }
    totals_.worst_overlap = std::max(totals_.worst_overlap, sim.dem().stats().max_overlap_ratio);
    const bool row_due = s % steps_per_row_ == 0 || s == total_steps_;
    if (row_due || sim.dem().stats().max_overlap_ratio > options_.max_overlap_ratio || s % 200 == 0) {
        std::string problem = sim.health_problem(options_.max_overlap_ratio);
        if (!problem.empty()) {
            fail(std::move(problem));
            return false;
        }
    }
    if (row_due) timed([&] { record_row(); });
    if (steps_per_snapshot_ && s % steps_per_snapshot_ == 0) timed([&] { outputs_->snapshot(sim); });
    if (steps_per_checkpoint_ && s % steps_per_checkpoint_ == 0) write_regular_checkpoint();
    if (seconds_since(run0_) >= next_progress_) {
        progress(false);
        next_progress_ += progress_every_;
    }
    return true;
}

// The checkpoint of the state now (after a completed step, its row and snapshot).
Checkpoint CaseRun::checkpoint_now() const {
    Checkpoint k;
    k.case_text = case_text_;
    CheckpointRun& r = k.run;
    r.step = sim_->steps();
    r.time = sim_->time();
    r.peak_temperature = totals_.peak_temperature;
    r.peak_time = totals_.peak_time;
    r.max_imbalance = totals_.max_imbalance;
    r.worst_overlap = totals_.worst_overlap;
    r.wall_seconds = before().wall_seconds + seconds_since(wall0_);
    r.setup_seconds = before().setup_seconds + setup_seconds_;
    r.stepping_seconds = before().stepping_seconds + seconds_since(run0_);
    r.output_seconds = before().output_seconds + output_seconds_;
    r.stage_seconds.assign(sim_->profile().seconds.begin(), sim_->profile().seconds.end());
    r.restarts = before().restarts + (options_.restart ? 1 : 0);
    r.linear_iterations = totals_.linear_iterations;
    r.gas_solves = totals_.gas_solves;
    r.max_residual = totals_.max_residual;
    StateWriter ws;
    sim_->save_state(ws);
    k.simulation = ws.take();
    StateWriter wo;
    outputs_->save_state(wo);
    k.outputs = wo.take();
    return k;
}

void CaseRun::write_regular_checkpoint() {
    timed([&] {
        series_->flush();  // the rows up to the checkpoint are on disk before it
        outputs_->flush();
        last_checkpoint_ = write_checkpoint(options_.out_dir, checkpoint_now(), c_.output.checkpoints_kept).string();
    });
    last_checkpoint_step_ = sim_->steps();
}

// After the last step: the last checkpoint (or the rescue one of a failed run), the progress line's end,
// the time series and the end-of-run files of the observers.
void CaseRun::finish() {
    if (result_.ok && steps_per_checkpoint_ && last_checkpoint_step_ != sim_->steps()) write_regular_checkpoint();
    if (!result_.ok) {
        // Keep the state that went wrong, for a look at it (hotbed never restarts from a rescue by itself).
        try {
            const fs::path rescue = write_rescue_checkpoint(options_.out_dir, checkpoint_now());
            result_.failure += fmt::format("; the state at the failure is in the rescue checkpoint {}", rescue.string());
        } catch (const std::exception& e) {
            result_.failure += fmt::format("; no rescue checkpoint could be written: {}", e.what());
        }
    }
    if (result_.ok) progress(true);
    else if (!options_.quiet && tty_) std::fprintf(stderr, "\n");
    series_->flush();
    timed([&] { outputs_->finish(*sim_, options_.out_dir / "timeseries.csv"); });
    run_seconds_ = seconds_since(run0_);
    result_.wall_seconds = seconds_since(wall0_);
    result_.steps = sim_->steps();
}

// summary.json, the run's part: status, times (all sessions together), counts, the DEM.
void CaseRun::add_run_figures(JsonObject& j, const BedObservations& end) const {
    const Simulation& sim = *sim_;
    const double wall_total = before().wall_seconds + result_.wall_seconds;
    const double stepping_total = before().stepping_seconds + run_seconds_;
    // feed and withdrawal change the count: the particle steps the run made, and the count now
    const double particle_steps = sim.particle_steps();
    j.add("case", c_.name)
        .add("status", result_.ok ? "completed" : "failed")
        .add("failure", result_.failure)
        .add("wall_seconds", wall_total)
        .add("setup_seconds", before().setup_seconds + setup_seconds_)
        .add("stepping_seconds", stepping_total)
        .add("steps", (long long)sim.steps())
        .add("simulated_time", sim.time())
        .add("time_step", sim.dt())
        .add("particles", (long long)sim.particles().size())
        .add("initial_particles", c_.particles.count)
        .add("particles_fed", (long long)sim.exchange_totals().fed)
        .add("particles_withdrawn", (long long)sim.exchange_totals().withdrawn)
        .add("threads", sim.threads())
        .add("particle_steps_per_second", stepping_total > 0 ? particle_steps / stepping_total : 0.0)
        .add("wall_seconds_per_simulated_second", sim.time() > 0 ? stepping_total / sim.time() : 0.0)
        .add("restarted_from", restart_path_)
        .add("restarts", (long long)(before().restarts + (options_.restart ? 1 : 0)))
        .add("last_checkpoint", last_checkpoint_)
        .add("neighbour_list_rebuilds", (long long)sim.dem().rebuild_count())
        .add("neighbour_pairs", (long long)sim.dem().pair_count())
        .add("peak_resident_bytes", (long long)peak_resident_bytes())
        .add("final_bed_height", end.bed_height)
        .add("final_kinetic_energy", end.kinetic_energy)
        .add("max_overlap_ratio", totals_.worst_overlap);
}

// summary.json: the gas solve, the reaction, the energy balance.
void CaseRun::add_gas_and_reaction(JsonObject& j, const BedObservations& end) const {
    const Simulation& sim = *sim_;
    const RunTotals& t = totals_;
    j.add_bool("gas", sim.has_gas())
        .add("u_mf_wen_yu", sim.wen_yu_umf())
        .add("superficial_velocity", c_.gas.enabled ? mean_superficial_velocity(c_, case_wen_yu_umf(c_)) : 0.0)
        .add("gas_steps", (long long)sim.gas_steps())
        .add("max_mass_imbalance", t.max_imbalance)
        .add("gas_linear_iterations_per_solve",
             t.gas_solves ? double(t.linear_iterations) / double(t.gas_solves) : 0.0)
        .add("gas_continuity_residual_max", t.max_residual)
        .add("final_pressure_drop", end.pressure_drop)
        .add_bool("reaction", c_.reaction.enabled)
        .add("catalyst_mass", sim.catalyst_mass())
        .add("catalyst_mass_source", sim.catalyst_mass_source())
        .add("population_catalyst_cut_fraction", sim.population_cut()[0])
        .add("population_heat_cut_fraction", sim.population_cut()[1])
        .add("population_feed_rate", c_.population.enabled ? population_feed(population_law(c_), draw_population(
                                                                 population_law(c_), c_.particles.count, c_.random.seed))
                                                                 .particles_per_second
                                                           : 0.0)
        .add("final_mean_particle_temperature", end.mean_particle_temperature)
        .add("final_max_particle_temperature", end.max_particle_temperature)
        .add("final_outlet_gas_temperature", end.outlet_gas_temperature)
        .add("peak_particle_temperature", t.peak_temperature)
        .add("peak_particle_temperature_time", t.peak_time)
        .add("energy_generated", sim.energy_totals().generated)
        .add("energy_imbalance", end.energy_imbalance)
        .add("polymer_produced", sim.energy_totals().polymer);
}

// summary.json: the observers (snapshots, mixing, hot spots, agglomerates, defluidization) and the stages.
void CaseRun::add_observers(JsonObject& j) const {
    const RunOutputs& outputs = *outputs_;
    const HottestCell hottest_cell = outputs.hottest_cell();
    j.add("output_seconds", before().output_seconds + output_seconds_)
        .add("snapshots", outputs.snapshots())
        .add("final_mixing_sigma_over_sigma0", outputs.last_mixing())
        .add("hottest_particle_id", outputs.hot_spots().hottest_id)
        .add("particles_above_softening", (long long)outputs.hot_spots().above_count)
        .add("longest_time_above_softening", outputs.hot_spots().longest_time_above)
        .add("final_p999_particle_temperature", outputs.last_p999_temperature())
        .add("hottest_cell_mean_temperature", hottest_cell.temperature)
        .add("hottest_cell_x", hottest_cell.x)
        .add("hottest_cell_y", hottest_cell.y)
        .add("final_hottest_interior_particle_temperature", outputs.last_hottest_interior().temperature)
        .add("final_hottest_interior_particle_x", outputs.last_hottest_interior().x)
        .add("final_hottest_interior_particle_y", outputs.last_hottest_interior().y);
    // sintering's agglomerates (zeros without sintering) and the defluidization watch (runs with gas)
    const AgglomerateStatistics& ag = outputs.agglomerates();
    const bool any = ag.agglomerates > 0;
    const DefluidizationState& d = outputs.defluidization();
    j.add("final_bonds", (long long)ag.bonds)
        .add("final_agglomerates", (long long)ag.agglomerates)
        .add("final_largest_agglomerate_particles", (long long)ag.largest_particles)
        .add("final_largest_agglomerate_mass", ag.largest_mass)
        .add("final_largest_agglomerate_x", any ? ag.largest.x : NAN)
        .add("final_largest_agglomerate_y", any ? ag.largest.y : NAN)
        .add("final_largest_agglomerate_formed", any ? ag.largest.formed : NAN)
        .add_bool("defluidized", !std::isnan(d.first_time))
        .add("defluidized_at", d.first_time)
        .add("defluidization_cause", d.first_cause)
        .add_bool("final_defluidized", d.now);
    for (int st = 0; st < kStageCount; ++st)
        j.add(fmt::format("stage_seconds_{}", kStageNames[st]), sim_->profile().seconds[st]);
}

// summary.json (the whole run, all sessions together) and report.html.
void CaseRun::write_summary() {
    const BedObservations end = sim_->observe();
    JsonObject summary;
    add_run_figures(summary, end);
    add_gas_and_reaction(summary, end);
    add_observers(summary);
    write_file_atomic(options_.out_dir / "summary.json", summary.str());
    write_report_html(options_.out_dir, c_.name);
}

// The stage profile (--profile) and the run's last lines.
void CaseRun::print_end() {
    const Simulation& sim = *sim_;
    if (options_.profile) {
        double total = 0;
        for (double v : sim.profile().seconds) total += v;
        log_ << fmt::format("stage profile ({} steps, {} threads):\n", sim.steps(), sim.threads());
        for (int st = 0; st < kStageCount; ++st)
            log_ << fmt::format("  {:<12} {:9.3f} s  {:5.1f} %  {:8.2f} us/step\n", kStageNames[st],
                                sim.profile().seconds[st], total > 0 ? 100 * sim.profile().seconds[st] / total : 0.0,
                                sim.steps() ? 1e6 * sim.profile().seconds[st] / double(sim.steps()) : 0.0);
    }
    const double session_particle_steps = sim.particle_steps() - first_particle_steps_;
    log_ << fmt::format("{}: {} steps, {:.4g} s simulated in {:.3g} s wall ({:.3g} particle-steps/s); output in {}\n",
                        result_.ok ? "done" : "FAILED", sim.steps(), sim.time(), result_.wall_seconds,
                        run_seconds_ > 0 ? session_particle_steps / run_seconds_ : 0.0, options_.out_dir.string());
    if (!result_.ok) log_ << "error: " << result_.failure << "\n";
}

RunResult CaseRun::run() {
    announce();
    if (options_.restart) open_restart();
    else prepare_out_dir(options_.out_dir, options_.force);
    build_simulation();
    write_file_atomic(options_.out_dir / "case.resolved.toml", case_text_);
    open_time_series();
    const CheckpointRun& b = before();
    totals_ = RunTotals{b.linear_iterations, b.gas_solves, b.max_residual, b.max_imbalance,
                        b.peak_temperature,  b.peak_time,  b.worst_overlap};
    gas_steps_seen_ = sim_->gas_steps();
    const double dt = sim_->dt();
    steps_per_snapshot_ = steps_per(c_.output.snapshot_interval, dt);
    steps_per_checkpoint_ = steps_per(c_.output.checkpoint_interval, dt);
    if (!options_.restart) {
        record_row();
        if (steps_per_snapshot_) timed([&] { outputs_->snapshot(*sim_); });
    }

    run0_ = std::chrono::steady_clock::now();
    next_progress_ = progress_every_;
    total_steps_ = std::int64_t(std::ceil(c_.time.end / dt - 1e-9));
    steps_per_row_ = std::max<std::int64_t>(1, std::llround(c_.output.interval / dt));
    first_step_ = sim_->steps();
    first_particle_steps_ = sim_->particle_steps();
    t_start_ = sim_->time();
    last_checkpoint_step_ = options_.restart ? first_step_ : -1;
    if (!options_.restart) check_settling();
    for (std::int64_t s = first_step_ + 1; result_.ok && s <= total_steps_; ++s)
        if (!step_once(s)) break;
    finish();
    write_summary();
    print_end();
    return result_;
}
}  // namespace

RunResult run_case(const Case& c, const RunOptions& options, std::ostream& log) {
    return CaseRun(c, options, log).run();
}

UmfResult run_umf(const Case& c, const RunOptions& options, const UmfOptions& u, std::ostream& log) {
    if (!c.gas.enabled) throw Error(fmt::format("{}: hotbed umf needs the gas phase (gas.enabled = true)", c.source));
    if (u.levels < 3 || u.from_umf <= u.to_umf || u.to_umf <= 0 || u.average_time <= 0 || u.average_time > u.level_time)
        throw Error("hotbed umf: need --levels >= 3, --from > --to > 0 and 0 < --average <= --level-time");
    const std::vector<std::string> warnings = check_case_physics(c);
    for (const auto& w : warnings) log << "warning: " << w << "\n";
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (!options.force && fs::exists(options.out_dir / "umf.csv"))
        throw Error(fmt::format("{} already holds umf.csv; choose another --out or pass --force", options.out_dir.string()));

    Simulation sim(c, options.threads);
    write_file_atomic(options.out_dir / "case.resolved.toml", resolved_case_toml(c));
    const double umf_wy = sim.wen_yu_umf();
    const double m = particle_mass(c);
    const double weight = c.particles.count * m * (1 - c.gas.density / c.particles.density) * kGravity /
                          plate_area(c);
    std::string csv = "superficial_velocity,pressure_drop,pressure_drop_std,bed_height\n";
    std::vector<double> velocity, drop;
    for (int k = 0; k < u.levels; ++k) {
        const double U = umf_wy * (u.from_umf + (u.to_umf - u.from_umf) * k / (u.levels - 1));
        const std::vector<double> inlet(sim.grid().nx, U);
        sim.set_inlet_superficial_velocity(inlet);
        const double t_level_end = sim.time() + u.level_time;
        const double t_average = t_level_end - u.average_time;
        double sum = 0, sum2 = 0, height = 0;
        long samples = 0;
        while (sim.time() < t_level_end - 0.5 * sim.dt()) {
            sim.step();
            if (sim.time() >= t_average) {
                const BedObservations o = sim.observe();
                sum += o.pressure_drop;
                sum2 += o.pressure_drop * o.pressure_drop;
                height += o.bed_height;
                ++samples;
            }
        }
        const std::string problem = sim.health_problem(options.max_overlap_ratio);
        if (!problem.empty()) throw Error("hotbed umf: the run became unstable: " + problem);
        const double mean = sum / samples, sd = std::sqrt(std::max(0.0, sum2 / samples - mean * mean));
        velocity.push_back(U);
        drop.push_back(mean);
        csv += fmt::format("{},{},{},{}\n", U, mean, sd, height / samples);
        write_file_atomic(options.out_dir / "umf.csv", csv);
        if (!options.quiet)
            log << fmt::format("  u = {:.4f} m/s ({:.2f} u_mf Wen-Yu): pressure drop {:.1f} +- {:.1f} Pa\n", U,
                               U / umf_wy, mean, sd)
                << std::flush;
    }
    const UmfEstimate est = estimate_umf(velocity, drop, weight);
    UmfResult r;
    r.u_mf_wen_yu = umf_wy;
    r.plateau = est.plateau;
    r.u_mf = est.u_mf;
    const double plateau = est.plateau;
    const int n_plateau = est.plateau_levels, n_line = est.falling_levels;
    log << fmt::format("buoyant bed weight {:.1f} Pa; plateau {:.1f} Pa over {} levels; falling line over {} levels\n",
                       weight, plateau, n_plateau, n_line);
    if (std::isfinite(r.u_mf))
        log << fmt::format("u_mf by simulation: {:.4f} m/s (Wen-Yu: {:.4f} m/s); pressure drops in {}\n", r.u_mf,
                           umf_wy, (options.out_dir / "umf.csv").string());
    else
        log << "u_mf by simulation: not found (the sweep needs levels on the plateau and at least two below it: "
               "widen --from/--to)\n";
    return r;
}

}  // namespace hotbed
