// Checkpoint files (io/checkpoint.hpp) and the state encoding (core/state_io.hpp): round trip, refusal of
// corrupt, truncated and wrong-version files, pruning, the case comparison of a restart, and the time series
// that continues an existing file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/io/case_file.hpp"
#include "hotbed/io/checkpoint.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/simulation.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {
namespace {

namespace fs = std::filesystem;

Checkpoint sample() {
    Checkpoint c;
    c.case_text = "[time]\nend = 1.0\n";
    c.run.step = 1234;
    c.run.time = 0.5;
    c.run.peak_temperature = 351.25;
    c.run.stage_seconds = {1, 2, 3};
    c.run.restarts = 2;
    StateWriter w;
    w.tag("TEST");
    w.f64(-0.0);
    w.f64(std::nextafter(1.0, 2.0));
    w.vec(std::vector<std::int32_t>{3, 1, 2});
    c.simulation = w.take();
    c.outputs = std::string("\0\1\2", 3);
    return c;
}

TEST(Checkpoint, RoundTripIsExact) {
    const Checkpoint c = sample();
    const std::string file = encode_checkpoint(c);
    EXPECT_EQ(file.substr(0, 8), "HOTBEDCK");
    const Checkpoint d = decode_checkpoint(file, "f");
    EXPECT_EQ(d.case_text, c.case_text);
    EXPECT_EQ(d.run.step, 1234);
    EXPECT_EQ(d.run.time, 0.5);
    EXPECT_EQ(d.run.peak_temperature, 351.25);
    EXPECT_EQ(d.run.stage_seconds, c.run.stage_seconds);
    EXPECT_EQ(d.run.restarts, 2);
    EXPECT_EQ(d.simulation, c.simulation);
    EXPECT_EQ(d.outputs, c.outputs);
    StateReader r(d.simulation, "sim");
    r.expect_tag("TEST");
    const double z = r.f64();
    EXPECT_TRUE(z == 0.0 && std::signbit(z));
    EXPECT_EQ(r.f64(), std::nextafter(1.0, 2.0));
    std::vector<std::int32_t> v;
    r.vec(v);
    EXPECT_EQ(v, (std::vector<std::int32_t>{3, 1, 2}));
    EXPECT_TRUE(r.at_end());
    EXPECT_THROW(r.f64(), Error);  // never reads past the end
}

TEST(Checkpoint, RefusesCorruptTruncatedAndWrongVersionFiles) {
    const std::string file = encode_checkpoint(sample());
    for (std::size_t at : {std::size_t(40), file.size() / 2, file.size() - 1}) {
        std::string bad = file;
        bad[at] ^= 0x01;
        try {
            decode_checkpoint(bad, "bad.bin");
            ADD_FAILURE() << "a flipped byte at " << at << " was accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
        }
    }
    std::string version = file;
    const std::uint32_t other = kCheckpointVersion + 1;  // a version this build does not read
    version[8] = char(other);
    try {
        decode_checkpoint(version, "v.bin");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("version " + std::to_string(other)), std::string::npos) << e.what();
    }
    EXPECT_THROW(decode_checkpoint(file.substr(0, file.size() - 3), "short.bin"), Error);
    EXPECT_THROW(decode_checkpoint(file.substr(0, 10), "tiny.bin"), Error);
    EXPECT_THROW(decode_checkpoint("not a checkpoint at all, just some text", "txt"), Error);
}

TEST(Checkpoint, KeepsTheNewestAndFallsBackPastBadOnes) {
    const fs::path dir = fs::temp_directory_path() / "hotbed_checkpoint_unit";
    fs::remove_all(dir);
    Checkpoint c = sample();
    for (long long step : {10, 20, 30, 40}) {
        c.run.step = step;
        write_checkpoint(dir, c, 3);
    }
    const auto all = list_checkpoints(dir);
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].filename(), "checkpoint_0000000040.bin");
    EXPECT_EQ(all[2].filename(), "checkpoint_0000000020.bin");
    std::ofstream(all[0], std::ios::binary | std::ios::trunc) << "HOTBEDCK garbage";
    const FoundCheckpoint f = find_restart_checkpoint(dir);
    EXPECT_EQ(f.path.filename(), "checkpoint_0000000030.bin");
    EXPECT_EQ(f.checkpoint.run.step, 30);
    ASSERT_EQ(f.refused.size(), 1u);
    const fs::path rescue = write_rescue_checkpoint(dir, c);
    EXPECT_EQ(rescue.filename(), "rescue_0000000040.bin");
    EXPECT_EQ(list_checkpoints(dir).size(), 3u);  // rescues are not regular checkpoints
    EXPECT_THROW(find_restart_checkpoint(dir / "nowhere"), Error);
    fs::remove_all(dir);
}

TEST(Checkpoint, CaseComparisonNamesTheDifferingKeys) {
    const Case base = parse_case_string("", "a.toml");
    Case other = base;
    other.particles.density = 700;
    other.time.end = 9;
    other.output.interval = 0.5;
    auto allowed = [](std::string_view k) { return k == "time.end" || k.substr(0, 7) == "output."; };
    const auto keys = differing_case_keys(resolved_case_toml(base), resolved_case_toml(other), +allowed);
    EXPECT_EQ(keys, (std::vector<std::string>{"particles.density"}));
    EXPECT_TRUE(differing_case_keys(resolved_case_toml(base), resolved_case_toml(base), nullptr).empty());
    other = base;
    other.reaction.catalyst_mass = 1e-9;  // an optional set in one only
    EXPECT_EQ(differing_case_keys(resolved_case_toml(base), resolved_case_toml(other), +allowed),
              (std::vector<std::string>{"reaction.catalyst_mass"}));
}

TEST(Checkpoint, TimeSeriesResumesAtTheCheckpointTime) {
    const fs::path dir = fs::temp_directory_path() / "hotbed_checkpoint_series";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::vector<std::string> cols = {"t", "a"};
    const std::string existing = "t,a\n0,1\n0.5,2\n1,3\n1.5,4\n2,5";  // unterminated last line
    TimeSeriesFile s(dir / "ts.csv", cols);
    EXPECT_EQ(s.resume(existing, 1.0), 1.0);
    EXPECT_EQ(s.rows(), 3u);
    s.append({1.5, 7});
    s.flush();
    EXPECT_EQ(hotbed::test::read_file(dir / "ts.csv"), "t,a\n0,1\n0.5,2\n1,3\n1.5,7\n");
    TimeSeriesFile other(dir / "other.csv", {"t", "b"});
    EXPECT_THROW(other.resume(existing, 1.0), Error);
    fs::remove_all(dir);
}

TEST(Checkpoint, SimulationStateRoundTripsAndContinuesIdentically) {
    // A particle-only bed and a coupled one: save, restore into a fresh Simulation, step both: identical.
    for (bool gas : {false, true}) {
        Case c = parse_case_string("", "state.toml");
        c.particles.count = 200;
        c.bed.width = 0.02;
        c.bed.height = 0.06;
        c.grid.nx = 5;
        c.grid.ny = 16;
        c.gas.enabled = gas;
        c.reaction.enabled = gas;
        c.time.step = 1e-5;
        c.initial.settle_time = 0.01;
        c.distributor.superficial_velocity_umf = 3.0;
        Simulation a(c, 1);
        for (int k = 0; k < 300; ++k) a.step();
        StateWriter w;
        a.save_state(w);
        const std::string state = w.take();
        auto b = Simulation::from_state(c, 1, state, "state");
        for (int k = 0; k < 300; ++k) {
            a.step();
            b->step();
        }
        StateWriter wa, wb;
        a.save_state(wa);
        b->save_state(wb);
        EXPECT_TRUE(wa.bytes() == wb.bytes()) << "gas " << gas;
        EXPECT_EQ(a.time(), b->time());
        // A state for another particle count is refused.
        Case d = c;
        d.particles.count = 199;
        EXPECT_THROW(Simulation::from_state(d, 1, state, "state"), Error);
    }
}

}  // namespace
}  // namespace hotbed::test
