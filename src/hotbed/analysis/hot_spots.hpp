#pragma once
// Hot-spot observer (Figs. 8-9 of Kaneko, Shiojima & Horio 1999: particles in dead zones and eddy cores
// heat above the softening point of the polymer, about 430 K for PP and 400 K for PE). Per update: the
// hottest particle, how many particles are above the softening temperature, and per particle (by
// persistent id, since particles are reordered, inserted and removed between calls) the time spent above it.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/analysis/id_index.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

struct HotSpotState {
    double time = 0.0;                        // s, of the last update
    double hottest_temperature = 0.0;         // K (NaN before any particle was seen)
    double hottest_x = 0.0, hottest_y = 0.0;  // m
    std::int32_t hottest_id = -1;             // lowest id among equally hot particles
    double mean_temperature = 0.0;            // K, all particles
    std::size_t above_count = 0;              // particles with T > softening temperature
    double above_fraction = 0.0;              // above_count / particles
    // Accumulated time above the softening temperature (total over all episodes), s, and whose.
    double longest_time_above = 0.0;
    std::int32_t longest_id = -1;  // -1 while no particle has been above
    // Longest CURRENT uninterrupted episode above (resets when the particle cools below), s, and whose.
    double longest_episode = 0.0;
    std::int32_t longest_episode_id = -1;
};

class HotSpotTracker {
public:
    // Ids: any unique non-negative int32. A particle new to an update (inserted) starts with no time above
    // and gains none in that update; one missing from an update (removed) is dropped: its times no longer
    // count. particle_count: a size hint.
    explicit HotSpotTracker(std::size_t particle_count = 0);

    // One observation at time t. The state seen now is taken to have held over the last dt_since_last
    // seconds (backward rectangle rule): a particle above the softening temperature now gains dt_since_last
    // of time above (if it was there at the last call). Pass 0 on the first call. Throws hotbed::Error on
    // spans of different lengths, a negative or repeated id or a negative dt_since_last.
    const HotSpotState& update(double t, double dt_since_last, std::span<const double> temperature,
                               std::span<const std::int32_t> id, std::span<const double> x,
                               std::span<const double> y, double softening_temperature);
    void reset();
    void save_state(StateWriter& w) const;  // checkpoints: the accumulated state
    void load_state(StateReader& r);

    const HotSpotState& state() const { return state_; }
    // Accumulated / current-episode time above the softening temperature of particle `id`, s (0 if not in
    // the last update).
    double time_above(std::int32_t id) const;
    double episode_time(std::int32_t id) const;
    // The ids of the last update, ascending, and their accumulated times above (same order).
    std::span<const std::int32_t> ids() const { return index_.ids(); }
    std::span<const double> time_above_by_slot() const { return time_above_; }

private:
    HotSpotState state_;
    IdIndex index_;
    std::vector<double> time_above_;   // by slot of index_
    std::vector<double> episode_;      // by slot of index_
    std::vector<std::uint8_t> known_;  // by slot: 0 for a particle new to this update
};

}  // namespace hotbed
