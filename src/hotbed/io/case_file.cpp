// The case-file reader. One table of parameter descriptors (params(), below) drives parsing, the resolved
// case and the Markdown reference: a parameter is one row (section, key, field accessor, range, unit, doc).
#include "hotbed/io/case_file.hpp"

// The Debian package ships toml++ as a compiled library (its CMake/pkg-config flags say the same).
#ifndef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 0
#endif
#ifndef TOML_SHARED_LIB
#define TOML_SHARED_LIB 1
#endif
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/size_distribution.hpp"

namespace hotbed {
namespace {

// ---------------------------------------------------------------------------------------------------------
// Parameter descriptors

struct Bound {
    double value = 0.0;
    bool inclusive = true;
};

// Allowed values of a real or integer (each element, for a list). No bound = unbounded that side.
struct Range {
    std::optional<Bound> low;
    std::optional<Bound> high;
};

constexpr Range at_least(double v) {
    return {Bound{v, true}, std::nullopt};
}
constexpr Range above(double v) {
    return {Bound{v, false}, std::nullopt};
}
// Temperatures, K: where the material data hold (constant specific heats, Eq. 5's Arrhenius constants, an
// ideal gas): polyolefins decompose well below 1,000 K and their monomers condense above 100 K at the
// reactor's pressures; a 1e6 K wall or feed is a typo, not a reactor.
constexpr Range temperature_range() {
    return {Bound{100.0, true}, Bound{1000.0, true}};
}
constexpr Range zero_to_one_open_closed() {
    return {Bound{0.0, false}, Bound{1.0, true}};
}

enum class Kind { real, optional_real, integer, boolean, choice, text, real_list, seed };

using RealRef = double& (*)(Case&);
using OptionalRealRef = std::optional<double>& (*)(Case&);
using IntegerRef = int& (*)(Case&);
using BooleanRef = bool& (*)(Case&);
using TextRef = std::string& (*)(Case&);
using RealListRef = std::vector<double>& (*)(Case&);
using SeedRef = std::uint64_t& (*)(Case&);
// a choice read into an enum once (contact.normal): the index of the name among the choices is the value
using NormalRef = NormalModel& (*)(Case&);
using FieldRef =
    std::variant<RealRef, OptionalRealRef, IntegerRef, BooleanRef, TextRef, RealListRef, SeedRef, NormalRef>;

struct Param {
    std::string_view section;
    std::string_view key;
    Kind kind = Kind::real;
    FieldRef field;
    Range range;                                // reals, integers, list elements
    std::string_view unit;                      // "" = dimensionless
    std::string_view doc;                       // one line: what it is, where it comes from
    std::span<const std::string_view> choices;  // Kind::choice
    std::string_view rule;                      // cross-field constraint, for the reference
    std::string_view unset_doc;                 // what "unset" means (optional kinds, superficial_velocity)
    bool (*is_unset)(const Case&) = nullptr;    // for a non-optional field that can be unset; optional_real
                                              // fields are unset when empty. Unset = a comment when written.
    std::string_view default_doc;  // shown as the default instead of the struct's value
};

// A row: the fields every kind has.
constexpr Param row(std::string_view section, std::string_view key, Kind kind, FieldRef field,
                    std::string_view doc) {
    Param p;
    p.section = section;
    p.key = key;
    p.kind = kind;
    p.field = field;
    p.doc = doc;
    return p;
}

constexpr Param real(std::string_view s, std::string_view k, RealRef f, Range r, std::string_view unit,
                     std::string_view doc) {
    Param p = row(s, k, Kind::real, f, doc);
    p.range = r;
    p.unit = unit;
    return p;
}
constexpr Param optional_real(std::string_view s, std::string_view k, OptionalRealRef f, Range r,
                              std::string_view unit, std::string_view doc, std::string_view unset_doc) {
    Param p = row(s, k, Kind::optional_real, f, doc);
    p.range = r;
    p.unit = unit;
    p.unset_doc = unset_doc;
    return p;
}
constexpr Param integer(std::string_view s, std::string_view k, IntegerRef f, Range r, std::string_view unit,
                        std::string_view doc) {
    Param p = row(s, k, Kind::integer, f, doc);
    p.range = r;
    p.unit = unit;
    return p;
}
constexpr Param boolean(std::string_view s, std::string_view k, BooleanRef f, std::string_view doc) {
    return row(s, k, Kind::boolean, f, doc);
}
constexpr Param choice(std::string_view s, std::string_view k, TextRef f, std::span<const std::string_view> c,
                       std::string_view doc) {
    Param p = row(s, k, Kind::choice, f, doc);
    p.choices = c;
    return p;
}
constexpr Param choice(std::string_view s, std::string_view k, NormalRef f, std::span<const std::string_view> c,
                       std::string_view doc) {
    Param p = row(s, k, Kind::choice, f, doc);
    p.choices = c;
    return p;
}
constexpr Param text(std::string_view s, std::string_view k, TextRef f, std::string_view doc) {
    return row(s, k, Kind::text, f, doc);
}
constexpr Param real_list(std::string_view s, std::string_view k, RealListRef f, Range element_range,
                          std::string_view unit, std::string_view doc) {
    Param p = row(s, k, Kind::real_list, f, doc);
    p.range = element_range;
    p.unit = unit;
    return p;
}
constexpr Param seed(std::string_view s, std::string_view k, SeedRef f, std::string_view doc) {
    return row(s, k, Kind::seed, f, doc);
}

constexpr Param with_rule(Param p, std::string_view rule) {
    p.rule = rule;
    return p;
}
constexpr Param with_unset(Param p, bool (*is_unset)(const Case&), std::string_view unset_doc) {
    p.is_unset = is_unset;
    p.unset_doc = unset_doc;
    return p;
}
constexpr Param with_default_doc(Param p, std::string_view default_doc) {
    p.default_doc = default_doc;
    return p;
}

// "section", "key", accessor of Case::section.key: the key is the field's name by construction.
// clang-format off
#define HOTBED_FIELD(section, key) #section, #key, [](Case& c) -> auto& { return c.section.key; }
// clang-format on

constexpr std::array<std::string_view, 4> distributor_types{"none", "porous", "perforated", "profile"};
constexpr std::array<std::string_view, 3> hole_patterns{"", "square", "triangular"};
constexpr std::array<std::string_view, 3> drag_laws{"gidaspow", "paper", "beetstra"};
constexpr std::array<std::string_view, 2> bed_shapes{"box", "cylinder"};
constexpr std::array<std::string_view, 5> size_distributions{"mono", "normal", "lognormal", "discrete", "file"};
constexpr std::array<std::string_view, 3> wall_heat_kinds{"adiabatic", "fixed", "cooled"};
constexpr std::array<std::string_view, 4> wall_heat_overrides{"", "adiabatic", "fixed", "cooled"};
constexpr std::array<std::string_view, 2> fraction_bases{"number", "mass"};
constexpr std::array<std::string_view, 2> effectiveness_models{"none", "thiele"};
constexpr std::array<std::string_view, 2> withdrawal_modes{"rate", "bed_mass"};
constexpr std::array<std::string_view, 2> residence_models{"cstr", "fixed"};

bool bed_is_cylinder(const Case& c) { return c.bed.shape == "cylinder"; }
bool feed_position_is_unset(const Case& c) { return c.feed.position.empty(); }
bool withdrawal_region_is_unset(const Case& c) { return c.withdrawal.region.empty(); }

bool diameter_file_is_unset(const Case& c) { return c.particles.diameter_file.empty(); }

// superficial_velocity (m/s) is in force only when superficial_velocity_umf is unset.
constexpr bool velocity_is_unset(const Case& c) {
    return c.distributor.superficial_velocity_umf.has_value();
}

// clang-format off
constexpr auto param_table = std::to_array<Param>({
    with_default_doc(text("case", "name", [](Case& c) -> std::string& { return c.name; },
        "run name, used in titles"), "the case file's stem"),

    with_unset(real(HOTBED_FIELD(bed, width), above(0), "m", "inner width of the bed (x), Table 1; not with a cylinder"),
        bed_is_cylinder, "a cylinder: its diameter"),
    real(HOTBED_FIELD(bed, height), above(0), "m", "height of the column (y), Table 1"),
    with_unset(real(HOTBED_FIELD(bed, depth), at_least(0), "m",
        "slab depth (z): in 2-D the depth of the voidage (0 = one particle diameter, the largest for mixed "
        "sizes; assumption 3); with dimension = 3 the slab's depth, at least the largest diameter; not with a "
        "cylinder"), bed_is_cylinder, "a cylinder: its diameter"),
    integer(HOTBED_FIELD(bed, dimension), Range{Bound{2, true}, Bound{3, true}}, "",
        "2: the paper's bed one particle thick, motion in the x-y plane; 3: particles move in 3-D in a slab "
        "bed.depth deep (front and back walls at z = 0 and z = depth; one gas cell through the depth)"),

    integer(HOTBED_FIELD(particles, count), at_least(1), "", "number of particles n_t, Table 1"),
    real(HOTBED_FIELD(particles, diameter), above(0), "m",
        "particle diameter d_p: of every particle (mono), the mean (normal), the median (lognormal)"),
    choice(HOTBED_FIELD(particles, size_distribution), size_distributions,
        "each particle its own size: all `diameter` (mono), normal, lognormal, discrete, or from a file"),
    with_rule(real(HOTBED_FIELD(particles, diameter_std), at_least(0), "m",
        "normal: standard deviation of the diameter"),
        "without diameter_min, diameter - 4 diameter_std must be > 0"),
    real(HOTBED_FIELD(particles, diameter_gsd), at_least(1), "",
        "lognormal: geometric standard deviation of the diameter"),
    with_rule(optional_real(HOTBED_FIELD(particles, diameter_min), above(0), "m",
        "normal, lognormal: no smaller diameters (truncation)",
        "normal: mean - 4 std; lognormal: number median / gsd^6"),
        "< diameter_max; the window must hold at least 1e-6 of the distribution"),
    with_rule(optional_real(HOTBED_FIELD(particles, diameter_max), above(0), "m",
        "normal, lognormal: no larger diameters (truncation)",
        "normal: mean + 4 std; lognormal: mass median x gsd^6"),
        "> diameter_min"),
    with_rule(real_list(HOTBED_FIELD(particles, diameters), above(0), "m", "discrete: the diameters"),
        "discrete: at least one, as many as fractions"),
    with_rule(real_list(HOTBED_FIELD(particles, fractions), at_least(0), "",
        "discrete: the share of each diameter (by fraction_basis)"),
        "sum to 1 (within 1e-9)"),
    choice(HOTBED_FIELD(particles, fraction_basis), fraction_bases,
        "what the fractions or the distribution count: by number of particles or by mass"),
    with_unset(text(HOTBED_FIELD(particles, diameter_file),
        "file: CSV of diameters in m (commas, blanks or lines; `#` comments; no header), relative to the case "
        "file; exactly `count` values by number are used in order, otherwise drawn with replacement"),
        diameter_file_is_unset, "no file"),
    real(HOTBED_FIELD(particles, density), above(0), "kg/m^3", "particle density rho_p, Table 2"),
    real(HOTBED_FIELD(particles, restitution), zero_to_one_open_closed(), "",
        "coefficient of restitution e, particle-particle"),
    real(HOTBED_FIELD(particles, friction), at_least(0), "", "friction coefficient mu, particle-particle"),
    real(HOTBED_FIELD(particles, spring_constant), above(0), "N/m",
        "contact stiffness k, normal and tangential"),
    real(HOTBED_FIELD(particles, wall_restitution), zero_to_one_open_closed(), "",
        "coefficient of restitution e, particle-wall"),
    real(HOTBED_FIELD(particles, wall_friction), at_least(0), "", "friction coefficient mu, particle-wall"),
    real(HOTBED_FIELD(particles, front_back_restitution), zero_to_one_open_closed(), "",
        "coefficient of restitution e against the front and back walls (bed.dimension = 3)"),
    real(HOTBED_FIELD(particles, front_back_friction), at_least(0), "",
        "friction coefficient mu against the front and back walls (bed.dimension = 3; the paper's are "
        "frictionless, assumption 3)"),
    real(HOTBED_FIELD(particles, specific_heat), above(0), "J/kg/K", "particle specific heat c_p,p, Table 2"),
    real(HOTBED_FIELD(particles, initial_temperature), temperature_range(), "K",
        "initial particle temperature T_p,0, Table 2"),

    // [bed]'s shape keys, listed after [particles] so that a bare `diameter` suggests particles.diameter
    choice(HOTBED_FIELD(bed, shape), bed_shapes,
        "bed.dimension = 3: a box (side walls at x = 0, width; front and back at z = 0, depth) or a vertical "
        "cylinder of bed.diameter (axis along y at x = z = diameter / 2; the particles meet its round wall)"),
    optional_real(HOTBED_FIELD(bed, diameter), above(0), "m",
        "inner diameter of a cylinder (bed.shape = \"cylinder\", required; not with a box)", "a box"),

    boolean(HOTBED_FIELD(gas, enabled), "false = particles only: no gas phase, no drag, no buoyancy"),
    real(HOTBED_FIELD(gas, density), above(0), "kg/m^3", "gas density rho_g (constant), Table 2"),
    real(HOTBED_FIELD(gas, viscosity), above(0), "Pa s", "gas viscosity mu_g, Table 2"),
    real(HOTBED_FIELD(gas, thermal_conductivity), above(0), "W/m/K",
        "gas thermal conductivity lambda_g, Table 2"),
    real(HOTBED_FIELD(gas, specific_heat), above(0), "J/kg/K", "gas specific heat c_p,g, Table 2"),
    real(HOTBED_FIELD(gas, pressure), above(0), "Pa", "system pressure p (= p_r of Eq. 5), Table 2"),
    real(HOTBED_FIELD(gas, inlet_temperature), temperature_range(), "K", "inlet gas temperature T_g,i, Table 2"),
    real(HOTBED_FIELD(gas, initial_temperature), Range{Bound{0.0, true}, Bound{1000.0, true}}, "K",
        "initial gas temperature in the bed; 0 = the inlet temperature"),
    choice(HOTBED_FIELD(gas, drag_law), drag_laws,
        "\"gidaspow\" (Ergun-consistent), \"paper\" (Eqs. A.9-A.10 as printed) or \"beetstra\" (Beetstra et al. "
        "2007, per particle, polydisperse)"),
    integer(HOTBED_FIELD(gas, step_interval), at_least(1), "particle steps",
        "solve the gas every n-th particle step"),

    integer(HOTBED_FIELD(grid, nx), at_least(1), "cells", "fluid cells across the bed, Table 1"),
    integer(HOTBED_FIELD(grid, ny), at_least(1), "cells", "fluid cells up the column, Table 1"),
    integer(HOTBED_FIELD(grid, nz), at_least(1), "cells",
            "fluid cells through the depth (bed.dimension = 3); 1 = the depth-averaged gas, > 1 the 3-D gas"),

    choice(HOTBED_FIELD(distributor, type), distributor_types,
        "gas distributor: none (closed bottom), porous plate, perforated plate, or a per-cell profile"),
    with_unset(with_rule(real(HOTBED_FIELD(distributor, superficial_velocity), at_least(0), "m/s",
        "mean superficial gas velocity over the bottom"),
        "give this or superficial_velocity_umf, not both"),
        velocity_is_unset, "superficial_velocity_umf times u_mf (Wen-Yu) is used"),
    with_rule(optional_real(HOTBED_FIELD(distributor, superficial_velocity_umf), at_least(0), "u_mf",
        "mean superficial gas velocity as a multiple of u_mf (Wen-Yu)",
        "superficial_velocity in m/s is used"),
        "give this or superficial_velocity, not both"),
    with_rule(integer(HOTBED_FIELD(distributor, holes), at_least(1), "",
        "perforated: number of holes, evenly spaced with half a pitch to each wall"),
        "= the length of hole_positions when that is given"),
    with_rule(real_list(HOTBED_FIELD(distributor, hole_positions), above(0), "m",
        "perforated: hole centres from the left wall; [] = evenly spaced"),
        "strictly increasing (but for round holes); each hole inside (0, bed.width)"),
    with_rule(real(HOTBED_FIELD(distributor, hole_width), at_least(0), "m",
        "perforated: width of each hole; 0 = one bottom cell (bed.width / grid.nx)"),
        "the holes must fit across the bed without overlapping"),
    with_rule(real_list(HOTBED_FIELD(distributor, profile), at_least(0), "m/s",
        "profile: superficial velocity of each bottom cell, left to right"),
        "grid.nx values (a 2-D plate: or grid.nx grid.nz, index i + nx k) when type = \"profile\"; not with "
        "profile_umf"),
    with_rule(real_list(HOTBED_FIELD(distributor, profile_umf), at_least(0), "u_mf",
        "profile: superficial velocity of each bottom cell as multiples of u_mf (Wen-Yu)"),
        "grid.nx values (a 2-D plate: or grid.nx grid.nz, index i + nx k) when type = \"profile\"; not with "
        "profile"),
    with_rule(real_list(HOTBED_FIELD(distributor, blocked), at_least(0), "m",
        "blocked plate (a fouled distributor, any type): x ranges [x0, x1, x2, x3, ...] that pass no gas; "
        "the open part carries the plate's whole flow"),
        "pairs x0 < x1 inside [0, bed.width], increasing, not overlapping, leaving some of the plate open"),
    with_rule(real(HOTBED_FIELD(distributor, hole_diameter), at_least(0), "m",
        "perforated, 2-D plate (grid.nz > 1): diameter of the round holes; 0 = the smaller of a bottom cell's "
        "dx and dz"),
        "only with round holes (hole_positions_z or pattern); grid.nz > 1"),
    with_rule(real_list(HOTBED_FIELD(distributor, hole_positions_z), at_least(0), "m",
        "perforated, 2-D plate (grid.nz > 1): the round holes' centres from the wall at z = 0, one for each "
        "x in hole_positions"),
        "as many values as hole_positions; each hole inside the plate, no two overlapping; grid.nz > 1"),
    with_rule(choice(HOTBED_FIELD(distributor, pattern), hole_patterns,
        "perforated, 2-D plate (grid.nz > 1): round holes filling the plate in a \"square\" or \"triangular\" "
        "lattice of pitch, centred on the plate; \"\" = none"),
        "not with hole_positions; needs pitch; grid.nz > 1"),
    with_rule(real(HOTBED_FIELD(distributor, pitch), at_least(0), "m",
        "perforated pattern: distance between neighbouring hole centres (triangular rows pitch sqrt(3)/2 apart)"),
        "at least hole_diameter; with pattern"),
    with_rule(real_list(HOTBED_FIELD(distributor, blocked_regions), at_least(0), "m",
        "blocked rectangles on a 2-D plate (any type, grid.nz > 1): [x0, x1, z0, z1, ...] that pass no gas, with "
        "the x ranges of blocked; the open part carries the plate's whole flow"),
        "x0 < x1 in [0, bed.width], z0 < z1 in [0, bed.depth], not overlapping each other or blocked, leaving "
        "some of the plate open; grid.nz > 1"),

    boolean(HOTBED_FIELD(reaction, enabled), "polymerization heat release in the particles (Eq. 5)"),
    real(HOTBED_FIELD(reaction, rate_constant), at_least(0), "kg-polymer/s/Pa/kg-cat",
        "rate constant k_p0 of Eq. (5), Table 2"),
    real(HOTBED_FIELD(reaction, activation_energy), at_least(0), "J/mol",
        "activation energy E of Eq. (5), Table 2"),
    real(HOTBED_FIELD(reaction, heat_of_polymerization), at_least(0), "J/kg",
        "heat of polymerization -dH_r (Table 2 prints 2.51e3: read as kJ/kg)"),
    optional_real(HOTBED_FIELD(reaction, catalyst_mass), above(0), "kg",
        "catalyst mass per particle w_c (Table 2: 7.0e-10 PP, 4.2e-9 PE)", "w_c from Eq. (6)"),
    with_rule(real(HOTBED_FIELD(reaction, design_outlet_temperature), temperature_range(), "K",
        "design outlet gas temperature T_g,o of Eq. (6), Table 2"),
        "> gas.inlet_temperature when the reaction is on and catalyst_mass is unset"),
    real(HOTBED_FIELD(reaction, softening_temperature), temperature_range(), "K",
        "softening temperature, for hot-spot reports (PP 430 K; HDPE 400 K)"),

    with_rule(boolean(HOTBED_FIELD(growth, enabled),
        "growing polymer particles: per-particle catalyst, age and polymer; Eq. (5) with a decaying activity; "
        "the size follows the polymer made (docs/growth.md)"),
        "needs reaction.enabled"),
    real(HOTBED_FIELD(growth, catalyst_density), above(0), "kg/m^3", "catalyst density rho_cat"),
    real(HOTBED_FIELD(growth, polymer_density), Range{Bound{100.0, true}, Bound{3000.0, true}}, "kg/m^3",
        "polymer density rho_pol (polyolefins 850-970; the range admits porous prepolymer and filled grades)"),
    real(HOTBED_FIELD(growth, deactivation_rate), at_least(0), "1/s",
        "first-order deactivation rate k_d: activity exp(-k_d age) (1/h = 2.778e-4)"),
    real(HOTBED_FIELD(growth, initial_age), at_least(0), "s", "age of every particle at t = 0"),
    real(HOTBED_FIELD(growth, time_scale), above(0), "",
        "growth clock per real second: polymer added, age and deactivation run this much faster (not the heat "
        "release); a device for size effects within simulated seconds"),
    choice(HOTBED_FIELD(growth, effectiveness), effectiveness_models,
        "effectiveness factor of monomer diffusion into the particle: none (eta = 1) or thiele (spherical "
        "Thiele modulus from monomer_diffusivity)"),
    real(HOTBED_FIELD(growth, monomer_diffusivity), above(0), "m^2/s",
        "effective monomer diffusivity D_e in the particle (effectiveness = \"thiele\")"),

    with_rule(boolean(HOTBED_FIELD(feed, enabled),
        "catalyst feed: fresh prepolymerized particles inserted at a position and rate during the run "
        "(docs/growth.md)"),
        "needs growth.enabled"),
    real(HOTBED_FIELD(feed, rate), above(0), "1/s", "fresh particles fed per second"),
    with_rule(real(HOTBED_FIELD(feed, diameter), above(0), "m", "diameter of a fed (prepolymerized) particle"),
        "> feed.catalyst_diameter; fits the slab depth and a gas cell"),
    real(HOTBED_FIELD(feed, catalyst_diameter), above(0), "m",
        "diameter of a fed particle's catalyst grain: w_c = growth.catalyst_density pi d^3 / 6; the rest is "
        "polymer"),
    with_rule(with_unset(real_list(HOTBED_FIELD(feed, position), at_least(0), "m",
        "feed position [x, y] (a slab: [x, y, z])"), feed_position_is_unset,
        "the bed's centre line at a tenth of its height (a slab: mid-depth)"),
        "inside the bed"),
    real(HOTBED_FIELD(feed, spread), at_least(0), "m",
        "radius of the disc about the feed position where a fresh particle is placed (a free place is drawn, "
        "no overlap)"),
    optional_real(HOTBED_FIELD(feed, temperature), temperature_range(), "K", "temperature of a fed particle",
        "gas.inlet_temperature"),
    with_rule(boolean(HOTBED_FIELD(withdrawal, enabled),
        "product withdrawal: particles removed through an outlet region during the run (docs/growth.md)"),
        "needs growth.enabled"),
    choice(HOTBED_FIELD(withdrawal, mode), withdrawal_modes,
        "rate: withdrawal.rate kg/s; bed_mass: hold the bed's mass at target_bed_mass, approached as "
        "exp(-t / time_constant)"),
    real(HOTBED_FIELD(withdrawal, rate), above(0), "kg/s", "mass withdrawn per second (mode = \"rate\")"),
    optional_real(HOTBED_FIELD(withdrawal, target_bed_mass), above(0), "kg",
        "the bed mass the withdrawal holds (mode = \"bed_mass\")", "the bed's mass at t = 0"),
    real(HOTBED_FIELD(withdrawal, time_constant), above(0), "s",
        "time constant of the bed-mass controller (mode = \"bed_mass\")"),
    with_rule(with_unset(real_list(HOTBED_FIELD(withdrawal, region), at_least(0), "m",
        "outlet region [x0, y0, x1, y1]: particles whose centre lies in it may be withdrawn, oldest first"),
        withdrawal_region_is_unset, "the bottom fifth of the bed, across its width"),
        "x0 < x1, y0 < y1, inside the bed; holds particles at t = 0"),

    with_rule(boolean(HOTBED_FIELD(population, enabled),
        "the initial bed as the population of a continuous reactor: each particle a catalyst grain of an age "
        "drawn from the residence-time distribution, grown by the growth law at particles.initial_temperature "
        "(docs/growth.md)"),
        "needs growth.enabled; replaces particles.size_distribution and reaction.catalyst_mass"),
    real(HOTBED_FIELD(population, grain_diameter), above(0), "m", "median diameter of the catalyst grains"),
    real(HOTBED_FIELD(population, grain_gsd), at_least(1), "",
        "geometric standard deviation of the grains (lognormal; 1 = all equal)"),
    choice(HOTBED_FIELD(population, residence), residence_models,
        "residence-time distribution: cstr (ages exponential of mean residence_time, a well-mixed reactor) or "
        "fixed (every particle aged residence_time)"),
    real(HOTBED_FIELD(population, residence_time), above(0), "s",
        "mean residence time tau (cstr), or the age of every particle (fixed), on the growth clock"),
    real(HOTBED_FIELD(population, min_diameter), at_least(0), "m",
        "the cut: particles smaller than this are left out (drawn again); the run reports the catalyst and heat "
        "release they hold"),

    real(HOTBED_FIELD(initial, settle_time), at_least(0), "s", "gas-free DEM settling before t = 0"),
    real(HOTBED_FIELD(particles, neighbour_skin), above(0), "d_max",
        "Verlet skin, in largest particle diameters: the neighbour list keeps pairs closer than their contact "
        "distance plus the skin and is rebuilt when a particle has moved half of it"),
    real(HOTBED_FIELD(initial, lattice_spacing), at_least(1), "d_max",
        "placement lattice pitch, in largest particle diameters"),
    with_rule(real(HOTBED_FIELD(initial, jitter), at_least(0), "d_max",
        "random offset of each lattice site, in largest particle diameters"),
        "<= (lattice_spacing - 1) / 2, so that neighbours cannot overlap"),

    optional_real(HOTBED_FIELD(time, step), above(0), "s", "particle time step dt",
        "step_fraction times Eq. (8)"),
    real(HOTBED_FIELD(time, step_fraction), zero_to_one_open_closed(), "",
        "dt as a fraction of Eq. (8) when step is unset (Table 1's step is 0.494 of Eq. 8)"),
    real(HOTBED_FIELD(time, end), above(0), "s", "simulated time"),
    integer(HOTBED_FIELD(time, energy_interval), at_least(1), "particle steps",
        "advance the energy balances (Eqs. 1, 7) every n-th particle step"),

    real(HOTBED_FIELD(output, interval), above(0), "s", "simulated time between time-series rows"),
    real(HOTBED_FIELD(output, snapshot_interval), at_least(0), "s",
        "simulated time between snapshots (VTK/PNG); 0 = none"),
    real(HOTBED_FIELD(output, progress_interval), above(0), "s", "wall-clock time between progress lines"),
    real(HOTBED_FIELD(output, average_start), at_least(0), "s",
        "start of the time averages (voidage histogram, temperature profiles, solid velocity)"),
    boolean(HOTBED_FIELD(output, vtk), "write VTK snapshots (ParaView: particles.pvd, grid.pvd)"),
    boolean(HOTBED_FIELD(output, pictures), "write PNG pictures at each snapshot"),
    real(HOTBED_FIELD(output, slice_height), at_least(0), "m",
         "height of the horizontal (x-z) slice pictures of the 3-D gas (grid.nz > 1); 0 = half the height of "
         "the case's particles packed at a voidage of 0.4"),
    real(HOTBED_FIELD(output, checkpoint_interval), at_least(0), "s",
        "simulated time between checkpoints (DIR/checkpoints/, for hotbed run --restart); 0 = none"),
    integer(HOTBED_FIELD(output, checkpoints_kept), at_least(1), "", "newest checkpoints kept in DIR/checkpoints/"),

    boolean(HOTBED_FIELD(mixing, enabled), "degree of mixing M = sigma/sigma_0 (Eqs. 9-12)"),
    real(HOTBED_FIELD(mixing, tracer_height), above(0), "m",
        "particles below this height at start_time are tracers (0.03642 m: ten fluid cells)"),
    real(HOTBED_FIELD(mixing, start_time), at_least(0), "s", "when the tracers are tagged"),
    integer(HOTBED_FIELD(mixing, columns), at_least(1), "", "sampling cells across the column (paper: 20)"),
    integer(HOTBED_FIELD(mixing, rows), at_least(1), "", "sampling cells up the column (paper: 52)"),
    integer(HOTBED_FIELD(mixing, min_count), at_least(0), "particles",
        "a sampling cell counts when it holds more than this many particles (paper: 10)"),

    choice(HOTBED_FIELD(contact, normal), kNormalLawNames,
        "normal part of the contact model: linear spring-dashpot (Eq. A.5, particles.spring_constant), "
        "hertz (contact.youngs_modulus, contact.poisson_ratio; Mindlin's tangential stiffness) or jkr (Hertz's "
        "with JKR adhesion, contact.surface_energy; contacts hold beyond zero overlap until they separate)"),
    real(HOTBED_FIELD(contact, youngs_modulus), at_least(0), "Pa",
        "Young's modulus E of the particles and walls (hertz, jkr; required there)"),
    real(HOTBED_FIELD(contact, poisson_ratio), Range{Bound{0.0, true}, Bound{0.5, false}}, "",
        "Poisson ratio nu (hertz, jkr)"),
    real(HOTBED_FIELD(contact, surface_energy), at_least(0), "J/m^2",
        "surface energy gamma of each surface (jkr; required there): the work of adhesion is w = 2 gamma "
        "and the pull-off force 3 pi gamma R* (JKR); the walls do not adhere"),
    real(HOTBED_FIELD(contact, impact_velocity), above(0), "m/s",
        "normal impact velocity at which the Hertz contact time sets the time step (Eq. 8's equivalent) and "
        "validate's collision check"),
    real(HOTBED_FIELD(contact, rolling_friction), Range{Bound{0.0, true}, Bound{1.0, true}}, "",
        "rolling resistance mu_r particle-particle: a torque up to mu_r R* |F_n| against the relative "
        "rolling; 0 = none (with wall_rolling_friction 0, the rolling part is off); at most 1: mu_r R* is "
        "the lever arm of the normal force, within the contact circle, itself far smaller than R* "
        "(measured: 0.001-0.1)"),
    real(HOTBED_FIELD(contact, wall_rolling_friction), Range{Bound{0.0, true}, Bound{1.0, true}}, "",
        "rolling resistance mu_r particle-wall (at most 1, as rolling_friction)"),

    boolean(HOTBED_FIELD(sintering, enabled),
        "sintering of softened particles: necks grow in enduring contacts above reaction.softening_temperature "
        "and bond the pairs (2-D; needs reaction.softening_temperature given)"),
    real(HOTBED_FIELD(sintering, reference_viscosity), above(0), "Pa s",
        "melt viscosity eta_ref at reference_temperature"),
    with_rule(real(HOTBED_FIELD(sintering, reference_temperature), temperature_range(), "K",
        "reference temperature T_ref of the melt viscosity"), ">= reaction.softening_temperature"),
    real(HOTBED_FIELD(sintering, activation_energy), at_least(0), "J/mol",
        "activation energy E of the melt's flow: eta(T) = eta_ref exp(E/R (1/T - 1/T_ref))"),
    real(HOTBED_FIELD(sintering, surface_tension), above(0), "N/m",
        "surface tension gamma of the melt (Frenkel: ds/dt = 3 gamma a / (2 eta), s = x^2)"),
    real(HOTBED_FIELD(sintering, bridge_strength), above(0), "Pa",
        "strength sigma_b of a bridge: a bond of neck radius x holds up to sigma_b pi x^2 in tension"),
    with_rule(real(HOTBED_FIELD(sintering, bridge_length), above(0), "d_max",
        "the largest gap a bond holds over, in largest particle diameters"), "< particles.neighbour_skin"),
    real(HOTBED_FIELD(sintering, neck_cap), zero_to_one_open_closed(), "",
        "neck radius over the pair's radius, x/a, where the neck stops growing (Frenkel's law holds to ~0.3)"),
    real(HOTBED_FIELD(sintering, defluidization_fraction), zero_to_one_open_closed(), "",
        "defluidization: the pressure drop below this fraction of the bed's buoyant weight per distributor area "
        "(for defluidization_time) flags the bed defluidized (watched in every run with gas, sintering on or off)"),
    real(HOTBED_FIELD(sintering, defluidization_time), at_least(0), "s",
        "defluidization: how long the pressure drop must stay below defluidization_fraction of the weight, or "
        "an agglomerate span the bed's width"),
    boolean(HOTBED_FIELD(heat, contact_conduction),
        "conduction through each particle-particle and particle-wall contact, H = 4 a k1 k2 / (k1 + k2) "
        "(Batchelor & O'Brien 1977), a the contact radius of the real material (docs/physics.md)"),
    boolean(HOTBED_FIELD(heat, gas_lens),
        "conduction through the gas lens between near or touching particles and between a particle and a wall "
        "(Rong & Horio 1999, as MFiX's DES conduction)"),
    choice(HOTBED_FIELD(heat, walls), wall_heat_kinds,
        "all walls (side walls, plate, front and back): adiabatic (the paper, assumption 9), fixed (the wall "
        "surface at heat.wall_temperature) or cooled (the surface exchanges heat with a coolant through "
        "heat.coolant_coefficient)"),
    choice(HOTBED_FIELD(heat, side_walls), wall_heat_overrides, "the side walls alone; \"\" = heat.walls"),
    choice(HOTBED_FIELD(heat, plate), wall_heat_overrides, "the distributor plate alone; \"\" = heat.walls"),
    choice(HOTBED_FIELD(heat, front_back), wall_heat_overrides,
        "the front and back walls alone (a 2-D bed: the gas only; a slab: particles and gas); \"\" = heat.walls"),
    real(HOTBED_FIELD(heat, conductivity), above(0), "W/m/K", "thermal conductivity k_p of the particles"),
    real(HOTBED_FIELD(heat, wall_conductivity), above(0), "W/m/K", "thermal conductivity k_w of the walls"),
    real(HOTBED_FIELD(heat, youngs_modulus), above(0), "Pa",
        "Young's modulus of the real particle material, for the contact radius of conduction (the simulated "
        "spring is far softer; docs/physics.md)"),
    real(HOTBED_FIELD(heat, poisson_ratio), Range{Bound{0.0, true}, Bound{0.5, false}}, "",
        "Poisson ratio of the real particle material"),
    real(HOTBED_FIELD(heat, wall_youngs_modulus), above(0), "Pa", "Young's modulus of the wall material"),
    real(HOTBED_FIELD(heat, wall_poisson_ratio), Range{Bound{0.0, true}, Bound{0.5, false}}, "",
        "Poisson ratio of the wall material"),
    optional_real(HOTBED_FIELD(heat, contact_radius), above(0), "m",
        "every contact's radius held at this value (closed-form tests)", "the contact radius of each contact"),
    optional_real(HOTBED_FIELD(heat, wall_temperature), temperature_range(), "K", "temperature of fixed walls",
        "the inlet gas temperature"),
    optional_real(HOTBED_FIELD(heat, coolant_temperature), temperature_range(), "K", "coolant temperature of cooled walls",
        "the inlet gas temperature"),
    optional_real(HOTBED_FIELD(heat, coolant_coefficient), above(0), "W/m^2/K",
        "heat transfer coefficient from a cooled wall's surface to its coolant (required by cooled walls)",
        "none"),
    real(HOTBED_FIELD(heat, gas_wall_coefficient), at_least(0), "W/m^2/K",
        "heat transfer coefficient from the gas to the surface of a fixed or cooled wall (0 = none)"),
    real(HOTBED_FIELD(heat, lens_thickness), above(0), "",
        "the gas lens reaches (1 + this) R from the centre (MFiX's FLPC; the neighbour skin must cover it)"),
    with_rule(real(HOTBED_FIELD(heat, min_gap), at_least(1e-10), "m",
                   "smallest gap the gas lens conducts across (Rong & Horio's cut-off: a roughness or the "
                   "gas's mean free path; not below an atomic spacing, 1e-10 m)"),
              "<= 0.1 x the smallest particle diameter (gas lens on)"),
    integer(HOTBED_FIELD(heat, step_interval), at_least(1), "particle steps",
        "conduction through contacts and walls every n-th particle step, each pass over n steps' time (as "
        "gas.step_interval; docs/physics.md: impacts are sampled, not lost; on Fig. 8's bed 10 changes the "
        "temperatures by under 2e-5 K and costs an eighth of 1; 1 = every step)"),

    seed(HOTBED_FIELD(random, seed), "seed of the random generator (initial jitter); same seed, same run"),
});
// clang-format on

#undef HOTBED_FIELD

constexpr std::span<const Param> params() {
    return param_table;
}

struct SectionDoc {
    std::string_view name;
    std::string_view title;
    std::string_view notes;  // Markdown, for the reference; "" = none
};

constexpr auto section_table = std::to_array<SectionDoc>({
    {"case", "the run", "Optional. Without `name` the case is named after its file's stem."},
    {"bed", "geometry of the 2-D bed", ""},
    {"particles", "the particles (defaults: polypropylene, PP, Tables 1-2)",
     "Each particle its own size (`src/hotbed/dem/size_distribution.hpp`), drawn for `random.seed`: "
     "`size_distribution = \"mono\"` (every particle `diameter`), `\"normal\"` (`diameter` the mean, "
     "`diameter_std`), `\"lognormal\"` (`diameter` the median, `diameter_gsd`), `\"discrete\"` (`diameters` "
     "with `fractions`: exact counts by the largest remainder, in random order) or `\"file\"` "
     "(`diameter_file`). `fraction_basis` says whether the fractions or the distribution count particles "
     "(`\"number\"`) or mass (`\"mass\"`: the number density is the mass density / d^3; for the lognormal "
     "the number median is the mass median x exp(-3 ln^2 gsd), Hatch-Choate).\n\n"
     "`diameter_min` and `diameter_max` cut the normal and the lognormal; the normal is always cut at mean "
     "+- 4 std (without `diameter_min` the lower cut must be > 0), the lognormal at 6 gsd below the number "
     "median and above the mass median. A window holding less than 1e-6 of the distribution is refused.\n\n"
     "A diameter file holds diameters in m separated by commas, blanks or line ends, `#` comments, no header; "
     "a missing or empty file or one with a value that is not a number > 0 is refused naming its line. With "
     "exactly `count` values (by number) they are used in the file's order, otherwise drawn with replacement "
     "(by mass each value is an equal mass, drawn with number weight 1/d^3).\n\n"
     "Keys of another distribution than the chosen one are named in a warning (validate, run). Lengths in "
     "diameters (`neighbour_skin`, `initial.lattice_spacing`, `initial.jitter`, `bed.depth = 0`) count in the "
     "largest diameter; the time step of Eq. (8) and the collision check follow the smallest particle."},
    {"gas", "the gas phase (defaults: propylene at 343 K and 3.1 MPa, Table 2)",
     "The ambient case of Fig. 3 is not in the paper's tables; propylene at 0.1013 MPa and 343 K as an ideal "
     "gas gives `density = 1.495`."},
    {"grid", "the fluid grid", ""},
    {"distributor", "the gas distributor at the bottom",
     "The mean superficial velocity is given in exactly one way: `superficial_velocity` in m/s, or "
     "`superficial_velocity_umf` as a multiple of u_mf (Wen-Yu, from the particle and gas properties). "
     "With neither, the default is `superficial_velocity_umf = 3.0`. Giving `superficial_velocity` unsets "
     "`superficial_velocity_umf`; giving both in the file is an error. The mean applies to `none` (unused), "
     "`porous` (uniform over the bottom) and `perforated` (the holes carry the same total flow); "
     "`profile` ignores it and uses `profile` or `profile_umf` (exactly one of them, `grid.nx` values; "
     "on a 2-D plate also `grid.nx` x `grid.nz`).\n\n"
     "`perforated`: with `hole_positions = []` there are `holes` holes evenly spaced with half a pitch to "
     "each wall; "
     "with positions, `holes` is their number. Each hole is `hole_width` wide (0 = one bottom cell). "
     "The holes must lie inside the bed and must not overlap.\n\n"
     "`blocked` closes parts of any plate, the way fouling or a sheet of fused polymer does: each pair of "
     "values is an x range that passes no gas. The flow the plate would pass there goes through the open "
     "part, each open cell's velocity raised in proportion to its own (a hole partly covered loses that "
     "part), so the mean superficial velocity, the bed's gas flow and Eq. (6) are unchanged. A range outside "
     "the plate, or blocking all of its gas, is refused.\n\n"
     "On a 2-D plate (the gas resolved through the depth, `grid.nz` > 1; bottom cell (i, k) spans "
     "x in [i dx, (i+1) dx] and z in [k dz, (k+1) dz], z from 0 to bed.depth): `porous` is uniform over the plate; "
     "`profile` takes `grid.nx` values (the same through the depth) or `grid.nx` x `grid.nz` values, index "
     "i + nx k; `perforated` without z keys keeps its x holes, each a slot through the depth. Round holes of "
     "`hole_diameter` come from `hole_positions` (x) with `hole_positions_z` (z, one for each x: a separate "
     "list, so that `hole_positions` means the same on every grid and keeps its checks), or from `pattern` = "
     "\"square\" or \"triangular\" with `pitch`: a lattice centred on the plate holding every hole whose circle "
     "lies on it (triangular: rows pitch sqrt(3)/2 apart, every other row offset by pitch / 2). Each round "
     "hole carries an equal share of the porous plate's flow, split among the bottom cells by the exact area "
     "of its circle in each. A hole reaching outside the plate, two holes overlapping, a pitch below the "
     "diameter or a pattern leaving no hole is refused. `blocked_regions` closes rectangles "
     "[x0, x1, z0, z1, ...] (with `blocked`'s x ranges through the whole depth), each cell by the area "
     "fraction covered, the flow going through the open part as in 1-D. These keys with `grid.nz` = 1 are "
     "refused: one gas cell through the depth could not tell z apart.\n\n"
     "The keys of the other types are kept but ignored, so `--set distributor.type=...` can switch types."},
    {"reaction", "polymerization heat release (Eqs. 5-6, Table 2)",
     "Table 2's catalyst masses do not agree with Eq. (6) for PP (factor 2.8, docs/paper-numbers.md, "
     "reading 2): leave `catalyst_mass` unset for Eq. (6), or pin it to the table value."},
    {"growth", "growing polymer particles (issue 13, docs/growth.md)",
     "Off by default. Each particle is a catalyst grain of w_c (the reaction's catalyst mass per particle) "
     "with its polymer: volume w_c / catalyst_density + m_pol / polymer_density, mass w_c + m_pol. At t = 0 "
     "the polymer fills the placed diameter, so the particles keep their sizes (particles.density then sets "
     "only the settling before t = 0 and u_mf; give it about the polymer's density). Eq. (5) runs per "
     "particle with the activity exp(-deactivation_rate age); the polymer arrives as monomer at the gas "
     "temperature (the particle's balance carries dm/dt c_p,g (T_g - T_p)). `time_scale` runs polymer, age "
     "and deactivation faster than the heat release; the time series' polymer_produced counts the growth "
     "clock's polymer."},
    {"feed", "catalyst feed during the run (issue 13, docs/growth.md)",
     "Off by default; needs `growth.enabled`. Every energy update (`time.energy_interval` steps) the feed owes "
     "`rate` x the interval's particles; each is a sphere of `diameter` holding a catalyst grain of "
     "`catalyst_diameter` and polymer for the rest (prepolymerized catalyst, as industrial reactors are fed), at "
     "age 0, at rest, at `temperature`, placed at a free point of the disc of radius `spread` about `position` "
     "(no overlap with any particle or wall; up to 20 tries, else it waits for the next update). Each gets a "
     "new id (ids are never reused). The time series' `mass_fed` counts their mass."},
    {"withdrawal", "product withdrawal during the run (issue 13, docs/growth.md)",
     "Off by default; needs `growth.enabled`. Every energy update, particles whose centre lies in `region` "
     "are removed, oldest id first: with `mode = \"rate\"` as many as `rate` x the interval's mass owes (the "
     "rest carried to the next update); with `mode = \"bed_mass\"` as many as bring the bed's mass down to "
     "a reference that approaches `target_bed_mass` as exp(-t / time_constant) from the bed's mass at t = 0 "
     "(never more than the region holds; nothing when the bed is below it). The time series' "
     "`mass_withdrawn` and `polymer_withdrawn` count what left."},
    {"population", "the initial bed as the population of a continuous reactor (issue 13, docs/growth.md)",
     "Off by default; needs `growth.enabled`. `particles.count` particles, each a catalyst grain (lognormal "
     "about `grain_diameter` with `grain_gsd`; 1 = all equal) of an age drawn from the residence-time "
     "distribution (`cstr`: exponential of mean `residence_time`; `fixed`: that age), holding the polymer the "
     "growth law gives at `particles.initial_temperature` (Eq. 5 at full activity times the decay "
     "exp(-growth.deactivation_rate age), integrated): age, size, polymer and remaining activity follow from "
     "the draw. Draws smaller than `min_diameter` are drawn again; `validate`, the run's first lines and "
     "summary.json report the fraction of the catalyst and of the heat release they held. **The population "
     "wins**: its sizes replace `particles.size_distribution` and its grains replace `reaction.catalyst_mass` "
     "and Eq. (6) (which the reaction then does not use). The bed's mass follows from `particles.count`."},
    {"initial", "the initial packed bed", ""},
    {"time", "time stepping",
     "Table 1's steps (1.298e-5 s PP, 1.346e-5 s PE) are 0.494 of Eq. (8); set `step` to pin one."},
    {"output", "output cadence", ""},
    {"mixing", "the degree of mixing (Section 4.4, Eqs. 9-12)", ""},
    {"contact", "the contact model, built from parts (dem/contact_model.hpp)",
     "The normal part is chosen by `normal`; the tangential part (Coulomb with spring history, Eqs. A.6-A.7) "
     "follows it (the linear spring's k, or Mindlin's stiffness with hertz); rolling resistance is on when "
     "either rolling coefficient is above 0. A coefficient of a part that is not chosen draws a warning from "
     "`validate` and `run`. Particle-wall contacts use the same model, the wall as a body of infinite radius "
     "and mass of the particles' material."},
    {"sintering", "sintering of softened particles (dem/sintering.hpp)",
     "Off by default. Above `reaction.softening_temperature` (which the case must then give itself) the "
     "neck s = x^2 of every contact that has lasted longer than the run's longest binary collision grows by "
     "Frenkel's law ds/dt = 3 gamma a / (2 eta(T)), a = 2 r_i r_j / (r_i + r_j), T the pair's mean "
     "temperature, up to x = neck_cap a (capped there; no later-stage law); it persists below the softening "
     "point. A pair with a neck is bonded: its normal spring acts in tension too, also apart up to "
     "`bridge_length`, and its tangential spring is elastic up to Coulomb's limit plus the bridge's "
     "strength F_max = sigma_b pi x^2; beyond F_max in tension, that limit in shear, or the bridge length it "
     "breaks (and may form again). In a 3-D slab the bond also resists bending and twisting (Potyondy & "
     "Cundall's parallel bond). See docs/physics.md. The bonded clusters "
     "(agglomerates) are counted at each time-series row and listed in `agglomerates.csv` at each snapshot. "
     "Every run with gas, sintering on or off, is watched for defluidization: the pressure drop below "
     "`defluidization_fraction` of the buoyant weight, or agglomerates spanning the bed's width (to within a "
     "largest diameter), either for `defluidization_time` (the time series' `defluidized`, the summary's "
     "`defluidized_at`)."},
    {"heat", "heat through contacts and walls (dem/contact_heat.hpp, docs/physics.md)",
     "Off by default (the paper's assumptions 9 and 13). Conduction between particles is an exchange: it sums "
     "to zero. Heat leaving through the walls is the time series' `heat_to_walls` (W, positive when the bed "
     "loses heat) and its columns per wall. `cooled` walls need `coolant_coefficient`; the gas lens needs a "
     "neighbour skin (`particles.neighbour_skin`) at least `2 lens_thickness` radii."},
    {"random", "random numbers",
     "The seed is a TOML integer (0 to 2^63-1) or a string of decimal digits (up to 2^64-1)."},
});

const SectionDoc* find_section(std::string_view name) {
    for (const SectionDoc& s : section_table) {
        if (s.name == name) return &s;
    }
    return nullptr;
}

const Param* find_param(std::string_view section, std::string_view key) {
    for (const Param& p : params()) {
        if (p.section == section && p.key == key) return &p;
    }
    return nullptr;
}

// The parameter "section.key", or null.
const Param* find_param(std::string_view name) {
    const auto dot = name.find('.');
    if (dot == std::string_view::npos) return nullptr;
    return find_param(name.substr(0, dot), name.substr(dot + 1));
}

std::string full_name(const Param& p) {
    return std::string(p.section) + "." + std::string(p.key);
}

// Keys given together that say the same thing in two ways; an override of one drops the other.
struct KeyPair {
    std::string_view first;
    std::string_view second;
    bool exclusive;  // both given = error (otherwise a consistency rule decides)
};
constexpr auto key_pairs = std::to_array<KeyPair>({
    {"distributor.superficial_velocity", "distributor.superficial_velocity_umf", true},
    {"distributor.profile", "distributor.profile_umf", true},
    {"distributor.holes", "distributor.hole_positions", false},
});

// ---------------------------------------------------------------------------------------------------------
// Text helpers

// The shortest text that reads back as x, as a TOML float: "0.154", "1.0e-5", "3.1e6", "3.0".
std::string format_real(double x) {
    std::array<char, 64> buffer{};
    const double magnitude = std::fabs(x);
    const bool scientific = std::isfinite(x) && magnitude != 0.0 && (magnitude < 1e-3 || magnitude >= 1e5);
    const auto format = scientific ? std::chars_format::scientific : std::chars_format::fixed;
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x, format);
    std::string s(buffer.data(), result.ptr);
    if (!std::isfinite(x)) return s;
    const auto e = s.find('e');
    std::string mantissa = s.substr(0, e);
    if (mantissa.find('.') == std::string::npos) mantissa += ".0";
    if (e == std::string::npos) return mantissa;
    std::string exponent = s.substr(e + 1);  // "-05", "+06"
    const bool negative = exponent.front() == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    return mantissa + "e" + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}

std::string toml_string(std::string_view s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto u = static_cast<unsigned char>(ch);
        switch (ch) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (u < 0x20 || u == 0x7f) {
                    std::array<char, 8> esc{};
                    std::snprintf(esc.data(), esc.size(), "\\u%04x", u);
                    out += esc.data();
                } else {
                    out += ch;
                }
        }
    }
    return out + "\"";
}

std::string real_list_text(const std::vector<double>& values) {
    std::string s = "[";
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i > 0) s += ", ";
        s += format_real(values[i]);
    }
    return s + "]";
}

// A number for people (6 significant digits): limits and derived values in messages, bounds in the reference.
std::string human(double x) {
    std::array<char, 32> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.6g", x);
    return buffer.data();
}

std::string bound_text(const Bound& b) {
    return human(b.value);
}

// "> 0", ">= 1", "in (0, 1]"; "" when unbounded.
std::string range_text(const Range& r) {
    if (r.low && r.high) {
        return std::string("in ") + (r.low->inclusive ? "[" : "(") + bound_text(*r.low) + ", " +
               bound_text(*r.high) + (r.high->inclusive ? "]" : ")");
    }
    if (r.low) return std::string(r.low->inclusive ? ">= " : "> ") + bound_text(*r.low);
    if (r.high) return std::string(r.high->inclusive ? "<= " : "< ") + bound_text(*r.high);
    return "";
}

bool in_range(double x, const Range& r) {
    if (r.low && (r.low->inclusive ? x < r.low->value : x <= r.low->value)) return false;
    if (r.high && (r.high->inclusive ? x > r.high->value : x >= r.high->value)) return false;
    return true;
}

std::string unit_suffix(const Param& p) {
    return p.unit.empty() ? "" : " (" + std::string(p.unit) + ")";
}

std::string choices_text(const Param& p) {
    std::string s;
    for (std::size_t i = 0; i < p.choices.size(); ++i) {
        if (i > 0) s += i + 1 == p.choices.size() ? " or " : ", ";
        s += toml_string(p.choices[i]);
    }
    return s;
}

// What a real (or an element of a real list) of p must be: "a real number > 0 (m)".
std::string real_expectation(const Param& p) {
    const std::string range = range_text(p.range);
    return "a real number" + (range.empty() ? "" : " " + range) + unit_suffix(p);
}

// What a value of p must be: "a real number > 0 (m)", "an integer >= 1", "one of ...".
std::string expectation(const Param& p) {
    const std::string range = range_text(p.range);
    const std::string ranged = range.empty() ? "" : " " + range;
    switch (p.kind) {
        case Kind::real:
        case Kind::optional_real:
            return real_expectation(p);
        case Kind::integer:
            return "an integer" + ranged + unit_suffix(p);
        case Kind::boolean:
            return "true or false";
        case Kind::choice:
            return "one of " + choices_text(p);
        case Kind::text:
            return "a non-empty string";
        case Kind::real_list:
            return "an array of real numbers" + (range.empty() ? "" : ", each " + range) + unit_suffix(p);
        case Kind::seed:
            return "an integer >= 0 (or a string of decimal digits, up to 18446744073709551615)";
    }
    return "";
}

std::string describe(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string:
            return "the string " + toml_string(n.as_string()->get());
        case toml::node_type::integer:
            return "the integer " + std::to_string(n.as_integer()->get());
        case toml::node_type::floating_point:
            return "the real number " + format_real(n.as_floating_point()->get());
        case toml::node_type::boolean:
            return n.as_boolean()->get() ? "the boolean true" : "the boolean false";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
            diagonal = up;
        }
    }
    return row[b.size()];
}

constexpr std::size_t max_suggestion_distance = 2;

std::string suggest_section(std::string_view name) {
    std::string best;
    std::size_t best_distance = max_suggestion_distance + 1;
    std::string all;
    for (const SectionDoc& s : section_table) {
        all += (all.empty() ? "" : ", ") + std::string("[") + std::string(s.name) + "]";
        const std::size_t d = edit_distance(name, s.name);
        if (d < best_distance) {
            best_distance = d;
            best = s.name;
        }
    }
    if (!best.empty()) return "; did you mean [" + best + "]?";
    return "; the sections are " + all;
}

// A suggestion for an unknown `section.key` (section may be unknown or empty too).
std::string suggest_key(std::string_view section, std::string_view key) {
    const Param* best = nullptr;
    std::size_t best_distance = max_suggestion_distance + 1;
    for (const Param& p : params()) {  // a close key of the same section
        if (p.section != section) continue;
        const std::size_t d = edit_distance(key, p.key);
        if (d < best_distance) {
            best_distance = d;
            best = &p;
        }
    }
    if (best == nullptr) {  // the same key in another section, else a close full name
        for (const Param& p : params()) {
            if (p.key == key) {
                best = &p;
                break;
            }
        }
    }
    if (best == nullptr) {
        const std::string wanted = std::string(section) + "." + std::string(key);
        for (const Param& p : params()) {
            const std::size_t d = edit_distance(wanted, full_name(p));
            if (d < best_distance) {
                best_distance = d;
                best = &p;
            }
        }
    }
    if (best != nullptr) return "; did you mean " + full_name(*best) + "?";
    if (find_section(section) == nullptr) return "";
    std::string all;
    for (const Param& p : params()) {
        if (p.section == section) all += (all.empty() ? "" : ", ") + std::string(p.key);
    }
    return "; the keys of [" + std::string(section) + "] are " + all;
}

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string_view::npos) return {};
    const auto last = s.find_last_not_of(" \t");
    return s.substr(first, last - first + 1);
}

// ---------------------------------------------------------------------------------------------------------
// Reading

[[noreturn]] void fail(const std::string& where, const std::string& what) {
    throw CaseError(where + ": " + what);
}

class CaseReader {
  public:
    explicit CaseReader(std::string source_name) : source_name_(std::move(source_name)) {
        c_.source = source_name_;
        const std::string stem = std::filesystem::path(source_name_).stem().string();
        if (!stem.empty()) c_.name = stem;
    }

    void read_document(std::string_view toml_text) {
        toml::table doc;
        try {
            doc = toml::parse(toml_text, source_name_);
        } catch (const toml::parse_error& e) {
            fail(where(e.source()), "TOML syntax error: " + std::string(e.description()));
        }
        for (auto&& [key, node] : doc) {
            const std::string_view name = key.str();
            if (find_section(name) == nullptr) {
                if (node.is_table()) {
                    fail(where(key.source()),
                         "unknown section [" + std::string(name) + "]" + suggest_section(name));
                }
                fail(where(key.source()), "unknown top-level key " + std::string(name) +
                                              " (every key belongs in a section)" + suggest_key("", name));
            }
            const toml::table* table = node.as_table();
            if (table == nullptr) {
                fail(where(key.source()),
                     "[" + std::string(name) + "] must be a table (a section), got " + describe(node));
            }
            for (auto&& [sub_key, value] : *table) {
                const Param* p = find_param(name, sub_key.str());
                if (p == nullptr) {
                    fail(where(sub_key.source()), "unknown key " + std::string(name) + "." +
                                                      std::string(sub_key.str()) +
                                                      suggest_key(name, sub_key.str()));
                }
                apply(*p, value, where(value.source()), true);
                given_[full_name(*p)] = where(sub_key.source());
            }
        }
    }

    void apply_override(std::string_view text) {
        const std::string at = source_name_ + ": --set " + std::string(text);
        const auto equals = text.find('=');
        if (equals == std::string_view::npos) {
            fail(at, "an override must read --set section.key=value (e.g. --set particles.count=2000)");
        }
        const std::string_view name = trim(text.substr(0, equals));
        const std::string_view value_source = trim(text.substr(equals + 1));
        const auto dot = name.find('.');
        const std::string_view section =
            dot == std::string_view::npos ? std::string_view{} : name.substr(0, dot);
        const std::string_view key = dot == std::string_view::npos ? name : name.substr(dot + 1);
        const Param* p = find_param(section, key);
        if (p == nullptr) {
            fail(at, "--set names the unknown key " + toml_string(name) + suggest_key(section, key));
        }

        // The value as TOML; anything else (e.g. a bare word) is a string.
        toml::table parsed;
        const toml::node* node = nullptr;
        try {
            const std::string document = "value = " + std::string(value_source);
            parsed = toml::parse(std::string_view(document), std::string_view("--set"));
            if (parsed.size() == 1) node = parsed.get("value");
        } catch (const toml::parse_error&) {
            node = nullptr;
        }
        const toml::value<std::string> raw{std::string(value_source)};
        const bool wants_string = p->kind == Kind::text || p->kind == Kind::choice;
        if (node == nullptr || (wants_string && !node->is_string())) node = &raw;

        apply(*p, *node, at, false);
        const std::string name_text = full_name(*p);
        for (const KeyPair& pair : key_pairs) {  // an override of one of a pair replaces the other
            const std::string_view partner = pair.first == name_text    ? pair.second
                                             : pair.second == name_text ? pair.first
                                                                        : std::string_view{};
            if (partner.empty()) continue;
            reset_to_default(*find_param(partner));
            given_.erase(std::string(partner));
        }
        given_[name_text] = at;
    }

    Case finish() {
        check_pairs();
        DistributorSpec& d = c_.distributor;
        if (is_given("distributor.superficial_velocity")) {
            d.superficial_velocity_umf.reset();
        } else {
            d.superficial_velocity = DistributorSpec{}.superficial_velocity;
        }
        check_shape();
        check_holes();
        check_blocked();
        check_profile();
        check_plate();
        check_initial();
        check_reaction();
        check_growth();
        check_feed();
        check_population();
        check_withdrawal();
        check_growth_depth();
        check_sintering();
        check_sizes();
        if (!c_.particles.diameter_file.empty()) {  // absolute, so that the resolved case reads it from anywhere
            c_.particles.diameter_file =
                std::filesystem::absolute(diameter_file_path(c_)).lexically_normal().string();
        }
        c_.given = given_;
        return c_;
    }

  private:
    std::string where(const toml::source_region& region) const {
        return source_name_ + ":" + std::to_string(region.begin.line) + ":" +
               std::to_string(region.begin.column);
    }

    bool is_given(std::string_view name) const { return given_.find(std::string(name)) != given_.end(); }

    // Where the first given one of `names` was set, for cross-field messages; the file when none was.
    std::string where_given(std::initializer_list<std::string_view> names) const {
        for (const std::string_view name : names) {
            const auto it = given_.find(std::string(name));
            if (it != given_.end()) return it->second;
        }
        return source_name_;
    }

    void reset_to_default(const Param& p) {
        Case defaults;
        std::visit([&](auto ref) { ref(c_) = ref(defaults); }, p.field);
    }

    double read_real(const Param& p, const toml::node& n, const std::string& at,
                     const std::string& name) const {
        std::optional<double> x;
        if (const auto* v = n.as_floating_point()) x = v->get();
        if (const auto* v = n.as_integer()) x = static_cast<double>(v->get());
        if (!x) fail(at, name + " must be " + real_expectation(p) + ", got " + describe(n));
        if (!std::isfinite(*x)) fail(at, name + " must be a finite real number, got " + format_real(*x));
        if (!in_range(*x, p.range)) {
            fail(at, name + " must be " + range_text(p.range) + unit_suffix(p) + ", got " + format_real(*x));
        }
        return *x;
    }

    [[noreturn]] static void fail_type(const Param& p, const toml::node& n, const std::string& at) {
        fail(at, full_name(p) + " must be " + expectation(p) + ", got " + describe(n));
    }

    // Checks n against p and stores it. Elements of a list from the file get their own line and column.
    void apply(const Param& p, const toml::node& n, const std::string& at, bool from_file) {
        const std::string name = full_name(p);
        switch (p.kind) {
            case Kind::real:
                std::get<RealRef>(p.field)(c_) = read_real(p, n, at, name);
                break;
            case Kind::optional_real:
                std::get<OptionalRealRef>(p.field)(c_) = read_real(p, n, at, name);
                break;
            case Kind::integer: {
                const auto* v = n.as_integer();
                if (v == nullptr) fail_type(p, n, at);
                const std::int64_t x = v->get();
                if (!in_range(static_cast<double>(x), p.range)) {
                    fail(at, name + " must be " + range_text(p.range) + unit_suffix(p) + ", got " +
                                 std::to_string(x));
                }
                if (x > INT_MAX || x < INT_MIN) {
                    fail(at, name + " must be " + expectation(p) + " and at most " + std::to_string(INT_MAX) +
                                 ", got " + std::to_string(x));
                }
                std::get<IntegerRef>(p.field)(c_) = static_cast<int>(x);
                break;
            }
            case Kind::boolean: {
                const auto* v = n.as_boolean();
                if (v == nullptr) fail_type(p, n, at);
                std::get<BooleanRef>(p.field)(c_) = v->get();
                break;
            }
            case Kind::choice: {
                const auto* v = n.as_string();
                if (v == nullptr) fail_type(p, n, at);
                const std::string& s = v->get();
                if (std::find(p.choices.begin(), p.choices.end(), s) == p.choices.end()) {
                    std::string hint;
                    for (const std::string_view option : p.choices) {
                        if (edit_distance(s, option) <= max_suggestion_distance) {
                            hint = "; did you mean " + toml_string(option) + "?";
                            break;
                        }
                    }
                    fail(at, name + " must be " + expectation(p) + ", got " + toml_string(s) + hint);
                }
                if (const auto* e = std::get_if<NormalRef>(&p.field))  // the list of laws is in the enum's order
                    (*e)(c_) = NormalModel(std::find(p.choices.begin(), p.choices.end(), s) - p.choices.begin());
                else
                    std::get<TextRef>(p.field)(c_) = s;
                break;
            }
            case Kind::text: {
                const auto* v = n.as_string();
                if (v == nullptr || v->get().empty()) fail_type(p, n, at);
                std::get<TextRef>(p.field)(c_) = v->get();
                break;
            }
            case Kind::real_list: {
                const auto* array = n.as_array();
                if (array == nullptr) fail_type(p, n, at);
                std::vector<double> values;
                for (std::size_t i = 0; i < array->size(); ++i) {
                    const toml::node& element = *array->get(i);
                    const std::string element_at = from_file ? where(element.source()) : at;
                    values.push_back(read_real(p, element, element_at, name + "[" + std::to_string(i) + "]"));
                }
                std::get<RealListRef>(p.field)(c_) = std::move(values);
                break;
            }
            case Kind::seed: {
                std::uint64_t x = 0;
                if (const auto* v = n.as_integer()) {
                    if (v->get() < 0) fail_type(p, n, at);
                    x = static_cast<std::uint64_t>(v->get());
                } else if (const auto* s = n.as_string()) {
                    const std::string& digits = s->get();
                    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
                    const bool whole = ec == std::errc{} && end == digits.data() + digits.size();
                    if (digits.empty() || !whole) fail_type(p, n, at);
                } else {
                    fail_type(p, n, at);
                }
                std::get<SeedRef>(p.field)(c_) = x;
                break;
            }
        }
    }

    void check_pairs() const {
        for (const KeyPair& pair : key_pairs) {
            if (!pair.exclusive || !is_given(pair.first) || !is_given(pair.second)) continue;
            const Param* first = find_param(pair.first);
            const Param* second = find_param(pair.second);
            // Empty lists say nothing: at most one of two lists may have values.
            Case copy = c_;
            if (first->kind == Kind::real_list && (std::get<RealListRef>(first->field)(copy).empty() ||
                                                   std::get<RealListRef>(second->field)(copy).empty())) {
                continue;
            }
            fail(given_.at(std::string(pair.second)),
                 std::string(pair.second) + " (" + std::string(second->unit) + ") and " +
                     std::string(pair.first) + " (" + std::string(first->unit) + ", at " +
                     given_.at(std::string(pair.first)) + ") are both given: give only one of them");
        }
    }

    void check_holes() {
        DistributorSpec& d = c_.distributor;
        if (!d.hole_positions.empty()) {
            const int count = static_cast<int>(d.hole_positions.size());
            if (is_given("distributor.holes") && d.holes != count) {
                fail(where_given({"distributor.holes"}),
                     "distributor.holes = " + std::to_string(d.holes) +
                         " but distributor.hole_positions has " + std::to_string(count) +
                         " values: give holes = " + std::to_string(count) + " or leave holes out");
            }
            d.holes = count;
        }
        if (d.type != "perforated") return;
        if (!d.hole_positions_z.empty() || !d.pattern.empty()) return;  // round holes: check_plate, the distributor
        const double width = c_.bed.width;
        const double hole = d.hole_width > 0.0 ? d.hole_width : width / c_.grid.nx;
        const std::string at =
            where_given({"distributor.hole_positions", "distributor.holes", "distributor.hole_width",
                         "distributor.type", "bed.width", "grid.nx"});
        if (d.holes * hole > width * (1.0 + 1e-12)) {
            fail(at, "distributor.holes = " + std::to_string(d.holes) + " holes of width " + human(hole) +
                         " m (distributor.hole_width; 0 = one bottom cell) do not fit across bed.width = " +
                         human(width) + " m");
        }
        const double slack = 1e-12 * width;
        for (std::size_t i = 0; i < d.hole_positions.size(); ++i) {
            const double x = d.hole_positions[i];
            const std::string name = "distributor.hole_positions[" + std::to_string(i) + "]";
            if (x - 0.5 * hole < -slack || x + 0.5 * hole > width + slack) {
                fail(at, name + " = " + human(x) + " m: a hole " + human(hole) +
                             " m wide must lie inside the bed, (0, bed.width = " + human(width) + ") m");
            }
            if (i > 0 && x - d.hole_positions[i - 1] < hole - slack) {
                fail(at, name + " = " + human(x) +
                             " m must exceed the previous hole centre by at least "
                             "the hole width " +
                             human(hole) +
                             " m (hole positions strictly increasing, "
                             "holes not overlapping)");
            }
        }
    }

    // distributor.blocked: pairs of x, each range inside the plate, in order, leaving some of it open (whether
    // the open part passes gas, e.g. holds a hole, is the distributor's own check when it is built)
    void check_blocked() const {
        const std::vector<double>& b = c_.distributor.blocked;
        if (b.empty()) return;
        const std::string at = where_given({"distributor.blocked"});
        if (b.size() % 2 != 0)
            fail(at, "distributor.blocked has " + std::to_string(b.size()) +
                         " values: give pairs [x0, x1, ...] of the blocked x ranges, m");
        const double width = c_.bed.width;
        double closed = 0.0;
        for (std::size_t k = 0; k + 1 < b.size(); k += 2) {
            const std::string range = "[" + human(b[k]) + ", " + human(b[k + 1]) + "]";
            if (!(b[k] < b[k + 1]) || b[k + 1] > width * (1.0 + 1e-12))
                fail(at, "distributor.blocked range " + range + " m must have x0 < x1 and lie on the plate, "
                             "[0, bed.width = " + human(width) + "] m");
            if (k > 0 && b[k] < b[k - 1])
                fail(at, "distributor.blocked range " + range + " m overlaps or precedes the one before it: give "
                             "the ranges in increasing x, not overlapping");
            closed += b[k + 1] - b[k];
        }
        if (closed >= width * (1.0 - 1e-12))
            fail(at, "distributor.blocked closes the whole plate (" + human(closed) + " of " + human(width) +
                         " m): no gas could enter the bed; leave part of it open");
    }

    void check_profile() const {
        const DistributorSpec& d = c_.distributor;
        if (d.type != "profile") return;
        const bool in_m_per_s = !d.profile.empty();
        if (!in_m_per_s && d.profile_umf.empty()) {
            fail(where_given({"distributor.type", "distributor.profile", "distributor.profile_umf"}),
                 "distributor.type = \"profile\" needs distributor.profile (m/s) or distributor.profile_umf "
                 "(u_mf), with grid.nx = " +
                     std::to_string(c_.grid.nx) + " values");
        }
        const std::string name = in_m_per_s ? "distributor.profile" : "distributor.profile_umf";
        const std::size_t n = in_m_per_s ? d.profile.size() : d.profile_umf.size();
        const std::size_t plate = static_cast<std::size_t>(c_.grid.nx) * static_cast<std::size_t>(c_.grid.nz);
        if (c_.grid.nz > 1 && n != static_cast<std::size_t>(c_.grid.nx) && n != plate) {
            fail(where_given({name, "grid.nx", "grid.nz", "distributor.type"}),
                 name + " must have grid.nx = " + std::to_string(c_.grid.nx) +
                     " values (the same through the depth) or grid.nx grid.nz = " + std::to_string(plate) +
                     " (one per bottom cell, index i + nx k), got " + std::to_string(n));
        }
        if (c_.grid.nz <= 1 && n != static_cast<std::size_t>(c_.grid.nx)) {
            fail(where_given({name, "grid.nx", "distributor.type"}),
                 name + " must have grid.nx = " + std::to_string(c_.grid.nx) +
                     " values (one per bottom cell), "
                     "got " +
                     std::to_string(n));
        }
    }

    // The keys of a 2-D plate: only with grid.nz > 1; round holes given one way, with what they need (their
    // places on the plate are the distributor's check, gas/distributor.cpp, which has the cells' sizes).
    void check_plate() const {
        const DistributorSpec& d = c_.distributor;
        const std::array<std::pair<const char*, bool>, 5> keys{{
            {"distributor.hole_positions_z", !d.hole_positions_z.empty()},
            {"distributor.pattern", !d.pattern.empty()},
            {"distributor.pitch", d.pitch > 0.0},
            {"distributor.hole_diameter", d.hole_diameter > 0.0},
            {"distributor.blocked_regions", !d.blocked_regions.empty()},
        }};
        if (c_.grid.nz <= 1) {
            for (const auto& [key, set] : keys)
                if (set)
                    fail(where_given({key, "grid.nz"}),
                         std::string(key) +
                             " shapes a 2-D distributor plate, which needs the gas resolved through "
                             "the depth: grid.nz > 1 (bed.dimension = 3); grid.nz is 1");
            return;
        }
        if (d.type == "perforated") {
            if (!d.pattern.empty() && !d.hole_positions.empty())
                fail(where_given({"distributor.pattern", "distributor.hole_positions"}),
                     "give distributor.pattern or distributor.hole_positions (with hole_positions_z), not "
                     "both");
            if (d.pattern.empty() && d.hole_positions_z.empty() && (d.hole_diameter > 0.0 || d.pitch > 0.0))
                fail(where_given({"distributor.hole_diameter", "distributor.pitch"}),
                     "distributor.hole_diameter and distributor.pitch are for round holes: give "
                     "distributor.hole_positions_z (with hole_positions) or distributor.pattern");
            if (!d.hole_positions_z.empty() && d.hole_positions_z.size() != d.hole_positions.size())
                fail(where_given({"distributor.hole_positions_z", "distributor.hole_positions"}),
                     "distributor.hole_positions_z has " + std::to_string(d.hole_positions_z.size()) +
                         " values but distributor.hole_positions has " +
                         std::to_string(d.hole_positions.size()) + ": give one z for each hole's x");
            if (!d.pattern.empty() && !(d.pitch > 0.0))
                fail(where_given({"distributor.pattern", "distributor.pitch"}),
                     "distributor.pattern = \"" + d.pattern +
                         "\" needs distributor.pitch > 0 (m), the spacing of "
                         "its holes");
        }
        check_blocked_regions();
    }

    // distributor.blocked_regions: rectangles on the plate, not overlapping each other or the blocked x
    // ranges (so that their areas add), leaving some of the plate open.
    void check_blocked_regions() const {
        const std::vector<double>& b = c_.distributor.blocked_regions;
        const std::vector<double>& ranges = c_.distributor.blocked;
        if (b.empty()) return;
        const std::string at = where_given({"distributor.blocked_regions"});
        if (b.size() % 4 != 0)
            fail(at, "distributor.blocked_regions has " + std::to_string(b.size()) +
                         " values: give rectangles [x0, x1, z0, z1, ...], m, four values each");
        const double width = c_.bed.width, depth = c_.bed.depth;
        if (!(depth > 0.0)) return;  // a 3-D gas needs bed.depth: the set-up checks say so
        const double plate = width * depth;
        double closed = 0.0;
        for (std::size_t k = 0; k + 1 < ranges.size(); k += 2) closed += (ranges[k + 1] - ranges[k]) * depth;
        for (std::size_t n = 0; n < b.size(); n += 4) {
            const std::string rect = "[" + human(b[n]) + ", " + human(b[n + 1]) + "] x [" + human(b[n + 2]) +
                                     ", " + human(b[n + 3]) + "]";
            if (!(b[n] < b[n + 1]) || !(b[n + 2] < b[n + 3]) || b[n + 1] > width * (1.0 + 1e-12) ||
                b[n + 3] > depth * (1.0 + 1e-12))
                fail(at, "distributor.blocked_regions rectangle " + rect +
                             " m must have x0 < x1, z0 < z1 and lie on "
                             "the plate, [0, bed.width = " +
                             human(width) + "] x [0, bed.depth = " + human(depth) + "] m");
            for (std::size_t m = 0; m < n; m += 4) {
                const double ox = std::min(b[n + 1], b[m + 1]) - std::max(b[n], b[m]);
                const double oz = std::min(b[n + 3], b[m + 3]) - std::max(b[n + 2], b[m + 2]);
                if (ox > 1e-12 * width && oz > 1e-12 * depth)
                    fail(at, "distributor.blocked_regions rectangle " + rect + " m overlaps rectangle " +
                                 std::to_string(m / 4) + ": give rectangles that do not overlap");
            }
            for (std::size_t k = 0; k + 1 < ranges.size(); k += 2)
                if (std::min(b[n + 1], ranges[k + 1]) - std::max(b[n], ranges[k]) > 1e-12 * width)
                    fail(at, "distributor.blocked_regions rectangle " + rect +
                                 " m overlaps the distributor.blocked "
                                 "x range [" +
                                 human(ranges[k]) + ", " + human(ranges[k + 1]) +
                                 "] m (which runs through "
                                 "the whole depth): give them apart");
            closed += (b[n + 1] - b[n]) * (b[n + 3] - b[n + 2]);
        }
        if (closed >= plate * (1.0 - 1e-12))
            fail(at, "distributor.blocked_regions with distributor.blocked close the whole plate (" +
                         human(closed) + " of " + human(plate) +
                         " m^2): no gas could enter the bed; leave part of it open");
    }

    void check_initial() const {
        const InitialSpec& i = c_.initial;
        const double limit = 0.5 * (i.lattice_spacing - 1.0);
        if (i.jitter > limit + 1e-12) {  // a rounding error of the difference is no overlap
            fail(where_given({"initial.jitter", "initial.lattice_spacing"}),
                 "initial.jitter must be <= (initial.lattice_spacing - 1) / 2 = " + human(limit) +
                     " (d_max) so that neighbouring particles cannot overlap, got " + human(i.jitter));
        }
    }

    void check_sintering() const {
        const SinteringSpec& s = c_.sintering;
        if (!s.enabled) return;
        if (!is_given("reaction.softening_temperature"))
            fail(where_given({"sintering.enabled"}),
                 "sintering.enabled = true needs reaction.softening_temperature given in the case (its default, "
                 "430 K, serves the hot-spot reports only)");
        if (s.reference_temperature < c_.reaction.softening_temperature)
            fail(where_given({"sintering.reference_temperature", "reaction.softening_temperature"}),
                 "sintering.reference_temperature must be >= reaction.softening_temperature = " +
                     human(c_.reaction.softening_temperature) + " (K), got " + human(s.reference_temperature));
        if (!(s.bridge_length < c_.particles.neighbour_skin))
            fail(where_given({"sintering.bridge_length", "particles.neighbour_skin"}),
                 "sintering.bridge_length must be < particles.neighbour_skin = " +
                     human(c_.particles.neighbour_skin) + " (d_max) so that the neighbour list keeps every bonded "
                     "pair, got " + human(s.bridge_length));
    }

    void check_reaction() const {
        const ReactionSpec& r = c_.reaction;
        if (!r.enabled || r.catalyst_mass || r.design_outlet_temperature > c_.gas.inlet_temperature) return;
        fail(where_given({"reaction.design_outlet_temperature", "gas.inlet_temperature", "reaction.enabled"}),
             "reaction.design_outlet_temperature must be > gas.inlet_temperature = " +
                 human(c_.gas.inlet_temperature) + " (K) for Eq. (6) to give a catalyst mass, got " +
                 human(r.design_outlet_temperature) + "; or set reaction.catalyst_mass (kg)");
    }

    // Growth runs in the energy step: it needs the reaction (and with it the gas phase).
    void check_growth() const {
        if (!c_.growth.enabled) return;
        if (!(c_.reaction.enabled && c_.gas.enabled))
            fail(where_given({"growth.enabled", "reaction.enabled", "gas.enabled"}),
                 "growth.enabled = true needs reaction.enabled = true and gas.enabled = true (the polymer is made by "
                 "Eq. (5) in the energy step)");
    }

    // A cylinder (3-D only) is given by its diameter alone; its bounding box [0, D] x [0, D] becomes the bed's
    // width and depth (read by the gas grid, the pictures and the checks below), so that no other part needs
    // to know the shape to size itself.
    void check_shape() {
        BedSpec& b = c_.bed;
        if (b.shape != "cylinder") {
            if (is_given("bed.diameter"))
                fail(where_given({"bed.diameter"}), "bed.diameter is given but bed.shape = \"box\": a box has "
                     "bed.width and bed.depth; set bed.shape = \"cylinder\" for a round bed");
            return;
        }
        if (b.dimension != 3)
            fail(where_given({"bed.shape"}), "bed.shape = \"cylinder\" needs bed.dimension = 3 (got " +
                 std::to_string(b.dimension) + "): a 2-D bed has no round wall");
        for (const std::string_view key : {"bed.width", "bed.depth"})
            if (is_given(key))
                fail(where_given({key}), std::string(key) + " is given with bed.shape = \"cylinder\": a cylinder "
                     "is sized by bed.diameter alone (its width and depth are the diameter)");
        if (!b.diameter)
            fail(where_given({"bed.shape"}), "bed.shape = \"cylinder\" needs bed.diameter (m, > 0), the inner "
                 "diameter of the cylinder");
        b.width = b.depth = *b.diameter;
    }

    // A 2-D bed's voidage depth defaults to the largest diameter at the start, which the first growth update
    // outgrows (docs/growth.md): growing particles need a depth of their own (checked after the feed's and the
    // withdrawal's own rules, which name their keys).
    void check_growth_depth() const {
        if (c_.growth.enabled && c_.bed.dimension != 3 && !(c_.bed.depth > 0))
            fail(where_given({"bed.depth", "growth.enabled"}),
                 "growth.enabled = true in a 2-D bed needs bed.depth > 0 (m): its default, the largest diameter at the "
                 "start, is outgrown by the first growth update; give the largest diameter the run reaches");
    }

    // Continuous operation needs the per-particle catalyst of growth. (Sintering goes with it: its bonds are
    // rows of the DEM's pair field table, which follows particles that come and go, and the agglomerates are
    // found anew from the bonds by particle id.)
    void check_continuous(std::string_view key) const {
        const std::string enabled = std::string(key) + ".enabled";
        if (!c_.growth.enabled)
            fail(where_given({enabled, "growth.enabled"}),
                 enabled + " = true needs growth.enabled = true (each particle its own catalyst and polymer)");
    }

    void check_feed() const {
        const FeedSpec& f = c_.feed;
        if (!f.enabled) return;
        check_continuous("feed");
        if (!(f.catalyst_diameter < f.diameter))
            fail(where_given({"feed.catalyst_diameter", "feed.diameter"}),
                 "feed.catalyst_diameter = " + human(f.catalyst_diameter) + " (m) must be < feed.diameter = " +
                     human(f.diameter) + " (m): the fed particle is the grain and its polymer");
        if (f.position.empty()) return;
        const bool slab = c_.bed.dimension == 3;
        const std::size_t want = slab ? 3 : 2;
        const std::string at = where_given({"feed.position"});
        if (f.position.size() != want)
            fail(at, "feed.position must have " + std::to_string(want) + " values ([x, y" + (slab ? ", z" : "") +
                         "], m), got " + std::to_string(f.position.size()));
        const double r = 0.5 * f.diameter;
        const bool inside = f.position[0] >= r && f.position[0] <= c_.bed.width - r && f.position[1] >= r &&
                            f.position[1] <= c_.bed.height - r;
        if (!inside)
            fail(at, "feed.position = [" + human(f.position[0]) + ", " + human(f.position[1]) +
                         "] (m) is outside the bed (" + human(c_.bed.width) + " x " + human(c_.bed.height) +
                         " m, a fed particle's radius from each wall)");
    }

    void check_population() const {
        if (!c_.population.enabled || c_.growth.enabled) return;
        fail(where_given({"population.enabled", "growth.enabled"}),
             "population.enabled = true needs growth.enabled = true (each particle its own grain, polymer and age)");
    }

    void check_withdrawal() const {
        const WithdrawalSpec& w = c_.withdrawal;
        if (!w.enabled) return;
        check_continuous("withdrawal");
        if (w.region.empty()) return;
        const std::string at = where_given({"withdrawal.region"});
        if (w.region.size() != 4)
            fail(at, "withdrawal.region must have 4 values ([x0, y0, x1, y1], m), got " + std::to_string(w.region.size()));
        const auto& g = w.region;
        if (!(g[0] < g[2] && g[1] < g[3] && g[2] > 0 && g[0] < c_.bed.width && g[3] > 0 && g[1] < c_.bed.height))
            fail(at, "withdrawal.region = [" + human(g[0]) + ", " + human(g[1]) + ", " + human(g[2]) + ", " +
                         human(g[3]) + "] (m) must have x0 < x1, y0 < y1 and overlap the bed (" + human(c_.bed.width) +
                         " x " + human(c_.bed.height) + " m)");
    }

    // An impossible size distribution (the per-key ranges refuse negative spreads).
    void check_sizes() const {
        const ParticleSpec& p = c_.particles;
        const std::string& kind = p.size_distribution;
        if (p.diameter_min && p.diameter_max && !(*p.diameter_min < *p.diameter_max)) {
            fail(where_given({"particles.diameter_min", "particles.diameter_max"}),
                 "particles.diameter_min = " + human(*p.diameter_min) + " (m) must be < particles.diameter_max = " +
                     human(*p.diameter_max) + " (m)");
        }
        if (kind == "normal" || kind == "lognormal") check_window();
        if (kind == "discrete") check_discrete();
        if (kind == "file") check_diameter_file();
    }

    void check_window() const {
        const ParticleSpec& p = c_.particles;
        const bool normal = p.size_distribution == "normal";
        const std::string spread = normal ? "particles.diameter_std" : "particles.diameter_gsd";
        const double low = p.diameter - kNormalTail * p.diameter_std;
        if (normal && !p.diameter_min && !(low > 0.0)) {
            fail(where_given({spread, "particles.diameter", "particles.size_distribution"}),
                 "particles.size_distribution = \"normal\" with particles.diameter = " + human(p.diameter) +
                     " (m) and particles.diameter_std = " + human(p.diameter_std) +
                     " (m) reaches diameters <= 0 (mean - 4 std = " + human(low) +
                     " m): give particles.diameter_min (m) or a smaller diameter_std");
        }
        const double share = window_probability(p);
        if (!(share >= kSmallestWindow)) {
            const SizeWindow w = size_window(p);
            fail(where_given({"particles.diameter_min", "particles.diameter_max", spread, "particles.diameter",
                              "particles.size_distribution"}),
                 "particles.diameter_min and particles.diameter_max leave the window [" + human(w.low) + ", " +
                     human(w.high) + "] m, which holds " + human(share) + " of the " + p.size_distribution +
                     " distribution (at least " + human(kSmallestWindow) + " needed)");
        }
    }

    void check_discrete() const {
        const ParticleSpec& p = c_.particles;
        const std::string at = where_given({"particles.fractions", "particles.diameters", "particles.size_distribution"});
        if (p.diameters.empty()) {
            fail(at, "particles.size_distribution = \"discrete\" needs particles.diameters (m) and "
                     "particles.fractions, one fraction per diameter");
        }
        if (p.fractions.size() != p.diameters.size()) {
            fail(at, "particles.fractions must have one value per diameter of particles.diameters (" +
                         std::to_string(p.diameters.size()) + "), got " + std::to_string(p.fractions.size()));
        }
        double sum = 0.0;
        for (const double f : p.fractions) sum += f;
        if (!(std::fabs(sum - 1.0) <= 1e-9)) {
            std::array<char, 32> text{};
            std::snprintf(text.data(), text.size(), "%.12g", sum);
            fail(at, "particles.fractions must sum to 1 (within 1e-9), got " + std::string(text.data()));
        }
    }

    void check_diameter_file() const {
        const ParticleSpec& p = c_.particles;
        if (p.diameter_file.empty()) {
            fail(where_given({"particles.size_distribution"}),
                 "particles.size_distribution = \"file\" needs particles.diameter_file (a CSV of diameters in m)");
        }
        try {
            read_diameter_file(diameter_file_path(c_));
        } catch (const Error& e) {
            fail(where_given({"particles.diameter_file"}),
                 "particles.diameter_file = " + toml_string(p.diameter_file) + ": " + e.what());
        }
    }

    std::string source_name_;
    Case c_;
    std::map<std::string, std::string> given_;  // "section.key" -> where it was set
};

// ---------------------------------------------------------------------------------------------------------
// Writing

// The value of p in c as TOML text.
std::string value_text(const Param& p, Case& c) {
    switch (p.kind) {
        case Kind::real:
            return format_real(std::get<RealRef>(p.field)(c));
        case Kind::optional_real: {
            const std::optional<double>& v = std::get<OptionalRealRef>(p.field)(c);
            return v ? format_real(*v) : "...";
        }
        case Kind::integer:
            return std::to_string(std::get<IntegerRef>(p.field)(c));
        case Kind::boolean:
            return std::get<BooleanRef>(p.field)(c) ? "true" : "false";
        case Kind::choice:
            if (const auto* e = std::get_if<NormalRef>(&p.field)) return toml_string(p.choices[std::size_t((*e)(c))]);
            return toml_string(std::get<TextRef>(p.field)(c));
        case Kind::text:
            return toml_string(std::get<TextRef>(p.field)(c));
        case Kind::real_list:
            return real_list_text(std::get<RealListRef>(p.field)(c));
        case Kind::seed: {
            const std::uint64_t s = std::get<SeedRef>(p.field)(c);
            const auto largest = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
            return s <= largest ? std::to_string(s) : toml_string(std::to_string(s));
        }
    }
    return "";
}

bool unset_in(const Param& p, Case& c) {
    if (p.is_unset != nullptr) return p.is_unset(c);
    return p.kind == Kind::optional_real && !std::get<OptionalRealRef>(p.field)(c).has_value();
}

std::string type_text(const Param& p) {
    switch (p.kind) {
        case Kind::real:
            return "real";
        case Kind::optional_real:
            return "real, optional";
        case Kind::integer:
            return "integer";
        case Kind::boolean:
            return "boolean";
        case Kind::choice:
            return "string, one of";
        case Kind::text:
            return "string";
        case Kind::real_list:
            return "array of reals";
        case Kind::seed:
            return "integer (64-bit)";
    }
    return "";
}

std::string allowed_text(const Param& p) {
    std::string s;
    switch (p.kind) {
        case Kind::boolean:
            s = "`true`, `false`";
            break;
        case Kind::choice:
            for (const std::string_view option : p.choices)
                s += (s.empty() ? "" : ", ") + std::string("`\"") + std::string(option) + "\"`";
            break;
        case Kind::text:
            s = "non-empty";
            break;
        case Kind::seed:
            s = "0 to 2^64-1";
            break;
        case Kind::real_list: {
            const std::string range = range_text(p.range);
            s = range.empty() ? "any" : "each " + range;
            break;
        }
        default: {
            const std::string range = range_text(p.range);
            s = range.empty() ? "any" : range;
        }
    }
    if (!p.rule.empty()) s += "; " + std::string(p.rule);
    return s;
}

std::string default_text(const Param& p) {
    Case defaults;
    if (unset_in(p, defaults)) return "unset: " + std::string(p.unset_doc);
    if (!p.default_doc.empty()) return std::string(p.default_doc);
    return "`" + value_text(p, defaults) + "`";
}

std::string markdown_cell(std::string_view s) {
    std::string out;
    for (const char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
}

}  // namespace

Case parse_case_string(std::string_view toml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
    CaseReader reader(source_name);
    reader.read_document(toml_text);
    for (const std::string& o : overrides) reader.apply_override(o);
    return reader.finish();
}

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError(path + ": cannot open the case file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw CaseError(path + ": cannot read the case file");
    return parse_case_string(text.str(), path, overrides);
}

std::string resolved_case_toml(const Case& c) {
    Case copy = c;  // the accessors take a mutable Case
    constexpr std::size_t comment_column = 40;
    std::string out = "# hotbed case " + toml_string(c.name) + ", resolved from " + c.source +
                      ": every parameter, defaults filled in (SI units).\n"
                      "# Reading this file gives back the same case. Reference: docs/case-reference.md\n";
    for (const SectionDoc& section : section_table) {
        out += "\n# " + std::string(section.title) + "\n[" + std::string(section.name) + "]\n";
        for (const Param& p : params()) {
            if (p.section != section.name) continue;
            const bool unset = unset_in(p, copy);
            std::string line = (unset ? "# " : "") + std::string(p.key) + " = " +
                               (unset ? std::string("...") : value_text(p, copy));
            line += std::string(line.size() < comment_column ? comment_column - line.size() : 2, ' ');
            line += "# " + (p.unit.empty() ? std::string() : std::string(p.unit) + "; ") + std::string(p.doc);
            if (unset) line += " (unset: " + std::string(p.unset_doc) + ")";
            out += line + "\n";
        }
    }
    return out;
}

std::string case_reference_markdown() {
    std::string out =
        "# Case-file reference\n\n"
        "<!-- Generated from the parameter table in src/hotbed/io/case_file.cpp by "
        "hotbed::case_reference_markdown(); do not edit.\n"
        "     Regenerate: HOTBED_REGENERATE_DOCS=1 build/release/hotbed_unit_tests "
        "--gtest_filter='CaseReference.*' -->\n\n"
        "A case file is TOML. Every key is optional: what is left out takes the default below (the paper's "
        "polypropylene case of Tables 1-2, Kaneko, Shiojima & Horio 1999). Units are SI. A real accepts an "
        "integer (`1` = `1.0`); an integer does not accept a real. Key names are the fields of "
        "`src/hotbed/core/case.hpp`.\n\n"
        "Overrides: `--set section.key=value` (repeatable, applied in order after the file) reads the value "
        "as "
        "a TOML value (`3`, `0.5`, `true`, `[1.0, 2.0]`, `\"porous\"`); text that is not a TOML value, and "
        "any value of a string key, is taken as a string, so `--set distributor.type=perforated` works. An "
        "override of `distributor.superficial_velocity` drops the file's `superficial_velocity_umf` and the "
        "other way round; likewise `profile` / `profile_umf` and `holes` / `hole_positions`.\n\n"
        "Errors name the file, line and column (or the `--set` text), the key as `section.key`, and what was "
        "expected with its range and unit. An unknown section or key is an error, with the closest known key "
        "suggested.\n\n"
        "The resolved case (every key, defaults filled in, unset optionals as comments) is "
        "`hotbed::resolved_case_toml`; reading it back gives the same case.\n";
    for (const SectionDoc& section : section_table) {
        out += "\n## [" + std::string(section.name) + "]: " + std::string(section.title) + "\n\n";
        if (!section.notes.empty()) out += std::string(section.notes) + "\n\n";
        out += "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
        for (const Param& p : params()) {
            if (p.section != section.name) continue;
            out += "| `" + std::string(p.key) + "` | " + type_text(p) + " | " +
                   (p.unit.empty() ? std::string("-") : markdown_cell(p.unit)) + " | " +
                   markdown_cell(default_text(p)) + " | " + markdown_cell(allowed_text(p)) + " | " +
                   markdown_cell(p.doc) + " |\n";
        }
    }
    return out;
}

}  // namespace hotbed
