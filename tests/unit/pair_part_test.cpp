// The DEM's pair-part interface (dem/pair_part.hpp, issue 26): a part written in a test, with a law of its
// own and a per-pair history, acts on the pairs through the interface alone. A constant attraction F0
// between particles within a reach of touching is exact under velocity Verlet (a constant force): two
// particles at rest move as x = x0 +- F0 t^2 / (2 m) until they touch; its history row is carried through
// rebuilds; a step where the part does not act leaves the kernel's forces; a reach beyond the list's skin is
// refused at initialise.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hotbed/core/error.hpp"
#include "hotbed/dem/pair_fields.hpp"
#include "hotbed/dem/pair_part.hpp"
#include "support/dem_fixtures.hpp"

namespace hotbed::test {
namespace {

// F0 attracting every pair whose gap is below `reach`; counts, per pair, the steps it was within it.
class ToyAttraction final : public PairForcePart {
public:
    ToyAttraction(double f0, double reach) : f0_(f0), reach_(reach) {}
    bool on = true;               // prepare's answer
    int rebuilds_seen = 0;        // list_rebuilt calls
    std::vector<double>* steps_near = nullptr;

    void add_rows(PairFields& rows) override { steps_near = &rows.add("toy_steps_near").values; }
    void check_reach(double skin) const override {
        if (!(reach_ < skin)) throw Error("the toy's reach is beyond the skin");
    }
    void list_rebuilt(std::size_t, int) override { ++rebuilds_seen; }
    void histories_changed() override {}
    bool prepare(const Particles&, int) override { return on; }
    void before_kernel(const Particles&, const PairStep&, std::size_t, std::size_t, int) override {}
    void after_kernel(const Particles& p, const PairStep& s, std::size_t begin, std::size_t end, int) override {
        for (std::size_t m = begin; m < end; ++m) {
            const std::int32_t i = s.row_of[m], j = s.partner[m];
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], d = std::hypot(dx, dy);
            if (d - (p.radius[i] + p.radius[j]) >= reach_) continue;
            s.fx[m] += f0_ * dx / d;  // on i, toward j (j gets the opposite in the gather)
            s.fy[m] += f0_ * dy / d;
            (*steps_near)[m] += 1.0;
        }
    }

private:
    double f0_, reach_;
};

constexpr double kF0 = 1e-6;  // N
constexpr double kSkin = 0.3 * kDiameter;

// Two particles 0.1 d apart, at rest, no gravity; a third far away (moved to force rebuilds).
Particles three() {
    return particles_at({{0.05 - 0.55 * kDiameter, 0.05, 0.0, 0.0},
                         {0.05 + 0.55 * kDiameter, 0.05, 0.0, 0.0},
                         {0.02, 0.08, 0.0, 0.0}});
}

TEST(PairPart, ConstantAttractionIsExactUnderVerletAndConservesMomentum) {
    Particles p = three();
    const double dt = 1e-5;
    ToyAttraction toy(kF0, 0.2 * kDiameter);
    DemSolver dem(pp_law(), Box{0.1, 0.1}, dt, 0.0, kSkin, 1);
    dem.attach_pair_part(toy);
    dem.initialise(p);
    const std::size_t a = index_of(p, 0), b = index_of(p, 1);
    EXPECT_EQ(p.fx[a], kF0);   // the part's force alone (the pair does not touch)
    EXPECT_EQ(p.fx[b], -kF0);
    EXPECT_EQ(p.fy[a], 0.0);
    // until contact: gap(t) = 0.1 d - F0 t^2 / m
    const double m = p.mass[a];
    const int steps = 200;  // t = 2 ms: the gap closes by F0 t^2 / m = 5.7e-6 m of its 1e-4
    for (int s = 0; s < steps; ++s) dem.step(p);
    const double t = steps * dt;
    const double shift = 0.5 * kF0 * t * t / m;
    EXPECT_NEAR(p.x[index_of(p, 0)], 0.05 - 0.55 * kDiameter + shift, 1e-15);
    EXPECT_NEAR(p.x[index_of(p, 1)], 0.05 + 0.55 * kDiameter - shift, 1e-15);
    EXPECT_EQ(p.vx[index_of(p, 0)] + p.vx[index_of(p, 1)], 0.0);  // Newton's third law, exactly
    EXPECT_NEAR(p.vx[index_of(p, 0)], kF0 * t / m, 1e-12 * kF0 * t / m);
}

TEST(PairPart, ItsHistoryRowIsCarriedThroughRebuilds) {
    Particles p = three();
    ToyAttraction toy(kF0, 0.2 * kDiameter);
    DemSolver dem(pp_law(), Box{0.1, 0.1}, 1e-5, 0.0, kSkin, 2);
    dem.attach_pair_part(toy);
    dem.initialise(p);  // 1 step within reach (initialise computes the forces)
    for (int s = 0; s < 9; ++s) dem.step(p);
    const std::int64_t before = dem.rebuild_count();
    const int seen = toy.rebuilds_seen;
    // the far particle jumps by more than skin / 2: the next step rebuilds the list (and re-sorts)
    p.x[index_of(p, 2)] += kSkin;
    dem.step(p);
    ASSERT_EQ(dem.rebuild_count(), before + 1);
    EXPECT_EQ(toy.rebuilds_seen, seen + 1);
    ASSERT_EQ(toy.steps_near->size(), dem.pair_count());
    double counted = 0;
    for (std::size_t m = 0; m < dem.pair_count(); ++m) counted = std::max(counted, (*toy.steps_near)[m]);
    EXPECT_EQ(counted, 11.0);  // 1 + 9 + 1 steps near, through the rebuild
}

TEST(PairPart, AStepWhereItDoesNotActLeavesTheKernelsForces) {
    Particles p = three();
    ToyAttraction toy(kF0, 0.2 * kDiameter);
    toy.on = false;
    DemSolver dem(pp_law(), Box{0.1, 0.1}, 1e-5, 0.0, kSkin, 1);
    dem.attach_pair_part(toy);
    dem.initialise(p);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.fx[i], 0.0);
}

TEST(PairPart, AReachBeyondTheSkinIsRefused) {
    Particles p = three();
    ToyAttraction toy(kF0, 2.0 * kSkin);
    DemSolver dem(pp_law(), Box{0.1, 0.1}, 1e-5, 0.0, kSkin, 1);
    dem.attach_pair_part(toy);
    EXPECT_THROW(dem.initialise(p), Error);
}

}  // namespace
}  // namespace hotbed::test
