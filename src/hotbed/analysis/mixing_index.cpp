#include "hotbed/analysis/mixing_index.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

std::size_t tag_tracers_below(std::span<const double> y, double height_limit,
                              std::span<std::uint8_t> tracer_flags) {
    if (y.size() != tracer_flags.size())
        throw Error(fmt::format("tag_tracers_below: {} positions but {} tracer flags", y.size(),
                                tracer_flags.size()));
    std::size_t n = 0;
    for (std::size_t k = 0; k < y.size(); ++k) {
        const bool below = y[k] < height_limit;
        tracer_flags[k] = below ? 1 : 0;
        n += below;
    }
    return n;
}

void TracerTags::tag_below(std::span<const std::int32_t> id, std::span<const double> y, double height_limit) {
    if (id.size() != y.size())
        throw Error(fmt::format("TracerTags::tag_below: {} ids but {} positions", id.size(), y.size()));
    index_.update(id);
    by_slot_.assign(index_.size(), 0);
    for (std::size_t k = 0; k < y.size(); ++k) by_slot_[std::size_t(index_.slot_of(k))] = y[k] < height_limit;
    tagged_ = true;
}

std::span<const std::uint8_t> TracerTags::flags(std::span<const std::int32_t> id) {
    now_.assign(id.size(), 0);
    if (!tagged_) return now_;
    if (index_.update(id)) index_.carry(by_slot_, std::uint8_t(0));
    for (std::size_t k = 0; k < id.size(); ++k) now_[k] = by_slot_[std::size_t(index_.slot_of(k))];
    return now_;
}

std::size_t TracerTags::tracer_count() const { return std::size_t(std::count(now_.begin(), now_.end(), 1)); }

void TracerTags::save_state(StateWriter& w) const {
    w.tag("TRAC");
    w.boolean(tagged_);
    index_.save_state(w);
    w.vec(by_slot_);
}

void TracerTags::load_state(StateReader& r) {
    r.expect_tag("TRAC");
    tagged_ = r.boolean();
    index_.load_state(r);
    r.vec_exact(by_slot_, index_.size(), "the tracer flags");
    now_.clear();
}

MixingIndex::MixingIndex(const MixingIndexConfig& config) : config_(config) {
    if (!(config_.width > 0.0) || !(config_.height > 0.0) || config_.columns < 1 || config_.rows < 1 ||
        config_.min_count < 0)
        throw Error(fmt::format("MixingIndex: bad sampling grid {} x {} over {} m x {} m (min count {})",
                                config_.columns, config_.rows, config_.width, config_.height,
                                config_.min_count));
    inv_dx_ = config_.columns / config_.width;
    inv_dy_ = config_.rows / config_.height;
    count_.assign(std::size_t(config_.columns) * config_.rows, 0);
    tracer_count_.assign(count_.size(), 0);
}

int MixingIndex::cell_of(double x, double y) const { return sampling_cell(config_, inv_dx_, inv_dy_, x, y); }

MixingResult MixingIndex::evaluate(std::span<const double> x, std::span<const double> y,
                                   std::span<const std::uint8_t> tracer) {
    if (x.size() != y.size() || x.size() != tracer.size())
        throw Error(fmt::format("MixingIndex::evaluate: spans of {}, {} and {} particles", x.size(), y.size(),
                                tracer.size()));
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(tracer_count_.begin(), tracer_count_.end(), 0);
    std::size_t tracers = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        const int c = cell_of(x[k], y[k]);
        const int t = tracer[k] != 0;
        ++count_[c];
        tracer_count_[c] += t;
        tracers += t;
    }

    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    MixingResult r;
    r.particles = x.size();
    r.tracers = tracers;
    // C-bar is the tracer fraction of ALL particles ("the concentration of tracer particles in the bed",
    // Eq. 10), not of the counted cells' particles: it is then conserved in time, so sigma0 (Eq. 11) is the
    // constant "standard deviation before mixing" and the curves of Fig. 10 share one reference; the
    // counted cells only decide which C_i are sampled.
    r.c_bar = x.empty() ? nan : double(tracers) / double(x.size());

    double sum_sq = 0.0;
    std::size_t in_used = 0;
    int used = 0;
    for (std::size_t c = 0; c < count_.size(); ++c) {
        const int n = count_[c];
        if (n <= config_.min_count) continue;
        const double ci = double(tracer_count_[c]) / double(n);
        sum_sq += (ci - r.c_bar) * (ci - r.c_bar);
        in_used += std::size_t(n);
        ++used;
    }
    r.cells_used = used;
    r.particles_in_used_cells = in_used;
    r.n_bar = used > 0 ? double(in_used) / used : nan;
    r.sigma = used > 1 ? std::sqrt(sum_sq / (used - 1)) : nan;  // Eq. (10)
    const double var0 = r.c_bar * (1.0 - r.c_bar);
    r.sigma0 = std::sqrt(var0);                              // Eq. (11)
    r.sigma_r = used > 0 ? std::sqrt(var0 / r.n_bar) : nan;  // Eq. (12)
    r.m = var0 > 0.0 ? r.sigma / r.sigma0 : nan;             // Eq. (9)
    r.sigma_over_sigma_r = var0 > 0.0 ? r.sigma / r.sigma_r : nan;
    return r;
}

}  // namespace hotbed
