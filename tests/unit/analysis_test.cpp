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
#include "hotbed/analysis/mixing_index.hpp"
#include "hotbed/analysis/profiles.hpp"
#include "hotbed/analysis/voidage_histogram.hpp"
#include "hotbed/core/error.hpp"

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
    EXPECT_EQ(tracker.time_above_by_id().size(), std::size_t(n));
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
    // A larger id grows the tables.
    id = {0, 7};
    t = {300, 500};
    tracker.update(0, 0.5, t, id, x, y, 400);
    EXPECT_DOUBLE_EQ(tracker.time_above(7), 0.5);
}

}  // namespace
}  // namespace hotbed
