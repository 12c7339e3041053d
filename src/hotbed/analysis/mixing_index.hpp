#pragma once
// Degree of mixing of tracer particles, Eqs. (9)-(12) and Fig. 10 of Kaneko, Shiojima & Horio (1999).
// The column [0, width] x [0, height] is divided into sampling cells (20 x 52 in the paper, each about four
// fluid cells); a particle belongs to the sampling cell holding its centre (clamped into the column). Only
// sampling cells holding MORE than `min_count` particles (10 in the paper) enter sigma and n-bar.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/analysis/id_index.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

// Tracer height of the paper: ten fluid cells from the distributor, m.
inline constexpr double kTracerHeight = 0.03642;

// Marks particles with centre strictly below `height_limit` as tracers (flag 1), all others 0 (Fig. 10:
// particles initially below 0.03642 m, tagged at the start time). Returns the number of tracers.
std::size_t tag_tracers_below(std::span<const double> y, double height_limit,
                              std::span<std::uint8_t> tracer_flags);

// The tracer set, by persistent id: tagged once, then the flags for the particles of any later call,
// whatever their order. A particle new since the tagging is no tracer; one that is gone is dropped.
class TracerTags {
public:
    bool tagged() const { return tagged_; }
    // Tags the particles with centre strictly below `height_limit` (as tag_tracers_below), replacing any
    // earlier tagging. Throws hotbed::Error on spans of different lengths or a negative or repeated id.
    void tag_below(std::span<const std::int32_t> id, std::span<const double> y, double height_limit);
    // 1 for each tracer among the particles `id`, in that order (all 0 before the tagging). The span
    // stays valid until the next call.
    std::span<const std::uint8_t> flags(std::span<const std::int32_t> id);
    std::size_t tracer_count() const;  // tracers among the particles of the last call

    void save_state(StateWriter& w) const;  // checkpoints: the tagging
    void load_state(StateReader& r);

private:
    bool tagged_ = false;
    IdIndex index_;
    std::vector<std::uint8_t> by_slot_;  // by slot of index_
    std::vector<std::uint8_t> now_;      // in the order of the last call
};

struct MixingIndexConfig {
    double width = 0.154;    // m, column width
    double height = 0.3825;  // m, column height
    int columns = 20;        // sampling cells across
    int rows = 52;           // sampling cells up
    int min_count = 10;      // a cell counts when it holds MORE than this many particles
};

struct MixingResult {
    double sigma = 0.0;               // Eq. (10), N - 1 in the denominator
    double sigma0 = 0.0;              // Eq. (11), sqrt(C-bar (1 - C-bar))
    double sigma_r = 0.0;             // Eq. (12), sqrt(C-bar (1 - C-bar) / n-bar)
    double m = 0.0;                   // Eq. (9), sigma / sigma0
    double sigma_over_sigma_r = 0.0;  // 1 at perfect (random) mixing
    double c_bar = 0.0;               // tracer fraction of the whole bed
    int cells_used = 0;               // N: sampling cells with more than min_count particles
    double n_bar = 0.0;               // mean particles per counted cell
    std::size_t particles = 0;        // all particles
    std::size_t tracers = 0;          // all tracers
    std::size_t particles_in_used_cells = 0;
};

// The sampling cell (column + columns * row) of a particle at (x, y) on the grid of `config`, given its
// inverse cell sizes (columns / width, rows / height); particles on or beyond an edge count in the edge cell.
// The one cell map of Eqs. (9)-(12), shared by the mixing index and the hottest-cell average.
inline int sampling_cell(const MixingIndexConfig& config, double inv_dx, double inv_dy, double x, double y) {
    const int i = std::clamp(int(std::floor(x * inv_dx)), 0, config.columns - 1);
    const int j = std::clamp(int(std::floor(y * inv_dy)), 0, config.rows - 1);
    return i + config.columns * j;
}

class MixingIndex {
public:
    explicit MixingIndex(const MixingIndexConfig& config = {});

    // Eqs. (9)-(12) for the current positions. Undefined quantities (N < 2, C-bar = 0 or 1, no counted
    // cell) are NaN. Allocates nothing. Throws hotbed::Error if the spans differ in length.
    MixingResult evaluate(std::span<const double> x, std::span<const double> y,
                          std::span<const std::uint8_t> tracer);

    const MixingIndexConfig& config() const { return config_; }
    int cell_of(double x, double y) const;

private:
    MixingIndexConfig config_;
    double inv_dx_, inv_dy_;
    std::vector<std::int32_t> count_;         // particles per sampling cell
    std::vector<std::int32_t> tracer_count_;  // tracers per sampling cell
};

}  // namespace hotbed
