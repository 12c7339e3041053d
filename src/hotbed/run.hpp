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
};

struct RunResult {
    bool ok = true;
    std::string failure;  // what went wrong, where and when (empty when ok)
    double wall_seconds = 0;
    long long steps = 0;
};

// Runs the case; throws hotbed::Error before the run on bad input or an unusable output directory.
RunResult run_case(const Case& c, const RunOptions& options, std::ostream& log);

// Human-readable derived numbers of a case (for `hotbed validate`).
std::string describe_case(const Case& c);

}  // namespace hotbed
