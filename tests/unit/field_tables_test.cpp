// The field tables (dem/particles.hpp, dem/pair_fields.hpp): a per-particle array and a per-pair history that
// only this test adds are sized, follow their particles and pairs through a list rebuild that reorders the
// particles, through the compaction after a withdrawal and a feed, and through a checkpoint, with no other
// code knowing of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/dem/dem_solver.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed {
namespace {

using test::kDensity;
using test::kDiameter;

constexpr double kWidth = 0.02, kHeight = 0.02, kSkin = 0.2e-3;
constexpr int kColumns = 6, kRows = 5;

// The test's own values: a function of the particle's persistent id, and of the pair's two ids (never 0).
double particle_value(std::int32_t id) { return 1.5 * id + 0.25; }
double pair_value(std::int32_t a, std::int32_t b) { return 1000.0 * std::min(a, b) + std::max(a, b) + 0.5; }

// A lattice of spheres 0.3 skin apart (listed with their four lattice neighbours, not with the diagonals),
// at rest, no gravity: nothing moves unless the test moves it.
Particles lattice() {
    Particles p;
    p.resize(std::size_t(kColumns * kRows));
    p.set_spheres(0.5 * kDiameter, kDensity);
    const double pitch = kDiameter + 0.3 * kSkin;
    for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kColumns; ++c) {
            const std::size_t i = std::size_t(r * kColumns + c);
            p.x[i] = 0.004 + c * pitch;
            p.y[i] = 0.004 + r * pitch;
        }
    return p;
}

// The pairs of the list by their particles' ids, with the history row's value.
std::map<std::pair<std::int32_t, std::int32_t>, double> pairs_by_id(const Particles& p, const DemSolver& dem,
                                                                    const PairField& row) {
    std::map<std::pair<std::int32_t, std::int32_t>, double> out;
    EXPECT_EQ(row.values.size(), dem.pair_count());
    for (std::size_t m = 0; m < dem.pair_count(); ++m) {
        const std::int32_t a = p.id[std::size_t(dem.pair_rows()[m])], b = p.id[std::size_t(dem.pair_partners()[m])];
        out[{std::min(a, b), std::max(a, b)}] = row.values[m];
    }
    return out;
}

void expect_particle_field(const Particles& p, std::size_t field, std::int32_t new_from = 1 << 30) {
    ASSERT_EQ(p.added[field].values.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_EQ(p.added[field].values[i], p.id[i] >= new_from ? 0.0 : particle_value(p.id[i])) << "id " << p.id[i];
}

TEST(FieldTables, AFieldAndAPairHistoryOfATestFollowRebuildCompactionAndCheckpoint) {
    Particles p = lattice();
    const std::size_t field = p.add_field("test_charge");
    const std::size_t slab_field = p.add_field("test_slab_only", true);
    for (std::size_t i = 0; i < p.size(); ++i) p.added[field].values[i] = particle_value(p.id[i]);
    DemSolver dem(test::pp_law(), Box{kWidth, kHeight}, 1e-6, 0.0, kSkin, 2);
    PairField& history = dem.pair_fields().add("test_history");
    const PairField& slab_history = dem.pair_fields().add("test_slab_history", true);
    dem.initialise(p);

    // sized: one value per pair (zeros), the slab-only ones empty in 2-D
    const std::size_t lattice_pairs = std::size_t(kRows * (kColumns - 1) + kColumns * (kRows - 1));
    ASSERT_EQ(dem.pair_count(), lattice_pairs);
    ASSERT_EQ(history.values.size(), lattice_pairs);
    EXPECT_TRUE(std::all_of(history.values.begin(), history.values.end(), [](double v) { return v == 0.0; }));
    EXPECT_TRUE(slab_history.values.empty());
    EXPECT_TRUE(p.added[slab_field].values.empty());
    EXPECT_TRUE(dem.pair_fields().find("spring_y")->values.empty());
    expect_particle_field(p, field);  // permuted by initialise's sort

    for (std::size_t m = 0; m < dem.pair_count(); ++m)
        history.values[m] = pair_value(p.id[std::size_t(dem.pair_rows()[m])], p.id[std::size_t(dem.pair_partners()[m])]);

    // A rebuild that reorders every particle: the lattice mirrored in x (the same pairs, the sort reverses
    // each row). The moved particles make begin_step rebuild.
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] = kWidth - p.x[i];
    const std::vector<std::int32_t> ids_before = p.id;
    const std::int64_t rebuilds = dem.rebuild_count();
    dem.step(p);
    ASSERT_EQ(dem.rebuild_count(), rebuilds + 1);
    ASSERT_NE(p.id, ids_before);  // permuted
    expect_particle_field(p, field);
    {
        const auto pairs = pairs_by_id(p, dem, history);
        ASSERT_EQ(pairs.size(), lattice_pairs);
        for (const auto& [ids, v] : pairs) EXPECT_EQ(v, pair_value(ids.first, ids.second));
    }

    // A withdrawal of three particles and a feed of one where a withdrawn one stood (the compaction):
    // the kept pairs keep their values, the fresh particle's pairs start at 0, the kept particles' field too.
    const std::vector<std::int32_t> withdraw_ids = {7, 8, 20};  // lattice (1,1), (2,1), (2,3)
    std::vector<std::int32_t> keep, from;
    double place[2] = {};
    for (std::int32_t i = 0; i < std::int32_t(p.size()); ++i) {
        if (std::find(withdraw_ids.begin(), withdraw_ids.end(), p.id[std::size_t(i)]) == withdraw_ids.end())
            keep.push_back(i);
        else if (p.id[std::size_t(i)] == 8)
            place[0] = p.x[std::size_t(i)], place[1] = p.y[std::size_t(i)];
    }
    p.keep_only(keep);
    from = keep;
    const std::size_t fresh = p.size();
    p.resize(fresh + 1);
    p.set_sphere(fresh, 0.5 * kDiameter, kDensity);
    p.x[fresh] = place[0];
    p.y[fresh] = place[1];
    const std::int32_t fresh_id = 100;
    p.id[fresh] = fresh_id;
    from.push_back(-1);
    dem.particles_replaced(p, from);
    expect_particle_field(p, field, fresh_id);
    {
        const auto pairs = pairs_by_id(p, dem, history);
        // the lattice's pairs less those of the withdrawn (7: 4, 8: 4 less the pair 7-8, 20: 4), plus the
        // fresh particle's in 8's place (4 less the pair with 7, which left)
        ASSERT_EQ(pairs.size(), lattice_pairs - 11 + 3);
        int fresh_pairs = 0;
        for (const auto& [ids, v] : pairs) {
            EXPECT_TRUE(std::find(withdraw_ids.begin(), withdraw_ids.end(), ids.first) == withdraw_ids.end());
            EXPECT_TRUE(std::find(withdraw_ids.begin(), withdraw_ids.end(), ids.second) == withdraw_ids.end());
            if (ids.second == fresh_id) {
                ++fresh_pairs;
                EXPECT_EQ(v, 0.0);
            } else {
                EXPECT_EQ(v, pair_value(ids.first, ids.second));
            }
        }
        EXPECT_EQ(fresh_pairs, 3);
    }

    // A checkpoint restores both, in a solver and a bed whose parts add the same rows.
    StateWriter w;
    p.save_state(w);
    dem.save_state(w);
    Particles q = lattice();
    q.add_field("test_charge");
    q.add_field("test_slab_only", true);
    q.resize(p.size());
    DemSolver restored(test::pp_law(), Box{kWidth, kHeight}, 1e-6, 0.0, kSkin, 2);
    const PairField& restored_history = restored.pair_fields().add("test_history");
    restored.pair_fields().add("test_slab_history", true);
    for (std::size_t i = 0; i < q.size(); ++i) q.x[i] = p.x[i], q.y[i] = p.y[i];  // a bed to initialise
    restored.initialise(q);
    StateReader r(w.bytes(), "test state");
    q.load_state(r, p.size());
    restored.load_state(r, q);
    EXPECT_TRUE(r.at_end());
    EXPECT_EQ(q.added[field].values, p.added[field].values);
    EXPECT_EQ(q.id, p.id);
    EXPECT_EQ(restored_history.values, history.values);
    EXPECT_EQ(restored.pair_fields().find("spring")->values, dem.pair_fields().find("spring")->values);

    // a case whose parts keep other rows does not read it
    Particles other = q;
    DemSolver without(test::pp_law(), Box{kWidth, kHeight}, 1e-6, 0.0, kSkin, 2);
    without.initialise(other);
    StateReader again(w.bytes(), "test state");
    other.load_state(again, p.size());
    EXPECT_THROW(without.load_state(again, other), Error);
    Particles plain = lattice();
    plain.resize(p.size());
    StateReader third(w.bytes(), "test state");
    EXPECT_THROW(plain.load_state(third, p.size()), Error);
}

// A row added once the list exists is sized to it at once (a part that starts after the DEM, as contact heat).
TEST(FieldTables, ARowAddedLaterIsSizedToTheList) {
    Particles p = lattice();
    DemSolver dem(test::pp_law(), Box{kWidth, kHeight}, 1e-6, 0.0, kSkin, 1);
    dem.initialise(p);
    const PairField& late = dem.pair_fields().add("late");
    EXPECT_EQ(late.values.size(), dem.pair_count());
    const std::size_t f = p.add_field("late_particle");
    EXPECT_EQ(p.added[f].values.size(), p.size());
}

// A cache row (saved = false) is carried like any row but not checkpointed: the state holds only the saved
// rows, and after a restore the cache is zeros (the part takes it again).
TEST(FieldTables, ACacheRowIsCarriedButNotCheckpointed) {
    PairFields rows;
    PairField& kept = rows.add("kept");
    PairField& cache = rows.add("cache", false, false);
    rows.resize(3);
    for (std::size_t m = 0; m < 3; ++m) kept.values[m] = 1.0 + double(m), cache.values[m] = 10.0 + double(m);
    rows.keep_old();
    rows.resize(2);
    const std::int32_t origin[2] = {2, -1};
    rows.carry(origin, 0, 2);
    EXPECT_EQ(cache.values[0], 12.0);
    EXPECT_EQ(cache.values[1], 0.0);
    StateWriter w;
    rows.save_state(w);
    PairFields plain;  // the same table without the cache reads the same state: it holds only "kept"
    plain.add("kept");
    plain.resize(2);
    StateReader r(w.bytes(), "test state");
    plain.load_state(r);
    EXPECT_EQ(plain.begin()->values[0], 3.0);
    PairFields again;
    again.add("kept");
    const PairField& restored = again.add("cache", false, false);
    again.resize(2);
    StateReader r2(w.bytes(), "test state");
    again.load_state(r2);
    EXPECT_EQ(restored.values, (std::vector<double>{0.0, 0.0}));
}

}  // namespace
}  // namespace hotbed
