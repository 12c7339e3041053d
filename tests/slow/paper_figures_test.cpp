// The paper's qualitative findings, one test per figure, on shortened runs of its cases (cases/fig*.toml)
// through the `hotbed` binary: what each figure shows must already show after a second or less of the
// bed. Each bound is the paper's claim (smaller, steeper, hotter, falls), with a margin from the run's
// own noise named beside it; the full-length comparison with spreads over seeds is
// scripts/reproduce-paper's (docs/validation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_files.hpp"

namespace {

namespace fs = std::filesystem;

using Columns = std::map<std::string, std::vector<double>>;

// A CSV file's columns by name (empty cells as NaN).
Columns read_csv(const fs::path& path) {
    std::stringstream csv(hotbed::test::read_file(path));
    std::string line, cell;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::stringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
    Columns c;
    while (std::getline(csv, line)) {
        std::stringstream ss(line);
        for (const std::string& name : header) {
            if (!std::getline(ss, cell, ',')) cell.clear();
            c[name].push_back(cell.empty() ? NAN : std::stod(cell));
        }
    }
    return c;
}

// Runs cases/NAME.toml to time.end = end with averages from average_start, no pictures or VTK, one thread.
fs::path run_case(const std::string& name, double end, double average_start, const std::string& extra = "") {
    const fs::path dir = fs::temp_directory_path() / ("hotbed_paper_figures_" + name);
    const hotbed::test::CommandResult r = hotbed::test::run_hotbed(
        "run " + std::string(HOTBED_SOURCE_DIR) + "/cases/" + name + ".toml --quiet --force --threads 1 --out " +
        dir.string() + " --set time.end=" + std::to_string(end) + " --set output.average_start=" +
        std::to_string(average_start) + " --set output.vtk=false --set output.pictures=false " + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    return dir;
}

// The mean of a column over the rows with t >= t0.
double mean_from(const Columns& c, const std::string& column, double t0) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < c.at("t").size(); ++k)
        if (c.at("t")[k] >= t0 - 1e-9 && std::isfinite(c.at(column)[k])) sum += c.at(column)[k], ++n;
    EXPECT_GT(n, 0) << column;
    return sum / n;
}

// The lower edge of the most frequent voidage bin (voidage_histogram.csv: cells with eps <= 0.9).
double dense_phase_peak(const fs::path& run) {
    const Columns h = read_csv(run / "voidage_histogram.csv");
    const auto& f = h.at("frequency");
    return h.at("voidage_low")[std::size_t(std::max_element(f.begin(), f.end()) - f.begin())];
}

// The gas temperature of profiles.csv's row nearest to height y.
double gas_temperature_at(const Columns& p, double y) {
    std::size_t best = 0;
    for (std::size_t k = 0; k < p.at("y").size(); ++k)
        if (std::fabs(p.at("y")[k] - y) < std::fabs(p.at("y")[best] - y)) best = k;
    return p.at("gas_temperature")[best];
}

// The mean over the rows from t0 of column a less column b (where both are finite).
double mean_difference_from(const Columns& c, const std::string& a, const std::string& b, double t0) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < c.at("t").size(); ++k)
        if (c.at("t")[k] >= t0 - 1e-9 && std::isfinite(c.at(a)[k]) && std::isfinite(c.at(b)[k]))
            sum += c.at(a)[k] - c.at(b)[k], ++n;
    EXPECT_GT(n, 0) << a << " - " << b;
    return sum / n;
}

// The particle temperature of profiles.csv's row nearest to height y.
double particle_temperature_at(const Columns& p, double y) {
    std::size_t best = 0;
    for (std::size_t k = 0; k < p.at("y").size(); ++k)
        if (std::fabs(p.at("y")[k] - y) < std::fabs(p.at("y")[best] - y)) best = k;
    return p.at("particle_temperature")[best];
}

// Fig. 1: "the spring constant did not affect the macroscopic bed behavior even under polymerization
// conditions": k = 8, 800 and 80,000 N/m (Fig. 5 (a)'s PP bed, perforated plate; each with its own Eq. (8)
// step), 0.6 s, means over 0.3-0.6 s. The bed's expansion, its bubbles and its heating agree with k = 800's
// within bounds set by the bubbling's own noise (one seed: bubble counts and sizes scatter by ~10-20 % between
// seeds over so short a window; the bed height by ~1 %, the heating, set by the energy balance, by less).
TEST(PaperFigures, Fig1TheSpringConstantDoesNotChangeTheBed) {
    struct Bed {
        double height, bubbles, bubble_diameter, rise;
    };
    auto bed = [](const std::string& name) {
        const Columns c = read_csv(run_case(name, 0.6, 0.3) / "timeseries.csv");
        return Bed{mean_from(c, "bed_height", 0.3), mean_from(c, "bubble_count", 0.3),
                   mean_from(c, "mean_bubble_diameter", 0.3), c.at("mean_particle_temperature").back() - 343.0};
    };
    const Bed k800 = bed("fig5_pp_perforated");
    for (const std::string name : {"fig1_k8", "fig1_k80000"}) {
        const Bed b = bed(name);
        std::printf("[ report ] Fig. 1 %s against k = 800: bed height %.4g / %.4g m, bubbles %.3g / %.3g, bubble "
                    "diameter %.4g / %.4g m, mean rise %.4g / %.4g K\n", name.c_str(), b.height, k800.height,
                    b.bubbles, k800.bubbles, b.bubble_diameter, k800.bubble_diameter, b.rise, k800.rise);
        EXPECT_NEAR(b.height / k800.height, 1.0, 0.05) << name;
        EXPECT_NEAR(b.bubbles / k800.bubbles, 1.0, 0.3) << name;
        EXPECT_NEAR(b.bubble_diameter / k800.bubble_diameter, 1.0, 0.25) << name;
        EXPECT_NEAR(b.rise / k800.rise, 1.0, 0.02) << name;
    }
}

// Fig. 3 and Fig. 4: at 3.1 MPa the bubbles are smaller and the dense phase holds more gas than at ambient
// pressure. 1 s of fluidization, averages over 0.6-1 s: before about 0.6 s the 3.1 MPa bed still holds a
// packed layer (a peak at eps = 0.40 over 0.3-0.6 s); docs/validation.md section 6 at 2 s: 12.6 mm
// against 24.8 mm, peaks 0.675 against 0.475.
TEST(PaperFigures, Fig3And4BubblesAreSmallerAndTheDensePhaseLooserAtPressure) {
    const fs::path high = run_case("fig3_pp_pressure", 1.0, 0.6), ambient = run_case("fig3_pp_ambient", 1.0, 0.6);
    const Columns h = read_csv(high / "timeseries.csv"), a = read_csv(ambient / "timeseries.csv");
    const double d_high = mean_from(h, "mean_bubble_diameter", 0.6), d_ambient = mean_from(a, "mean_bubble_diameter", 0.6);
    const double peak_high = dense_phase_peak(high), peak_ambient = dense_phase_peak(ambient);
    std::printf("[ report ] Fig. 3: mean bubble diameter 3.1 MPa %.4g m, ambient %.4g m; Fig. 4: dense-phase peak "
                "%.3f against %.3f\n", d_high, d_ambient, peak_high, peak_ambient);
    EXPECT_LT(d_high, d_ambient);
    EXPECT_GT(peak_high, peak_ambient);
}

// Fig. 5: "the gas temperature in the bubble phase was 2-3 K less than that in the emulsion phase", for the
// PP bed (inlet at the bed's 343 K, perforated plate) of 14,000 and of 28,000 particles: the bubbles' gas
// (cells below the surface with eps > 0.8) is cooler than the emulsion's (eps < 0.6) in every row, and most in
// the lowest 3 cm, where the gas enters. 0.6 s, means over 0.3-0.6 s. hotbed's difference is far below the
// paper's 2-3 K (0.06-0.09 K here, 0.13 K at 3 s: docs/validation.md section 5): the bed has barely warmed
// above its inlet, and a bubble's gas cannot be cooler than the inlet; the sign is the finding tested here.
TEST(PaperFigures, Fig5TheBubbleGasIsCoolerThanTheEmulsionGas) {
    for (const std::string name : {"fig5_pp_perforated", "fig5_pp_perforated_28k"}) {
        const Columns c = read_csv(run_case(name, 0.6, 0.3) / "timeseries.csv");
        const double all = mean_difference_from(c, "emulsion_gas_temperature", "bubble_gas_temperature", 0.3);
        const double low = mean_difference_from(c, "emulsion_gas_temperature_low", "bubble_gas_temperature_low", 0.3);
        std::printf("[ report ] Fig. 5 %s: emulsion - bubble gas %.4g K, in the lowest 3 cm %.4g K\n", name.c_str(),
                    all, low);
        EXPECT_GT(all, 0.0) << name;
        EXPECT_GT(low, 0.0) << name;
        EXPECT_GE(low, all) << name;  // the bottom, where the gas enters, differs most
        // the difference stays below the bed's own rise above the inlet: the bubbles are not colder than the inlet
        EXPECT_LT(all, mean_from(c, "mean_particle_temperature", 0.3) - 343.0) << name;
    }
}

// Fig. 6: the PE bed (inlet gas 293 K, 70 K below the bed; porous plate): the bubbles carry the cold inlet gas
// up (their gas far cooler than the emulsion's, by more than PP's Fig. 5 bed ever is), and "the temperature of
// the particles located at the position of relatively low gas temperature is also lower than that in other
// areas": the particles in the lowest rows, where the gas is coldest, are cooler than those higher up.
// 0.6 s, means over 0.3-0.6 s (docs/validation.md section 5: 2.4 K bubble/emulsion over 1-3 s).
TEST(PaperFigures, Fig6ColdBubbleGasAndCoolerParticlesWhereTheGasIsCold) {
    const fs::path run = run_case("fig6_pe_porous", 0.6, 0.3);
    const Columns c = read_csv(run / "timeseries.csv"), p = read_csv(run / "profiles.csv");
    const double all = mean_difference_from(c, "emulsion_gas_temperature", "bubble_gas_temperature", 0.3);
    const double gas_low = gas_temperature_at(p, 0.002), gas_high = gas_temperature_at(p, 0.1);
    const double particles_low = particle_temperature_at(p, 0.002), particles_high = particle_temperature_at(p, 0.1);
    std::printf("[ report ] Fig. 6: emulsion - bubble gas %.4g K; at 2 mm gas %.5g K, particles %.5g K; at 100 mm "
                "gas %.5g K, particles %.5g K\n", all, gas_low, particles_low, gas_high, particles_high);
    EXPECT_GT(all, 1.0);  // PP's difference (Fig. 5) is below 0.2 K
    EXPECT_LT(gas_low, gas_high);
    EXPECT_LT(particles_low, particles_high - 1.0);  // cooler where the gas is cold, beyond the rows' noise
    EXPECT_GT(particles_low, gas_low);  // the particles warm the cold gas, not the other way round
}

// Fig. 7: the gas warms steeply over the lowest centimetres and is flat above, and far more steeply for PE
// (inlet 70 K below the bed, larger heat of reaction) than for PP (inlet at the bed's temperature):
// porous plate, 0.6 s, profiles over 0.3-0.6 s; the rise over the lowest 5 cm (docs/validation.md:
// PE 55 K, PP 0.7 K at 3 s).
TEST(PaperFigures, Fig7TheBottomGradientIsSteeperForPeThanPp) {
    const Columns pp = read_csv(run_case("fig8_pp_porous", 0.6, 0.3) / "profiles.csv");
    const Columns pe = read_csv(run_case("fig6_pe_porous", 0.6, 0.3) / "profiles.csv");
    const double rise_pp = gas_temperature_at(pp, 0.05) - gas_temperature_at(pp, 0.0);
    const double rise_pe = gas_temperature_at(pe, 0.05) - gas_temperature_at(pe, 0.0);
    const double upper_pe = gas_temperature_at(pe, 0.10) - gas_temperature_at(pe, 0.05);
    std::printf("[ report ] Fig. 7: gas rise over the lowest 5 cm, PP %.3f K, PE %.3f K; PE 5-10 cm %.3f K\n", rise_pp,
                rise_pe, upper_pe);
    EXPECT_GT(rise_pp, 0.0);
    EXPECT_GT(rise_pe, 10.0 * rise_pp);
    EXPECT_LT(std::fabs(upper_pe), 0.5 * rise_pe);  // steep at the bottom, flatter above
}

// Fig. 8: "For the case of the perforated distributor, a dead zone of particles appeared at the corner of the
// distributor where particle and gas temperatures continuously increased during calculation. In the case of
// the porous plate distributor, there was no high temperature zone". PP, 3 u_mf, 1.5 s, the sampling cells'
// temperatures averaged over 1-1.5 s (at 1 s the corner heap is not yet the hottest place). With 5 holes the
// hottest sampling cell (20 x 52 cells of 7.7 x 7.4 mm) is a bottom corner cell and the hottest particle sits
// on the plate by a side wall, and it warms faster than the bed over the last half second; with the porous
// plate the hottest cell is none of the bottom corner cells. (How far the hottest cell stands above the bed's
// mean does not yet tell the plates apart at 1.5 s: 0.034 K perforated, 0.040 K porous.)
TEST(PaperFigures, Fig8ThePerforatedPlateLeavesAHotDeadZoneInTheCorners) {
    const double width = 0.154, cell_width = width / 20, cell_height = 0.3825 / 52;
    const Columns perforated = read_csv(run_case("fig8_pp_perforated", 1.5, 1.0) / "timeseries.csv");
    const Columns porous = read_csv(run_case("fig8_pp_porous", 1.5, 1.0) / "timeseries.csv");
    auto end = [](const Columns& c, const std::string& column) { return c.at(column).back(); };
    const double x = end(perforated, "hottest_cell_x"), y = end(perforated, "hottest_cell_y");
    const double excess_perforated = end(perforated, "hottest_cell_mean_temperature") -
                                     end(perforated, "mean_particle_temperature");
    const double excess_porous = end(porous, "hottest_cell_mean_temperature") - end(porous, "mean_particle_temperature");
    const double porous_x = end(porous, "hottest_cell_x"), porous_y = end(porous, "hottest_cell_y");
    std::printf("[ report ] Fig. 8 at 1.5 s: perforated hottest cell (%.1f, %.1f) mm, %.3f K above the mean; hottest "
                "particle (%.1f, %.1f) mm; porous hottest cell (%.1f, %.1f) mm, %.3f K above the mean\n", 1e3 * x,
                1e3 * y, excess_perforated, 1e3 * end(perforated, "max_particle_x"), 1e3 * end(perforated, "max_particle_y"),
                1e3 * porous_x, 1e3 * porous_y, excess_porous);
    EXPECT_LT(y, cell_height);                                    // the bottom row of cells
    EXPECT_TRUE(x < cell_width || x > width - cell_width) << x;   // by a side wall
    EXPECT_LT(end(perforated, "max_particle_y"), 1.5e-3);         // the hottest particle on the plate
    const double px = end(perforated, "max_particle_x");
    EXPECT_TRUE(px < cell_width || px > width - cell_width) << px;
    EXPECT_FALSE(porous_y < cell_height && (porous_x < cell_width || porous_x > width - cell_width))
        << "the porous plate's hottest cell is a bottom corner: (" << porous_x << ", " << porous_y << ")";
    // the dead zone keeps warming: the hottest particle's rise over the last 0.5 s is no less than the bed's
    const auto& t = perforated.at("t");
    std::size_t k = 0;
    while (k + 1 < t.size() && t[k] < 1.0 - 1e-9) ++k;
    const double hot_rise = end(perforated, "max_particle_temperature") - perforated.at("max_particle_temperature")[k];
    const double mean_rise = end(perforated, "mean_particle_temperature") - perforated.at("mean_particle_temperature")[k];
    EXPECT_GT(hot_rise, mean_rise);
}

// Fig. 9: the same mean feed (3 u_mf) through the plate uniformly (a), and concentrated on the 3 centre cells
// (b: 9.33 / 2.5 u_mf; c: 15.67 / 2.0 u_mf). "The more the gas injection was localized, the higher became the
// hot spot temperature ... rather stable particle circulation eddies were induced by the non-uniform gas
// injection. In the region of lower particle velocity, particle temperature is much higher". 2 s, averages over
// 1-2 s. What shows so early: the more localized the feed, the warmer the bed (its particles' mean) and the
// more of the cold gas leaves without having warmed (the outlet gas: the jet is a bypass), and (c)'s hottest
// sampling cell sits off the walls and off the plate, in an eddy, where (a)'s hottest places are the slow wall
// streams. The ranking of the hottest particles needs the paper's 6 s and seeds: at 2 s (a) and (c) are within
// 0.1 K of each other (docs/validation.md, scripts/reproduce-paper's tables).
TEST(PaperFigures, Fig9TheLocalizedFeedWarmsTheBedAndHoldsItsHotSpotInAnEddy) {
    struct Bed {
        double mean, outlet, cell_x, cell_y;
    };
    auto bed = [](const std::string& name) {
        const Columns c = read_csv(run_case(name, 2.0, 1.0) / "timeseries.csv");
        return Bed{mean_from(c, "mean_particle_temperature", 1.0), mean_from(c, "outlet_gas_temperature", 1.0),
                   c.at("hottest_cell_x").back(), c.at("hottest_cell_y").back()};
    };
    const Bed a = bed("fig9a_pe_uniform"), b = bed("fig9b_pe_centre"), c = bed("fig9c_pe_centre");
    std::printf("[ report ] Fig. 9 over 1-2 s: mean particle temperature (a) %.5g, (b) %.5g, (c) %.5g K; outlet gas "
                "%.5g, %.5g, %.5g K; (c)'s hottest cell at (%.1f, %.1f) mm, (a)'s at (%.1f, %.1f) mm\n", a.mean, b.mean,
                c.mean, a.outlet, b.outlet, c.outlet, 1e3 * c.cell_x, 1e3 * c.cell_y, 1e3 * a.cell_x, 1e3 * a.cell_y);
    EXPECT_LT(a.mean, b.mean);
    EXPECT_LT(b.mean, c.mean);
    EXPECT_GT(a.outlet, b.outlet);
    EXPECT_GT(b.outlet, c.outlet);
    const double width = 0.154, cell_width = width / 20, cell_height = 0.3825 / 52;
    EXPECT_GT(c.cell_x, cell_width);  // not the cells by the side walls
    EXPECT_LT(c.cell_x, width - cell_width);
    EXPECT_GT(c.cell_y, cell_height);  // nor on the plate
}

// Fig. 10: the degree of mixing M = sigma / sigma_0 (Eqs. 9-12) falls from 1 as bubbles mix the tracers
// (tagged below 0.03642 m at t = 0) and stays above perfect mixing (sigma / sigma_r >= 1). Fig. 9 (c),
// 1 s (docs/validation.md: M = 0.59 at 1 s).
TEST(PaperFigures, Fig10MixingFallsFromOneTowardPerfectMixing) {
    const Columns c = read_csv(run_case("fig9c_pe_centre", 1.0, 0.3) / "timeseries.csv");
    const auto& m = c.at("mixing_sigma_over_sigma0");
    const double m_end = m.back(), r_end = c.at("mixing_sigma_over_sigmar").back();
    std::printf("[ report ] Fig. 10 (c): M at t = 0 %.3f, at 1 s %.3f; sigma/sigma_r at 1 s %.3f\n", m.front(), m_end,
                r_end);
    EXPECT_GT(m.front(), 0.95);
    EXPECT_LT(m_end, 0.8);
    EXPECT_GT(r_end, 1.0);
}

}  // namespace
