// The `hotbed` command line end to end: exit statuses, the run directory, overrides, refusals.
#include "support/test_files.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace {

namespace fs = std::filesystem;
using hotbed::test::CommandResult;
using hotbed::test::read_file;
using hotbed::test::run_hotbed;



fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("hotbed_cli_test_" + name);
    fs::remove_all(dir);
    return dir;
}

const std::string kDemo = std::string(HOTBED_SOURCE_DIR) + "/cases/demo.toml";

TEST(CommandLine, HelpAndVersion) {
    EXPECT_EQ(run_hotbed("--help").status, 0);
    EXPECT_NE(run_hotbed("--help").output.find("validate"), std::string::npos);
    EXPECT_EQ(run_hotbed("--version").status, 0);
    EXPECT_NE(run_hotbed("").status, 0);
    EXPECT_NE(run_hotbed("frobnicate").status, 0);
}

TEST(CommandLine, ValidatePrintsTimeStepAndCollisionResolution) {
    const CommandResult r = run_hotbed("validate " + kDemo);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("steps per collision"), std::string::npos);
    // The default case greets a new user with no warning: its step resolves a collision (12 steps).
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
    // Table 1's step at the paper's k = 800 N/m: ~3.6 steps per collision, warned.
    const CommandResult coarse =
        run_hotbed("validate " + kDemo + " --set particles.spring_constant=800 --set time.step=1.346e-5");
    EXPECT_NE(coarse.output.find("warning"), std::string::npos) << coarse.output;
    EXPECT_NE(coarse.output.find("3.6"), std::string::npos) << coarse.output;
}

TEST(CommandLine, RunWritesTheRunDirectory) {
    const fs::path dir = fresh_dir("run");
    const CommandResult r = run_hotbed("run " + kDemo + " --out " + dir.string() + " --quiet --set time.end=0.02");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"case.resolved.toml", "timeseries.csv", "summary.json"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
    const std::string csv = read_file(dir / "timeseries.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    for (const char* column : {"t,", "bed_height", "kinetic_energy", "max_overlap_ratio", "pressure_drop", "mass_imbalance"})
        EXPECT_NE(header.find(column), std::string::npos) << column;
    const std::string summary = read_file(dir / "summary.json");
    for (const char* key : {"\"wall_seconds\"", "\"steps\"", "\"particles\": 2000", "\"particle_steps_per_second\"",
                            "\"status\": \"completed\""})
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    // The resolved case holds the override and re-validates.
    EXPECT_NE(read_file(dir / "case.resolved.toml").find("end = 0.02"), std::string::npos);
    EXPECT_EQ(run_hotbed("validate " + (dir / "case.resolved.toml").string()).status, 0);
    // A second run into the same directory is refused unless --force.
    const CommandResult again = run_hotbed("run " + kDemo + " --out " + dir.string() + " --quiet --set time.end=0.01");
    EXPECT_EQ(again.status, 1);
    EXPECT_NE(again.output.find("--force"), std::string::npos);
    EXPECT_EQ(run_hotbed("run " + kDemo + " --out " + dir.string() + " --quiet --force --set time.end=0.01").status, 0);
}

TEST(CommandLine, BadInputIsRefusedBeforeTheRun) {
    const fs::path dir = fresh_dir("bad");
    const CommandResult key = run_hotbed("run " + kDemo + " --out " + dir.string() + " --set particles.diamter=1e-3");
    EXPECT_EQ(key.status, 1);
    EXPECT_NE(key.output.find("diameter"), std::string::npos) << key.output;  // "did you mean"
    const CommandResult fit = run_hotbed("run " + kDemo + " --out " + dir.string() + " --set particles.count=100000");
    EXPECT_EQ(fit.status, 1);
    EXPECT_NE(fit.output.find("do not fit"), std::string::npos) << fit.output;
    const CommandResult step = run_hotbed("run " + kDemo + " --out " + dir.string() + " --set time.step=1e-4");
    EXPECT_EQ(step.status, 1);
    EXPECT_NE(step.output.find("cannot resolve a contact"), std::string::npos) << step.output;
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    EXPECT_EQ(run_hotbed("run /nonexistent/case.toml --out " + dir.string()).status, 1);
}

TEST(CommandLine, ImpossibleCouplingIsRefusedBeforeTheRunNamingTheKey) {
    // A slab thinner than its particles (the demo's are 1 mm) and gas as dense as the particles (the demo's
    // are PE, 717 kg/m3): both ran before (the first to a negative pressure drop, the second into
    // SimpleSolver); now exit 1, nothing written.
    for (const auto& [set, key] : {std::pair{"bed.depth=0.0005", "bed.depth"}, std::pair{"gas.density=750", "gas.density"},
                                   std::pair{"gas.density=717", "gas.density"}}) {
        const fs::path dir = fresh_dir("coupling_refused");
        const CommandResult r = run_hotbed("run " + kDemo + " --out " + dir.string() + " --quiet --set " + set);
        EXPECT_EQ(r.status, 1) << r.output;
        EXPECT_NE(r.output.find("--set " + std::string(set)), std::string::npos) << r.output;  // file and override
        EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(dir)) << set;
        EXPECT_EQ(run_hotbed("validate " + kDemo + " --set " + set).status, 1) << set;
    }
    // Given in the file: its line is named.
    const fs::path dir = fresh_dir("coupling_refused_file");
    fs::create_directories(dir);
    const fs::path file = dir / "thin.toml";
    std::ofstream(file) << "[particles]\ndiameter = 1.0e-3\n\n[bed]\ndepth = 0.0008\n";
    const CommandResult r = run_hotbed("validate " + file.string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("thin.toml:5:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bed.depth"), std::string::npos) << r.output;
}

TEST(CommandLine, UnstableRunStopsWithWhereAndWhenAndKeepsOutput) {
    // A step at the edge of resolving a contact with a very soft spring lets particles sink into each other.
    const fs::path dir = fresh_dir("blowup");
    const CommandResult r = run_hotbed("run " + kDemo + " --out " + dir.string() +
                         " --quiet --set particles.spring_constant=0.05 --set time.step=2e-4 --set time.end=0.5 "
                         "--set initial.settle_time=0 --set gas.enabled=false");
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("t = "), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
    EXPECT_NE(read_file(dir / "summary.json").find("\"status\": \"failed\""), std::string::npos);
}

}  // namespace

namespace {

TEST(CommandLine, ContactPartsAreCheckedAndUnusedCoefficientsNamed) {
    // the chosen part needs its coefficients: refused before the run, naming the key, nothing written
    const fs::path dir = fresh_dir("hertz_without_modulus");
    CommandResult r = run_hotbed("run " + kDemo + " --out " + dir.string() + " --quiet --set contact.normal=hertz");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("contact.youngs_modulus"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
    // a coefficient of a part that is not chosen: a warning that names it, from validate and run
    r = run_hotbed("validate " + kDemo + " --set contact.poisson_ratio=0.4");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("warning: contact.poisson_ratio is set"), std::string::npos) << r.output;
    const fs::path run_dir = fresh_dir("unused_part");
    r = run_hotbed("run " + kDemo + " --out " + run_dir.string() +
                   " --quiet --set time.end=0.001 --set contact.youngs_modulus=1e8");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("contact.youngs_modulus is set"), std::string::npos) << r.output;
    r = run_hotbed("validate " + kDemo + " --set particles.front_back_friction=0.3");
    EXPECT_NE(r.output.find("particles.front_back_friction is set"), std::string::npos) << r.output;
    // a Hertz bed with its modulus validates, and says what sets its time step
    r = run_hotbed("validate " + kDemo + " --set contact.normal=hertz --set contact.youngs_modulus=1e6");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("Hertz contact time of the smallest pair"), std::string::npos) << r.output;
}

TEST(CommandLine, DepthThinnerThanAParticleIsRefused) {
    // the demo's particles are 1 mm: a 0.5 mm voidage depth (2-D) or slab (3-D) cannot hold them
    for (const char* dimension : {"2", "3"}) {
        const fs::path dir = fresh_dir(std::string("thin_depth_") + dimension);
        const CommandResult r = run_hotbed("run " + kDemo + " --out " + dir.string() +
                                           " --quiet --set bed.depth=0.0005 --set bed.dimension=" + dimension);
        EXPECT_EQ(r.status, 1) << r.output;
        EXPECT_NE(r.output.find("bed.depth"), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
    }
}

}  // namespace
