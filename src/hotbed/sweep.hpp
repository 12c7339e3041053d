#pragma once
// A study: one case run across values of some keys and over seeds (`hotbed sweep CASE --out DIR --vary
// key=v1,v2 ... [--seeds N] [--jobs J]`). Every combination (with N seeds, random.seed = 1..N) is an
// ordinary run directory DIR/<name>, named after its values (distributor.type-porous_seed-1); J runs go at
// once, each with max(1, cores / J) threads; DIR/sweep.json (written atomically at every change) lists the
// combinations and each run's status. Started again on the same DIR, a sweep skips the runs that finished
// and continues the others from their checkpoints (it gives every run output.checkpoint_interval when the
// case has none). A run that fails does not stop the others. At the end the runs are compared
// (compare.hpp: DIR/compare.html, DIR/compare.csv).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hotbed {

// One --vary: the key and its values, in the order given.
struct VaryAxis {
    std::string key;
    std::vector<std::string> values;
};
// "key=v1,v2,...", split at the commas outside [] and quotes (an array is one value): throws hotbed::CaseError naming the key when there are no values (or an empty one) or
// the text has no '='. Whether the key and values suit the case is checked by plan_sweep.
VaryAxis parse_vary(std::string_view text);

// One run of the study.
struct SweepPoint {
    std::string name;                                         // the run directory's name
    std::vector<std::pair<std::string, std::string>> values;  // key -> value (random.seed last, with seeds)
    std::vector<std::string> overrides;                       // "key=value" for `--set`, after the sweep's own
};

// A filename-safe form of a key or value: letters, digits, '.', '+' and '-' are kept, anything else is '-'.
std::string sanitize_name(std::string_view text);
// "distributor.type-porous_seed-1" (random.seed is written "seed").
std::string sweep_run_name(const std::vector<std::pair<std::string, std::string>>& values);

// Every combination, the first axis outermost, then seeds 1..`seeds` innermost (none when seeds == 0).
// Throws hotbed::Error when two combinations get the same directory name, a key is varied twice, or
// random.seed is both varied and given --seeds.
std::vector<SweepPoint> sweep_points(const std::vector<VaryAxis>& axes, int seeds);

struct SweepOptions {
    std::string case_path;
    std::filesystem::path out_dir;
    std::vector<std::string> overrides;  // --set, applied to every run before its own values
    std::vector<std::string> vary;       // --vary texts
    int seeds = 0;                       // 0: the case's own random.seed
    int jobs = 1;
    int threads = 0;                     // per run; 0: max(1, cores / jobs)
    bool quiet = false;                  // no progress line
};

struct SweepResult {
    int runs = 0, completed = 0, failed = 0;  // failed: unstable or stopped with an error
    int skipped = 0;                          // finished before this session
};

// Plans the sweep and checks every combination as `hotbed run` would (load_case and the physics checks)
// before anything starts; throws hotbed::Error (hotbed::CaseError for the case file and --vary/--set) on
// bad input. Runs the runs as child processes of this executable and compares them at the end.
SweepResult run_sweep(const SweepOptions& options, std::ostream& log);

}  // namespace hotbed
