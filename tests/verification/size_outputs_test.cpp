// size_distribution.csv, the size pictures and the report's hot spots by size (issue 13, outputs), through
// the binary: a bidisperse bed's classes hold exactly its particles at every row; a monodisperse bed without
// growth writes none of it (nothing of the size classes runs).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "hotbed/io/run_directory.hpp"
#include "support/test_files.hpp"

namespace {

namespace fs = std::filesystem;
using hotbed::test::read_file;
using hotbed::test::run_hotbed;

const std::string kBed =
    std::string(HOTBED_SOURCE_DIR) +
    "/cases/demo.toml --threads 1 --quiet --set particles.count=400 --set bed.width=0.02 "
    "--set grid.nx=5 --set mixing.columns=2 --set mixing.tracer_height=0.015 "
    "--set initial.settle_time=0.02 --set time.step=1e-5 --set output.interval=0.005 "
    "--set output.snapshot_interval=0.01 --set output.average_start=0.005 --set time.end=0.01";

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("hotbed_size_outputs_test_" + name);
    fs::remove_all(dir);
    return dir;
}

TEST(SizeOutputs, ABidisperseBedsClassesHoldItsParticlesExactly) {
    const fs::path dir = fresh_dir("bidisperse");
    const hotbed::test::CommandResult r = run_hotbed(
        "run " + kBed +
        " --set particles.size_distribution=discrete --set particles.diameters=[0.0008,0.0012]"
        " --set particles.fractions=[0.75,0.25] --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const hotbed::CsvTable t = hotbed::read_csv_table(dir / "size_distribution.csv");
    ASSERT_FALSE(t.rows.empty());
    const int ct = t.column("t"), clo = t.column("d_lower"), chi = t.column("d_upper"), cn = t.column("count"),
              cf = t.column("mass_fraction"), cmean = t.column("mean_temperature"), cmax = t.column("max_temperature");
    ASSERT_GE(std::min({ct, clo, chi, cn, cf, cmean, cmax, t.column("hottest_id")}), 0);
    // per row time: the classes' counts add to the bed, the fractions to 1, only the two sizes' classes hold any
    std::map<double, double> count, fraction;
    std::map<double, int> occupied;
    for (const auto& row : t.rows) {
        const double n = row[std::size_t(cn)];
        count[row[std::size_t(ct)]] += n;
        fraction[row[std::size_t(ct)]] += row[std::size_t(cf)];
        if (n > 0) {
            ++occupied[row[std::size_t(ct)]];
            const double lo = row[std::size_t(clo)], hi = row[std::size_t(chi)];
            EXPECT_TRUE((lo <= 0.8e-3 && 0.8e-3 < hi) || (lo <= 1.2e-3 && 1.2e-3 < hi)) << lo << " " << hi;
            EXPECT_LE(row[std::size_t(cmean)], row[std::size_t(cmax)]);
        } else {
            EXPECT_TRUE(std::isnan(row[std::size_t(cmax)]));
        }
    }
    EXPECT_EQ(count.size(), 3u);  // t = 0, 0.005, 0.01
    for (const auto& [time, n] : count) {
        EXPECT_EQ(n, 400.0) << time;
        EXPECT_NEAR(fraction[time], 1.0, 1e-12) << time;
        EXPECT_EQ(occupied[time], 2) << time;
    }
    for (const char* picture : {"pictures/size_distribution.png", "pictures/temperature_by_size.png",
                                "pictures/particles_d_00000.png"})
        EXPECT_TRUE(fs::exists(dir / picture)) << picture;
    const std::string report = read_file(dir / "report.html");
    EXPECT_NE(report.find("Hot spots by particle size"), std::string::npos);
}

TEST(SizeOutputs, AMonodisperseBedWithoutGrowthWritesNone) {
    const fs::path dir = fresh_dir("mono");
    const hotbed::test::CommandResult r = run_hotbed("run " + kBed + " --out " + dir.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir / "size_distribution.csv"));
    EXPECT_FALSE(fs::exists(dir / "pictures/size_distribution.png"));
    EXPECT_FALSE(fs::exists(dir / "pictures/particles_d_00000.png"));
    EXPECT_EQ(read_file(dir / "report.html").find("Hot spots by particle size"), std::string::npos);
}

}  // namespace
