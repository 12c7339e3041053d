#include "hotbed/analysis/id_index.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hotbed/core/state_io.hpp"

namespace hotbed {

bool IdIndex::update(std::span<const std::int32_t> id) {
    const std::size_t n = id.size();
    slot_of_.resize(n);
    // Same set: every id found, none twice (n ids onto n slots).
    bool same = n == ids_.size();
    if (same) {
        seen_.assign(n, 0);
        for (std::size_t k = 0; k < n; ++k) {
            const std::int32_t s = find(id[k]);
            if (s < 0 || seen_[std::size_t(s)]) {
                same = false;
                break;
            }
            seen_[std::size_t(s)] = 1;
            slot_of_[k] = s;
        }
    }
    if (same) return false;

    std::vector<std::int32_t> sorted(id.begin(), id.end());
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty() && sorted.front() < 0)
        throw Error(fmt::format("negative particle id {}", sorted.front()));
    if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
        throw Error(fmt::format("particle id {} appears twice", *twice));
    previous_ids_.swap(ids_);
    ids_.swap(sorted);
    build_lookup();
    for (std::size_t k = 0; k < n; ++k) slot_of_[k] = find(id[k]);
    return true;
}

void IdIndex::build_lookup() {
    dense_.clear();
    sparse_.clear();
    const std::size_t span = ids_.empty() ? 0 : std::size_t(ids_.back()) + 1;
    dense_lookup_ = span <= 4 * ids_.size() + 1024;
    if (dense_lookup_) {
        dense_.assign(span, -1);
        for (std::size_t s = 0; s < ids_.size(); ++s) dense_[std::size_t(ids_[s])] = std::int32_t(s);
    } else {
        sparse_.reserve(ids_.size());
        for (std::size_t s = 0; s < ids_.size(); ++s) sparse_.emplace(ids_[s], std::int32_t(s));
    }
}

void IdIndex::clear() {
    ids_.clear();
    previous_ids_.clear();
    slot_of_.clear();
    build_lookup();
}

void IdIndex::save_state(StateWriter& w) const { w.vec(ids_); }

void IdIndex::load_state(StateReader& r) {
    std::vector<std::int32_t> ids;
    r.vec(ids);
    if (!ids.empty() && ids.front() < 0) r.fail("a negative particle id");
    for (std::size_t s = 1; s < ids.size(); ++s)
        if (ids[s] <= ids[s - 1]) r.fail("particle ids not ascending");
    ids_ = std::move(ids);
    previous_ids_ = ids_;
    slot_of_.clear();
    build_lookup();
}

}  // namespace hotbed
