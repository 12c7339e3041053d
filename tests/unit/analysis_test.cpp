// Analysis observers: degree of mixing (Eqs. 9-12, Fig. 10), voidage histogram (Fig. 4), vertical profiles
// (Fig. 7), solid velocity field (Fig. 9) and the hot-spot tracker.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hotbed/analysis/hot_spots.hpp"
#include "hotbed/analysis/id_index.hpp"
#include "hotbed/analysis/mixing_index.hpp"
#include "hotbed/analysis/profiles.hpp"
#include "hotbed/analysis/voidage_histogram.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {
namespace {

// The paper's short bed (Table 1) and its sampling grid for the mixing index.
constexpr double kWidth = 0.154, kHeight = 0.3825;
constexpr int kSampleCols = 20, kSampleRows = 52;
const StaggeredGrid kGrid = StaggeredGrid::over_bed(41, 105, kWidth, kHeight, 1e-3);

std::vector<std::string> read_lines(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::filesystem::path temp_path(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("hotbed_analysis_test_" + name);
}

// Puts `per_cell` particles inside every sampling cell on a regular sub-lattice (strictly inside the cell).
void fill_sampling_cells(int per_side, std::vector<double>& x, std::vector<double>& y) {
    const double sdx = kWidth / kSampleCols, sdy = kHeight / kSampleRows;
    for (int j = 0; j < kSampleRows; ++j)
        for (int i = 0; i < kSampleCols; ++i)
            for (int b = 0; b < per_side; ++b)
                for (int a = 0; a < per_side; ++a) {
                    x.push_back((i + (a + 0.5) / per_side) * sdx);
                    y.push_back((j + (b + 0.5) / per_side) * sdy);
                }
}

// ---------------------------------------------------------------------------------------------------------
// Mixing index

TEST(TagTracers, MarksCentresStrictlyBelowTheLimit) {
    const std::vector<double> y = {0.0, 0.01, kTracerHeight - 1e-12, kTracerHeight, 0.05, 0.2};
    std::vector<std::uint8_t> flags(y.size(), 7);
    EXPECT_EQ(tag_tracers_below(y, kTracerHeight, flags), 3u);
    EXPECT_EQ(flags, (std::vector<std::uint8_t>{1, 1, 1, 0, 0, 0}));
}

// Perfect segregation: every counted cell holds only tracers or only non-tracers, all with the same count.
// Then sum (C_i - C-bar)^2 = N f (1 - C-bar)^2 + N (1 - f) C-bar^2 with f = C-bar, i.e. N C-bar (1 - C-bar),
// and with the N - 1 of Eq. (10), M = sqrt(N / (N - 1)) exactly: 1.000481 for N = 20 x 52 = 1040, not 1.
TEST(MixingIndex, FullySegregatedLayoutIsSqrtNOverNMinusOne) {
    std::vector<double> x, y;
    fill_sampling_cells(4, x, y);  // 16 particles per sampling cell
    std::vector<std::uint8_t> tracer(x.size());
    MixingIndex mixing;  // defaults: the paper's column, 20 x 52, more than 10 particles
    const double n_cells = kSampleCols * kSampleRows;
    for (const int tracer_rows : {26, 13}) {  // lower half (C-bar = 0.5), lower quarter (C-bar = 0.25)
        const std::size_t tracers = tag_tracers_below(y, tracer_rows * (kHeight / kSampleRows), tracer);
        ASSERT_EQ(tracers, std::size_t(tracer_rows) * kSampleCols * 16);
        const MixingResult r = mixing.evaluate(x, y, tracer);
        const double c_bar = double(tracer_rows) / kSampleRows;
        EXPECT_EQ(r.cells_used, kSampleCols * kSampleRows);
        EXPECT_DOUBLE_EQ(r.n_bar, 16.0);
        EXPECT_DOUBLE_EQ(r.c_bar, c_bar);
        EXPECT_DOUBLE_EQ(r.sigma0, std::sqrt(c_bar * (1 - c_bar)));
        EXPECT_DOUBLE_EQ(r.sigma_r, std::sqrt(c_bar * (1 - c_bar) / 16.0));
        EXPECT_NEAR(r.m, std::sqrt(n_cells / (n_cells - 1.0)), 1e-12);
        EXPECT_NEAR(r.sigma_over_sigma_r, 4.0 * std::sqrt(n_cells / (n_cells - 1.0)), 1e-11);
    }
}

// Cells with exactly 10 particles are left out, with 11 they count (Section 4: "more than ten").
TEST(MixingIndex, CountsOnlyCellsWithMoreThanTenParticles) {
    const double sdx = kWidth / kSampleCols, sdy = kHeight / kSampleRows;
    std::vector<double> x, y;
    std::vector<std::uint8_t> tracer;
    auto put = [&](int i, int j, int n, int tracers) {
        for (int k = 0; k < n; ++k) {
            x.push_back((i + 0.5) * sdx);
            y.push_back((j + 0.5) * sdy);
            tracer.push_back(k < tracers);
        }
    };
    put(3, 0, 11, 11);  // C = 1
    put(7, 5, 11, 0);   // C = 0
    put(9, 9, 10, 5);   // 10 particles: not counted, but its particles are in C-bar
    MixingIndex mixing;
    const MixingResult r = mixing.evaluate(x, y, tracer);
    EXPECT_EQ(r.cells_used, 2);
    EXPECT_EQ(r.particles, 32u);
    EXPECT_EQ(r.tracers, 16u);
    EXPECT_EQ(r.particles_in_used_cells, 22u);
    EXPECT_DOUBLE_EQ(r.c_bar, 0.5);
    EXPECT_DOUBLE_EQ(r.n_bar, 11.0);
    EXPECT_DOUBLE_EQ(r.sigma, std::sqrt(0.5));  // (0.25 + 0.25) / (N - 1)
    EXPECT_DOUBLE_EQ(r.m, std::sqrt(2.0));
    // Fewer than two counted cells: sigma undefined.
    const MixingResult one =
        mixing.evaluate(std::span(x).first(11), std::span(y).first(11), std::span(tracer).first(11));
    EXPECT_EQ(one.cells_used, 1);
    EXPECT_TRUE(std::isnan(one.sigma));
}

// Random mixing (Eq. 12): each particle a tracer with probability p, placed uniformly over the column.
// Given the realised counts n_i, C_i has variance pq/n_i and, with C-bar the bed fraction,
// E[sum (C_i - C-bar)^2] = pq (sum 1/n_i - N/n_total), so E[sigma^2] = pq (sum 1/n_i - 1/n-bar) / (N - 1),
// which equals sigma_r^2 = pq/n-bar when all n_i are equal (and exceeds it by about 1/n-bar otherwise).
// Var[(C_i - p)^2] = 2 (pq/n_i)^2 + pq (1 - 6pq)/n_i^3 (binomial fourth moment) gives the standard error
// of sigma^2, and SE(M) = SE(sigma^2) / (2 sigma sigma0). Tolerance: 4 standard errors.
TEST(MixingIndex, RandomLayoutReachesSigmaR) {
    constexpr double p = 0.5;
    constexpr int per_cell = 100;
    const std::size_t n = std::size_t(per_cell) * kSampleCols * kSampleRows;
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> ux(0.0, kWidth), uy(0.0, kHeight), u01(0.0, 1.0);
    std::vector<double> x(n), y(n);
    std::vector<std::uint8_t> tracer(n);
    MixingIndex mixing;
    constexpr int trials = 16;
    double sum_m = 0.0, sum_expected = 0.0, sum_var = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
        for (std::size_t k = 0; k < n; ++k) {
            x[k] = ux(rng);
            y[k] = uy(rng);
            tracer[k] = u01(rng) < p;
        }
        const MixingResult r = mixing.evaluate(x, y, tracer);
        ASSERT_EQ(r.cells_used, kSampleCols * kSampleRows);  // P(n_i <= 10) ~ 1e-30 at n-bar = 100
        std::vector<int> counts(std::size_t(kSampleCols) * kSampleRows, 0);
        for (std::size_t k = 0; k < n; ++k) ++counts[mixing.cell_of(x[k], y[k])];
        const double pq = p * (1 - p), cells = double(counts.size());
        double sum_inv = 0.0, var_s2 = 0.0;
        for (const int c : counts) {
            const double v = pq / c;
            sum_inv += 1.0 / c;
            var_s2 += 2.0 * v * v + pq * (1.0 - 6.0 * pq) / (double(c) * c * c);
        }
        var_s2 /= (cells - 1.0) * (cells - 1.0);
        const double expected_s2 = pq * (sum_inv - 1.0 / r.n_bar) / (cells - 1.0);
        const double expected_m = std::sqrt(expected_s2) / r.sigma0;
        const double se_m = std::sqrt(var_s2) / (2.0 * std::sqrt(expected_s2) * r.sigma0);
        const double random_m = r.sigma_r / r.sigma0;  // Eq. (12) / Eq. (11) = 1 / sqrt(n-bar) = 0.1
        EXPECT_NEAR(random_m, 0.1, 1e-12);
        // The counting bias of uneven n_i is small against the noise: under 1 % here.
        EXPECT_NEAR(expected_m / random_m, 1.0, 0.01);
        EXPECT_NEAR(r.m, expected_m, 4.0 * se_m) << "trial " << trial;
        EXPECT_NEAR(r.m, random_m, std::abs(expected_m - random_m) + 4.0 * se_m) << "trial " << trial;
        EXPECT_NEAR(r.sigma_over_sigma_r, 1.0, (std::abs(expected_m - random_m) + 4.0 * se_m) / random_m);
        sum_m += r.m;
        sum_expected += expected_m;
        sum_var += se_m * se_m;
    }
    // The mean over independent layouts: standard error smaller by sqrt(trials).
    const double se_mean = std::sqrt(sum_var) / trials;
    EXPECT_NEAR(sum_m / trials, sum_expected / trials, 4.0 * se_mean);
}

TEST(MixingIndex, RejectsMismatchedSpans) {
    MixingIndex mixing;
    std::vector<double> x(3, 0.01), y(2, 0.01);
    std::vector<std::uint8_t> t(3, 0);
    EXPECT_THROW(mixing.evaluate(x, y, t), Error);
}

// ---------------------------------------------------------------------------------------------------------
// Voidage histogram

TEST(VoidageHistogram, CountsEveryCellAtMostPointNineOnce) {
    VoidageHistogram h;  // 0.025 wide over [0, 0.9]
    ASSERT_EQ(h.bin_count(), 36);
    EXPECT_DOUBLE_EQ(h.bin_high(35), 0.9);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.3, 1.0);
    std::vector<double> eps(kGrid.cell_count());
    for (double& e : eps) e = u(rng);
    // Edge values: exactly 0, 0.9, just above 0.9, 1, NaN.
    eps[0] = 0.0;
    eps[1] = 0.9;
    eps[2] = std::nextafter(0.9, 1.0);
    eps[3] = 1.0;
    eps[4] = std::numeric_limits<double>::quiet_NaN();
    std::int64_t at_most = 0;
    std::vector<std::int64_t> expected(36, 0);
    for (const double e : eps) {
        if (!(e <= 0.9)) continue;
        ++at_most;
        int hits = 0;  // brute force over the bins' own edges: [low, high), the last one closed
        for (int k = 0; k < 36; ++k) {
            const bool in = e >= h.bin_low(k) && (e < h.bin_high(k) || (k == 35 && e <= h.bin_high(k)));
            if (in) {
                ++expected[k];
                ++hits;
            }
        }
        ASSERT_EQ(hits, 1) << e;
    }
    ASSERT_TRUE(h.sample(1.0, eps));
    EXPECT_EQ(h.cells_counted(), at_most);
    EXPECT_EQ(std::vector<std::int64_t>(h.counts().begin(), h.counts().end()), expected);
    EXPECT_EQ(h.counts()[0], 1);   // eps = 0
    EXPECT_GE(h.counts()[35], 1);  // eps = 0.9 in the last bin
    const std::vector<double> f1 = h.frequencies();
    EXPECT_NEAR(std::accumulate(f1.begin(), f1.end(), 0.0), 1.0, 1e-12);
    // A second identical sample doubles the counts and leaves the frequencies.
    ASSERT_TRUE(h.sample(2.0, eps));
    EXPECT_EQ(h.cells_counted(), 2 * at_most);
    EXPECT_EQ(h.samples(), 2u);
    const std::vector<double> f2 = h.frequencies();
    for (int k = 0; k < 36; ++k) EXPECT_DOUBLE_EQ(f2[k], f1[k]);
}

TEST(VoidageHistogram, PeakWindowAndCsv) {
    VoidageHistogram h(0.025, 0.9, TimeWindow{1.0, 2.0});
    std::vector<double> eps(kGrid.cell_count(), 0.95);               // bubble everywhere...
    for (std::size_t c = 0; c < eps.size() / 2; ++c) eps[c] = 0.56;  // ...but half dense phase
    for (std::size_t c = eps.size() / 2; c < eps.size() / 2 + 100; ++c) eps[c] = 0.47;
    EXPECT_FALSE(h.sample(0.5, eps));  // before the window
    EXPECT_TRUE(std::isnan(h.peak_bin_centre()));
    EXPECT_TRUE(h.sample(1.5, eps));
    EXPECT_FALSE(h.sample(2.5, eps));               // after
    EXPECT_DOUBLE_EQ(h.peak_bin_centre(), 0.5625);  // bin [0.55, 0.575)
    const double dense = double(eps.size() / 2), counted = dense + 100;
    EXPECT_DOUBLE_EQ(h.frequencies()[22], dense / counted);
    EXPECT_DOUBLE_EQ(h.frequencies()[18], 100 / counted);
    const auto path = temp_path("voidage.csv");
    h.write_csv(path);
    const auto lines = read_lines(path);
    ASSERT_EQ(lines.size(), 37u);
    EXPECT_EQ(lines[0], "voidage_low,voidage_high,frequency");
    EXPECT_EQ(lines[23].substr(0, 11), "0.55,0.575,");
    EXPECT_EQ(lines[36].substr(0, 10), "0.875,0.9,");
    std::filesystem::remove(path);
    // A width that does not divide 0.9: the last bin is narrower and ends at 0.9.
    VoidageHistogram odd(0.04);
    EXPECT_EQ(odd.bin_count(), 23);
    EXPECT_DOUBLE_EQ(odd.bin_high(22), 0.9);
    EXPECT_THROW(VoidageHistogram(0.0), Error);
}

// ---------------------------------------------------------------------------------------------------------
// Vertical profiles and solid velocity

// Particles placed in pairs symmetric about each band centre, T linear in height: each band's mean particle
// temperature and mean gas temperature is the linear value at the band centre.
TEST(VerticalProfiles, LinearTemperatureFieldGivesLinearValuesPerBand) {
    const double t0 = 343.0, slope = 25.0;  // K, K/m
    auto linear = [&](double h) { return t0 + slope * h; };
    for (const int bands : {0, 15}) {  // one per grid row (105), or 7 rows per band
        VerticalProfiles prof(kGrid, bands);
        const int nb = prof.band_count();
        ASSERT_EQ(nb, bands == 0 ? kGrid.ny : bands);
        std::vector<double> y, tp;
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> off(0.0, 0.49);
        for (int b = 0; b < nb - 1; ++b) {  // the top band stays empty
            for (int k = 0; k < 5 + b % 3; ++k) {
                const double d = off(rng) * prof.band_height();
                for (const double h : {prof.band_centre(b) - d, prof.band_centre(b) + d}) {
                    y.push_back(h);
                    tp.push_back(linear(h));
                }
            }
        }
        std::vector<double> tg(kGrid.cell_count());
        for (int j = 0; j < kGrid.ny; ++j)
            for (int i = 0; i < kGrid.nx; ++i) tg[kGrid.cell(i, j)] = linear((j + 0.5) * kGrid.dy);
        ASSERT_TRUE(prof.sample(0.1, y, tp, tg));
        ASSERT_TRUE(prof.sample(0.2, y, tp, tg));
        for (int b = 0; b < nb - 1; ++b) {
            EXPECT_NEAR(prof.particle_temperature(b), linear(prof.band_centre(b)), 1e-9) << b;
            EXPECT_NEAR(prof.gas_temperature(b), linear(prof.band_centre(b)), 1e-9) << b;
            EXPECT_DOUBLE_EQ(prof.mean_particles(b), 2.0 * (5 + b % 3));
        }
        EXPECT_TRUE(std::isnan(prof.particle_temperature(nb - 1)));
        EXPECT_NEAR(prof.gas_temperature(nb - 1), linear(prof.band_centre(nb - 1)), 1e-9);
        const auto path = temp_path("profiles.csv");
        prof.write_csv(path);
        const auto lines = read_lines(path);
        ASSERT_EQ(lines.size(), std::size_t(nb) + 1);
        EXPECT_EQ(lines[0], "y,particle_temperature,gas_temperature,particles");
        // Empty band: particle temperature is an empty field, particles 0.
        const std::string& top = lines.back();
        EXPECT_NE(top.find(",,"), std::string::npos) << top;
        EXPECT_EQ(top.substr(top.size() - 2), ",0") << top;
        std::filesystem::remove(path);
    }
}

TEST(VerticalProfiles, WindowAndSizeChecks) {
    VerticalProfiles prof(kGrid, 0, TimeWindow{1.0, 2.0});
    std::vector<double> y = {0.1}, tp = {350.0}, tg(kGrid.cell_count(), 300.0);
    EXPECT_FALSE(prof.sample(0.5, y, tp, tg));
    EXPECT_EQ(prof.samples(), 0u);
    EXPECT_TRUE(prof.sample(1.0, y, tp, tg));
    std::vector<double> short_tg(10, 300.0);
    EXPECT_THROW(prof.sample(1.5, y, tp, short_tg), Error);
}

// Particle-count weighting: a cell seen with 1 particle (vx = 1) and then 3 (vx = 3) averages to
// (1 + 9) / 4 = 2.5, not the mean of the two snapshot means (2).
TEST(SolidVelocityField, ParticleCountWeightedTimeAverage) {
    SolidVelocityField field(kGrid);
    const double xc = (4 + 0.5) * kGrid.dx, yc = (7 + 0.5) * kGrid.dy;
    const int c = kGrid.cell(4, 7);
    std::vector<double> x1 = {xc}, y1 = {yc}, vx1 = {1.0}, vy1 = {-0.5};
    std::vector<double> x2(3, xc), y2(3, yc), vx2(3, 3.0), vy2(3, 0.5);
    // The gas cells' voidage: a known field per sample, eps_1(c) = 0.4 + c / (2 n_c), eps_2 = 1 - eps_1 / 2;
    // each sample weighs the same (time average), whatever the particles in the cell.
    const std::size_t nc = kGrid.cell_count();
    std::vector<double> eps1(nc), eps2(nc);
    for (std::size_t k = 0; k < nc; ++k) {
        eps1[k] = 0.4 + 0.5 * double(k) / double(nc);
        eps2[k] = 1.0 - 0.5 * eps1[k];
    }
    ASSERT_TRUE(field.sample(0.0, x1, y1, vx1, vy1, eps1));
    ASSERT_TRUE(field.sample(0.1, x2, y2, vx2, vy2, eps2));
    EXPECT_DOUBLE_EQ(field.voidage(c), 0.5 * (eps1[c] + eps2[c]));
    EXPECT_DOUBLE_EQ(field.voidage(0), 0.5 * (0.4 + 0.8));  // no particle ever, still a voidage
    EXPECT_THROW(field.sample(0.15, x1, y1, vx1, vy1, std::vector<double>(5, 1.0)), Error);
    EXPECT_DOUBLE_EQ(field.solid_vx(c), 2.5);
    EXPECT_DOUBLE_EQ(field.solid_vy(c), (-0.5 + 1.5) / 4.0);
    EXPECT_EQ(field.cell_samples(c), 4);
    EXPECT_TRUE(std::isnan(field.solid_vx(0)));
    // Particles at or beyond the walls are clamped into the edge cells.
    std::vector<double> xw = {-1e-6, kWidth}, yw = {0.0, kHeight}, v0(2, 0.0);
    field.sample(0.2, xw, yw, v0, v0);
    EXPECT_EQ(field.cell_samples(kGrid.cell(0, 0)), 1);
    EXPECT_EQ(field.cell_samples(kGrid.cell(kGrid.nx - 1, kGrid.ny - 1)), 1);
    const auto path = temp_path("solid_velocity.csv");
    field.write_csv(path);
    const auto lines = read_lines(path);
    ASSERT_EQ(lines.size(), kGrid.cell_count() + 1);
    EXPECT_EQ(lines[0], "x,y,solid_vx,solid_vy,samples,voidage");
    std::istringstream row(lines[1 + c]);
    std::string fx, fy, fvx, fvy, fn, feps;
    std::getline(row, fx, ',');
    std::getline(row, fy, ',');
    std::getline(row, fvx, ',');
    std::getline(row, fvy, ',');
    std::getline(row, fn, ',');
    std::getline(row, feps, ',');
    EXPECT_DOUBLE_EQ(std::stod(fx), xc);
    EXPECT_DOUBLE_EQ(std::stod(fy), yc);
    EXPECT_DOUBLE_EQ(std::stod(fvx), 2.5);
    EXPECT_EQ(fn, "4");
    EXPECT_EQ(std::stod(feps), 0.5 * (eps1[c] + eps2[c]));  // shortest exact representation
    EXPECT_NE(lines[2].find(",,,0,"), std::string::npos) << lines[2];  // cell 1: empty velocity fields
    std::filesystem::remove(path);
    // Without a gas phase (no voidage given): an empty voidage field.
    SolidVelocityField dry(kGrid);
    dry.sample(0.0, x1, y1, vx1, vy1);
    EXPECT_TRUE(std::isnan(dry.voidage(c)));
    dry.write_csv(path);
    EXPECT_EQ(read_lines(path)[1 + c].back(), ',');
    std::filesystem::remove(path);
}

// ---------------------------------------------------------------------------------------------------------
// Hot spots

// Temperatures are defined per persistent id; each update presents the particles in a different order.
TEST(HotSpotTracker, TimeAboveSofteningAccumulatesAcrossReordering) {
    constexpr double soft = 400.0, dt = 0.1;
    constexpr int n = 6;
    // Per update, temperature of id 0..5: id 3 always above; id 1 above in updates 1 and 2, then below;
    // id 5 above only in update 3.
    const std::vector<std::vector<double>> t_by_id = {
        {350, 390, 360, 410, 380, 370},
        {350, 401, 360, 420, 380, 370},
        {350, 405, 360, 430, 380, 370},
        {350, 395, 360, 415, 380, 440},
    };
    HotSpotTracker tracker(n);
    std::mt19937_64 rng(11);
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t u = 0; u < t_by_id.size(); ++u) {
        std::shuffle(order.begin(), order.end(), rng);
        std::vector<double> temp(n), x(n), y(n);
        for (int k = 0; k < n; ++k) {
            temp[k] = t_by_id[u][order[k]];
            x[k] = 0.01 * order[k];
            y[k] = 0.02 * order[k];
        }
        const HotSpotState& s = tracker.update(u * dt, u == 0 ? 0.0 : dt, temp, order, x, y, soft);
        const int hottest = u < 3 ? 3 : 5;
        EXPECT_EQ(s.hottest_id, hottest);
        EXPECT_DOUBLE_EQ(s.hottest_temperature, t_by_id[u][hottest]);
        EXPECT_DOUBLE_EQ(s.hottest_x, 0.01 * hottest);
        EXPECT_DOUBLE_EQ(s.hottest_y, 0.02 * hottest);
        const std::size_t above = u == 0 ? 1 : 2;
        EXPECT_EQ(s.above_count, above);
        EXPECT_DOUBLE_EQ(s.above_fraction, double(above) / n);
    }
    // Backward rectangle rule: the first update (dt 0) adds nothing.
    EXPECT_NEAR(tracker.time_above(3), 3 * dt, 1e-15);
    EXPECT_NEAR(tracker.time_above(1), 2 * dt, 1e-15);
    EXPECT_NEAR(tracker.time_above(5), 1 * dt, 1e-15);
    EXPECT_EQ(tracker.time_above(0), 0.0);
    EXPECT_EQ(tracker.episode_time(1), 0.0);  // cooled below in the last update
    EXPECT_NEAR(tracker.episode_time(3), 3 * dt, 1e-15);
    EXPECT_EQ(tracker.state().longest_id, 3);
    EXPECT_NEAR(tracker.state().longest_time_above, 3 * dt, 1e-15);
    EXPECT_EQ(tracker.state().longest_episode_id, 3);
    EXPECT_EQ(tracker.ids().size(), std::size_t(n));
    EXPECT_EQ(tracker.time_above_by_slot().size(), std::size_t(n));
}

TEST(HotSpotTracker, RejectsBadInput) {
    HotSpotTracker tracker(2);
    std::vector<double> t = {300, 301}, x = {0, 0}, y = {0, 0};
    std::vector<std::int32_t> id = {0, -1};
    EXPECT_THROW(tracker.update(0, 0, t, id, x, y, 400), Error);
    id = {0, 1};
    EXPECT_THROW(tracker.update(0, -1.0, t, id, x, y, 400), Error);
    std::vector<std::int32_t> short_id = {0};
    EXPECT_THROW(tracker.update(0, 0, t, short_id, x, y, 400), Error);
    id = {3, 3};
    EXPECT_THROW(tracker.update(0, 0, t, id, x, y, 400), Error);
    // Any ids: after the failed calls the tracker still works.
    id = {0, 7};
    t = {300, 500};
    tracker.update(0, 0, t, id, x, y, 400);
    tracker.update(0.5, 0.5, t, id, x, y, 400);
    EXPECT_DOUBLE_EQ(tracker.time_above(7), 0.5);
}

// ---------------------------------------------------------------------------------------------------------
// Ids that are not 0..n-1 (particles inserted and removed): the id index and the observers keyed by id

using Ids = std::vector<std::int32_t>;
using Reals = std::vector<double>;

// n distinct ids spread over the int32 range, ascending: relabelling particle i as label[i] keeps the order
// of the ids, and with it every lowest-id tie-break.
Ids sparse_labels(std::size_t n, std::mt19937_64& rng) {
    Ids label = {7, 1000003};
    std::uniform_int_distribution<std::int32_t> any(0, std::numeric_limits<std::int32_t>::max());
    while (label.size() < n) {
        while (label.size() < n) label.push_back(any(rng));
        std::sort(label.begin(), label.end());
        label.erase(std::unique(label.begin(), label.end()), label.end());
    }
    return label;
}

std::vector<std::uint8_t> bytes_of(std::span<const std::uint8_t> f) { return {f.begin(), f.end()}; }

TEST(IdIndex, SameSetInAnotherOrderKeepsTheSlots) {
    std::mt19937_64 rng(3);
    constexpr std::size_t n = 500;
    for (bool sparse : {false, true}) {
        Ids ids(n);
        std::iota(ids.begin(), ids.end(), 0);
        if (sparse) ids = sparse_labels(n, rng);
        const Ids ascending = ids;
        std::shuffle(ids.begin(), ids.end(), rng);
        IdIndex index;
        EXPECT_TRUE(index.update(ids));
        ASSERT_EQ(index.size(), n);
        EXPECT_TRUE(std::equal(ascending.begin(), ascending.end(), index.ids().begin()));
        for (int round = 0; round < 2; ++round) {
            for (std::size_t k = 0; k < n; ++k) {
                ASSERT_EQ(index.ids()[std::size_t(index.slot_of(k))], ids[k]);
                ASSERT_EQ(index.find(ids[k]), index.slot_of(k));
            }
            std::shuffle(ids.begin(), ids.end(), rng);
            EXPECT_FALSE(index.update(ids)) << "sparse " << sparse;  // only reordered
            EXPECT_TRUE(std::equal(ascending.begin(), ascending.end(), index.ids().begin()));
        }
        std::int32_t missing = 8;
        while (std::find(ids.begin(), ids.end(), missing) != ids.end()) ++missing;
        EXPECT_EQ(index.find(missing), -1);
        EXPECT_EQ(index.find(-1), -1);
    }
}

TEST(IdIndex, CarryKeepsStayingIdsDropsGoneOnesAndStartsNewOnesFresh) {
    IdIndex index;
    const Ids first = {1000003, 7, 42};
    index.update(first);
    Reals value(3);
    for (std::size_t k = 0; k < first.size(); ++k) value[std::size_t(index.slot_of(k))] = first[k] + 0.5;
    ASSERT_TRUE(index.update(Ids{42, 2000000000, 7}));  // 1000003 gone, 2000000000 new
    index.carry(value, -1.0);
    ASSERT_EQ(value.size(), 3u);
    EXPECT_EQ(value[std::size_t(index.find(7))], 7.5);
    EXPECT_EQ(value[std::size_t(index.find(42))], 42.5);
    EXPECT_EQ(value[std::size_t(index.find(2000000000))], -1.0);
    EXPECT_EQ(index.find(1000003), -1);
    Reals out_of_step(5);
    EXPECT_THROW(index.carry(out_of_step, 0.0), Error);
    EXPECT_TRUE(index.update(Ids{42, 7, 8}));  // as many ids, another set
}

TEST(IdIndex, RefusesNegativeAndRepeatedIdsAndKeepsItsSet) {
    IdIndex index;
    index.update(Ids{5, 9});
    EXPECT_THROW(index.update(Ids{5, -2}), Error);
    EXPECT_THROW(index.update(Ids{9, 9}), Error);  // as many ids as the set, one twice
    EXPECT_THROW(index.update(Ids{9, 5, 9}), Error);
    ASSERT_EQ(index.size(), 2u);
    EXPECT_EQ(index.ids()[0], 5);
    EXPECT_EQ(index.ids()[1], 9);
    EXPECT_FALSE(index.update(Ids{9, 5}));
}

TEST(IdIndex, SaveLoadRoundTripWithSparseIds) {
    std::mt19937_64 rng(5);
    Ids ids = sparse_labels(100, rng);
    std::shuffle(ids.begin(), ids.end(), rng);
    IdIndex a;
    a.update(ids);
    StateWriter w;
    a.save_state(w);
    const std::string saved = w.take();
    IdIndex b;
    StateReader r(saved, "test");
    b.load_state(r);
    EXPECT_TRUE(r.at_end());
    ASSERT_TRUE(std::equal(a.ids().begin(), a.ids().end(), b.ids().begin(), b.ids().end()));
    EXPECT_FALSE(b.update(ids));  // the same slots: no renumbering after a restart
    for (std::size_t k = 0; k < ids.size(); ++k) EXPECT_EQ(b.slot_of(k), a.slot_of(k));
    StateWriter bad;
    bad.vec(Ids{9, 5});
    const std::string not_ascending = bad.take();
    StateReader rb(not_ascending, "bad");
    IdIndex c;
    EXPECT_THROW(c.load_state(rb), Error);
}

TEST(HotSpotTracker, SparseShuffledIdsGiveTheSameResultsAsZeroToNMinusOne) {
    constexpr std::size_t n = 300;
    constexpr double soft = 400.0, dt = 0.05;
    std::mt19937_64 rng(21);
    std::normal_distribution<double> temperature(396.0, 8.0);
    // Whole kelvins: ties for the hottest, and sums that do not depend on the order.
    std::vector<Reals> t_of(12, Reals(n));
    for (Reals& round : t_of)
        for (double& v : round) v = std::round(temperature(rng));
    Ids dense(n);
    std::iota(dense.begin(), dense.end(), 0);
    const Ids sparse = sparse_labels(n, rng);
    auto run = [&](const Ids& label, HotSpotTracker& tracker, std::uint64_t seed) {
        std::mt19937_64 order_rng(seed);
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::vector<HotSpotState> states;
        for (std::size_t u = 0; u < t_of.size(); ++u) {
            std::shuffle(order.begin(), order.end(), order_rng);
            Reals t(n), x(n), y(n);
            Ids id(n);
            for (std::size_t k = 0; k < n; ++k) {
                const std::size_t i = order[k];
                t[k] = t_of[u][i];
                x[k] = 0.001 * double(i);
                y[k] = 0.002 * double(i);
                id[k] = label[i];
            }
            states.push_back(tracker.update(double(u) * dt, u == 0 ? 0.0 : dt, t, id, x, y, soft));
        }
        return states;
    };
    HotSpotTracker a, b;
    const std::vector<HotSpotState> sa = run(dense, a, 1), sb = run(sparse, b, 2);
    auto relabel = [&](std::int32_t i) { return i < 0 ? i : sparse[std::size_t(i)]; };
    for (std::size_t u = 0; u < sa.size(); ++u) {
        EXPECT_EQ(relabel(sa[u].hottest_id), sb[u].hottest_id) << u;
        EXPECT_EQ(sa[u].hottest_temperature, sb[u].hottest_temperature);
        EXPECT_EQ(sa[u].hottest_x, sb[u].hottest_x);
        EXPECT_EQ(sa[u].mean_temperature, sb[u].mean_temperature);
        EXPECT_EQ(sa[u].above_count, sb[u].above_count);
        EXPECT_EQ(sa[u].longest_time_above, sb[u].longest_time_above);
        EXPECT_EQ(relabel(sa[u].longest_id), sb[u].longest_id) << u;
        EXPECT_EQ(sa[u].longest_episode, sb[u].longest_episode);
        EXPECT_EQ(relabel(sa[u].longest_episode_id), sb[u].longest_episode_id) << u;
    }
    EXPECT_GT(sa.back().longest_time_above, 3 * dt);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(a.time_above(std::int32_t(i)), b.time_above(sparse[i]));
        EXPECT_EQ(a.episode_time(std::int32_t(i)), b.episode_time(sparse[i]));
    }
}

TEST(HotSpotTracker, ARemovedParticleNoLongerCountsAndAnInsertedOneStartsAtZero) {
    constexpr double soft = 400.0, dt = 0.1;
    HotSpotTracker tracker;
    const Reals x(3, 0.0), y(3, 0.0);
    tracker.update(0.0, 0.0, Reals{410, 450, 300}, Ids{5, 900, 42}, x, y, soft);
    tracker.update(dt, dt, Reals{300, 450, 300}, Ids{42, 900, 5}, x, y, soft);
    tracker.update(2 * dt, dt, Reals{450, 410, 300}, Ids{900, 5, 42}, x, y, soft);
    EXPECT_EQ(tracker.state().longest_id, 900);
    EXPECT_NEAR(tracker.state().longest_time_above, 2 * dt, 1e-15);
    // 900 is removed, 77777 inserted (hot).
    const HotSpotState& s = tracker.update(3 * dt, dt, Reals{430, 300, 460}, Ids{5, 42, 77777}, x, y, soft);
    EXPECT_EQ(tracker.time_above(900), 0.0);
    EXPECT_EQ(tracker.time_above(77777), 0.0);  // it was not there over the last interval
    EXPECT_EQ(tracker.episode_time(77777), 0.0);
    EXPECT_NEAR(tracker.time_above(5), 2 * dt, 1e-15);
    EXPECT_EQ(s.longest_id, 5);
    EXPECT_NEAR(s.longest_time_above, 2 * dt, 1e-15);
    EXPECT_EQ(s.hottest_id, 77777);
    EXPECT_EQ(s.above_count, 2u);
    EXPECT_EQ(tracker.ids().size(), 3u);
    tracker.update(4 * dt, dt, Reals{460, 300, 300}, Ids{77777, 42, 5}, x, y, soft);
    EXPECT_NEAR(tracker.time_above(77777), dt, 1e-15);
    EXPECT_EQ(tracker.episode_time(5), 0.0);
    // A particle back under an old id is a new one.
    tracker.update(5 * dt, dt, Reals{460, 460, 300}, Ids{77777, 900, 5}, x, y, soft);
    EXPECT_EQ(tracker.time_above(900), 0.0);
    EXPECT_EQ(tracker.time_above(42), 0.0);
    EXPECT_NEAR(tracker.time_above(77777), 2 * dt, 1e-15);
    EXPECT_EQ(tracker.state().longest_id, 5);  // a tie with 77777 at 2 dt: the lowest id
}

TEST(HotSpotTracker, SaveLoadWithSparseIdsContinuesIdentically) {
    constexpr std::size_t n = 200;
    std::mt19937_64 rng(8);
    const Ids label = sparse_labels(n, rng);
    std::normal_distribution<double> temperature(398.0, 6.0);
    const Reals x(n, 0.0), y(n, 0.0);
    Reals t(n);
    Ids id;
    auto next_round = [&] {
        id = label;
        std::shuffle(id.begin(), id.end(), rng);
        for (double& v : t) v = temperature(rng);
    };
    HotSpotTracker a;
    for (int u = 0; u < 4; ++u) {
        next_round();
        a.update(0.1 * u, u ? 0.1 : 0.0, t, id, x, y, 400.0);
    }
    StateWriter w;
    a.save_state(w);
    const std::string saved = w.take();
    HotSpotTracker b;
    StateReader r(saved, "test");
    b.load_state(r);
    EXPECT_TRUE(r.at_end());
    for (int u = 4; u < 8; ++u) {
        next_round();
        if (u == 6) id.back() = 123;  // one removed, one inserted
        a.update(0.1 * u, 0.1, t, id, x, y, 400.0);
        b.update(0.1 * u, 0.1, t, id, x, y, 400.0);
    }
    StateWriter wa, wb;
    a.save_state(wa);
    b.save_state(wb);
    EXPECT_TRUE(wa.bytes() == wb.bytes());
    EXPECT_GT(b.state().longest_time_above, 0.0);
}

TEST(TracerTags, SparseShuffledIdsGiveTheSameMixingAsZeroToNMinusOne) {
    Reals x0, y0;
    fill_sampling_cells(4, x0, y0);
    const std::size_t n = x0.size();
    std::mt19937_64 rng(13);
    const Ids sparse = sparse_labels(n, rng);
    Ids dense(n);
    std::iota(dense.begin(), dense.end(), 0);
    // Round u: particle i sits at lattice site where[u][i] (round 0: its own; then ever more mixed).
    std::vector<std::vector<std::size_t>> where(4, std::vector<std::size_t>(n));
    for (std::size_t u = 0; u < where.size(); ++u) {
        std::iota(where[u].begin(), where[u].end(), 0);
        if (u > 0) std::shuffle(where[u].begin(), where[u].begin() + std::ptrdiff_t(n * u / 4), rng);
    }
    struct Rounds {
        std::vector<MixingResult> mixing;
        std::vector<std::vector<std::uint8_t>> tracer_of;  // by particle
    };
    auto run = [&](const Ids& label, std::uint64_t seed) {
        TracerTags tags;
        MixingIndex mixing;
        std::mt19937_64 order_rng(seed);
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), 0);
        Rounds out;
        for (std::size_t u = 0; u < where.size(); ++u) {
            std::shuffle(order.begin(), order.end(), order_rng);
            Reals x(n), y(n);
            Ids id(n);
            for (std::size_t k = 0; k < n; ++k) {
                x[k] = x0[where[u][order[k]]];
                y[k] = y0[where[u][order[k]]];
                id[k] = label[order[k]];
            }
            if (u == 0) tags.tag_below(id, y, kTracerHeight);
            const std::span<const std::uint8_t> f = tags.flags(id);
            out.mixing.push_back(mixing.evaluate(x, y, f));
            std::vector<std::uint8_t> by_particle(n);
            for (std::size_t k = 0; k < n; ++k) by_particle[order[k]] = f[k];
            out.tracer_of.push_back(by_particle);
        }
        return out;
    };
    const Rounds a = run(dense, 1), b = run(sparse, 2);
    std::vector<std::uint8_t> below(n);
    const std::size_t tracers = tag_tracers_below(y0, kTracerHeight, below);
    ASSERT_GT(tracers, 0u);
    for (std::size_t u = 0; u < where.size(); ++u) {
        EXPECT_EQ(a.mixing[u].tracers, tracers);
        EXPECT_EQ(b.mixing[u].tracers, tracers);
        EXPECT_EQ(a.mixing[u].m, b.mixing[u].m) << u;
        EXPECT_EQ(a.mixing[u].sigma_over_sigma_r, b.mixing[u].sigma_over_sigma_r) << u;
        EXPECT_TRUE(a.tracer_of[u] == below && b.tracer_of[u] == below) << u;  // tagged once, by id
    }
    EXPECT_LT(a.mixing.back().m, a.mixing.front().m);
}

TEST(TracerTags, NewParticlesAreNoTracersAndRemovedOnesAreDropped) {
    TracerTags tags;
    EXPECT_EQ(bytes_of(tags.flags(Ids{3, 1})), (std::vector<std::uint8_t>{0, 0}));  // before the tagging
    tags.tag_below(Ids{1000003, 7, 42}, Reals{0.01, 0.02, 0.2}, kTracerHeight);
    EXPECT_TRUE(tags.tagged());
    EXPECT_EQ(bytes_of(tags.flags(Ids{42, 7, 1000003})), (std::vector<std::uint8_t>{0, 1, 1}));
    EXPECT_EQ(bytes_of(tags.flags(Ids{42, 99, 7})), (std::vector<std::uint8_t>{0, 0, 1}));  // 1000003 gone
    EXPECT_EQ(tags.tracer_count(), 1u);
    EXPECT_EQ(bytes_of(tags.flags(Ids{1000003, 7})), (std::vector<std::uint8_t>{0, 1}));  // back: a new one
    EXPECT_THROW(tags.tag_below(Ids{1, 2}, Reals{0.0}, kTracerHeight), Error);
}

TEST(TracerTags, SaveLoadRoundTripWithSparseIds) {
    std::mt19937_64 rng(17);
    constexpr std::size_t n = 400;
    Ids id = sparse_labels(n, rng);
    std::shuffle(id.begin(), id.end(), rng);
    std::uniform_real_distribution<double> height(0.0, 0.1);
    Reals y(n);
    for (double& v : y) v = height(rng);
    TracerTags a;
    a.tag_below(id, y, kTracerHeight);
    StateWriter w;
    a.save_state(w);
    const std::string saved = w.take();
    TracerTags b;
    StateReader r(saved, "test");
    b.load_state(r);
    EXPECT_TRUE(r.at_end());
    EXPECT_TRUE(b.tagged());
    std::shuffle(id.begin(), id.end(), rng);
    id.back() = 5;  // one removed, one inserted
    EXPECT_EQ(bytes_of(a.flags(id)), bytes_of(b.flags(id)));
    EXPECT_GT(b.tracer_count(), 0u);
    StateWriter wa, wb;
    a.save_state(wa);
    b.save_state(wb);
    EXPECT_TRUE(wa.bytes() == wb.bytes());
}

}  // namespace
}  // namespace hotbed
