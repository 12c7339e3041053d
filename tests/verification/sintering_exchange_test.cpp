// Sintering with feed and withdrawal (issue 26, item 4): the bonds and the agglomerates follow particles that
// arrive and leave. A bonded pair keeps its neck, its rotation and its time in touch through a compaction
// that keeps both particles (DemSolver::particles_replaced, through the pair field table's carry); a
// withdrawn particle takes its bonds with it; and over a run with sintering, growth, feed and withdrawal the
// agglomerate tracker's counts equal a brute-force union-find over the bonds, by particle id, after every
// exchange; a restart of that run, with bonds and particles exchanged, is bit-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include "hotbed/analysis/agglomerates.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/simulation.hpp"
#include "support/dem_fixtures.hpp"
#include "support/growing_bed.hpp"
#include "support/simulation_state.hpp"

namespace hotbed::test {
namespace {

using IdPair = std::pair<std::int32_t, std::int32_t>;

// Per pair of the DEM's list, by its particles' ids (the smaller first): the value of a per-pair array.
std::map<IdPair, double> by_ids(const Particles& p, const DemSolver& dem, std::span<const double> values) {
    std::map<IdPair, double> out;
    EXPECT_EQ(values.size(), dem.pair_count());
    for (std::size_t m = 0; m < values.size(); ++m) {
        const std::int32_t a = p.id[std::size_t(dem.pair_rows()[m])], b = p.id[std::size_t(dem.pair_partners()[m])];
        out[{std::min(a, b), std::max(a, b)}] = values[m];
    }
    return out;
}

// The bonded pairs (neck > 0) by ids.
std::set<IdPair> bonds_by_ids(const Particles& p, const DemSolver& dem, const SinteringPart& bonds) {
    std::set<IdPair> out;
    for (const auto& [ids, s] : by_ids(p, dem, bonds.necks()))
        if (s > 0.0) out.insert(ids);
    return out;
}

SinteringModel melt() {
    SinteringModel s;
    s.reference_viscosity = 1e2;
    s.reference_temperature = 450.0;
    s.activation_energy = 4.0e4;
    s.softening_temperature = 430.0;
    s.surface_tension = 0.03;
    s.bridge_strength = 1.0e5;
    s.bridge_length = 0.05 * kDiameter;
    s.neck_cap = 0.3;
    s.enduring_time = contact_duration(kRestitution, 0.5 * pp_mass(), kStiffness);
    return s;
}

TEST(SinteringExchange, BondSurvivesACompactionThatKeepsBothAndGoesWithAWithdrawnParticle) {
    // ids 0 and 1: a pair pressed together by an external force at the overlap that balances it, at 450 K;
    // ids 2 and 3: two loose particles far from it and from each other. No gravity.
    const double hold = 1e-5, a = 0.5 * kDiameter;
    Particles p = particles_at({{0.05 - a + 0.5 * hold / kStiffness, 0.05, 0.0, 0.0},
                                {0.05 + a - 0.5 * hold / kStiffness, 0.05, 0.0, 0.0},
                                {0.02, 0.02, 0.0, 0.0},
                                {0.08, 0.08, 0.0, 0.0}});
    const SinteringModel s = melt();
    const double dt = s.enduring_time / 20.0;
    SinteringPart bonds(s);
    DemSolver dem(pp_law(), Box{0.1, 0.1}, dt, 0.0, 0.25 * kDiameter, 2);
    dem.attach_pair_part(bonds);
    dem.add_gas_force(true);
    std::fill(p.temperature.begin(), p.temperature.end(), 450.0);
    p.gas_fx[0] = hold;
    p.gas_fx[1] = -hold;
    dem.initialise(p);
    auto push = [&](double f) {
        for (std::size_t i = 0; i < p.size(); ++i) p.gas_fx[i] = p.id[i] == 0 ? f : p.id[i] == 1 ? -f : 0.0;
    };
    auto run = [&](int steps) {
        for (int k = 0; k < steps; ++k) dem.step(p);
    };
    run(int(0.003 / dt));
    ASSERT_EQ(bonds.bond_count(), 1u);
    const std::map<IdPair, double> neck = by_ids(p, dem, bonds.necks());
    const std::map<IdPair, double> rotation = by_ids(p, dem, bonds.bond_rotations());
    const std::map<IdPair, double> touch = by_ids(p, dem, dem.pair_fields().find("sintering_touch_time")->values);
    ASSERT_GT(neck.at({0, 1}), 0.0);
    ASSERT_GT(touch.at({0, 1}), s.enduring_time);

    // The compaction: id 2 withdrawn, a new particle (id 10) fed far from the others. The kept pair's
    // histories are the ones it had, bit for bit.
    {
        std::vector<std::int32_t> keep, from;
        for (std::int32_t i = 0; i < std::int32_t(p.size()); ++i)
            if (p.id[std::size_t(i)] != 2) keep.push_back(i);
        p.keep_only(keep);
        from = keep;
        const std::size_t k = p.size();
        p.resize(k + 1);
        p.set_sphere(k, a, kDensity);
        p.x[k] = 0.08, p.y[k] = 0.02, p.id[k] = 10, p.temperature[k] = 450.0;
        from.push_back(-1);
        dem.particles_replaced(p, from);
    }
    push(hold);
    EXPECT_EQ(bonds.bond_count(), 1u);
    EXPECT_EQ(bonds_by_ids(p, dem, bonds), (std::set<IdPair>{{0, 1}}));
    EXPECT_EQ(by_ids(p, dem, bonds.necks()).at({0, 1}), neck.at({0, 1}));
    EXPECT_EQ(by_ids(p, dem, bonds.bond_rotations()).at({0, 1}), rotation.at({0, 1}));
    EXPECT_EQ(by_ids(p, dem, dem.pair_fields().find("sintering_touch_time")->values).at({0, 1}), touch.at({0, 1}));
    // and the bond goes on acting: it holds and its neck grows (hot, in touch)
    run(200);
    ASSERT_EQ(bonds.bond_count(), 1u);
    EXPECT_GT(by_ids(p, dem, bonds.necks()).at({0, 1}), neck.at({0, 1}));

    // The withdrawal of id 1: its bond leaves with it; the partner that stays has none and no pair with it.
    {
        std::vector<std::int32_t> keep;
        for (std::int32_t i = 0; i < std::int32_t(p.size()); ++i)
            if (p.id[std::size_t(i)] != 1) keep.push_back(i);
        p.keep_only(keep);
        dem.particles_replaced(p, keep);
    }
    push(0.0);
    EXPECT_EQ(bonds.bond_count(), 0u);
    EXPECT_TRUE(bonds_by_ids(p, dem, bonds).empty());
    EXPECT_EQ(bonds.necks().size(), dem.pair_count());
    for (const auto& [ids, v] : by_ids(p, dem, bonds.necks())) EXPECT_NE(ids.second, 1);
    run(200);
    EXPECT_EQ(bonds.bond_count(), 0u);  // no bond comes back from a stale history
}

// The agglomerates by a union-find of their own over the bonded id pairs: the count of clusters of two or
// more and the size of each, largest first.
struct Clusters {
    std::size_t bonds = 0;
    std::vector<std::size_t> sizes;
};
Clusters brute_force(const std::set<IdPair>& bonds) {
    std::map<std::int32_t, std::int32_t> parent;
    auto root = [&](std::int32_t i) {
        while (parent.at(i) != i) i = parent.at(i);
        return i;
    };
    for (const auto& [a, b] : bonds) parent.emplace(a, a), parent.emplace(b, b);
    for (const auto& [a, b] : bonds) {
        const std::int32_t ra = root(a), rb = root(b);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    std::map<std::int32_t, std::size_t> size;
    for (const auto& [i, unused] : parent) ++size[root(i)];
    Clusters c;
    c.bonds = bonds.size();
    for (const auto& [r, n] : size) c.sizes.push_back(n);
    std::sort(c.sizes.rbegin(), c.sizes.rend());
    return c;
}

// The growing bed fed and withdrawn (as continuous_test's), above its softening point: bonds form in the
// settled bed's enduring contacts, particles that carry bonds are withdrawn, fresh ones arrive.
Case sintering_continuous_bed() {
    Case c = continuous_bed();
    c.name = "sintering_continuous_bed";
    c.sintering.enabled = true;
    c.reaction.softening_temperature = 330.0;
    c.sintering.reference_temperature = 343.0;
    c.sintering.reference_viscosity = 1e2;
    return c;
}

TEST(SinteringExchange, AgglomeratesEqualAUnionFindOverTheBondsAfterEveryExchange) {
    const Case c = sintering_continuous_bed();
    Simulation sim(c, 2);
    ASSERT_TRUE(sim.has_exchange());
    ASSERT_TRUE(sim.sintering() != nullptr);
    AgglomerateTracker tracker(c.bed.width);
    int exchanges = 0, withdrawn_bonded = 0, checked_with_bonds = 0;
    std::set<IdPair> bonds = bonds_by_ids(sim.particles(), sim.dem(), *sim.sintering());
    std::uint64_t moved = 0;
    while (sim.time() < 0.04) {
        sim.step();
        const ExchangeTotals& e = sim.exchange_totals();
        const std::uint64_t now = std::uint64_t(e.fed + e.withdrawn);
        const std::set<IdPair> after = bonds_by_ids(sim.particles(), sim.dem(), *sim.sintering());
        if (now != moved) {
            moved = now;
            ++exchanges;
            const Particles& p = sim.particles();
            const std::set<std::int32_t> present(p.id.begin(), p.id.end());
            // a bonded particle that left took its bonds: none names an absent id
            for (const auto& [a, b] : bonds)
                if (!present.count(a) || !present.count(b)) ++withdrawn_bonded;
            for (const auto& [a, b] : after) ASSERT_TRUE(present.count(a) && present.count(b));
            ASSERT_EQ(sim.sintering()->necks().size(), sim.dem().pair_count());
            const AgglomerateStatistics& s =
                tracker.update(sim.time(), {sim.dem().pair_row_starts(), sim.dem().pair_partners(), sim.sintering()->necks()},
                               {p.mass, p.x, p.y, p.radius, p.id});
            const Clusters expected = brute_force(after);
            ASSERT_EQ(s.bonds, expected.bonds) << "t = " << sim.time();
            ASSERT_EQ(s.agglomerates, expected.sizes.size()) << "t = " << sim.time();
            std::vector<std::size_t> sizes;
            for (const Agglomerate& g : tracker.clusters()) sizes.push_back(g.particles);
            std::sort(sizes.rbegin(), sizes.rend());
            ASSERT_EQ(sizes, expected.sizes) << "t = " << sim.time();
            // every cluster the tracker names holds only particles of the bed, each in one cluster
            std::size_t members = 0;
            for (const std::int32_t k : tracker.cluster_of()) members += k >= 0;
            EXPECT_EQ(members, std::accumulate(expected.sizes.begin(), expected.sizes.end(), std::size_t(0)));
            checked_with_bonds += expected.bonds > 0;
        }
        bonds = after;
    }
    std::printf("[ report ] sintering with feed and withdrawal: %d exchanges (%d with bonds), %d bonds left with "
                "a withdrawn particle, %zu bonds at %.3f s\n",
                exchanges, checked_with_bonds, withdrawn_bonded, bonds.size(), sim.time());
    EXPECT_GT(exchanges, 10);
    EXPECT_GT(checked_with_bonds, 5);
    EXPECT_GT(withdrawn_bonded, 0);  // the run did withdraw bonded particles
}

TEST(SinteringExchange, RestartWithBondsAndExchangesIsBitIdentical) {
    const Case c = sintering_continuous_bed();
    Simulation straight(c, 2);
    straight.run_until(0.02);
    const std::string at_half = state_of(straight);
    const double exchanged = straight.exchange_totals().fed + straight.exchange_totals().withdrawn;
    straight.run_until(0.03);
    EXPECT_GT(straight.exchange_totals().fed + straight.exchange_totals().withdrawn, exchanged);
    EXPECT_GT(straight.sintering()->bond_count(), 0u);
    Simulation restarted(c, 2);
    StateReader r(at_half, "the checkpoint");
    restarted.load_state(r);
    restarted.run_until(0.03);
    EXPECT_EQ(state_of(restarted), state_of(straight));
}

}  // namespace
}  // namespace hotbed::test
