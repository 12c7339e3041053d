#pragma once
// A whole run: builds the Simulation, steps it to time.end, and writes the run directory
// (case.resolved.toml, timeseries.csv, summary.json), with a progress line and blow-up guards.
#include <filesystem>
#include <iosfwd>
#include <string>

#include "hotbed/core/case.hpp"

namespace hotbed {

struct RunOptions {
    std::filesystem::path out_dir = "runs/out";
    bool quiet = false;    // no progress line
    bool force = false;    // allow writing into a directory that holds another run
    bool profile = false;  // print the stage profile at the end
    int threads = 0;       // 0 = OpenMP's default
    double max_overlap_ratio = 0.5;  // stop when an overlap exceeds this fraction of d_p
    // Continue the run in out_dir from a checkpoint: restart_from, or (empty) out_dir's newest valid one.
    bool restart = false;
    std::filesystem::path restart_from;
};

struct RunResult {
    bool ok = true;
    std::string failure;  // what went wrong, where and when (empty when ok)
    double wall_seconds = 0;
    long long steps = 0;
};

// Runs the case; throws hotbed::Error before the run on bad input or an unusable output directory.
// With options.restart, continues from a checkpoint (io/checkpoint.hpp) into the same directory: the case
// may differ from the checkpoint's only in time.end and output.* (else Error naming the keys);
// timeseries.csv keeps its rows up to the checkpoint's time and goes on from there. Writes a checkpoint
// every output.checkpoint_interval and at the end, and a rescue checkpoint when the run becomes unstable.
RunResult run_case(const Case& c, const RunOptions& options, std::ostream& log);

// u_mf by simulation (Table 2, "estimated by simulation"): from a fluidized state the superficial velocity
// is stepped down level by level (uniform over the plate); at each level the bed pressure drop is averaged
// after a settling transient. Writes DIR/umf.csv (superficial_velocity, pressure_drop, pressure_drop_std,
// bed_height) and estimates u_mf where the falling line (least squares over the levels below 85 % of the
// plateau) meets the plateau (the mean of the levels above 95 % of the bed's buoyant weight).
struct UmfOptions {
    double from_umf = 3.0;      // first level, multiple of the Wen-Yu u_mf
    double to_umf = 0.25;       // last level
    int levels = 12;
    double level_time = 0.3;    // s of simulated time per level
    double average_time = 0.2;  // s at the end of each level that are averaged
};
struct UmfResult {
    double u_mf = 0;       // m/s, NaN when the sweep did not reach below u_mf
    double plateau = 0;    // Pa
    double u_mf_wen_yu = 0;
};
UmfResult run_umf(const Case& c, const RunOptions& options, const UmfOptions& umf, std::ostream& log);

// A wall-clock duration for progress lines: "42s", "3m05s", "1h07m"; "?" when not finite or negative.
std::string clock_text(double seconds);

// Human-readable derived numbers of a case (for `hotbed validate`).
std::string describe_case(const Case& c);

}  // namespace hotbed
