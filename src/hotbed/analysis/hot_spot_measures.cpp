#include "hotbed/analysis/hot_spot_measures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

double quantile(std::span<const double> values, double q, std::vector<double>& scratch) {
    if (!(q >= 0.0 && q <= 1.0)) throw Error(fmt::format("quantile: q = {} must lie in [0, 1]", q));
    const std::size_t n = values.size();
    if (n == 0) return std::numeric_limits<double>::quiet_NaN();
    scratch.assign(values.begin(), values.end());  // no allocation when the capacity suffices
    const double h = double(n - 1) * q;
    const std::size_t lo = std::min(n - 1, std::size_t(std::floor(h)));
    const auto at = scratch.begin() + std::ptrdiff_t(lo);
    std::nth_element(scratch.begin(), at, scratch.end());
    const double v_lo = *at;
    if (lo + 1 >= n) return v_lo;
    const double v_hi = *std::min_element(at + 1, scratch.end());  // the next rank: the least above lo
    return v_lo + (h - double(lo)) * (v_hi - v_lo);
}

HottestParticle hottest_interior_particle(std::span<const double> temperature, std::span<const std::int32_t> id,
                                          std::span<const double> x, std::span<const double> y,
                                          std::span<const double> radius, double width, double height) {
    const std::size_t n = temperature.size();
    if (id.size() != n || x.size() != n || y.size() != n || radius.size() != n)
        throw Error(fmt::format("hottest_interior_particle: spans of {}, {}, {}, {} and {} particles", n, id.size(),
                                x.size(), y.size(), radius.size()));
    HottestParticle h;
    bool found = false;
    for (std::size_t k = 0; k < n; ++k) {
        if (touches_wall(x[k], y[k], radius[k], width, height)) continue;
        const double t = temperature[k];
        if (!found || t > h.temperature || (t == h.temperature && id[k] < h.id)) {
            found = true;
            h = HottestParticle{t, x[k], y[k], id[k]};
        }
    }
    return h;
}

CellTemperatureAverage::CellTemperatureAverage(const MixingIndexConfig& cells, TimeWindow window)
    : cells_(cells), window_(window) {
    if (!(cells_.width > 0.0) || !(cells_.height > 0.0) || cells_.columns < 1 || cells_.rows < 1 ||
        cells_.min_count < 0)
        throw Error(fmt::format("CellTemperatureAverage: bad sampling grid {} x {} over {} m x {} m (min count {})",
                                cells_.columns, cells_.rows, cells_.width, cells_.height, cells_.min_count));
    inv_dx_ = cells_.columns / cells_.width;
    inv_dy_ = cells_.rows / cells_.height;
    const std::size_t m = std::size_t(cells_.columns) * std::size_t(cells_.rows);
    count_.assign(m, 0);
    temperature_sum_.assign(m, 0.0);
    mean_sum_.assign(m, 0.0);
    contributed_.assign(m, 0);
}

void CellTemperatureAverage::sample(double t, std::span<const double> x, std::span<const double> y,
                                    std::span<const double> temperature) {
    const std::size_t n = temperature.size();
    if (x.size() != n || y.size() != n)
        throw Error(fmt::format("CellTemperatureAverage::sample: spans of {}, {} and {} particles", x.size(),
                                y.size(), n));
    if (!window_.contains(t)) return;
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(temperature_sum_.begin(), temperature_sum_.end(), 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t c = std::size_t(sampling_cell(cells_, inv_dx_, inv_dy_, x[k], y[k]));
        ++count_[c];
        temperature_sum_[c] += temperature[k];
    }
    for (std::size_t c = 0; c < count_.size(); ++c) {
        if (count_[c] <= cells_.min_count) continue;
        mean_sum_[c] += temperature_sum_[c] / double(count_[c]);
        ++contributed_[c];
    }
    ++samples_;
}

double CellTemperatureAverage::cell_average(int column, int row) const {
    if (column < 0 || column >= cells_.columns || row < 0 || row >= cells_.rows)
        throw Error(fmt::format("CellTemperatureAverage::cell_average: no cell ({}, {}) in {} x {}", column, row,
                                cells_.columns, cells_.rows));
    const std::size_t c = std::size_t(column) + std::size_t(cells_.columns) * std::size_t(row);
    return contributed_[c] > 0 ? mean_sum_[c] / double(contributed_[c]) : std::numeric_limits<double>::quiet_NaN();
}

HottestCell CellTemperatureAverage::hottest() const {
    HottestCell h;
    for (std::size_t c = 0; c < contributed_.size(); ++c) {
        if (contributed_[c] == 0 || 2 * contributed_[c] < samples_) continue;
        const double t = mean_sum_[c] / double(contributed_[c]);
        if (h.column < 0 || t > h.temperature) {  // the first qualifying cell, or a hotter one (lowest index wins a tie)
            h.temperature = t;
            h.column = int(c % std::size_t(cells_.columns));
            h.row = int(c / std::size_t(cells_.columns));
        }
    }
    if (h.column >= 0) {
        h.x = (h.column + 0.5) / inv_dx_;
        h.y = (h.row + 0.5) / inv_dy_;
    }
    return h;
}

void CellTemperatureAverage::save_state(StateWriter& w) const {
    w.tag("CELT");
    w.i64(samples_);
    w.vec(mean_sum_);
    w.vec(contributed_);
}

void CellTemperatureAverage::load_state(StateReader& r) {
    r.expect_tag("CELT");
    samples_ = r.i64();
    r.vec_exact(mean_sum_, count_.size(), "the sampling cells' temperature sums");
    r.vec_exact(contributed_, count_.size(), "the sampling cells' sample counts");
}

}  // namespace hotbed
