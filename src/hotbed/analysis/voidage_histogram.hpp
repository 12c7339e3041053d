#pragma once
// Frequency distribution of the fluid-cell voidage, Fig. 4 of Kaneko, Shiojima & Horio (1999): over a time
// window, every fluid cell with eps <= 0.9 (the dense phase and bubble edges; bubble interiors excluded) is
// counted once per sample into a bin; frequency = count in bin / number of cells with eps <= 0.9, both
// pooled over all samples of the window.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <vector>

namespace hotbed {

class StateReader;
class StateWriter;

// Closed time interval [begin, end], s, over which a time-averaging observer accepts samples.
struct TimeWindow {
    double begin = -std::numeric_limits<double>::infinity();
    double end = std::numeric_limits<double>::infinity();
    bool contains(double t) const { return t >= begin && t <= end; }
};

class VoidageHistogram {
public:
    // Bins of `bin_width` from 0 up to `upper` (the last bin ends at `upper`, narrower if the width does
    // not divide it). Throws hotbed::Error unless 0 < bin_width <= upper.
    explicit VoidageHistogram(double bin_width = 0.025, double upper = 0.9, TimeWindow window = {});

    // Adds one snapshot of the cell voidages if t lies in the window; returns whether it did. A cell with
    // eps <= upper lands in exactly one bin (eps < 0 in the first, eps = upper in the last); cells above
    // `upper` (and NaN) are skipped.
    bool sample(double t, std::span<const double> voidage);
    void reset();
    void save_state(StateWriter& w) const;  // checkpoints: the accumulated state
    void load_state(StateReader& r);

    int bin_count() const { return int(counts_.size()); }
    double bin_low(int k) const { return k * bin_width_; }
    double bin_high(int k) const;
    double bin_centre(int k) const { return 0.5 * (bin_low(k) + bin_high(k)); }
    std::span<const std::int64_t> counts() const { return counts_; }
    std::int64_t cells_counted() const { return cells_counted_; }  // cells with eps <= upper, all samples
    std::size_t samples() const { return samples_; }

    // count in bin / cells_counted(); all zero before any cell was counted.
    std::vector<double> frequencies() const;
    // Centre of the most frequent bin (the lowest such bin on a tie); NaN before any cell was counted.
    double peak_bin_centre() const;
    // Columns voidage_low,voidage_high,frequency; written atomically.
    void write_csv(const std::filesystem::path& path) const;

private:
    double bin_width_, upper_, inv_width_;
    TimeWindow window_;
    std::vector<std::int64_t> counts_;
    std::int64_t cells_counted_ = 0;
    std::size_t samples_ = 0;
};

}  // namespace hotbed
