#pragma once
// Persistent particle id -> dense slot of an observer's per-particle tables. Ids are unique, non-negative
// int32 but need not be 0..n-1, and particles come and go between calls (growth: insertion, removal), so
// an observer keeps its per-particle state by slot and asks this index where each particle's slot is.
//
// Slots are in ascending id order (so a scan over the slots breaks ties by the lowest id, whatever the
// particle order). A call with the same id set as the last one (the usual case: the particles were only
// reordered) costs one lookup per particle and allocates nothing; only a changed set is sorted again.
// Lookups go through a flat table by id while the ids are compact (at most 4 n + 1024), a hash map otherwise.
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "hotbed/core/error.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class IdIndex {
public:
    // The ids of this call, in the current particle order. Returns true when the id set differs from the
    // last call's: the slots were renumbered, so carry() every per-slot table at once. Throws
    // hotbed::Error on a negative or repeated id (the id set is then unchanged).
    bool update(std::span<const std::int32_t> id);
    // Slot of the k-th particle of the last update.
    std::int32_t slot_of(std::size_t k) const { return slot_of_[k]; }
    // Slot of `id`, -1 if it is not in the set.
    std::int32_t find(std::int32_t id) const {
        if (dense_lookup_) return id >= 0 && std::size_t(id) < dense_.size() ? dense_[std::size_t(id)] : -1;
        const auto it = sparse_.find(id);
        return it == sparse_.end() ? -1 : it->second;
    }
    std::span<const std::int32_t> ids() const { return ids_; }  // by slot, ascending
    std::size_t size() const { return ids_.size(); }

    // Moves a per-slot table from the previous id set to the current one: ids still present keep their
    // values, new ids get `fresh`, gone ids are dropped (they no longer count).
    template <class T>
    void carry(std::vector<T>& by_slot, const T& fresh) const;

    void clear();
    // Checkpoints: the id set; after load_state the slots are those of the saved index.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    void build_lookup();

    std::vector<std::int32_t> ids_, previous_ids_;  // ascending
    std::vector<std::int32_t> slot_of_;             // per particle of the last update
    bool dense_lookup_ = true;
    std::vector<std::int32_t> dense_;  // slot by id (-1: none), while the ids are compact
    std::unordered_map<std::int32_t, std::int32_t> sparse_;
    std::vector<std::uint8_t> seen_;  // per slot, to tell a repeated id from the same set
};

template <class T>
void IdIndex::carry(std::vector<T>& by_slot, const T& fresh) const {
    if (by_slot.size() != previous_ids_.size())
        throw Error("IdIndex::carry: a table of " + std::to_string(by_slot.size()) + " entries for " +
                    std::to_string(previous_ids_.size()) + " previous ids");
    std::vector<T> out(ids_.size(), fresh);
    std::size_t j = 0;  // both id lists ascending: one merge walk
    for (std::size_t s = 0; s < ids_.size(); ++s) {
        while (j < previous_ids_.size() && previous_ids_[j] < ids_[s]) ++j;
        if (j < previous_ids_.size() && previous_ids_[j] == ids_[s]) out[s] = by_slot[j];
    }
    by_slot.swap(out);
}

}  // namespace hotbed
