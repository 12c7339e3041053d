// The `hotbed` command line end to end: exit statuses, the run directory, overrides, refusals.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
    int status;
    std::string output;
};

Result run(const std::string& args) {
    // One thread: ctest runs tests side by side on the machine's cores.
    const std::string cmd = "OMP_NUM_THREADS=1 " + std::string(HOTBED_BINARY) + " " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
    const int raw = pclose(pipe);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128, out};
}

std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("hotbed_cli_test_" + name);
    fs::remove_all(dir);
    return dir;
}

const std::string kDemo = std::string(HOTBED_SOURCE_DIR) + "/cases/demo.toml";

TEST(CommandLine, HelpAndVersion) {
    EXPECT_EQ(run("--help").status, 0);
    EXPECT_NE(run("--help").output.find("validate"), std::string::npos);
    EXPECT_EQ(run("--version").status, 0);
    EXPECT_NE(run("").status, 0);
    EXPECT_NE(run("frobnicate").status, 0);
}

TEST(CommandLine, ValidatePrintsTimeStepAndCollisionResolution) {
    const Result r = run("validate " + kDemo);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("steps per collision"), std::string::npos);
    EXPECT_NE(r.output.find("warning"), std::string::npos);  // Table 1's step: ~3.6 steps per collision
    const Result fine = run("validate " + kDemo + " --set time.step=2e-6");
    EXPECT_EQ(fine.output.find("warning"), std::string::npos) << fine.output;
}

TEST(CommandLine, RunWritesTheRunDirectory) {
    const fs::path dir = fresh_dir("run");
    const Result r = run("run " + kDemo + " --out " + dir.string() + " --quiet --set time.end=0.02");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"case.resolved.toml", "timeseries.csv", "summary.json"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
    const std::string csv = read(dir / "timeseries.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    for (const char* column : {"t,", "bed_height", "kinetic_energy", "max_overlap_ratio", "pressure_drop", "mass_imbalance"})
        EXPECT_NE(header.find(column), std::string::npos) << column;
    const std::string summary = read(dir / "summary.json");
    for (const char* key : {"\"wall_seconds\"", "\"steps\"", "\"particles\": 2000", "\"particle_steps_per_second\"",
                            "\"status\": \"completed\""})
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    // The resolved case holds the override and re-validates.
    EXPECT_NE(read(dir / "case.resolved.toml").find("end = 0.02"), std::string::npos);
    EXPECT_EQ(run("validate " + (dir / "case.resolved.toml").string()).status, 0);
    // A second run into the same directory is refused unless --force.
    const Result again = run("run " + kDemo + " --out " + dir.string() + " --quiet --set time.end=0.01");
    EXPECT_EQ(again.status, 1);
    EXPECT_NE(again.output.find("--force"), std::string::npos);
    EXPECT_EQ(run("run " + kDemo + " --out " + dir.string() + " --quiet --force --set time.end=0.01").status, 0);
}

TEST(CommandLine, BadInputIsRefusedBeforeTheRun) {
    const fs::path dir = fresh_dir("bad");
    const Result key = run("run " + kDemo + " --out " + dir.string() + " --set particles.diamter=1e-3");
    EXPECT_EQ(key.status, 1);
    EXPECT_NE(key.output.find("diameter"), std::string::npos) << key.output;  // "did you mean"
    const Result fit = run("run " + kDemo + " --out " + dir.string() + " --set particles.count=100000");
    EXPECT_EQ(fit.status, 1);
    EXPECT_NE(fit.output.find("do not fit"), std::string::npos) << fit.output;
    const Result step = run("run " + kDemo + " --out " + dir.string() + " --set time.step=1e-4");
    EXPECT_EQ(step.status, 1);
    EXPECT_NE(step.output.find("cannot resolve a contact"), std::string::npos) << step.output;
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    EXPECT_EQ(run("run /nonexistent/case.toml --out " + dir.string()).status, 1);
}

TEST(CommandLine, UnstableRunStopsWithWhereAndWhenAndKeepsOutput) {
    // A step at the edge of resolving a contact with a very soft spring lets particles sink into each other.
    const fs::path dir = fresh_dir("blowup");
    const Result r = run("run " + kDemo + " --out " + dir.string() +
                         " --quiet --set particles.spring_constant=0.05 --set time.step=2e-4 --set time.end=0.5 "
                         "--set initial.settle_time=0 --set gas.enabled=false");
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("t = "), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
    EXPECT_NE(read(dir / "summary.json").find("\"status\": \"failed\""), std::string::npos);
}

}  // namespace
