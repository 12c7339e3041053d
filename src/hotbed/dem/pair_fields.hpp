#pragma once
// The pair field table: every per-pair history of the DEM's half list is one row (the tangential spring
// and, in a 3-D slab, its y and z components; sintering's neck, time in touch and bond rotation; contact
// heat's time in touch). DemSolver owns the table and drives every row alike:
//   - resize: each row has one value per pair of the list (a slab-only row none in 2-D);
//   - carry: at a rebuild, and so at the compaction after feed and withdrawal (particles_replaced rebuilds),
//     each pair takes the value it had in the list before, through the pair origin index
//     (DemSolver::pair_origins()); a new pair, or one with a particle that left, starts at 0;
//   - checkpoint: DemSolver::save_state writes every row by name, load_state reads them back.
// A part that needs a per-pair history (in DemSolver or outside it, like ContactHeat) adds a row when it is
// on, keeps the reference, and reads and writes row.values as a plain array between rebuilds; nothing else.
// A row exists only while its part is on, so a case without the part has neither its values nor its bytes.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

namespace hotbed {

class StateReader;
class StateWriter;

struct PairField {
    std::string name;             // in checkpoint messages
    bool slab_only = false;       // exists only in a 3-D slab: empty in 2-D
    bool saved = true;            // false: a cache the part can take again (carried, not checkpointed; 0 after
                                  // a restore)
    std::vector<double> values;   // per pair of the list, in its order (take data() again after a rebuild)
    std::vector<double> old;      // during a rebuild: the values of the list before (the carry's source)
};

class PairFields {
public:
    // A new row, sized to the list as it stands (zeros). The reference stays valid for the table's life.
    PairField& add(std::string_view name, bool slab_only = false, bool saved = true);
    // 3: the slab-only rows exist (call before the first resize)
    void set_dimension(int dimension) { dimension_ = dimension; }
    std::size_t size() const { return rows_.size(); }
    std::size_t pair_count() const { return pairs_; }
    const PairField* find(std::string_view name) const;
    auto begin() { return rows_.begin(); }
    auto end() { return rows_.end(); }
    auto begin() const { return rows_.begin(); }
    auto end() const { return rows_.end(); }

    // Before a rebuild: each row's values become its old values (a swap, no copy).
    void keep_old();
    // Room for `pairs` pairs in every row that exists (and its old values), so that rebuilds do not allocate.
    void reserve(std::size_t pairs);
    // Every row for `pairs` pairs (new entries 0; no allocation once a row has held as many).
    void resize(std::size_t pairs);
    // The carry of the pairs [begin, end) of the new list: values[m] = old[origin[m]], or 0 where
    // origin[m] < 0. Threads may carry disjoint ranges at once.
    void carry(const std::int32_t* origin, std::size_t begin, std::size_t end);

    // Checkpoints: every saved row, by name, in the order the parts added them; load_state needs the same
    // rows (the same parts on) and resize() to have been called for the list read; an unsaved row (a cache)
    // is zeros after it.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    bool present(const PairField& row) const { return !row.slab_only || dimension_ == 3; }
    std::uint64_t saved_count() const;
    std::deque<PairField> rows_;  // a deque: add() keeps the earlier rows' addresses
    int dimension_ = 2;
    std::size_t pairs_ = 0;
};

}  // namespace hotbed
