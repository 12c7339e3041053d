#pragma once
// A restart checked end to end through the `hotbed` binary (the restart, growth and continuous-operation
// tests share it).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "hotbed/io/checkpoint.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {

// Through the binary: a run of 0.04 s straight (into temp/NAME_straight) and one of 0.02 s restarted to
// 0.04 s (NAME_split) give the same timeseries.csv, size_distribution.csv and final checkpoint.
// `straight_series` receives the straight run's timeseries.csv.
inline void expect_restart_matches_straight_run(const std::string& run_case, const std::string& name,
                                                std::string& straight_series) {
    namespace fs = std::filesystem;
    const fs::path straight = fs::temp_directory_path() / (name + "_straight"),
                   split = fs::temp_directory_path() / (name + "_split");
    fs::remove_all(straight);
    fs::remove_all(split);
    CommandResult r = run_hotbed("run " + run_case + " --set time.end=0.04 --out " + straight.string());
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_hotbed("run " + run_case + " --set time.end=0.02 --out " + split.string());
    ASSERT_EQ(r.status, 0) << r.output;
    r = run_hotbed("run " + run_case + " --set time.end=0.04 --out " + split.string() + " --restart");
    ASSERT_EQ(r.status, 0) << r.output;
    straight_series = read_file(straight / "timeseries.csv");
    EXPECT_EQ(straight_series, read_file(split / "timeseries.csv"));
    const std::string sizes = read_file(straight / "size_distribution.csv");  // growth: sizes vary
    EXPECT_FALSE(sizes.empty());
    EXPECT_EQ(sizes, read_file(split / "size_distribution.csv"));
    const auto last = [](const fs::path& dir) { return list_checkpoints(dir).front(); };  // newest first
    const Checkpoint a = read_checkpoint(last(straight)), b = read_checkpoint(last(split));
    EXPECT_TRUE(a.simulation == b.simulation);
    EXPECT_TRUE(a.outputs == b.outputs);
    // summary.json covers the whole run, the pressure solves before the restart included (they once covered
    // only the resumed part)
    const std::string sa = read_file(straight / "summary.json"), sb = read_file(split / "summary.json");
    for (const std::string key : {"\"gas_linear_iterations_per_solve\"", "\"gas_continuity_residual_max\""}) {
        const auto value = [&](const std::string& json) {
            const std::size_t at = json.find(key);
            return at == std::string::npos ? std::string("(missing)")
                                           : json.substr(at, json.find_first_of(",\n}", at) - at);
        };
        EXPECT_NE(value(sa), "(missing)") << key;
        EXPECT_EQ(value(sa), value(sb));
    }
}

}  // namespace hotbed::test
