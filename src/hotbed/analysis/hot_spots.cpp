#include "hotbed/analysis/hot_spots.hpp"

#include <fmt/format.h>

#include <limits>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

HotSpotTracker::HotSpotTracker(std::size_t particle_count) {
    time_above_.reserve(particle_count);
    episode_.reserve(particle_count);
    known_.reserve(particle_count);
    reset();
}

void HotSpotTracker::reset() {
    index_.clear();
    time_above_.clear();
    episode_.clear();
    known_.clear();
    state_ = HotSpotState{};
    state_.hottest_temperature = std::numeric_limits<double>::quiet_NaN();
}

double HotSpotTracker::time_above(std::int32_t id) const {
    const std::int32_t s = index_.find(id);
    return s >= 0 ? time_above_[std::size_t(s)] : 0.0;
}

double HotSpotTracker::episode_time(std::int32_t id) const {
    const std::int32_t s = index_.find(id);
    return s >= 0 ? episode_[std::size_t(s)] : 0.0;
}

const HotSpotState& HotSpotTracker::update(double t, double dt_since_last,
                                           std::span<const double> temperature,
                                           std::span<const std::int32_t> id, std::span<const double> x,
                                           std::span<const double> y, double softening_temperature) {
    const std::size_t n = temperature.size();
    if (id.size() != n || x.size() != n || y.size() != n)
        throw Error(fmt::format("HotSpotTracker::update: spans of {}, {}, {} and {} particles", n, id.size(),
                                x.size(), y.size()));
    if (!(dt_since_last >= 0.0))
        throw Error(fmt::format("HotSpotTracker::update: dt_since_last = {} s must be >= 0", dt_since_last));
    bool changed = false;
    try {
        changed = index_.update(id);
        if (changed) {
            index_.carry(time_above_, 0.0);
            index_.carry(episode_, 0.0);
            index_.carry(known_, std::uint8_t(0));
        }
    } catch (const Error& e) {
        throw Error(fmt::format("HotSpotTracker::update: {}", e.what()));
    }

    HotSpotState s;
    s.time = t;
    s.hottest_temperature =
        n > 0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
    double sum_t = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double tk = temperature[k];
        const std::size_t who = std::size_t(index_.slot_of(k));
        sum_t += tk;
        if (tk > s.hottest_temperature || (tk == s.hottest_temperature && id[k] < s.hottest_id)) {
            s.hottest_temperature = tk;
            s.hottest_x = x[k];
            s.hottest_y = y[k];
            s.hottest_id = id[k];
        }
        if (tk > softening_temperature) {
            ++s.above_count;
            const double gain = known_[who] ? dt_since_last : 0.0;  // a new particle was not there before
            time_above_[who] += gain;
            episode_[who] += gain;
        } else {
            episode_[who] = 0.0;
        }
    }
    if (changed) known_.assign(known_.size(), 1);
    s.mean_temperature = n > 0 ? sum_t / double(n) : std::numeric_limits<double>::quiet_NaN();
    s.above_fraction = n > 0 ? double(s.above_count) / double(n) : 0.0;
    // Over the particles of this update; slots ascend with id, so the lowest id wins a tie.
    const std::span<const std::int32_t> ids = index_.ids();
    for (std::size_t i = 0; i < time_above_.size(); ++i) {
        if (time_above_[i] > s.longest_time_above) {
            s.longest_time_above = time_above_[i];
            s.longest_id = ids[i];
        }
        if (episode_[i] > s.longest_episode) {
            s.longest_episode = episode_[i];
            s.longest_episode_id = ids[i];
        }
    }
    state_ = s;
    return state_;
}

void HotSpotTracker::save_state(StateWriter& w) const {
    w.tag("HOTS");
    const HotSpotState& s = state_;
    for (double v : {s.time, s.hottest_temperature, s.hottest_x, s.hottest_y, s.mean_temperature, s.above_fraction,
                     s.longest_time_above, s.longest_episode})
        w.f64(v);
    for (std::int32_t v : {s.hottest_id, s.longest_id, s.longest_episode_id}) w.i32(v);
    w.u64(s.above_count);
    index_.save_state(w);
    w.vec(time_above_);
    w.vec(episode_);
}

void HotSpotTracker::load_state(StateReader& r) {
    r.expect_tag("HOTS");
    HotSpotState& s = state_;
    for (double* v : {&s.time, &s.hottest_temperature, &s.hottest_x, &s.hottest_y, &s.mean_temperature,
                      &s.above_fraction, &s.longest_time_above, &s.longest_episode})
        *v = r.f64();
    for (std::int32_t* v : {&s.hottest_id, &s.longest_id, &s.longest_episode_id}) *v = r.i32();
    s.above_count = std::size_t(r.u64());
    index_.load_state(r);
    r.vec_exact(time_above_, index_.size(), "the hot-spot times");
    r.vec_exact(episode_, index_.size(), "the hot-spot episodes");
    known_.assign(index_.size(), 1);  // every particle of the saved update was seen
}

}  // namespace hotbed
