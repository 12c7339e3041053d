// Studies: the plan of a sweep (--vary parsing, combinations, run directory names), the refusals of bad
// --vary values before anything starts, and the comparison of run directories (the keys that differ, the
// groups of seeds and their statistics, compare.csv) on small hand-made run directories.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hotbed/compare.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/sweep.hpp"
#include "support/browser.hpp"
#include "support/test_files.hpp"

namespace hotbed {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::read_file;
using test::run_hotbed;
using test::TempDir;

const std::string kDemo = std::string(HOTBED_SOURCE_DIR) + "/cases/demo.toml";

TEST(SweepPlan, VaryListsTheValuesInOrder) {
    const VaryAxis a = parse_vary("distributor.type=porous, perforated");
    EXPECT_EQ(a.key, "distributor.type");
    EXPECT_EQ(a.values, (std::vector<std::string>{"porous", "perforated"}));
    EXPECT_EQ(parse_vary("particles.count=300").values.size(), 1u);
    // An array (or a quoted string) is one value.
    EXPECT_EQ(parse_vary("distributor.hole_positions=[0.03, 0.12],[0.05,0.10]").values,
              (std::vector<std::string>{"[0.03, 0.12]", "[0.05,0.10]"}));
    EXPECT_EQ(parse_vary("case.name=\"a,b\",c").values, (std::vector<std::string>{"\"a,b\"", "c"}));
}

TEST(SweepPlan, VaryWithoutValuesIsRefusedNamingTheKey) {
    for (const char* text : {"particles.count=", "particles.count= ", "particles.count=1,,2", "particles.count=1,1"}) {
        try {
            parse_vary(text);
            ADD_FAILURE() << text << " was accepted";
        } catch (const CaseError& e) {
            EXPECT_NE(std::string(e.what()).find("particles.count"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(parse_vary("particles.count"), CaseError);
    EXPECT_THROW(parse_vary("=1,2"), CaseError);
}

TEST(SweepPlan, EveryCombinationWithSeedsInnermostNamedAfterItsValues) {
    const std::vector<SweepPoint> p =
        sweep_points({parse_vary("distributor.type=porous,perforated"), parse_vary("gas.pressure=3.1e6,1e5")}, 2);
    ASSERT_EQ(p.size(), 8u);
    EXPECT_EQ(p[0].name, "distributor.type-porous_gas.pressure-3.1e6_seed-1");
    EXPECT_EQ(p[1].name, "distributor.type-porous_gas.pressure-3.1e6_seed-2");
    EXPECT_EQ(p[2].name, "distributor.type-porous_gas.pressure-1e5_seed-1");
    EXPECT_EQ(p[7].name, "distributor.type-perforated_gas.pressure-1e5_seed-2");
    EXPECT_EQ(p[3].overrides,
              (std::vector<std::string>{"distributor.type=porous", "gas.pressure=1e5", "random.seed=2"}));
    // Without --seeds the case's own seed is used and no seed is named.
    const std::vector<SweepPoint> q = sweep_points({parse_vary("particles.count=300,600")}, 0);
    ASSERT_EQ(q.size(), 2u);
    EXPECT_EQ(q[1].name, "particles.count-600");
    EXPECT_EQ(q[1].overrides, (std::vector<std::string>{"particles.count=600"}));
}

TEST(SweepPlan, NamesAreSafeAndNeverShared) {
    EXPECT_EQ(sanitize_name("a/b c\"d"), "a-b-c-d");
    EXPECT_EQ(sanitize_name("[0.01, 0.02]"), "-0.01--0.02-");
    EXPECT_THROW(sweep_points({parse_vary("case.name=a/b,a b")}, 0), CaseError);  // both "a-b"
    EXPECT_THROW(sweep_points({parse_vary("random.seed=1,2")}, 2), CaseError);
    EXPECT_THROW(sweep_points({parse_vary("gas.pressure=1"), parse_vary("gas.pressure=2")}, 0), CaseError);
}

// `hotbed sweep` with a bad --vary: exit 1, the key named, nothing started (no output directory).
void expect_refused(const std::string& vary, const std::string& named) {
    TempDir tmp("sweep_refused");
    const fs::path out = tmp.path() / "study";
    const CommandResult r = run_hotbed("sweep " + kDemo + " --out " + out.string() + " --vary '" + vary + "'");
    EXPECT_EQ(r.status, 1) << vary << ": " << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << vary << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << vary << " started something";
}

TEST(SweepCommandLine, BadVaryIsRefusedNamingTheKeyBeforeAnythingStarts) {
    expect_refused("particles.colour=1,2", "particles.colour");  // unknown key
    expect_refused("particles.count=300,many", "particles.count");  // a value of the wrong type
    expect_refused("particles.count=300,-5", "particles.count");    // out of range
    expect_refused("particles.count=", "particles.count");          // no values
    expect_refused("distributor.type=porous,sieve", "distributor.type");
    const CommandResult r = run_hotbed("sweep " + kDemo + " --out /tmp/hotbed_unused_sweep");
    EXPECT_EQ(r.status, 1) << r.output;  // nothing to vary
    EXPECT_NE(r.output.find("nothing to vary"), std::string::npos) << r.output;
}

// --- compare -------------------------------------------------------------------------------------------

void write_text(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// A run directory in miniature: its case, summary and time series.
void make_run(const fs::path& dir, const std::string& distributor, int seed, const std::string& status,
              double peak, double drop, double checkpoint_interval) {
    write_text(dir / "case.resolved.toml",
               "[case]\nname = \"demo\"\n\n[distributor]\ntype = \"" + distributor +
                   "\"   # gas distributor\n\n[random]\nseed = " + std::to_string(seed) +
                   "\n\n[output]\ncheckpoint_interval = " + std::to_string(checkpoint_interval) + "\n");
    JsonObject s;
    s.add("case", "demo").add("status", status).add("failure", status == "completed" ? "" : "overlap too large");
    s.add("peak_particle_temperature", peak).add("final_pressure_drop", drop).add("p999_particle_temperature", peak - 1);
    write_text(dir / "summary.json", s.str());
    write_text(dir / "timeseries.csv",
               "t,bed_height,pressure_drop,max_particle_temperature\n0,0.1,40,343\n0.1,0.11,41," +
                   std::to_string(peak) + "\n");
}

TEST(Compare, DifferingKeysGroupsOfSeedsAndTheirSpread) {
    TempDir tmp("compare");
    const fs::path a1 = tmp.path() / "a1", a2 = tmp.path() / "a2", a3 = tmp.path() / "a3";
    const fs::path b1 = tmp.path() / "b1", b2 = tmp.path() / "b2";
    make_run(a1, "porous", 1, "completed", 350.0, 40.0, 0.01);
    make_run(a2, "porous", 2, "completed", 352.0, 44.0, 0.02);  // output.* differs: not a difference
    make_run(a3, "porous", 3, "failed", 900.0, 1.0, 0.01);      // marked, left out of the spread
    make_run(b1, "perforated", 1, "completed", 360.0, 30.0, 0.01);
    make_run(b2, "perforated", 2, "completed", 361.0, 31.0, 0.01);
    std::ostringstream log;
    const Comparison c = write_comparison({a1, a2, a3, b1, b2}, tmp.path() / "cmp", log);
    EXPECT_NE(log.str().find("compare.html"), std::string::npos);

    EXPECT_EQ(c.differing_keys, (std::vector<std::string>{"distributor.type", "random.seed"}));
    ASSERT_EQ(c.groups.size(), 2u);
    EXPECT_EQ(c.groups[0].label, "distributor.type=porous");
    EXPECT_EQ(c.groups[0].members.size(), 3u);
    const FigureStats st = c.group_stats(c.groups[0], "peak_particle_temperature");
    EXPECT_EQ(st.n, 2);
    EXPECT_DOUBLE_EQ(st.mean, 351.0);
    EXPECT_DOUBLE_EQ(st.std, std::sqrt(2.0));  // sample standard deviation of 350 and 352
    EXPECT_DOUBLE_EQ(st.min, 350.0);
    EXPECT_DOUBLE_EQ(st.max, 352.0);
    // The robust hot-spot measure is in the table where the runs have it.
    EXPECT_NE(std::find(c.figures.begin(), c.figures.end(), "p999_particle_temperature"), c.figures.end());

    const std::string csv = read_file(tmp.path() / "cmp" / "compare.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "row,run,distributor.type,random.seed,runs,status,peak_particle_temperature,final_pressure_drop,"
              "p999_particle_temperature");
    EXPECT_NE(csv.find("\nrun,a3,porous,3,1,failed,900,1,899\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\nmean,distributor.type=porous,porous,,2,incomplete,351,42,350\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\nmin,distributor.type=perforated,perforated,,2,completed,360,30,359\n"), std::string::npos)
        << csv;
    const std::string html = read_file(tmp.path() / "cmp" / "compare.html");
    EXPECT_NE(html.find("overlap too large"), std::string::npos);  // the failed run is marked with its failure
    EXPECT_NE(html.find("<polyline"), std::string::npos);
    EXPECT_NE(html.find("href=\"../a1/report.html\""), std::string::npos);
}

TEST(Compare, RunsThatDifferInOneKeyHaveNoGroups) {
    TempDir tmp("compare_plain");
    make_run(tmp.path() / "p", "porous", 1, "completed", 350.0, 40.0, 0.01);
    make_run(tmp.path() / "q", "perforated", 1, "completed", 351.0, 41.0, 0.01);
    const Comparison c = read_comparison({tmp.path() / "p", tmp.path() / "q"});
    EXPECT_EQ(c.differing_keys, (std::vector<std::string>{"distributor.type"}));
    EXPECT_TRUE(c.groups.empty());
    EXPECT_EQ(comparison_csv(c).find("\nmean,"), std::string::npos);
}

TEST(CompareCommandLine, ADirectoryThatIsNotARunIsRefusedNamingIt) {
    TempDir tmp("compare_refused");
    make_run(tmp.path() / "run", "porous", 1, "completed", 350.0, 40.0, 0.01);
    const fs::path empty = tmp.path() / "not_a_run";
    fs::create_directories(empty);
    const CommandResult r = run_hotbed("compare " + (tmp.path() / "run").string() + " " + empty.string() +
                                       " --out " + (tmp.path() / "cmp").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(empty.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("not a run directory"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(tmp.path() / "cmp" / "compare.html"));
    const CommandResult missing = run_hotbed("compare /nonexistent/run --out " + (tmp.path() / "cmp").string());
    EXPECT_EQ(missing.status, 1);
    EXPECT_NE(missing.output.find("/nonexistent/run"), std::string::npos) << missing.output;
}

TEST(CompareStats, MeanSampleSpreadAndExtremesSkipMissingValues) {
    const FigureStats s = figure_stats({1.0, NAN, 2.0, 6.0});
    EXPECT_EQ(s.n, 3);
    EXPECT_DOUBLE_EQ(s.mean, 3.0);
    EXPECT_DOUBLE_EQ(s.std, std::sqrt(7.0));  // ((4 + 1 + 9) / 2)
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 6.0);
    EXPECT_EQ(figure_stats({5.0}).std, 0.0);
    EXPECT_EQ(figure_stats({NAN}).n, 0);
}

}  // namespace
}  // namespace hotbed
