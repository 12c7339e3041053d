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

// Fig. 8 has no test here yet: at 1 s the PP bed's corner heap is not yet the hottest place (the hottest
// particle and the hottest time-averaged sampling cell were up the side walls and at the bed's top in both
// plates' runs); docs/validation.md finds it there from about 1-3 s, which needs a run of a few seconds.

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
