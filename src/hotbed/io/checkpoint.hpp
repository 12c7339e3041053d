#pragma once
// Checkpoint files: the whole state of a run, to continue it bit-identically (`hotbed run --restart`).
//
// File layout (little-endian):
//   bytes 0-7    magic "HOTBEDCK"
//   bytes 8-11   format version (uint32, kCheckpointVersion)
//   bytes 12-15  header size (uint32, 32)
//   bytes 16-23  payload size (uint64)
//   bytes 24-31  FNV-1a 64 checksum of the payload (uint64)
//   payload      (core/state_io.hpp encoding) the resolved case text, the run loop's counters
//                (CheckpointRun), the Simulation's state and the RunOutputs' state, each length-prefixed.
// A file whose magic, version, size or checksum does not match is refused with a message saying which.
// Files go to DIR/checkpoints/checkpoint_<step>.bin (rescue_<step>.bin after a blow-up), written atomically
// (io/output_files.hpp); only the newest output.checkpoints_kept regular checkpoints are kept.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hotbed {

inline constexpr std::uint32_t kCheckpointVersion = 13;  // 13: the gas energy its own part (TGAS), the bookkeeping after it (ENER); 12: the pair field table (every per-pair history by name, PAIR; contact heat's pair history moved there) and the particle arrays parts add; 11: the pressure solves' statistics (summary.json over the whole run); 7: ids by slot, voidage sums, slab fields; 8: particle age, growth (DEM cells, GROW), robust hot-spot measures; 9: contact heat and wall heat; 10: agglomerates and defluidization (the output state), the sintering bonds' rotations
inline constexpr std::size_t kCheckpointHeaderSize = 32;

// The run loop's own state (run.cpp) at the checkpoint.
struct CheckpointRun {
    std::int64_t step = 0;                       // particle steps since t = 0
    double time = 0;                             // s
    double peak_temperature = 0, peak_time = 0;  // hottest particle seen, K, and when, s
    double max_imbalance = 0;                    // largest relative gas mass imbalance
    double worst_overlap = 0;                    // m
    // wall time spent before this checkpoint, all sessions together, s
    double wall_seconds = 0, setup_seconds = 0, stepping_seconds = 0, output_seconds = 0;
    std::vector<double> stage_seconds;  // per Stage
    std::int64_t restarts = 0;          // how many times the run was restarted before
    // the pressure correction's statistics since t = 0 (summary.json's gas_* figures cover the whole run)
    std::int64_t linear_iterations = 0, gas_solves = 0;
    double max_residual = 0;
};

struct Checkpoint {
    std::string case_text;  // resolved_case_toml of the run's case (time step resolved)
    CheckpointRun run;
    std::string simulation;  // Simulation::save_state
    std::string outputs;     // RunOutputs::save_state
};

std::uint64_t fnv1a64(std::string_view data);

// The whole file (header + payload) / the checkpoint back from it. decode throws hotbed::Error naming
// `name` and what is wrong (magic, version, size, checksum, or a payload that does not parse).
std::string encode_checkpoint(const Checkpoint& c);
Checkpoint decode_checkpoint(std::string_view file, const std::string& name);
Checkpoint read_checkpoint(const std::filesystem::path& path);

// Writes DIR/checkpoints/checkpoint_<step>.bin and removes the oldest regular checkpoints beyond `keep`.
std::filesystem::path write_checkpoint(const std::filesystem::path& run_dir, const Checkpoint& c, int keep);
// Writes DIR/checkpoints/rescue_<step>.bin (never pruned, never chosen by find_restart_checkpoint).
std::filesystem::path write_rescue_checkpoint(const std::filesystem::path& run_dir, const Checkpoint& c);

// The regular checkpoints of a run directory, newest (highest step) first.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& run_dir);

// The newest checkpoint of run_dir that reads back; the ones refused on the way are described in `refused`
// (one message each). Throws hotbed::Error when none is usable.
struct FoundCheckpoint {
    std::filesystem::path path;
    Checkpoint checkpoint;
    std::vector<std::string> refused;
};
FoundCheckpoint find_restart_checkpoint(const std::filesystem::path& run_dir);

// Keys ("section.key") whose values differ between two resolved case texts (resolved_case_toml), except
// those for which `allowed(key)` is true. Keys present in only one text count as differing. The texts are
// read with read_toml_values (io/run_directory.hpp): one that is not TOML throws hotbed::Error naming
// a_name or b_name, the line and what was expected.
std::vector<std::string> differing_case_keys(std::string_view a, std::string_view b,
                                             bool (*allowed)(std::string_view key),
                                             const std::string& a_name = "the checkpoint's case",
                                             const std::string& b_name = "the case");

}  // namespace hotbed
