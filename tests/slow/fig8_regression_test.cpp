// The paper's Fig. 8 perforated bed after the particle phase's redesign (issue 12) against statistics
// recorded from the code before it (tests/data/fig8_before_redesign.csv: commit b1f9e23, `hotbed run
// cases/fig8_pp_perforated.toml --set time.end=1 --set random.seed=N`, N = 1..3). A bubbling bed is chaotic,
// so runs are compared as groups of seeds, not run against run: for the mean pressure drop, bed height and
// mean particle temperature over 0.2-1 s, the difference of the two groups' means must lie within twice
// its standard error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_files.hpp"

namespace {

struct SeedMeans {
    double pressure_drop = 0, bed_height = 0, mean_particle_temperature = 0;
};

// The run of one seed through the `hotbed` binary, as the recorded statistics were made, and the means of
// its timeseries.csv rows with 0.2 <= t <= 1 s.
SeedMeans run_seed(int seed) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("hotbed_fig8_seed_" + std::to_string(seed));
    const hotbed::test::CommandResult r = hotbed::test::run_hotbed(
        std::string("run ") + HOTBED_SOURCE_DIR + "/cases/fig8_pp_perforated.toml --quiet --force --threads 2 --out " +
        dir.string() + " --set time.end=1.0 --set output.vtk=false --set output.pictures=false --set random.seed=" +
        std::to_string(seed));
    EXPECT_EQ(r.status, 0) << r.output;
    std::stringstream csv(hotbed::test::read_file(dir / "timeseries.csv"));
    std::string line, cell;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::stringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
    auto column = [&](const char* name) { return std::size_t(std::find(header.begin(), header.end(), name) - header.begin()); };
    const std::size_t t_col = column("t"), dp = column("pressure_drop"), h = column("bed_height"),
                      temp = column("mean_particle_temperature");
    SeedMeans m;
    int rows = 0;
    while (std::getline(csv, line)) {
        std::vector<double> v;
        for (std::stringstream ss(line); std::getline(ss, cell, ',');) v.push_back(cell.empty() ? 0.0 : std::stod(cell));
        if (v.size() < header.size() || v[t_col] < 0.2 - 1e-9 || v[t_col] > 1.0 + 1e-9) continue;
        m.pressure_drop += v[dp];
        m.bed_height += v[h];
        m.mean_particle_temperature += v[temp];
        ++rows;
    }
    EXPECT_GT(rows, 70);
    m.pressure_drop /= rows;
    m.bed_height /= rows;
    m.mean_particle_temperature /= rows;
    return m;
}

struct Group {
    double mean = 0, standard_error = 0;
};
Group group(const std::vector<double>& v) {
    Group g;
    for (double x : v) g.mean += x / double(v.size());
    double s2 = 0;
    for (double x : v) s2 += (x - g.mean) * (x - g.mean) / double(v.size() - 1);
    g.standard_error = std::sqrt(s2 / double(v.size()));
    return g;
}

TEST(Fig8Regression, MeansAgreeWithTheCodeBeforeTheRedesign) {
    std::ifstream in(HOTBED_SOURCE_DIR "/tests/data/fig8_before_redesign.csv");
    ASSERT_TRUE(in) << "tests/data/fig8_before_redesign.csv";
    std::string line;
    std::getline(in, line);  // seed,pressure_drop,bed_height,mean_particle_temperature
    std::map<std::string, std::vector<double>> before, after;
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
        ASSERT_EQ(v.size(), 4u) << line;
        before["pressure_drop"].push_back(v[1]);
        before["bed_height"].push_back(v[2]);
        before["mean_particle_temperature"].push_back(v[3]);
    }
    ASSERT_EQ(before["pressure_drop"].size(), 3u);
    for (int seed = 1; seed <= 3; ++seed) {
        const SeedMeans m = run_seed(seed);
        after["pressure_drop"].push_back(m.pressure_drop);
        after["bed_height"].push_back(m.bed_height);
        after["mean_particle_temperature"].push_back(m.mean_particle_temperature);
    }
    for (const auto& [name, values] : before) {
        const Group a = group(values), b = group(after[name]);
        const double se = std::sqrt(a.standard_error * a.standard_error + b.standard_error * b.standard_error);
        std::printf("[ report ] %s: before %.6g +- %.3g, after %.6g +- %.3g\n", name.c_str(), a.mean,
                    a.standard_error, b.mean, b.standard_error);
        EXPECT_LE(std::fabs(a.mean - b.mean), 2.0 * se + 1e-12 * std::fabs(a.mean)) << name;
    }
}

}  // namespace
