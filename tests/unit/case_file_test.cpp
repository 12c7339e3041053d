// The case-file reader: defaults, a full file, the resolved case's round trip, overrides, the malformed-case
// corpus under tests/cases/bad, and docs/case-reference.md.
#include "hotbed/io/case_file.hpp"
#include "hotbed/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/setup/case_checks.hpp"
#include "support/test_files.hpp"

namespace {

using hotbed::Case;
using hotbed::CaseError;
using hotbed::parse_case_string;
using hotbed::resolved_case_toml;

const std::filesystem::path source_dir{HOTBED_SOURCE_DIR};

Case parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return parse_case_string(text, "cases/test.toml", overrides);
}

// The message of the CaseError that `action` throws ("" and a test failure when it throws none).
std::string error_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const CaseError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no CaseError thrown";
    return "";
}

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return error_of([&] { parse(text, overrides); });
}

// Every field of every struct, written out by hand (not from the parameter table, so that a field the
// table misses shows up here).
void expect_same_case(const Case& a, const Case& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.source, b.source);
    EXPECT_EQ(a.bed.width, b.bed.width);
    EXPECT_EQ(a.bed.height, b.bed.height);
    EXPECT_EQ(a.bed.depth, b.bed.depth);
    EXPECT_EQ(a.particles.count, b.particles.count);
    EXPECT_EQ(a.particles.diameter, b.particles.diameter);
    EXPECT_EQ(a.particles.density, b.particles.density);
    EXPECT_EQ(a.particles.restitution, b.particles.restitution);
    EXPECT_EQ(a.particles.friction, b.particles.friction);
    EXPECT_EQ(a.particles.spring_constant, b.particles.spring_constant);
    EXPECT_EQ(a.particles.wall_restitution, b.particles.wall_restitution);
    EXPECT_EQ(a.particles.wall_friction, b.particles.wall_friction);
    EXPECT_EQ(a.particles.specific_heat, b.particles.specific_heat);
    EXPECT_EQ(a.particles.initial_temperature, b.particles.initial_temperature);
    EXPECT_EQ(a.particles.neighbour_skin, b.particles.neighbour_skin);
    EXPECT_EQ(a.particles.size_distribution, b.particles.size_distribution);
    EXPECT_EQ(a.particles.diameter_std, b.particles.diameter_std);
    EXPECT_EQ(a.particles.diameter_gsd, b.particles.diameter_gsd);
    EXPECT_EQ(a.particles.diameter_min, b.particles.diameter_min);
    EXPECT_EQ(a.particles.diameter_max, b.particles.diameter_max);
    EXPECT_EQ(a.particles.diameters, b.particles.diameters);
    EXPECT_EQ(a.particles.fractions, b.particles.fractions);
    EXPECT_EQ(a.particles.fraction_basis, b.particles.fraction_basis);
    EXPECT_EQ(a.particles.diameter_file, b.particles.diameter_file);
    EXPECT_EQ(a.gas.enabled, b.gas.enabled);
    EXPECT_EQ(a.gas.density, b.gas.density);
    EXPECT_EQ(a.gas.viscosity, b.gas.viscosity);
    EXPECT_EQ(a.gas.thermal_conductivity, b.gas.thermal_conductivity);
    EXPECT_EQ(a.gas.specific_heat, b.gas.specific_heat);
    EXPECT_EQ(a.gas.pressure, b.gas.pressure);
    EXPECT_EQ(a.gas.inlet_temperature, b.gas.inlet_temperature);
    EXPECT_EQ(a.gas.initial_temperature, b.gas.initial_temperature);
    EXPECT_EQ(a.gas.drag_law, b.gas.drag_law);
    EXPECT_EQ(a.gas.step_interval, b.gas.step_interval);
    EXPECT_EQ(a.grid.nx, b.grid.nx);
    EXPECT_EQ(a.grid.ny, b.grid.ny);
    EXPECT_EQ(a.distributor.type, b.distributor.type);
    EXPECT_EQ(a.distributor.superficial_velocity, b.distributor.superficial_velocity);
    EXPECT_EQ(a.distributor.superficial_velocity_umf, b.distributor.superficial_velocity_umf);
    EXPECT_EQ(a.distributor.holes, b.distributor.holes);
    EXPECT_EQ(a.distributor.hole_positions, b.distributor.hole_positions);
    EXPECT_EQ(a.distributor.hole_width, b.distributor.hole_width);
    EXPECT_EQ(a.distributor.profile, b.distributor.profile);
    EXPECT_EQ(a.distributor.profile_umf, b.distributor.profile_umf);
    EXPECT_EQ(a.reaction.enabled, b.reaction.enabled);
    EXPECT_EQ(a.reaction.rate_constant, b.reaction.rate_constant);
    EXPECT_EQ(a.reaction.activation_energy, b.reaction.activation_energy);
    EXPECT_EQ(a.reaction.heat_of_polymerization, b.reaction.heat_of_polymerization);
    EXPECT_EQ(a.reaction.catalyst_mass, b.reaction.catalyst_mass);
    EXPECT_EQ(a.reaction.design_outlet_temperature, b.reaction.design_outlet_temperature);
    EXPECT_EQ(a.reaction.softening_temperature, b.reaction.softening_temperature);
    EXPECT_EQ(a.growth.enabled, b.growth.enabled);
    EXPECT_EQ(a.growth.catalyst_density, b.growth.catalyst_density);
    EXPECT_EQ(a.growth.polymer_density, b.growth.polymer_density);
    EXPECT_EQ(a.growth.deactivation_rate, b.growth.deactivation_rate);
    EXPECT_EQ(a.growth.initial_age, b.growth.initial_age);
    EXPECT_EQ(a.growth.time_scale, b.growth.time_scale);
    EXPECT_EQ(a.growth.effectiveness, b.growth.effectiveness);
    EXPECT_EQ(a.growth.monomer_diffusivity, b.growth.monomer_diffusivity);
    EXPECT_EQ(a.feed.enabled, b.feed.enabled);
    EXPECT_EQ(a.feed.rate, b.feed.rate);
    EXPECT_EQ(a.feed.diameter, b.feed.diameter);
    EXPECT_EQ(a.feed.catalyst_diameter, b.feed.catalyst_diameter);
    EXPECT_EQ(a.feed.position, b.feed.position);
    EXPECT_EQ(a.feed.spread, b.feed.spread);
    EXPECT_EQ(a.feed.temperature, b.feed.temperature);
    EXPECT_EQ(a.withdrawal.enabled, b.withdrawal.enabled);
    EXPECT_EQ(a.withdrawal.mode, b.withdrawal.mode);
    EXPECT_EQ(a.withdrawal.rate, b.withdrawal.rate);
    EXPECT_EQ(a.withdrawal.target_bed_mass, b.withdrawal.target_bed_mass);
    EXPECT_EQ(a.withdrawal.time_constant, b.withdrawal.time_constant);
    EXPECT_EQ(a.withdrawal.region, b.withdrawal.region);
    EXPECT_EQ(a.population.enabled, b.population.enabled);
    EXPECT_EQ(a.population.grain_diameter, b.population.grain_diameter);
    EXPECT_EQ(a.population.grain_gsd, b.population.grain_gsd);
    EXPECT_EQ(a.population.residence, b.population.residence);
    EXPECT_EQ(a.population.residence_time, b.population.residence_time);
    EXPECT_EQ(a.population.min_diameter, b.population.min_diameter);
    EXPECT_EQ(a.initial.settle_time, b.initial.settle_time);
    EXPECT_EQ(a.initial.lattice_spacing, b.initial.lattice_spacing);
    EXPECT_EQ(a.initial.jitter, b.initial.jitter);
    EXPECT_EQ(a.time.step, b.time.step);
    EXPECT_EQ(a.time.step_fraction, b.time.step_fraction);
    EXPECT_EQ(a.time.end, b.time.end);
    EXPECT_EQ(a.output.interval, b.output.interval);
    EXPECT_EQ(a.output.snapshot_interval, b.output.snapshot_interval);
    EXPECT_EQ(a.output.progress_interval, b.output.progress_interval);
    EXPECT_EQ(a.sintering.enabled, b.sintering.enabled);
    EXPECT_EQ(a.sintering.reference_viscosity, b.sintering.reference_viscosity);
    EXPECT_EQ(a.sintering.reference_temperature, b.sintering.reference_temperature);
    EXPECT_EQ(a.sintering.activation_energy, b.sintering.activation_energy);
    EXPECT_EQ(a.sintering.surface_tension, b.sintering.surface_tension);
    EXPECT_EQ(a.sintering.bridge_strength, b.sintering.bridge_strength);
    EXPECT_EQ(a.sintering.bridge_length, b.sintering.bridge_length);
    EXPECT_EQ(a.sintering.neck_cap, b.sintering.neck_cap);
    EXPECT_EQ(a.random.seed, b.random.seed);
    EXPECT_EQ(a.contact.normal, b.contact.normal);
    EXPECT_EQ(a.contact.youngs_modulus, b.contact.youngs_modulus);
    EXPECT_EQ(a.contact.poisson_ratio, b.contact.poisson_ratio);
    EXPECT_EQ(a.contact.impact_velocity, b.contact.impact_velocity);
    EXPECT_EQ(a.contact.surface_energy, b.contact.surface_energy);
    EXPECT_EQ(a.contact.rolling_friction, b.contact.rolling_friction);
    EXPECT_EQ(a.contact.wall_rolling_friction, b.contact.wall_rolling_friction);
    EXPECT_EQ(a.heat.contact_conduction, b.heat.contact_conduction);
    EXPECT_EQ(a.heat.gas_lens, b.heat.gas_lens);
    EXPECT_EQ(a.heat.walls, b.heat.walls);
    EXPECT_EQ(a.heat.side_walls, b.heat.side_walls);
    EXPECT_EQ(a.heat.plate, b.heat.plate);
    EXPECT_EQ(a.heat.front_back, b.heat.front_back);
    EXPECT_EQ(a.heat.conductivity, b.heat.conductivity);
    EXPECT_EQ(a.heat.wall_conductivity, b.heat.wall_conductivity);
    EXPECT_EQ(a.heat.youngs_modulus, b.heat.youngs_modulus);
    EXPECT_EQ(a.heat.poisson_ratio, b.heat.poisson_ratio);
    EXPECT_EQ(a.heat.wall_youngs_modulus, b.heat.wall_youngs_modulus);
    EXPECT_EQ(a.heat.wall_poisson_ratio, b.heat.wall_poisson_ratio);
    EXPECT_EQ(a.heat.contact_radius, b.heat.contact_radius);
    EXPECT_EQ(a.heat.wall_temperature, b.heat.wall_temperature);
    EXPECT_EQ(a.heat.coolant_temperature, b.heat.coolant_temperature);
    EXPECT_EQ(a.heat.coolant_coefficient, b.heat.coolant_coefficient);
    EXPECT_EQ(a.heat.gas_wall_coefficient, b.heat.gas_wall_coefficient);
    EXPECT_EQ(a.heat.lens_thickness, b.heat.lens_thickness);
    EXPECT_EQ(a.heat.min_gap, b.heat.min_gap);
}

// Every key set away from its default (the PE perforated-plate case, more or less).
const char* const full_case = R"(
[case]
name = "pe_perforated"

[bed]
width = 0.16
height = 0.765
depth = 1.5e-3

[particles]
count = 28000
diameter = 1.1e-3
density = 717.0
restitution = 0.8
friction = 0.25
spring_constant = 900
wall_restitution = 0.7
wall_friction = 0.2
specific_heat = 2.30e3
initial_temperature = 363.0

[gas]
enabled = false
density = 20.44
viscosity = 1.1e-5
thermal_conductivity = 2.91e-2
specific_heat = 1.80e3
pressure = 2.1e6
inlet_temperature = 293.0
initial_temperature = 363.0
drag_law = "paper"
step_interval = 2

[grid]
nx = 40
ny = 210

[distributor]
type = "perforated"
superficial_velocity = 0.303
holes = 3
hole_positions = [0.02, 0.08, 0.14]
hole_width = 0.004
profile = [0.1, 0.2]

[reaction]
enabled = true
rate_constant = 9.0e-6
activation_energy = 11000.0
heat_of_polymerization = 3.77e6
catalyst_mass = 4.2e-9
design_outlet_temperature = 363.0
softening_temperature = 400.0

[growth]
enabled = false  # needs the gas phase, which this case turns off
catalyst_density = 2300.0
polymer_density = 940.0
deactivation_rate = 2.778e-4
initial_age = 60.0
time_scale = 100.0
effectiveness = "thiele"
monomer_diffusivity = 2e-10

[feed]
enabled = false  # needs growth
rate = 250.0
diameter = 3e-4
catalyst_diameter = 6e-5
position = [0.08, 0.05]
spread = 0.004
temperature = 330.0

[withdrawal]
enabled = false
mode = "rate"
rate = 2e-4
target_bed_mass = 0.05
time_constant = 30.0
region = [0.0, 0.0, 0.16, 0.1]

[population]
enabled = false
grain_diameter = 4e-5
grain_gsd = 1.3
residence = "fixed"
residence_time = 1800.0
min_diameter = 3e-4

[initial]
settle_time = 0.2
lattice_spacing = 1.2
jitter = 0.05

[time]
step = 1.346e-5
step_fraction = 0.5
end = 6.2

[output]
interval = 0.02
snapshot_interval = 0.1
progress_interval = 5.0

[sintering]
enabled = true
reference_viscosity = 2.0e4
reference_temperature = 420.0
activation_energy = 3.0e4
surface_tension = 0.025
bridge_strength = 2.0e6
bridge_length = 0.1
neck_cap = 0.25

[random]
seed = 12345
)";

Case full_case_expected() {
    Case c;
    c.name = "pe_perforated";
    c.source = "cases/test.toml";
    c.bed = {0.16, 0.765, 1.5e-3};
    c.particles = {28000, 1.1e-3, 717.0, 0.8, 0.25, 900.0, 0.7, 0.2, 2.30e3, 363.0};
    c.gas = {false, 20.44, 1.1e-5, 2.91e-2, 1.80e3, 2.1e6, 293.0, 363.0, "paper", 2};
    c.grid = {40, 210};
    c.distributor.type = "perforated";
    c.distributor.superficial_velocity = 0.303;
    c.distributor.superficial_velocity_umf.reset();
    c.distributor.holes = 3;
    c.distributor.hole_positions = {0.02, 0.08, 0.14};
    c.distributor.hole_width = 0.004;
    c.distributor.profile = {0.1, 0.2};
    c.reaction = {true, 9.0e-6, 11000.0, 3.77e6, 4.2e-9, 363.0, 400.0};
    c.growth = {false, 2300.0, 940.0, 2.778e-4, 60.0, 100.0, "thiele", 2e-10};
    c.feed = {false, 250.0, 3e-4, 6e-5, {0.08, 0.05}, 0.004, 330.0};
    c.withdrawal = {false, "rate", 2e-4, 0.05, 30.0, {0.0, 0.0, 0.16, 0.1}};
    c.population = {false, 4e-5, 1.3, "fixed", 1800.0, 3e-4};
    c.initial = {0.2, 1.2, 0.05};
    c.time = {1.346e-5, 0.5, 6.2};
    c.output = {0.02, 0.1, 5.0};
    c.sintering = {true, 2.0e4, 420.0, 3.0e4, 0.025, 2.0e6, 0.1, 0.25};
    c.random.seed = 12345;
    return c;
}

void expect_round_trip(const Case& c) {
    const std::string text = resolved_case_toml(c);
    SCOPED_TRACE(text);
    const Case again = parse_case_string(text, c.source);
    expect_same_case(c, again);
    EXPECT_EQ(resolved_case_toml(again), text);
}

using hotbed::test::read_file;

TEST(CaseFile, EmptyFileGivesTheDefaults) {
    Case expected;
    expected.name = "test";
    expected.source = "cases/test.toml";
    const Case c = parse("");
    expect_same_case(c, expected);
    EXPECT_EQ(c.distributor.superficial_velocity_umf, 3.0);
    EXPECT_FALSE(c.reaction.catalyst_mass.has_value());
    EXPECT_FALSE(c.time.step.has_value());
}

TEST(CaseFile, EmptySectionsGiveTheDefaults) {
    Case expected;
    expected.name = "test";
    expected.source = "cases/test.toml";
    expect_same_case(parse("[case]\n[bed]\n[particles]\n[gas]\n[grid]\n[distributor]\n[reaction]\n[initial]\n"
                           "[time]\n[output]\n[random]\n"),
                     expected);
}

TEST(CaseFile, FullFileSetsEveryKey) {
    expect_same_case(parse(full_case), full_case_expected());
}

TEST(CaseFile, IntegerIsAcceptedForAReal) {
    const Case c = parse("[particles]\nspring_constant = 800\ndensity = 700\n");
    EXPECT_EQ(c.particles.spring_constant, 800.0);
    EXPECT_EQ(c.particles.density, 700.0);
}

TEST(CaseFile, SuperficialVelocityInMetresPerSecondUnsetsTheUmfMultiple) {
    const Case c = parse("[distributor]\nsuperficial_velocity = 0.156\n");
    EXPECT_EQ(c.distributor.superficial_velocity, 0.156);
    EXPECT_FALSE(c.distributor.superficial_velocity_umf.has_value());
}

TEST(CaseFile, UmfMultipleLeavesTheVelocityAtZero) {
    const Case c = parse("[distributor]\nsuperficial_velocity_umf = 2.5\n");
    EXPECT_EQ(c.distributor.superficial_velocity_umf, 2.5);
    EXPECT_EQ(c.distributor.superficial_velocity, 0.0);
}

TEST(CaseFile, HolePositionsGiveTheHoleCount) {
    const Case c = parse("[distributor]\ntype = \"perforated\"\nhole_positions = [0.03, 0.077, 0.124]\n");
    EXPECT_EQ(c.distributor.holes, 3);
}

TEST(CaseFile, ProfileOfGridWidth) {
    const Case c = parse("[grid]\nnx = 3\n[distributor]\ntype = \"profile\"\nprofile_umf = [9.33, 0, 0]\n");
    EXPECT_EQ(c.distributor.profile_umf, (std::vector<double>{9.33, 0.0, 0.0}));
}

TEST(CaseFile, JitterMayReachHalfTheLatticeGap) {
    EXPECT_EQ(parse("[initial]\nlattice_spacing = 1.0\njitter = 0.0\n").initial.jitter, 0.0);
    EXPECT_EQ(parse("[initial]\nlattice_spacing = 1.2\njitter = 0.1\n").initial.jitter, 0.1);
}

TEST(CaseFile, CaseNameOverridesTheFileStem) {
    EXPECT_EQ(parse("").name, "test");
    EXPECT_EQ(parse("[case]\nname = \"pp ambient\"\n").name, "pp ambient");
}

TEST(CaseFile, LoadCaseReadsAFile) {
    const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "hotbed_pp_porous.toml";
    std::ofstream(path) << "[particles]\ncount = 2000\n";
    const Case c = hotbed::load_case(path.string(), {"time.end=0.5"});
    EXPECT_EQ(c.name, "hotbed_pp_porous");
    EXPECT_EQ(c.source, path.string());
    EXPECT_EQ(c.particles.count, 2000);
    EXPECT_EQ(c.time.end, 0.5);
    std::filesystem::remove(path);
}

// Sintering runs in a 3-D slab too (issue 26; it was refused as 2-D only): the small sintering case as a
// slab 4 diameters deep reads, and passes the physics checks.
TEST(CaseFile, SinteringIsReadInASlab) {
    const Case c = hotbed::load_case((source_dir / "cases/sintering_small.toml").string(),
                                     {"bed.dimension=3", "bed.depth=0.004", "mixing.enabled=false"});
    EXPECT_TRUE(c.sintering.enabled);
    EXPECT_EQ(c.bed.dimension, 3);
    EXPECT_NO_THROW((void)hotbed::check_case_physics(c));
}

TEST(CaseFile, LoadCaseOfAMissingFileNamesIt) {
    const std::string message = error_of([] { hotbed::load_case("/nonexistent/nothing.toml"); });
    EXPECT_NE(message.find("/nonexistent/nothing.toml"), std::string::npos) << message;
}

TEST(CaseFile, ErrorsNameFileLineColumnKeyRangeAndUnit) {
    const std::string message = parse_error("[bed]\nwidth = 0.154\n\n[particles]\ndiameter = -1.0e-3\n");
    EXPECT_EQ(message, "cases/test.toml:5:12: particles.diameter must be > 0 (m), got -0.001");
}

TEST(CaseFile, HeatKeysRefuseBadInputNamingFileLineAndKey) {
    EXPECT_EQ(parse_error("[heat]\nconductivity = 0\n"), "cases/test.toml:2:16: heat.conductivity must be > 0 (W/m/K), got 0.0");
    EXPECT_EQ(parse_error("[heat]\nwall_conductivity = -1\n"),
              "cases/test.toml:2:21: heat.wall_conductivity must be > 0 (W/m/K), got -1.0");
    EXPECT_EQ(parse_error("[heat]\nyoungs_modulus = 0\n"), "cases/test.toml:2:18: heat.youngs_modulus must be > 0 (Pa), got 0.0");
    EXPECT_EQ(parse_error("[heat]\nwall_temperature = -5\n"),
              "cases/test.toml:2:20: heat.wall_temperature must be in [100, 1000] (K), got -5.0");
    EXPECT_NE(parse_error("[heat]\nwalls = \"cold\"\n").find("heat.walls"), std::string::npos);
    // a coolant without its heat transfer coefficient: refused by the physics checks, naming where the wall was set
    const Case c = parse("[heat]\nplate = \"cooled\"\n");
    try {
        hotbed::check_case_physics(c);
        ADD_FAILURE() << "cooled walls without heat.coolant_coefficient accepted";
    } catch (const hotbed::Error& e) {
        EXPECT_NE(std::string(e.what()).find("cases/test.toml:2:"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("heat.coolant_coefficient"), std::string::npos) << e.what();
    }
    const Case ok = parse("[heat]\nwalls = \"cooled\"\ncoolant_coefficient = 100\ncontact_conduction = true\n");
    EXPECT_NO_THROW(hotbed::check_case_physics(ok));
    EXPECT_EQ(ok.heat.walls, "cooled");
}

// The JKR normal law's keys (issue 26): without contact.surface_energy or contact.youngs_modulus, or with a
// negative one, the case is refused naming the key and where it was set; a linear case that sets the
// surface energy is told it is not used; a JKR case round-trips through its resolved form.
TEST(CaseFile, JkrKeysAreRefusedNamingTheKey) {
    auto physics_error = [](const std::string& text) {
        try {
            hotbed::check_case_physics(parse(text));
        } catch (const hotbed::Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(physics_error("[contact]\nnormal = \"jkr\"\nyoungs_modulus = 1e7\n"),
              "cases/test.toml:2:1: contact.normal = \"jkr\" needs contact.surface_energy > 0 J/m^2 (got 0)");
    EXPECT_EQ(physics_error("[contact]\nnormal = \"jkr\"\nsurface_energy = 0.04\n"),
              "cases/test.toml:2:1: contact.normal = \"jkr\" needs contact.youngs_modulus > 0 Pa (got 0)");
    EXPECT_EQ(physics_error("[contact]\nnormal = \"jkr\"\nyoungs_modulus = 1e7\nsurface_energy = 0\n"),
              "cases/test.toml:4:1: contact.normal = \"jkr\" needs contact.surface_energy > 0 J/m^2 (got 0)");
    EXPECT_EQ(parse_error("[contact]\nnormal = \"jkr\"\nyoungs_modulus = 1e7\nsurface_energy = -0.04\n"),
              "cases/test.toml:4:18: contact.surface_energy must be >= 0 (J/m^2), got -0.04");
    EXPECT_EQ(parse_error("[contact]\nnormal = \"jkr\"\nyoungs_modulus = -1e7\nsurface_energy = 0.04\n"),
              "cases/test.toml:3:18: contact.youngs_modulus must be >= 0 (Pa), got -1.0e7");
    EXPECT_NE(parse_error("[contact]\nnormal = \"jkrr\"\n").find("\"jkr\""), std::string::npos);
    const std::vector<std::string> warnings = hotbed::check_case_physics(parse("[contact]\nsurface_energy = 0.04\n"));
    EXPECT_NE(std::find(warnings.begin(), warnings.end(),
                        "contact.surface_energy is set but contact.normal = \"linear\" (it belongs to \"jkr\"): it is not "
                        "used"),
              warnings.end())
        << ::testing::PrintToString(warnings);
    const Case jkr = parse("[contact]\nnormal = \"jkr\"\nyoungs_modulus = 1e7\nsurface_energy = 0.04\n");
    EXPECT_EQ(jkr.contact.normal, hotbed::NormalModel::jkr);
    EXPECT_NO_THROW(hotbed::check_case_physics(jkr));
    expect_round_trip(jkr);
}

TEST(CaseFile, UnknownKeySuggestsTheClosest) {
    EXPECT_NE(parse_error("[particles]\nrestitutoin = 0.9\n").find("did you mean particles.restitution?"),
              std::string::npos);
    EXPECT_NE(parse_error("[grid]\nmx = 3\n").find("did you mean grid.nx?"), std::string::npos);
}

TEST(ResolvedCase, RoundTripsTheDefaults) {
    Case c;
    expect_round_trip(c);
    expect_round_trip(parse(""));
}

TEST(ResolvedCase, RoundTripsTheFullFile) {
    expect_round_trip(parse(full_case));
}

TEST(ResolvedCase, RoundTripsAwkwardValues) {
    Case c = parse("");
    c.name = "quote \" backslash \\ tab \t end";
    c.bed.width = 0.1 + 0.2;
    c.particles.diameter = 1.0 / 3.0 * 1e-3;
    c.particles.spring_constant = 1.0e300;
    c.gas.viscosity = 5.0e-324;
    c.gas.pressure = 123456789.123;
    c.reaction.catalyst_mass = 7.0e-10;
    c.time.step = 1.298e-5;
    c.random.seed = std::numeric_limits<std::uint64_t>::max();
    expect_round_trip(c);
}

TEST(ResolvedCase, RoundTripsEachDistributor) {
    expect_round_trip(parse("[distributor]\ntype = \"none\"\nsuperficial_velocity = 0.0\n"));
    expect_round_trip(parse("[distributor]\ntype = \"perforated\"\nholes = 7\nhole_width = 0.002\n"));
    expect_round_trip(
        parse("[grid]\nnx = 4\n[distributor]\ntype = \"profile\"\nprofile = [0.1, 0.2, 0.3, 0]\n"));
}

TEST(ResolvedCase, RoundTripsEachSizeDistribution) {
    expect_round_trip(parse("[particles]\nsize_distribution = \"lognormal\"\ndiameter_gsd = 1.4\n"
                            "diameter_min = 0.5e-3\ndiameter_max = 2e-3\nfraction_basis = \"mass\"\n"));
    expect_round_trip(parse("[particles]\nsize_distribution = \"discrete\"\ndiameters = [0.8e-3, 1.2e-3]\n"
                            "fractions = [0.25, 0.75]\n"));
    expect_round_trip(parse("[particles]\nsize_distribution = \"normal\"\ndiameter_std = 1e-4\n"));
}

TEST(ResolvedCase, WritesEverySectionAndUnsetOptionalsAsComments) {
    const std::string text = resolved_case_toml(parse(""));
    for (const char* section : {"[case]", "[bed]", "[particles]", "[gas]", "[grid]", "[distributor]",
                                "[reaction]", "[initial]", "[time]", "[output]", "[random]"}) {
        EXPECT_NE(text.find(std::string("\n") + section + "\n"), std::string::npos) << section;
    }
    EXPECT_NE(text.find("\n# catalyst_mass = ...  "), std::string::npos) << text;
    EXPECT_NE(text.find("(unset: w_c from Eq. (6))"), std::string::npos) << text;
    EXPECT_NE(text.find("\n# step = ...  "), std::string::npos) << text;
    EXPECT_NE(text.find("\n# superficial_velocity = ...  "), std::string::npos) << text;
    EXPECT_NE(text.find("\nsuperficial_velocity_umf = 3.0  "), std::string::npos) << text;
    EXPECT_NE(text.find("\nwidth = 0.154  "), std::string::npos) << text;
    EXPECT_NE(text.find("# m; "), std::string::npos) << text;
}

TEST(Overrides, SetValuesOfEveryKind) {
    const Case c = parse(
        "[particles]\ncount = 100\n",
        {"particles.count=2000", "bed.width = 0.2", "gas.enabled=false", "time.step=1.3e-5",
         "distributor.type=perforated", "gas.drag_law=\"paper\"", "distributor.hole_positions=[0.05, 0.1]",
         "case.name=2024", "random.seed=7", "particles.count=3000"});
    EXPECT_EQ(c.particles.count, 3000);  // the last override wins
    EXPECT_EQ(c.bed.width, 0.2);
    EXPECT_FALSE(c.gas.enabled);
    EXPECT_EQ(c.time.step, 1.3e-5);
    EXPECT_EQ(c.distributor.type, "perforated");
    EXPECT_EQ(c.gas.drag_law, "paper");
    EXPECT_EQ(c.distributor.hole_positions, (std::vector<double>{0.05, 0.1}));
    EXPECT_EQ(c.distributor.holes, 2);
    EXPECT_EQ(c.name, "2024");
    EXPECT_EQ(c.random.seed, 7u);
}

TEST(Overrides, SeedBeyondTomlIntegers) {
    EXPECT_EQ(parse("", {"random.seed=18446744073709551615"}).random.seed,
              std::numeric_limits<std::uint64_t>::max());
}

TEST(Overrides, VelocityReplacesTheFilesUmfMultipleAndBack) {
    const Case by_velocity =
        parse("[distributor]\nsuperficial_velocity_umf = 2.0\n", {"distributor.superficial_velocity=0.2"});
    EXPECT_EQ(by_velocity.distributor.superficial_velocity, 0.2);
    EXPECT_FALSE(by_velocity.distributor.superficial_velocity_umf.has_value());

    const Case by_umf =
        parse("[distributor]\nsuperficial_velocity = 0.2\n", {"distributor.superficial_velocity_umf=4"});
    EXPECT_EQ(by_umf.distributor.superficial_velocity, 0.0);
    EXPECT_EQ(by_umf.distributor.superficial_velocity_umf, 4.0);
}

TEST(Overrides, ProfileReplacesTheFilesOtherProfile) {
    const Case c = parse("[grid]\nnx = 2\n[distributor]\ntype = \"profile\"\nprofile = [0.1, 0.2]\n",
                         {"distributor.profile_umf=[3, 3]"});
    EXPECT_TRUE(c.distributor.profile.empty());
    EXPECT_EQ(c.distributor.profile_umf, (std::vector<double>{3.0, 3.0}));
}

TEST(Overrides, HoleCountReplacesTheFilesHolePositions) {
    const Case c = parse("[distributor]\ntype = \"perforated\"\nhole_positions = [0.05, 0.1]\n",
                         {"distributor.holes=5"});
    EXPECT_EQ(c.distributor.holes, 5);
    EXPECT_TRUE(c.distributor.hole_positions.empty());
}

TEST(Overrides, ErrorsNameTheSetText) {
    const std::string no_equals = parse_error("", {"particles.count"});
    EXPECT_NE(no_equals.find("--set particles.count"), std::string::npos) << no_equals;
    EXPECT_NE(no_equals.find("section.key=value"), std::string::npos) << no_equals;

    const std::string unknown = parse_error("", {"particles.cont=3"});
    EXPECT_NE(unknown.find("--set particles.cont=3"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("did you mean particles.count?"), std::string::npos) << unknown;

    const std::string no_section = parse_error("", {"diameter=1e-3"});
    EXPECT_NE(no_section.find("did you mean particles.diameter?"), std::string::npos) << no_section;

    const std::string bad_value = parse_error("", {"particles.diameter=-1"});
    EXPECT_EQ(bad_value,
              "cases/test.toml: --set particles.diameter=-1: particles.diameter must be > 0 (m), "
              "got -1.0");

    const std::string bad_type = parse_error("", {"particles.count=many"});
    EXPECT_NE(bad_type.find("particles.count must be an integer >= 1, got the string \"many\""),
              std::string::npos)
        << bad_type;
}

// tests/cases/bad/NAME.toml: each file's first line is "# expect: <part of the error message>"; the files are
// refused by the case reader or by the physics and set-up checks of validate and run.
TEST(MalformedCases, EachFailsWithItsMessageFileAndLine) {
    const std::filesystem::path dir = source_dir / "tests" / "cases" / "bad";
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() == ".toml") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    EXPECT_GE(files.size(), 30u);
    for (const std::filesystem::path& file : files) {
        SCOPED_TRACE(file.string());
        std::ifstream in(file);
        std::string first_line;
        std::getline(in, first_line);
        const std::string marker = "# expect: ";
        ASSERT_EQ(first_line.rfind(marker, 0), 0u) << "the first line must be '" << marker << "...'";
        const std::string expected = first_line.substr(marker.size());
        // the case file's own checks, then every check a run makes before t = 0 (what validate calls)
        std::string message;
        try {
            hotbed::Simulation::check_before_run(hotbed::load_case(file.string()));
            ADD_FAILURE() << "accepted";
        } catch (const hotbed::Error& e) {  // CaseError from the reader, Error from the physics checks
            message = e.what();
        }
        EXPECT_NE(message.find(expected), std::string::npos) << "message: " << message;
        const std::string name = file.filename().string();
        const std::regex located(std::regex_replace(name, std::regex(R"([.])"), R"(\.)") + ":[0-9]+:");
        EXPECT_TRUE(std::regex_search(message, located)) << "no file:line in: " << message;
        EXPECT_EQ(message.rfind(file.string(), 0), 0u) << "does not start with the file: " << message;
    }
}

// docs/case-reference.md is case_reference_markdown(); HOTBED_REGENERATE_DOCS=1 rewrites it.
TEST(CaseReference, DocsFileIsUpToDate) {
    const std::filesystem::path path = source_dir / "docs" / "case-reference.md";
    const std::string expected = hotbed::case_reference_markdown();
    const char* regenerate = std::getenv("HOTBED_REGENERATE_DOCS");
    if (regenerate != nullptr && std::string(regenerate) == "1") {
        std::ofstream(path, std::ios::binary) << expected;
    }
    EXPECT_EQ(read_file(path), expected)
        << path << " is out of date: run HOTBED_REGENERATE_DOCS=1 hotbed_unit_tests "
        << "--gtest_filter='CaseReference.*' and commit the file";
}

TEST(CaseReference, DocumentsEveryKeyOfTheResolvedCase) {
    const std::string reference = hotbed::case_reference_markdown();
    std::istringstream lines(resolved_case_toml(parse("")));
    std::string line;
    int keys = 0;
    while (std::getline(lines, line)) {
        std::smatch key;
        if (!std::regex_search(line, key, std::regex(R"(^(# )?([a-z_]+) = )"))) continue;
        ++keys;
        EXPECT_NE(reference.find("| `" + key[2].str() + "` |"), std::string::npos) << key[2];
    }
    // Every documented key appears in the resolved case, and the other way round.
    int documented = 0;
    std::istringstream doc(reference);
    while (std::getline(doc, line))
        if (line.rfind("| `", 0) == 0) ++documented;
    EXPECT_EQ(keys, documented);
    EXPECT_GT(keys, 50);
}

}  // namespace
