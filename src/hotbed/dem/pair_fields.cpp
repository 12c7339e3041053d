#include "hotbed/dem/pair_fields.hpp"

#include <fmt/format.h>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

PairField& PairFields::add(std::string_view name, bool slab_only, bool saved) {
    PairField& row = rows_.emplace_back();
    row.name = std::string(name);
    row.slab_only = slab_only;
    row.saved = saved;
    row.values.assign(present(row) ? pairs_ : 0, 0.0);
    return row;
}

const PairField* PairFields::find(std::string_view name) const {
    for (const PairField& row : rows_)
        if (row.name == name) return &row;
    return nullptr;
}

void PairFields::keep_old() {
    for (PairField& row : rows_) row.old.swap(row.values);
}

void PairFields::reserve(std::size_t pairs) {
    for (PairField& row : rows_)
        if (present(row)) row.values.reserve(pairs), row.old.reserve(pairs);
}

void PairFields::resize(std::size_t pairs) {
    pairs_ = pairs;
    for (PairField& row : rows_) row.values.resize(present(row) ? pairs : 0);
}

void PairFields::carry(const std::int32_t* __restrict origin, std::size_t begin, std::size_t end) {
    for (PairField& row : rows_) {
        if (!present(row)) continue;
        const double* __restrict from = row.old.data();
        double* __restrict to = row.values.data();
        for (std::size_t m = begin; m < end; ++m) {
            const std::int32_t q = origin[m];
            to[m] = q >= 0 ? from[q] : 0.0;
        }
    }
}

std::uint64_t PairFields::saved_count() const {
    std::uint64_t count = 0;
    for (const PairField& row : rows_) count += row.saved;
    return count;
}

void PairFields::save_state(StateWriter& w) const {
    w.tag("PAIR");
    w.u64(saved_count());
    for (const PairField& row : rows_) {
        if (!row.saved) continue;
        w.text(row.name);
        w.vec(row.values);
    }
}

void PairFields::load_state(StateReader& r) {
    r.expect_tag("PAIR");
    const std::uint64_t count = r.u64();
    if (count != saved_count())
        throw Error(fmt::format("{}: the checkpoint has {} per-pair histories, this case's parts keep {} (a part "
                                "such as sintering or contact heat is on in one and off in the other)",
                                r.what(), count, saved_count()));
    for (PairField& row : rows_) {
        if (!row.saved) {
            row.values.assign(present(row) ? pairs_ : 0, 0.0);
            continue;
        }
        const std::string name = r.text();
        if (name != row.name)
            throw Error(fmt::format("{}: the checkpoint's per-pair history '{}' stands where this case keeps '{}'",
                                    r.what(), name, row.name));
        r.vec_exact(row.values, present(row) ? pairs_ : 0, row.name);
    }
}

}  // namespace hotbed
