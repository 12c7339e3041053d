// `hotbed sweep` end to end on a tiny bed (cases/demo.toml as 300 particles in a 2 cm slice on 5 x 41 cells,
// 0.1 s; about 3 s per run on one core): porous against perforated (2 holes) over two seeds.
// - It makes the four run directories and a comparison page that names the varied key and both values,
//   loads in headless Chromium with every picture, and whose compare.csv holds each run's figures exactly as
//   its summary.json has them, with each group's mean and spread over its seeds computed from those files.
// - Killed (SIGKILL) once its first run has finished and the second has a checkpoint, and started again, it
//   does not redo the first run (its summary.json is the same bytes), continues the second from its
//   checkpoint (restarts = 1) and ends with all four.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hotbed/io/checkpoint.hpp"
#include "hotbed/io/run_directory.hpp"
#include "support/browser.hpp"
#include "support/test_files.hpp"

namespace hotbed {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::read_file;
using test::TempDir;

const std::vector<std::string> kRuns = {"distributor.type-porous_seed-1", "distributor.type-porous_seed-2",
                                        "distributor.type-perforated_seed-1",
                                        "distributor.type-perforated_seed-2"};

std::vector<std::string> sweep_args(const fs::path& out, int jobs) {
    return {std::string(HOTBED_SOURCE_DIR) + "/cases/demo.toml",
            "--out", out.string(), "--jobs", std::to_string(jobs), "--threads", "1", "--quiet",
            "--vary", "distributor.type=porous,perforated", "--seeds", "2",
            "--set", "particles.count=300", "--set", "bed.width=0.02", "--set", "grid.nx=5",
            "--set", "distributor.holes=2", "--set", "time.end=0.1", "--set", "initial.settle_time=0.03",
            "--set", "output.snapshot_interval=0.05"};
}

std::string command_line(const std::vector<std::string>& args) {
    std::string s = std::string(HOTBED_BINARY) + " sweep";
    for (const auto& a : args) s += " '" + a + "'";
    return s;
}

std::map<std::string, std::string> summary_of(const fs::path& run) {
    bool complete = false;
    std::map<std::string, std::string> m;
    for (const JsonField& f : read_flat_json(read_file(run / "summary.json"), complete)) m[f.key] = f.value;
    EXPECT_TRUE(complete) << run;
    return m;
}

// compare.csv as rows of cells keyed by the header (no field of this sweep holds a comma).
std::vector<std::map<std::string, std::string>> read_compare_csv(const fs::path& csv) {
    std::istringstream in(read_file(csv));
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split_csv(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> cells = split_csv(line);
        EXPECT_EQ(cells.size(), header.size()) << line;
        std::map<std::string, std::string> row;
        for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
        rows.push_back(std::move(row));
    }
    return rows;
}

TEST(Sweep, TwoValuesTwoSeedsMakeFourRunsAndAComparison) {
    TempDir tmp("sweep");
    const fs::path out = tmp.path() / "study";
    const CommandResult r = test::run_command(command_line(sweep_args(out, 2)));
    ASSERT_EQ(r.status, 0) << r.output;
    for (const std::string& name : kRuns) {
        EXPECT_EQ(summary_of(out / name)["status"], "completed") << name;
        EXPECT_TRUE(fs::exists(out / name / "report.html")) << name;
    }
    const std::string manifest = read_file(out / "sweep.json");
    for (const std::string& name : kRuns) EXPECT_NE(manifest.find("\"name\": \"" + name + "\""), std::string::npos);
    EXPECT_NE(manifest.find("\"status\": \"completed\""), std::string::npos);

    // The page names the varied key and both values.
    const std::string html = read_file(out / "compare.html");
    for (const char* s : {"distributor.type", ">porous<", ">perforated<", "random.seed", "<polyline"})
        EXPECT_NE(html.find(s), std::string::npos) << s;

    // compare.csv: each run's figures as its summary.json has them; each group's mean and spread from them.
    const auto rows = read_compare_csv(out / "compare.csv");
    ASSERT_EQ(rows.size(), 4u + 2 * 4);
    std::vector<std::string> figures;
    for (const auto& [k, v] : rows[0])
        if (k != "row" && k != "run" && k != "runs" && k != "status" && k != "distributor.type" && k != "random.seed")
            figures.push_back(k);
    for (const char* f : {"peak_particle_temperature", "final_pressure_drop", "final_bed_height"})
        EXPECT_NE(std::find(figures.begin(), figures.end(), f), figures.end()) << f;
    std::map<std::string, std::map<std::string, std::string>> by_run;
    for (std::size_t i = 0; i < 4; ++i) {
        ASSERT_EQ(rows[i].at("row"), "run");
        by_run[rows[i].at("run")] = rows[i];
    }
    for (const std::string& name : kRuns) {
        ASSERT_TRUE(by_run.count(name)) << name;
        const auto summary = summary_of(out / name);
        for (const std::string& f : figures) EXPECT_EQ(by_run[name][f], summary.at(f)) << name << " " << f;
    }
    for (const std::string group : {"porous", "perforated"}) {
        std::map<std::string, std::map<std::string, std::string>> stat;
        for (const auto& row : rows)
            if (row.at("row") != "run" && row.at("distributor.type") == group) stat[row.at("row")] = row;
        ASSERT_EQ(stat.size(), 4u) << group;  // mean, std, min, max
        const auto s1 = summary_of(out / ("distributor.type-" + group + "_seed-1"));
        const auto s2 = summary_of(out / ("distributor.type-" + group + "_seed-2"));
        for (const std::string& f : figures) {
            const std::optional<double> x = parse_number(s1.at(f)), y = parse_number(s2.at(f));
            if (!x || !y) {  // null in summary.json (e.g. the degree of mixing before mixing.start_time)
                if (!x && !y) {
                    EXPECT_EQ(stat["mean"].at(f), "") << group << " " << f;
                }
                continue;
            }
            const double a = *x, b = *y;
            const double tol = 1e-12 * std::max(1.0, std::fabs(a) + std::fabs(b));
            EXPECT_NEAR(std::stod(stat["mean"].at(f)), 0.5 * (a + b), tol) << group << " " << f;
            EXPECT_NEAR(std::stod(stat["std"].at(f)), std::fabs(a - b) / std::sqrt(2.0), tol) << group << " " << f;
            EXPECT_NEAR(std::stod(stat["min"].at(f)), std::min(a, b), tol) << group << " " << f;
            EXPECT_NEAR(std::stod(stat["max"].at(f)), std::max(a, b), tol) << group << " " << f;
        }
    }
    // The two distributors make different beds (the 2 holes are not the porous plate).
    EXPECT_NE(by_run[kRuns[0]]["final_pressure_drop"], by_run[kRuns[2]]["final_pressure_drop"]);

    // In a browser: it loads, every picture (the runs' final snapshots) loads, every chart is parsed.
    HOTBED_REQUIRE_BROWSER(chromium)
    const std::string dom = test::dump_dom(chromium, out / "compare.html");
    const std::vector<test::ImageState> images = test::images_in(dom);
    EXPECT_GE(images.size(), 4u * 2);  // particles and gas temperature (and voidage) of each run
    for (const auto& image : images) EXPECT_EQ(image.loaded, "yes") << image.src << " did not load";
    auto count = [](const std::string& text, const std::string& what) {
        std::size_t n = 0;
        for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count(dom, "<polyline"), count(html, "<polyline"));
    EXPECT_EQ(count(dom, "<svg"), count(html, "<svg"));
}

TEST(Sweep, AnUnstableRunIsMarkedTheOthersFinishAndTheSweepEndsWithStatus3) {
    // A very soft spring at a large step lets particles sink into each other (as in the CLI's blow-up test).
    TempDir tmp("sweep_unstable");
    const fs::path out = tmp.path() / "study";
    const CommandResult r = test::run_command(
        std::string(HOTBED_BINARY) + " sweep " + HOTBED_SOURCE_DIR + "/cases/demo.toml --out " + out.string() +
        " --jobs 1 --threads 1 --quiet --vary particles.spring_constant=0.05,2 --set time.step=2e-4 --set time.end=0.3 "
        "--set initial.settle_time=0 --set gas.enabled=false");
    EXPECT_EQ(r.status, 3) << r.output;
    const fs::path soft = out / "particles.spring-constant-0.05", stiff = out / "particles.spring-constant-2";
    EXPECT_EQ(summary_of(soft)["status"], "failed");
    EXPECT_EQ(summary_of(stiff)["status"], "completed");  // the failure did not stop it
    const auto rows = read_compare_csv(out / "compare.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].at("status"), "failed");
    EXPECT_EQ(rows[1].at("status"), "completed");
    const std::string html = read_file(out / "compare.html");
    EXPECT_NE(html.find("status-failed\">failed</span> &mdash; overlap"), std::string::npos);
    EXPECT_NE(read_file(out / "sweep.json").find("\"status\": \"failed\""), std::string::npos);
}


TEST(Sweep, KilledAfterItsFirstRunItContinuesWithoutRedoingIt) {
    TempDir tmp("sweep_kill");
    const fs::path out = tmp.path() / "study", log = tmp.path() / "sweep.log";
    const std::vector<std::string> args = sweep_args(out, 1);
    std::vector<std::string> sweep = {"sweep"};
    sweep.insert(sweep.end(), args.begin(), args.end());
    const pid_t pid = test::start_hotbed(sweep, log);
    ASSERT_GT(pid, 0);
    // Kill it (this pid only, which this test started) once the first run has finished and the second has
    // written a checkpoint.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    bool ready = false;
    while (!ready && std::chrono::steady_clock::now() < deadline) {
        ready = fs::exists(out / kRuns[0] / "summary.json") && !list_checkpoints(out / kRuns[1]).empty();
        int raw = 0;
        ASSERT_EQ(::waitpid(pid, &raw, WNOHANG), 0) << "the sweep ended before it could be killed:\n"
                                                   << read_file(log);
        if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(ready) << read_file(log);
    ::kill(pid, SIGKILL);
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    ASSERT_TRUE(WIFSIGNALED(raw));
    const std::string first_summary = read_file(out / kRuns[0] / "summary.json");
    EXPECT_FALSE(fs::exists(out / kRuns[2] / "summary.json"));

    // Started again (it waits for the killed sweep's run to stop), it ends with all four.
    const CommandResult again = test::run_command(command_line(args));
    ASSERT_EQ(again.status, 0) << again.output;
    EXPECT_NE(again.output.find("1 finished before, kept"), std::string::npos) << again.output;
    EXPECT_EQ(read_file(out / kRuns[0] / "summary.json"), first_summary) << "the first run was done again";
    for (const std::string& name : kRuns) {
        const auto summary = summary_of(out / name);
        EXPECT_EQ(summary.at("status"), "completed") << name;
        EXPECT_EQ(summary.at("restarts"), name == kRuns[1] ? "1" : "0") << name;
    }
    EXPECT_NE(read_file(out / kRuns[1] / "summary.json").find("checkpoint_"), std::string::npos);  // restarted_from
    EXPECT_TRUE(fs::exists(out / "compare.csv"));
}

}  // namespace
}  // namespace hotbed
