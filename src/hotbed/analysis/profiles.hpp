#pragma once
// Time-averaged fields for the figures of Kaneko, Shiojima & Horio (1999):
//   - VerticalProfiles: mean particle and gas temperature per horizontal band (Fig. 7);
//   - SolidVelocityField: mean solid velocity per grid cell, for the velocity vectors of Fig. 9, and the
//     cell's time-averaged voidage (profiles across the bed at a height from one file).
// Both pool over all samples of their time window: a band's particle temperature is the sum of T over every
// (particle, sample) pair in the band divided by their number, so a band that is only sometimes occupied
// (bed surface, freeboard) is weighted by how often it holds particles, not by an average of averages.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "hotbed/analysis/voidage_histogram.hpp"  // TimeWindow
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class VerticalProfiles {
public:
    // `bands` horizontal bands of equal height over [0, grid.height()]; 0 = one band per grid row.
    // Throws hotbed::Error on a grid without cells or bands < 0.
    explicit VerticalProfiles(const StaggeredGrid& grid, int bands = 0, TimeWindow window = {});

    // Adds one snapshot if t lies in the window; returns whether it did. Particles go to the band holding
    // their centre (clamped into the column); each gas row (grid.nx cells, equal weight) goes to the band
    // holding its centre height. gas_temperature has grid.cell_count() entries, index grid.cell(i, j).
    bool sample(double t, std::span<const double> particle_y, std::span<const double> particle_temperature,
                std::span<const double> gas_temperature);
    void reset();
    void save_state(StateWriter& w) const;  // checkpoints: the accumulated state
    void load_state(StateReader& r);

    int band_count() const { return int(particle_count_.size()); }
    double band_height() const { return band_height_; }
    double band_centre(int b) const { return (b + 0.5) * band_height_; }
    std::size_t samples() const { return samples_; }
    // Time-averaged mean temperatures, K: NaN for a band that never held a particle / a gas cell.
    double particle_temperature(int b) const;
    double gas_temperature(int b) const;
    // Mean number of particles in the band per sample.
    double mean_particles(int b) const;

    // Columns y,particle_temperature,gas_temperature,particles (y = band centre, m; particles = mean count
    // per sample). A temperature that is NaN is written as an EMPTY field. Written atomically.
    void write_csv(const std::filesystem::path& path) const;

private:
    int band_of_height(double y) const;

    StaggeredGrid grid_;
    double band_height_, inv_band_height_;
    TimeWindow window_;
    std::vector<int> row_band_;                 // band of each gas row
    std::vector<double> particle_sum_;          // sum of T_p, K
    std::vector<std::int64_t> particle_count_;  // (particle, sample) pairs
    std::vector<double> gas_sum_;               // sum of cell T_g, K
    std::vector<std::int64_t> gas_count_;       // (cell, sample) pairs
    std::size_t samples_ = 0;
};

class SolidVelocityField {
public:
    // One averaging cell per grid cell (the fluid cells of the gas grid, or any coarser grid over the bed).
    explicit SolidVelocityField(const StaggeredGrid& grid, TimeWindow window = {});

    // Adds one snapshot if t lies in the window; returns whether it did. Each particle counts once in the
    // cell holding its centre (clamped into the grid): the mean is particle-count weighted. voidage: the gas
    // cells' voidage (grid.cell_count() values, index grid.cell(i, j)), or empty without a gas phase; each
    // sample weighs the same. Throws hotbed::Error on spans of different sizes.
    bool sample(double t, std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                std::span<const double> vy, std::span<const double> voidage = {});
    void reset();
    void save_state(StateWriter& w) const;  // checkpoints: the accumulated state
    void load_state(StateReader& r);

    const StaggeredGrid& grid() const { return grid_; }
    std::size_t samples() const { return samples_; }
    // Mean solid velocity of cell c, m/s: NaN where no particle was ever seen.
    double solid_vx(int c) const;
    double solid_vy(int c) const;
    // (particle, sample) pairs seen in cell c.
    std::int64_t cell_samples(int c) const { return count_[c]; }
    // Time-averaged voidage of cell c over the samples that had one: NaN when none had.
    double voidage(int c) const;

    // Columns x,y,solid_vx,solid_vy,samples,voidage (cell centre, m; mean velocity, m/s; particle-samples;
    // time-averaged voidage), one row per cell in index order grid.cell(i, j); velocities of empty cells and
    // the voidage of a run without gas are EMPTY fields. Written atomically.
    void write_csv(const std::filesystem::path& path) const;

private:
    StaggeredGrid grid_;
    TimeWindow window_;
    std::vector<double> sum_vx_, sum_vy_;
    std::vector<std::int64_t> count_;
    std::vector<double> sum_voidage_;
    std::size_t samples_ = 0, voidage_samples_ = 0;
};

}  // namespace hotbed
