#pragma once
// Robust hot-spot measures beside the hottest particle (HotSpotTracker), which is one extreme value of a
// noisy field: in a bubbling bed the hottest particle changes from row to row, and it is often a particle
// sliding down a side wall (docs/validation.md section 5). Three measures a comparison of runs can rest on:
//   - a high percentile of the particle temperatures (the 99.9th: the 15th hottest of 14,000 particles),
//     with linear interpolation between the closest ranks (Hyndman & Fan's type 7, numpy's default), so a
//     script can check it against numpy.quantile;
//   - the hottest sampling cell (the 20 x 52 cells of Eqs. 9-12, case keys mixing.columns / rows): each
//     cell's mean particle temperature, averaged over the output rows from output.average_start, the
//     largest of these time averages; a hot dead zone (Fig. 8) stays put and shows here, a single hot
//     particle passing through does not;
//   - the hottest particle that touches no wall (side walls x = 0 and x = width, the distributor y = 0,
//     the top y = height): excludes the slow wall streams and the particles lying on the plate.
// None allocates once its buffers have the size of the bed (reserved at construction).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "hotbed/analysis/mixing_index.hpp"
#include "hotbed/analysis/voidage_histogram.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

// The q-quantile (0 <= q <= 1) of `values`, linear between the closest ranks: with the values sorted
// ascending as v_0 .. v_{n-1} and h = (n - 1) q, v_floor(h) + (h - floor(h)) (v_floor(h)+1 - v_floor(h)).
// NaN for no values. `scratch` takes a copy (std::nth_element on it; no allocation when its capacity
// suffices). Throws hotbed::Error for q outside [0, 1].
double quantile(std::span<const double> values, double q, std::vector<double>& scratch);

// True when a particle of radius r centred at (x, y) is in contact with a wall of the bed
// [0, width] x [0, height] (closer to it than its radius, as the DEM's wall contact).
inline bool touches_wall(double x, double y, double r, double width, double height) {
    return x - r <= 0.0 || x + r >= width || y - r <= 0.0 || y + r >= height;
}

struct HottestParticle {
    double temperature = std::numeric_limits<double>::quiet_NaN();  // K (NaN when there is none)
    double x = std::numeric_limits<double>::quiet_NaN();            // m
    double y = std::numeric_limits<double>::quiet_NaN();            // m
    std::int32_t id = -1;                                           // lowest id among equally hot ones
};

// The hottest particle touching no wall of [0, width] x [0, height]. Throws hotbed::Error on spans of
// different lengths.
HottestParticle hottest_interior_particle(std::span<const double> temperature, std::span<const std::int32_t> id,
                                          std::span<const double> x, std::span<const double> y,
                                          std::span<const double> radius, double width, double height);

struct HottestCell {
    double temperature = std::numeric_limits<double>::quiet_NaN();  // K, time-averaged cell mean
    double x = std::numeric_limits<double>::quiet_NaN();            // m, the cell's centre
    double y = std::numeric_limits<double>::quiet_NaN();            // m
    int column = -1, row = -1;
};

// Time-averaged mean particle temperature per sampling cell. At each sample in the window, a cell holding
// more than cells.min_count particles (Eqs. 9-12's rule) contributes its mean particle temperature; its time
// average is the mean of its contributions. A cell enters hottest() when it contributed in at least half
// the samples (a cell at the bed surface, filled now and then, does not). A particle belongs to the cell
// holding its centre, clamped into the column (as MixingIndex::cell_of).
class CellTemperatureAverage {
public:
    CellTemperatureAverage(const MixingIndexConfig& cells, TimeWindow window);

    // One sample at time t (ignored outside the window). Allocates nothing. Throws hotbed::Error on spans
    // of different lengths.
    void sample(double t, std::span<const double> x, std::span<const double> y, std::span<const double> temperature);
    HottestCell hottest() const;  // NaN temperature before any sample, or when no cell qualifies
    // The time-averaged mean temperature of cell (column, row), K; NaN if it never contributed.
    double cell_average(int column, int row) const;
    long long samples() const { return samples_; }

    void save_state(StateWriter& w) const;  // checkpoints: the sums
    void load_state(StateReader& r);

private:
    MixingIndexConfig cells_;
    TimeWindow window_;
    double inv_dx_, inv_dy_;
    long long samples_ = 0;
    std::vector<std::int32_t> count_;       // particles per cell, this sample
    std::vector<double> temperature_sum_;   // sum of T per cell, this sample
    std::vector<double> mean_sum_;          // sum over samples of the cell's mean T
    std::vector<std::int64_t> contributed_; // samples in which the cell contributed
};

}  // namespace hotbed
