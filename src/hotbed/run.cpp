#include "hotbed/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "hotbed/core/case_checks.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/simulation.hpp"

namespace hotbed {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string clock_text(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const long s = std::lround(seconds);
    if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
    if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
    return fmt::format("{}s", s);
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

std::string describe_case(const Case& c) {
    const double m = particle_mass(c);
    const double dt = time_step(c);
    const double t_c = collision_time(c);
    const double t_pair = contact_duration(c.particles.restitution, 0.5 * m, c.particles.spring_constant);
    const LatticeFit fit = fit_lattice(c);
    std::string s;
    s += fmt::format("case {} ({})\n", c.name, c.source);
    s += fmt::format("  bed                {} m x {} m, slab depth {} m\n", c.bed.width, c.bed.height, slab_depth(c));
    s += fmt::format("  particles          {} of {} m, {} kg/m3, mass {:.5g} kg\n", c.particles.count,
                     c.particles.diameter, c.particles.density, m);
    s += fmt::format("  time step          {:.5g} s ({}; Eq. (8) gives {:.5g} s)\n", dt,
                     c.time.step ? "time.step" : fmt::format("{} x Eq. (8)", c.time.step_fraction), eq8_time_step(c));
    s += fmt::format("  collision time     pi sqrt(m/(2k)) = {:.5g} s: {:.2f} steps per collision\n", t_c, t_c / dt);
    s += fmt::format("  damped contact     {:.5g} s: {:.2f} steps per contact\n", t_pair, t_pair / dt);
    s += fmt::format("  initial lattice    {} columns x {} rows, up to {:.4g} m\n", fit.columns, fit.rows,
                     fit.fill_height);
    s += fmt::format("  steps to the end   {} ({} s)\n", std::llround(std::ceil(c.time.end / dt)), c.time.end);
    return s;
}

RunResult run_case(const Case& c, const RunOptions& options, std::ostream& log) {
    const std::vector<std::string> warnings = check_case_physics(c);
    for (const auto& w : warnings) log << "warning: " << w << "\n";
    prepare_out_dir(options.out_dir, options.force);

    const auto wall0 = std::chrono::steady_clock::now();
    Simulation sim(c, options.threads);
    const double setup_seconds = seconds_since(wall0);

    Case resolved = c;
    resolved.time.step = sim.dt();
    write_file_atomic(options.out_dir / "case.resolved.toml", resolved_case_toml(resolved));

    TimeSeriesFile series(options.out_dir / "timeseries.csv",
                          {"t", "bed_height", "kinetic_energy", "max_overlap_ratio"});
    auto record = [&] {
        const BedObservations o = sim.observe();
        series.append({sim.time(), o.bed_height, o.kinetic_energy, o.max_overlap_ratio});
    };
    record();

    const bool tty = ::isatty(STDERR_FILENO) == 1;
    const double progress_every = tty ? c.output.progress_interval : std::max(10.0, c.output.progress_interval);
    const auto run0 = std::chrono::steady_clock::now();
    double next_progress = progress_every;
    const double dt = sim.dt();
    const auto total_steps = std::int64_t(std::ceil(c.time.end / dt - 1e-9));
    const auto steps_per_row = std::max<std::int64_t>(1, std::llround(c.output.interval / dt));
    double worst_overlap = 0;
    RunResult result;
    auto progress = [&](bool final) {
        if (options.quiet) return;
        const double wall = seconds_since(run0);
        const double t = sim.time();
        const double rate = wall > 0 ? t / wall * 3600.0 : 0.0;  // simulated seconds per wall hour
        const double eta = final ? 0.0 : t > 0 ? wall * std::max(0.0, c.time.end - t) / t : NAN;
        const std::string line = fmt::format("t = {:.4f} / {:.4g} s | wall {} | {:.3g} sim-s per wall-hour | {} left",
                                             t, c.time.end, clock_text(wall), rate, clock_text(eta));
        if (tty) std::fprintf(stderr, "\r%-100s%s", line.c_str(), final ? "\n" : "");
        else std::fprintf(stderr, "%s\n", line.c_str());
        std::fflush(stderr);
    };

    for (std::int64_t s = 1; s <= total_steps; ++s) {
        sim.step();
        worst_overlap = std::max(worst_overlap, sim.dem().stats().max_overlap);
        const bool row_due = s % steps_per_row == 0 || s == total_steps;
        if (row_due || sim.dem().stats().max_overlap > options.max_overlap_ratio * c.particles.diameter ||
            s % 200 == 0) {
            std::string problem = sim.health_problem(options.max_overlap_ratio);
            if (!problem.empty()) {
                result.ok = false;
                result.failure = problem;
                break;
            }
        }
        if (row_due) record();
        if (seconds_since(run0) >= next_progress) {
            progress(false);
            next_progress += progress_every;
        }
    }
    if (result.ok) progress(true);
    else if (!options.quiet && tty) std::fprintf(stderr, "\n");
    series.flush();

    const double run_seconds = seconds_since(run0);
    result.wall_seconds = seconds_since(wall0);
    result.steps = sim.steps();
    const double particle_steps = double(sim.steps()) * double(c.particles.count);
    const BedObservations final_obs = sim.observe();
    JsonObject summary;
    summary.add("case", c.name)
        .add("status", result.ok ? "completed" : "failed")
        .add("failure", result.failure)
        .add("wall_seconds", result.wall_seconds)
        .add("setup_seconds", setup_seconds)
        .add("stepping_seconds", run_seconds)
        .add("steps", (long long)sim.steps())
        .add("simulated_time", sim.time())
        .add("time_step", sim.dt())
        .add("particles", c.particles.count)
        .add("threads", sim.threads())
        .add("particle_steps_per_second", run_seconds > 0 ? particle_steps / run_seconds : 0.0)
        .add("wall_seconds_per_simulated_second", sim.time() > 0 ? run_seconds / sim.time() : 0.0)
        .add("neighbour_list_rebuilds", (long long)sim.dem().rebuild_count())
        .add("final_bed_height", final_obs.bed_height)
        .add("final_kinetic_energy", final_obs.kinetic_energy)
        .add("max_overlap_ratio", worst_overlap / c.particles.diameter);
    for (int st = 0; st < kStageCount; ++st)
        summary.add(fmt::format("stage_seconds_{}", kStageNames[st]), sim.profile().seconds[st]);
    write_file_atomic(options.out_dir / "summary.json", summary.str());

    if (options.profile) {
        double total = 0;
        for (double v : sim.profile().seconds) total += v;
        log << fmt::format("stage profile ({} steps, {} threads):\n", sim.steps(), sim.threads());
        for (int st = 0; st < kStageCount; ++st)
            log << fmt::format("  {:<12} {:9.3f} s  {:5.1f} %  {:8.2f} us/step\n", kStageNames[st],
                               sim.profile().seconds[st], total > 0 ? 100 * sim.profile().seconds[st] / total : 0.0,
                               sim.steps() ? 1e6 * sim.profile().seconds[st] / double(sim.steps()) : 0.0);
    }
    log << fmt::format("{}: {} steps, {:.4g} s simulated in {:.3g} s wall ({:.3g} particle-steps/s); output in {}\n",
                       result.ok ? "done" : "FAILED", sim.steps(), sim.time(), result.wall_seconds,
                       run_seconds > 0 ? particle_steps / run_seconds : 0.0, options.out_dir.string());
    if (!result.ok) log << "error: " << result.failure << "\n";
    return result;
}

}  // namespace hotbed
