#pragma once
// The Case: every parameter of a run, in SI units, as plain structs with documented defaults.
// Parsed from TOML by io/case_file (the physics never sees TOML). Defaults are the paper's
// polypropylene (PP) case of Tables 1-2 (Kaneko, Shiojima & Horio 1999) unless said otherwise.
#include <cstdint>
#include <optional>
#include <map>
#include <string>
#include <vector>

namespace hotbed {

struct BedSpec {
    double width = 0.154;    // m (x), Table 1
    double height = 0.3825;  // m (y), Table 1, 14,000 particles
    double depth = 0.0;      // m, slab depth; 0 = one (the largest) particle diameter (assumption 3)
    int dimension = 2;       // 2: the paper's bed one particle thick (x-y motion); 3: a slab of bed.depth
    // 3-D only: "box" (walls at x = 0, width and z = 0, depth) or "cylinder" (a vertical cylinder of
    // `diameter`, axis along y at x = z = D/2; width and depth are then its bounding box, D, filled in by the
    // case reader: the gas grid and the pictures cover [0, D] x [0, D])
    std::string shape = "box";
    std::optional<double> diameter{};  // m, the cylinder's inner diameter (bed.shape = "cylinder")
};

struct ParticleSpec {
    int count = 14000;                   // n_t, Table 1
    double diameter = 1.0e-3;            // d_p, m
    double density = 667.0;              // rho_p, kg/m^3 (PP)
    double restitution = 0.9;            // e, particle-particle
    double friction = 0.3;               // mu, particle-particle
    double spring_constant = 800.0;      // k, N/m (normal and tangential)
    double wall_restitution = 0.9;       // e against walls
    double wall_friction = 0.3;          // mu against walls
    double specific_heat = 1.67e3;       // c_p,p, J/kg/K
    double initial_temperature = 343.0;  // T_p,0, K
    double neighbour_skin = 0.25;        // Verlet skin of the neighbour list, in largest particle diameters
    // Each particle its own size (dem/size_distribution.hpp): "mono" (all `diameter`), "normal" (`diameter`
    // the mean, `diameter_std`), "lognormal" (`diameter` the median, `diameter_gsd`), "discrete"
    // (`diameters`, `fractions`) or "file" (`diameter_file`, a CSV of diameters in m).
    std::string size_distribution = "mono";
    double diameter_std = 0.0;              // m, normal: standard deviation
    double diameter_gsd = 1.0;              // lognormal: geometric standard deviation (>= 1)
    std::optional<double> diameter_min{};   // m, truncates normal and lognormal
    std::optional<double> diameter_max{};   // m, truncates normal and lognormal
    std::vector<double> diameters{};        // m, discrete: the sizes
    std::vector<double> fractions{};        // discrete: the share of each size (sum 1)
    std::string fraction_basis = "number";  // "number" or "mass": what the fractions / the pdf count
    std::string diameter_file{};            // file: CSV of diameters (m), relative to the case file
    double front_back_restitution = 0.9; // e against the front and back walls of a 3-D slab
    double front_back_friction = 0.0;    // mu against them (the paper's are frictionless, assumption 3)
};

struct GasSpec {
    bool enabled = true;                   // false = particles only (no gas phase, no drag, no buoyancy)
    double density = 74.84;                // rho_g, kg/m^3 (propylene at 343 K, 3.1 MPa)
    double viscosity = 1.0e-5;             // mu_g, Pa s
    double thermal_conductivity = 2.09e-2; // lambda_g, W/m/K
    double specific_heat = 1.67e3;         // c_p,g, J/kg/K
    double pressure = 3.1e6;               // p (= p_r of Eq. 5), Pa
    double inlet_temperature = 343.0;      // T_g,i, K
    double initial_temperature = 0.0;      // K; 0 = the inlet temperature
    std::string drag_law = "gidaspow";     // "gidaspow" (Ergun-consistent), "paper" (A.9-A.10 as printed)
                                           // or "beetstra" (Beetstra et al. 2007, per particle, polydisperse)
    int step_interval = 1;                 // solve the gas every n-th particle step
};

struct GridSpec {
    int nx = 41;   // fluid cells across, Table 1
    int ny = 105;  // fluid cells up, Table 1
    int nz = 1;    // fluid cells through the depth (bed.dimension = 3): 1 = the depth-averaged gas of a slab
};

struct DistributorSpec {
    std::string type = "porous";  // "none", "porous", "perforated", "profile"
    // Mean superficial velocity over the whole bottom, m/s; or, when set, a multiple of u_mf (Wen-Yu).
    double superficial_velocity = 0.0;
    std::optional<double> superficial_velocity_umf = 3.0;
    // perforated: hole centres (m from the left wall); empty = `holes` holes evenly spaced, half a pitch
    // from each wall. Each hole is `hole_width` wide (0 = one bottom cell) and the holes carry the same total
    // flow as a porous plate at the mean superficial velocity.
    int holes = 5;
    std::vector<double> hole_positions;
    double hole_width = 0.0;
    // profile: superficial velocity per bottom cell, m/s, or multiples of u_mf: nx values, or on a 2-D plate
    // (grid.nz > 1) nx nz values, index i + nx k (nx values are then the same through the depth).
    std::vector<double> profile;
    std::vector<double> profile_umf;
    // Blocked plate (a fouled distributor, any type): x ranges [x0, x1, x2, x3, ...], m, that pass no gas;
    // the flow they would have passed goes through the open part, each open cell in proportion to its own.
    std::vector<double> blocked;
    // A 2-D plate (grid.nz > 1; gas/distributor.hpp). perforated with round holes of hole_diameter (m; 0 =
    // the smaller of a bottom cell's dx and dz): at (hole_positions[n], hole_positions_z[n]), m from the walls
    // at x = 0 and z = 0, or filling the plate in a `pattern` ("square" or "triangular") of `pitch` (m).
    double hole_diameter = 0.0;
    std::vector<double> hole_positions_z;
    std::string pattern;  // "" = no pattern
    double pitch = 0.0;
    // Blocked rectangles [x0, x1, z0, z1, ...], m, through which no gas passes (any type; with `blocked`).
    std::vector<double> blocked_regions;
};

struct ReactionSpec {
    bool enabled = false;
    double rate_constant = 8.948e-6;         // k_p0, kg-polymer/s/Pa/kg-cat, Table 2
    double activation_energy = 10585.0;      // E, J/mol
    double heat_of_polymerization = 2.51e6;  // -dH_r, J/kg (Table 2 prints 2.51e3: read as kJ/kg)
    std::optional<double> catalyst_mass;     // w_c, kg per particle; unset = Eq. (6)
    double design_outlet_temperature = 345.0;  // T_g,o of Eq. (6), K
    double softening_temperature = 430.0;      // K (PP; 400 K for HDPE)
};

// Growing polymer particles (chem/growth.hpp, docs/growth.md): each particle its own catalyst, age and
// polymer; Eq. (5) per particle with a decaying activity; the size follows the polymer made.
struct GrowthSpec {
    bool enabled = false;
    double catalyst_density = 1500.0;  // rho_cat, kg/m^3
    double polymer_density = 950.0;    // rho_pol, kg/m^3
    double deactivation_rate = 0.0;    // k_d, 1/s: activity exp(-k_d age)
    double initial_age = 0.0;          // s, the age of every particle at t = 0
    double time_scale = 1.0;           // growth clock per real second (polymer, age, deactivation; not heat)
    // effectiveness factor of monomer diffusion: "none" or "thiele" (spherical Thiele modulus)
    std::string effectiveness = "none";
    double monomer_diffusivity = 1.0e-10;  // D_e in the particle, m^2/s ("thiele")
};

// Continuous operation (docs/growth.md; needs growth): fresh prepolymerized particles fed at a position and
// rate, product withdrawn through an outlet region at a rate or to hold the bed mass.
struct FeedSpec {
    bool enabled = false;
    double rate = 100.0;                 // fresh particles per second
    double diameter = 2.0e-4;            // m, the fed (prepolymerized) particle
    double catalyst_diameter = 5.0e-5;   // m, its catalyst grain: w_c = rho_cat pi d_c^3 / 6
    std::vector<double> position;        // m, [x, y] (a slab: [x, y, z]); empty = the bed's centre line at a tenth of its height
    double spread = 2.0e-3;              // m, radius of the disc about the position where a fresh particle may go
    std::optional<double> temperature;   // K; unset = gas.inlet_temperature
};

struct WithdrawalSpec {
    bool enabled = false;
    std::string mode = "bed_mass";       // "rate" (withdrawal.rate kg/s) or "bed_mass" (held at target_bed_mass)
    double rate = 1.0e-4;                // kg/s ("rate")
    std::optional<double> target_bed_mass;  // kg ("bed_mass"); unset = the bed's mass at t = 0
    double time_constant = 1.0;          // s, the bed mass approaches its target as exp(-t / time_constant)
    std::vector<double> region;          // m, [x0, y0, x1, y1]: the outlet; empty = the bottom fifth of the bed
};

// The population of a continuous reactor as the initial bed (dem/population.hpp; needs growth): each particle a
// catalyst grain of an age drawn from the residence-time distribution, grown by the growth law at the bed's
// temperature; its catalyst replaces reaction.catalyst_mass and Eq. (6).
struct PopulationSpec {
    bool enabled = false;
    double grain_diameter = 5.0e-5;    // m, the median catalyst grain
    double grain_gsd = 1.0;            // geometric standard deviation of the grains (lognormal); 1 = all equal
    std::string residence = "cstr";    // "cstr" (ages exponential of mean residence_time) or "fixed" (one age)
    double residence_time = 3600.0;    // tau, s
    double min_diameter = 0.0;         // m, the cut: smaller particles are left out (drawn again)
};

struct InitialSpec {
    double settle_time = 0.0;     // s of gas-free DEM settling before t = 0
    double lattice_spacing = 1.1;  // placement lattice pitch, in largest particle diameters (>= 1)
    double jitter = 0.04;          // random offset of each lattice site, in largest particle diameters
};

struct TimeSpec {
    std::optional<double> step;   // dt, s; unset = Eq. (8) times step_fraction
    double step_fraction = 0.494;  // Table 1's step is 0.494 of Eq. (8)
    double end = 1.0;              // s of simulated time
    int energy_interval = 10;      // advance the energy balances every n-th particle step (exact exponential
                                   // integrator for the particles; the gas step checks its CFL number)
};

struct OutputSpec {
    double interval = 0.01;            // s between time-series rows
    double snapshot_interval = 0.0;    // s between snapshots (VTK/PNG); 0 = none
    double progress_interval = 1.0;    // wall seconds between progress lines
    double average_start = 0.5;        // s: time averages (voidage histogram, profiles, solid velocity) from here
    bool vtk = true;                   // VTK snapshots (ParaView) at each snapshot
    bool pictures = true;              // PNG pictures at each snapshot
    double slice_height = 0.0;         // m: the 3-D gas's horizontal (x-z) slice pictures; 0 = half the packed bed
    double checkpoint_interval = 0.0;  // s between checkpoints (DIR/checkpoints/); 0 = none
    int checkpoints_kept = 3;          // newest checkpoints kept
};

struct MixingSpec {
    bool enabled = true;
    double tracer_height = 0.03642;  // m: particles below it at start_time are tracers (ten fluid cells)
    double start_time = 0.0;         // s: when tracers are tagged
    int columns = 20;                // sampling cells across (Section 4.4: 20 x 52)
    int rows = 52;                   // sampling cells up
    int min_count = 10;              // a sampling cell counts when it holds more than this many particles
};

// The contact model's parts (dem/contact_model.hpp). The linear part's stiffness, the restitutions and the
// friction coefficients are particles.spring_constant, restitution, wall_restitution, friction and
// wall_friction (the paper's keys), for every normal part.
// The normal laws, in the order of the list of laws (dem/contact_model.hpp, NormalLaws): the case reader
// turns contact.normal's name into this once; everything else reads it or asks the law.
enum class NormalModel { linear, hertz, jkr };

struct ContactSpec {
    NormalModel normal = NormalModel::linear;  // linear (Eq. A.5), hertz (Mindlin's tangential), jkr (cohesive)
    double youngs_modulus = 0.0;        // E, Pa (hertz, jkr; required there)
    double poisson_ratio = 0.3;         // nu (hertz, jkr)
    double impact_velocity = 1.0;       // m/s: the Hertz contact time for the time step and validate
    double surface_energy = 0.0;        // gamma, J/m^2 per surface (jkr; required there): w = 2 gamma
    double rolling_friction = 0.0;      // mu_r particle-particle; 0 = no rolling resistance
    double wall_rolling_friction = 0.0; // mu_r particle-wall
};

// Sintering of softened particles (dem/sintering.hpp, issue 15): necks grow by Frenkel's viscous sintering
// in enduring contacts above reaction.softening_temperature and bond the pair until pulled or sheared
// beyond the bridge's strength. Defaults: a polyethylene melt (order of magnitude).
struct SinteringSpec {
    bool enabled = false;
    double reference_viscosity = 1.0e5;    // eta_ref, Pa s, melt viscosity at reference_temperature
    double reference_temperature = 450.0;  // T_ref, K (>= reaction.softening_temperature)
    double activation_energy = 4.0e4;      // E, J/mol: eta = eta_ref exp(E/R (1/T - 1/T_ref))
    double surface_tension = 0.03;         // gamma, N/m
    double bridge_strength = 1.0e6;        // sigma_b, Pa: a bond holds up to sigma_b pi x^2
    double bridge_length = 0.05;           // the largest gap a bond holds over, in largest particle diameters
    double neck_cap = 0.3;                 // x/a where the neck stops growing (Frenkel's range)
    // Defluidization (analysis/defluidization.hpp; watched in every run with gas, sintering on or off):
    // the pressure drop below this fraction of the buoyant weight for defluidization_time, or an
    // agglomerate spanning the bed's width, either for defluidization_time
    double defluidization_fraction = 0.9;
    double defluidization_time = 0.5;      // s
};

// Heat through contacts and walls (dem/contact_heat.hpp; the paper neglects both, assumptions 9 and 13).
// Off by default: the paper's cases run as before.
struct HeatSpec {
    bool contact_conduction = false;   // conduction through each particle-particle and particle-wall contact
    bool gas_lens = false;             // conduction through the gas lens of near or touching pairs (Rong & Horio)
    std::string walls = "adiabatic";   // "adiabatic", "fixed" or "cooled": all walls (side walls, plate, front/back)
    std::string side_walls = "";       // the same choice for the side walls alone; "" = heat.walls
    std::string plate = "";            // for the distributor plate alone; "" = heat.walls
    std::string front_back = "";       // for the front and back walls alone; "" = heat.walls
    double conductivity = 0.2;         // k_p of the particles, W/m/K (PP about 0.2, HDPE about 0.45)
    double wall_conductivity = 16.0;   // k_w of the walls, W/m/K (stainless steel)
    double youngs_modulus = 1.5e9;     // E of the real particle material, Pa (PP about 1.5 GPa), for the contact
                                       // radius (not the simulated spring: particles.spring_constant)
    double poisson_ratio = 0.4;        // nu of the particle material
    double wall_youngs_modulus = 2.0e11;  // E of the wall material, Pa (steel)
    double wall_poisson_ratio = 0.3;      // nu of the wall material
    std::optional<double> contact_radius{};  // m: every contact's radius held at this (tests); unset = from the contact
    std::optional<double> wall_temperature{};     // K, "fixed" walls; unset = the inlet gas temperature
    std::optional<double> coolant_temperature{};  // K, "cooled" walls; unset = the inlet gas temperature
    std::optional<double> coolant_coefficient{};  // W/m^2/K, wall surface to coolant ("cooled": required)
    double gas_wall_coefficient = 0.0;  // h_gw, W/m^2/K, gas to the wall surface (0 = no gas-wall convection)
    double lens_thickness = 0.2;        // the gas lens reaches (1 + this) R from a particle's centre (MFiX's FLPC)
    double min_gap = 1.0e-5;            // m, the smallest gap the lens conducts across (Rong & Horio's cut-off)
    int step_interval = 10;             // conduction every n-th particle step, over n steps' time (1 = every step)
};

struct RandomSpec {
    std::uint64_t seed = 1;
};

struct Case {
    std::string name = "case";      // for titles; defaults to the file's stem
    std::string source = "<defaults>";  // the file it came from
    // "section.key" -> where the case file or an override set it ("file:line:column", "file: --set text"),
    // for the messages of the physics checks (setup/case_checks.cpp); keys left at their default are absent.
    std::map<std::string, std::string> given;
    BedSpec bed;
    ParticleSpec particles;
    GasSpec gas;
    GridSpec grid;
    DistributorSpec distributor;
    ReactionSpec reaction;
    GrowthSpec growth;
    FeedSpec feed;
    WithdrawalSpec withdrawal;
    PopulationSpec population;
    InitialSpec initial;
    TimeSpec time;
    OutputSpec output;
    MixingSpec mixing;
    ContactSpec contact;
    SinteringSpec sintering;
    HeatSpec heat;
    RandomSpec random;
};

// Where the case file set a key (file:line:column), or the file: the place a refusal names.
inline std::string where_key(const Case& c, const std::string& key) {
    const auto at = c.given.find(key);
    return at != c.given.end() ? at->second : c.source;
}

}  // namespace hotbed
