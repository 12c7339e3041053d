// Robust hot-spot measures (analysis/hot_spot_measures.hpp) against closed forms: a percentile of a known
// set, the time-averaged cell means of a constructed temperature field on the paper's 20 x 52 sampling
// cells (Eqs. 9-12), and a hottest particle that touches a wall left out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "hotbed/analysis/hot_spot_measures.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {
namespace {

// The paper's short bed (Table 1) and its sampling grid.
constexpr double kWidth = 0.154, kHeight = 0.3825;
constexpr int kCols = 20, kRows = 52;
constexpr double kDx = kWidth / kCols, kDy = kHeight / kRows;

MixingIndexConfig paper_cells() { return MixingIndexConfig{kWidth, kHeight, kCols, kRows, 10}; }

// per_side^2 particles strictly inside every sampling cell; temperature field(i, j) for cell (i, j).
template <class Field>
void fill(int per_side, Field field, std::vector<double>& x, std::vector<double>& y, std::vector<double>& T) {
    x.clear(), y.clear(), T.clear();
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kCols; ++i)
            for (int b = 0; b < per_side; ++b)
                for (int a = 0; a < per_side; ++a) {
                    x.push_back((i + (a + 0.5) / per_side) * kDx);
                    y.push_back((j + (b + 0.5) / per_side) * kDy);
                    T.push_back(field(i, j));
                }
}

TEST(Quantile, OfOneToAThousandIsLinearBetweenRanks) {
    // Values 1 .. 1000 shuffled: h = 999 q, the value v_floor(h) + frac(h) (one apart) = 1 + h.
    std::vector<double> v(1000);
    std::iota(v.begin(), v.end(), 1.0);
    std::shuffle(v.begin(), v.end(), std::mt19937(7));
    std::vector<double> scratch;
    scratch.reserve(v.size());
    const double* buffer = scratch.data();
    for (double q : {0.0, 0.25, 0.5, 0.9, 0.999, 1.0}) EXPECT_NEAR(quantile(v, q, scratch), 1.0 + 999.0 * q, 1e-9) << q;
    EXPECT_DOUBLE_EQ(quantile(v, 0.999, scratch), 999.001);
    EXPECT_EQ(scratch.data(), buffer);  // no reallocation: the reserved buffer was used
    EXPECT_EQ(v.size(), 1000u);         // the input is untouched (a copy was partitioned)
}

TEST(Quantile, The999thOf14000MatchesTheSortedDefinition) {
    // 14,000 particles (the paper's bed), temperatures drawn at random: the sorted set's value at
    // h = 13999 * 0.999 = 13985.001, i.e. v[13985] + 0.001 (v[13986] - v[13985]).
    std::mt19937 rng(3);
    std::normal_distribution<double> d(344.0, 0.3);
    std::vector<double> v(14000);
    for (double& t : v) t = d(rng);
    std::vector<double> sorted = v, scratch;
    std::sort(sorted.begin(), sorted.end());
    const double expected = sorted[13985] + 0.001 * (sorted[13986] - sorted[13985]);
    EXPECT_DOUBLE_EQ(quantile(v, 0.999, scratch), expected);
}

TEST(Quantile, EdgeCases) {
    std::vector<double> scratch;
    EXPECT_TRUE(std::isnan(quantile(std::vector<double>{}, 0.5, scratch)));
    EXPECT_EQ(quantile(std::vector<double>{342.5}, 0.999, scratch), 342.5);
    EXPECT_EQ(quantile(std::vector<double>{2.0, 1.0}, 0.75, scratch), 1.75);
    EXPECT_THROW(quantile(std::vector<double>{1.0}, 1.5, scratch), Error);
    EXPECT_THROW(quantile(std::vector<double>{1.0}, -0.1, scratch), Error);
}

TEST(HottestInteriorParticle, LeavesOutParticlesTouchingAWall) {
    const double r = 0.5e-3;
    // id:                  0 left wall  1 bottom  2 right wall       3 top            4 interior  5 interior
    const std::vector<double> x = {r, 0.05, kWidth - 0.9 * r, 0.07, 0.08, 0.09};
    const std::vector<double> y = {0.10, r, 0.10, kHeight - 0.9 * r, 0.05, 0.06};
    const std::vector<double> T = {400.0, 399.0, 398.0, 397.0, 350.0, 349.0};
    const std::vector<std::int32_t> id = {0, 1, 2, 3, 4, 5};
    const std::vector<double> radius(6, r);
    const HottestParticle h = hottest_interior_particle(T, id, x, y, radius, kWidth, kHeight);
    EXPECT_EQ(h.id, 4);
    EXPECT_EQ(h.temperature, 350.0);
    EXPECT_EQ(h.x, 0.08);
    EXPECT_EQ(h.y, 0.05);
    // One hundredth of a radius off the left wall is no contact: that particle counts.
    std::vector<double> x2 = x;
    x2[0] = 1.01 * r;
    EXPECT_EQ(hottest_interior_particle(T, id, x2, y, radius, kWidth, kHeight).id, 0);
    // All on walls: none.
    const std::vector<double> T3 = {400.0, 399.0, 398.0, 397.0};
    const HottestParticle none =
        hottest_interior_particle(std::span(T3), std::span(id).first(4), std::span(x).first(4), std::span(y).first(4),
                                  std::span(radius).first(4), kWidth, kHeight);
    EXPECT_EQ(none.id, -1);
    EXPECT_TRUE(std::isnan(none.temperature));
    EXPECT_THROW(hottest_interior_particle(T, id, x, y, std::span(radius).first(5), kWidth, kHeight), Error);
}

TEST(CellTemperatureAverage, CellMeansOfAConstructedFieldOnThePapersCells) {
    // 16 particles in each of the 20 x 52 cells (more than the 10 of Eqs. 9-12), cell (i, j) at
    // 343 + 0.01 i + 0.001 j K, one cell (3, 5) at 360 K. Two samples; the second 2 K warmer everywhere:
    // each cell's time average is its first field + 1 K, the hottest is (3, 5) at 361 K, centred at
    // (3.5 dx, 5.5 dy).
    CellTemperatureAverage avg(paper_cells(), TimeWindow{1.0, 1e9});
    std::vector<double> x, y, T;
    auto field = [](int i, int j) { return i == 3 && j == 5 ? 360.0 : 343.0 + 0.01 * i + 0.001 * j; };
    fill(4, field, x, y, T);
    avg.sample(0.5, x, y, T);  // before output.average_start: ignored
    std::vector<double> T_hot = T;
    for (double& t : T_hot) t += 1000.0;
    avg.sample(0.99, x, y, T_hot);  // still before: ignored
    EXPECT_EQ(avg.samples(), 0);
    EXPECT_TRUE(std::isnan(avg.hottest().temperature));
    avg.sample(1.0, x, y, T);
    std::vector<double> T2 = T;
    for (double& t : T2) t += 2.0;
    avg.sample(1.01, x, y, T2);
    EXPECT_EQ(avg.samples(), 2);
    for (int j : {0, 17, 51})
        for (int i : {0, 9, 19}) EXPECT_NEAR(avg.cell_average(i, j), field(i, j) + 1.0, 1e-10) << i << " " << j;
    const HottestCell h = avg.hottest();
    EXPECT_EQ(h.column, 3);
    EXPECT_EQ(h.row, 5);
    EXPECT_NEAR(h.temperature, 361.0, 1e-10);
    EXPECT_NEAR(h.x, 3.5 * kDx, 1e-15);
    EXPECT_NEAR(h.y, 5.5 * kDy, 1e-15);
    EXPECT_THROW(avg.cell_average(20, 0), Error);
}

TEST(CellTemperatureAverage, SparseAndSeldomFilledCellsDoNotCount) {
    // Every cell holds 16 particles at 343 K, except: cell (0, 0) holds only 10 (not MORE than 10) at
    // 500 K; cell (19, 51) gets 16 extra particles at 450 K in one sample of three (its own mean is then
    // (16 * 343 + 16 * 450) / 32 = 396.5 K, contributed in every sample, so it counts: (396.5 + 343 + 343) / 3);
    // cell (10, 40) is emptied in two samples of three and holds 16 at 480 K in the third: under half, left out.
    CellTemperatureAverage avg(paper_cells(), TimeWindow{});
    std::vector<double> x, y, T;
    fill(4, [](int, int) { return 343.0; }, x, y, T);
    auto in_cell = [&](std::size_t k, int i, int j) {
        return int(std::floor(x[k] / kDx)) == i && int(std::floor(y[k] / kDy)) == j;
    };
    for (int s = 0; s < 3; ++s) {
        std::vector<double> xs, ys, Ts;
        int kept00 = 0;
        for (std::size_t k = 0; k < x.size(); ++k) {
            double t = T[k];
            if (in_cell(k, 0, 0)) {
                if (kept00 == 10) continue;
                ++kept00;
                t = 500.0;
            }
            if (in_cell(k, 10, 40)) {
                if (s != 2) continue;
                t = 480.0;
            }
            xs.push_back(x[k]), ys.push_back(y[k]), Ts.push_back(t);
        }
        if (s == 0)
            for (std::size_t k = 0; k < x.size(); ++k)
                if (in_cell(k, 19, 51)) xs.push_back(x[k]), ys.push_back(y[k] - 1e-5), Ts.push_back(450.0);
        avg.sample(double(s), xs, ys, Ts);
    }
    EXPECT_TRUE(std::isnan(avg.cell_average(0, 0)));
    EXPECT_NEAR(avg.cell_average(10, 40), 480.0, 1e-10);  // its own average, but in 1 of 3 samples
    const HottestCell h = avg.hottest();
    EXPECT_EQ(h.column, 19);
    EXPECT_EQ(h.row, 51);
    EXPECT_NEAR(h.temperature, (396.5 + 343.0 + 343.0) / 3.0, 1e-10);
}

TEST(CellTemperatureAverage, CheckpointRoundTripGivesTheSameBits) {
    CellTemperatureAverage a(paper_cells(), TimeWindow{}), b(paper_cells(), TimeWindow{});
    std::vector<double> x, y, T;
    fill(4, [](int i, int j) { return 343.0 + 0.37 * i + 0.011 * j; }, x, y, T);
    a.sample(0.0, x, y, T);
    StateWriter w;
    a.save_state(w);
    StateReader r(w.bytes(), "test");
    b.load_state(r);
    EXPECT_TRUE(r.at_end());
    for (double& t : T) t *= 1.001;
    a.sample(0.1, x, y, T);
    b.sample(0.1, x, y, T);
    EXPECT_EQ(a.hottest().temperature, b.hottest().temperature);
    EXPECT_EQ(a.cell_average(7, 7), b.cell_average(7, 7));
    EXPECT_THROW(CellTemperatureAverage(MixingIndexConfig{kWidth, kHeight, 0, kRows, 10}, TimeWindow{}), Error);
}

}  // namespace
}  // namespace hotbed
