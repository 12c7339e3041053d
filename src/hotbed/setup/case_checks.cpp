#include "hotbed/setup/case_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/dem/size_distribution.hpp"
#include "hotbed/setup/time_step.hpp"

namespace hotbed {

namespace {
constexpr double kManySteps = 1e9;  // a run of more time steps is warned about

// ---------------------------------------------------------------------------------------------------------
// The gas-particle coupling's checks (issue 12): what would run but give nonsense.

// Where the first given one of `keys` was set ("file:line:column", or "file: --set text"), else the case file.
std::string where_set(const Case& c, std::initializer_list<std::string_view> keys) {
    for (const std::string_view key : keys) {
        const auto it = c.given.find(std::string(key));
        if (it != c.given.end()) return it->second;
    }
    return c.source;
}

// The contact model's parts: a coefficient of a law that is not chosen is named (never silently ignored):
// every key of the other laws of NormalLaws that the chosen one does not read, set to other than its default.
void check_contact_parts(const Case& c, std::vector<std::string>& warnings) {
    const Case defaults;
    std::vector<std::string_view> read;  // the chosen law's keys
    with_normal_law(c.contact.normal, [&]<class Law>() {
        for (const NormalLawKey& k : Law::kKeys) read.push_back(k.key);
    });
    std::vector<std::pair<const NormalLawKey*, std::string>> others;  // a key and the laws it belongs to
    auto collect = [&]<class Law>() {
        for (const NormalLawKey& k : Law::kKeys) {
            if (std::find(read.begin(), read.end(), k.key) != read.end()) continue;
            auto it = std::find_if(others.begin(), others.end(), [&](const auto& o) { return o.first->key == k.key; });
            if (it == others.end()) others.push_back({&k, fmt::format("\"{}\"", Law::kName)});
            else it->second += fmt::format(", \"{}\"", Law::kName);
        }
    };
    [&]<class... Laws>(NormalLawList<Laws...>) { (collect.template operator()<Laws>(), ...); }(NormalLaws{});
    for (const auto& [k, owners] : others)
        if (k->value(c) != k->value(defaults))
            warnings.push_back(fmt::format("{} is set but contact.normal = \"{}\" (it belongs to {}): it is not used",
                                           k->key, normal_law_name(c.contact.normal), owners));
}

void check_coupling_physics(const Case& c) {
    const double d_max = largest_diameter(c);
    // A 2-D bed is one layer of particles (assumption 3): a voidage depth below the largest diameter gives
    // cells with more solid than volume (a negative voidage, clamped), and a pressure drop of the wrong sign;
    // a 3-D slab thinner than a particle cannot hold it.
    if (c.bed.depth > 0 && c.bed.depth < d_max)
        throw Error(fmt::format("{}: bed.depth = {} m is thinner than the largest particle ({} m): the {} must be "
                                "at least one particle deep (0 = one diameter)",
                                where_set(c, {"bed.depth"}), c.bed.depth, d_max,
                                c.bed.dimension == 3 ? "slab" : "voidage depth"));
    // A bed needs particles denser than the gas: else the gas carries them with no pressure drop to speak of
    // (and the hydrostatic start of the gas phase has no bed weight to carry).
    if (c.gas.enabled && !(c.gas.density < c.particles.density))
        throw Error(fmt::format("{}: gas.density = {} kg/m^3 is not below particles.density = {} kg/m^3: particles "
                                "lighter than the gas do not form a bed",
                                where_set(c, {"gas.density", "particles.density"}), c.gas.density,
                                c.particles.density));
}

// Heat through contacts and walls (dem/contact_heat.hpp).
void check_heat(const Case& c, std::vector<std::string>& warnings) {
    const HeatSpec& h = c.heat;
    auto kind = [&](const std::string& own) { return own.empty() ? h.walls : own; };
    const bool cooled = kind(h.side_walls) == "cooled" || kind(h.plate) == "cooled" || kind(h.front_back) == "cooled";
    if (cooled && !h.coolant_coefficient)
        throw Error(fmt::format("{}: heat.walls, heat.side_walls, heat.plate or heat.front_back makes a wall \"cooled\" "
                                "but heat.coolant_coefficient (W/m^2/K, wall to coolant) is not given",
                                where_set(c, {"heat.walls", "heat.side_walls", "heat.plate", "heat.front_back"})));
    // A cylinder's round wall is the side walls' jacket (heat.side_walls, or heat.walls): "fixed" conducts to
    // it; "cooled" would need the jacket's area (pi D H) and the gas side's convection to it, not in yet.
    if (c.bed.shape == "cylinder") {
        if (kind(h.side_walls) == "cooled")
            throw Error(fmt::format("{}: heat.side_walls (or heat.walls) = \"cooled\" with bed.shape = \"cylinder\": "
                                    "a cylinder's wall (its jacket) can be \"fixed\" or \"adiabatic\", not yet "
                                    "\"cooled\"", where_set(c, {"heat.side_walls", "heat.walls", "bed.shape"})));
        if (!h.front_back.empty() && h.front_back != "adiabatic")
            throw Error(fmt::format("{}: heat.front_back = \"{}\" with bed.shape = \"cylinder\": a cylinder has no "
                                    "front and back walls (its round wall is heat.side_walls)",
                                    where_set(c, {"heat.front_back"}), h.front_back));
    }
    if (h.gas_lens && c.particles.neighbour_skin < h.lens_thickness)
        throw Error(fmt::format("{}: heat.gas_lens needs particles.neighbour_skin ({} diameters) at least "
                                "heat.lens_thickness ({}): the neighbour list must hold every pair whose lenses meet",
                                where_set(c, {"heat.lens_thickness", "particles.neighbour_skin", "heat.gas_lens"}),
                                c.particles.neighbour_skin, h.lens_thickness));
    const bool exchange = kind(h.side_walls) != "adiabatic" || kind(h.plate) != "adiabatic" ||
                          kind(h.front_back) != "adiabatic";
    if (h.gas_wall_coefficient > 0 && (!exchange || !c.gas.enabled))
        warnings.push_back("heat.gas_wall_coefficient is set but no wall exchanges heat with the gas (adiabatic "
                           "walls or no gas phase): it is not used");
    if (h.coolant_coefficient && !cooled)
        warnings.push_back("heat.coolant_coefficient is set but no wall is \"cooled\": it is not used");
    if (c.given.count("heat.step_interval") && !h.contact_conduction && !h.gas_lens)
        warnings.push_back("heat.step_interval is set but neither heat.contact_conduction nor heat.gas_lens is on: "
                           "it is not used");
}

// The feed disc (feed.position, feed.spread): each fed particle tries a few places drawn uniformly in the disc
// and waits when none is free and inside the bed. A disc mostly outside the bed delivers a fraction of
// feed.rate (a 10 m spread over a 15 cm bed: 2e-4 of it), so the share of the disc inside the bed (the
// centres' box [r, W - r] x [r, H - r]) is integrated over x, chord by chord: under a tenth is said (the
// reader keeps feed.position inside the bed, so some of the disc always is).
void check_feed_disc(const Case& c, std::vector<std::string>& warnings) {
    if (!c.feed.enabled || !c.growth.enabled) return;
    const double r = 0.5 * c.feed.diameter, s = c.feed.spread;
    const double x0 = c.feed.position.empty() ? 0.5 * c.bed.width : c.feed.position[0];
    const double y0 = c.feed.position.size() < 2 ? 0.1 * c.bed.height : c.feed.position[1];
    const double x_lo = r, x_hi = c.bed.width - r, y_lo = r, y_hi = c.bed.height - r;
    double share = 0.0;
    if (s > 0.0) {
        const double a = std::max(x_lo, x0 - s), b = std::min(x_hi, x0 + s);
        constexpr int kChords = 512;
        double inside = 0.0;
        for (int i = 0; i < kChords && a < b; ++i) {
            const double x = a + (i + 0.5) * (b - a) / kChords;
            const double half = std::sqrt(std::max(0.0, s * s - (x - x0) * (x - x0)));
            inside += std::max(0.0, std::min(y_hi, y0 + half) - std::max(y_lo, y0 - half));
        }
        share = a < b ? inside * (b - a) / kChords / (kPi * s * s) : 0.0;
    } else {
        share = x0 >= x_lo && x0 <= x_hi && y0 >= y_lo && y0 <= y_hi ? 1.0 : 0.0;
    }
    const std::string where = where_set(c, {"feed.spread", "feed.position"});
    if (share < 0.1)
        warnings.push_back(fmt::format("{}: only {:.3g} % of the feed disc (feed.spread = {} m) lies inside the bed: "
                                       "most places it draws are outside, and the feed delivers far less than "
                                       "feed.rate; lower feed.spread",
                                       where, 100.0 * share, s));
}

// A fixed or cooled wall that nothing reaches does nothing (issue 30): the particles reach the side walls and
// the plate through contact conduction or the gas lens (the front and back walls too in a 3-D slab: a 2-D
// bed's particles have no z), the gas reaches every wall through heat.gas_wall_coefficient. Refused when no
// such wall is reached (the setting would change nothing), a warning when only some are.
void check_wall_paths(const Case& c, std::vector<std::string>& warnings) {
    const HeatSpec& h = c.heat;
    const bool by_particles = h.contact_conduction || h.gas_lens;
    const bool by_gas = c.gas.enabled && h.gas_wall_coefficient > 0;
    const bool slab = c.bed.dimension == 3;
    struct Group {
        const char* name;
        const std::string* own;
        const char* key;
        bool reached;
    };
    const Group groups[] = {{"the side walls", &h.side_walls, "heat.side_walls", by_particles || by_gas},
                            {"the plate", &h.plate, "heat.plate", by_particles || by_gas},
                            {"the front and back walls", &h.front_back, "heat.front_back",
                             (by_particles && slab) || by_gas}};
    std::string idle, where;
    int exchanging = 0, unreached = 0;
    bool front_back_2d = false;
    for (const Group& g : groups) {
        const std::string& kind = g.own->empty() ? h.walls : *g.own;
        if (kind == "adiabatic") continue;
        ++exchanging;
        if (g.reached) continue;
        idle += fmt::format("{}{} (\"{}\")", unreached++ ? ", " : "", g.name, kind);
        if (where.empty()) where = where_set(c, {g.key, "heat.walls"});
        front_back_2d = front_back_2d || (g.own == &h.front_back && by_particles);
    }
    if (!unreached) return;
    std::string fix = fmt::format("turn on heat.contact_conduction or heat.gas_lens (the particles' heat to the "
                                  "side walls and the plate{}), or set heat.gas_wall_coefficient > 0 (W/m^2/K, "
                                  "the gas's to every wall{})",
                                  slab ? " and, in this 3-D slab, the front and back walls" : "",
                                  c.gas.enabled ? "" : "; needs gas.enabled = true");
    if (front_back_2d)
        fix = "in a 2-D bed the particles never touch the front and back walls: only "
              "heat.gas_wall_coefficient > 0 (W/m^2/K, with the gas phase) reaches them";
    if (unreached == exchanging)
        throw Error(fmt::format("{}: nothing carries heat to {} (the run would be the same as with adiabatic "
                                "walls): {}",
                                where, idle, fix));
    warnings.push_back(
        fmt::format("{}: {} exchange heat with nothing and stay adiabatic: {}", where, idle, fix));
}

// x to three significant digits, rounded down (or up): a printed limit that is itself within the limit.
double three_digits(double x, bool down) {
    if (!(x > 0) || !std::isfinite(x)) return x;
    const double unit = std::pow(10.0, std::floor(std::log10(x)) - 2.0);
    return (down ? std::floor(x / unit * (1 + 1e-12)) : std::ceil(x / unit * (1 - 1e-12))) * unit;
}

// The most neighbours a rigid sphere (a disc in 2-D) of radius r can have within a surface gap g, each of
// radius r or more (a larger one holds a sphere of radius r on the same side, nearer): their centres (of
// the radius-r spheres) lie 2r to b = 2r + g from its centre and 2r from each other; two centres at angle theta
// are at most sqrt(g^2 + 4 b^2 sin^2(theta/2)) apart, so any two are at least 2 alpha apart, sin alpha =
// sqrt(4r^2 - g^2) / (2b), and most_around (dem/contact_model.hpp) counts them;
// and never more than the spheres of radius r that fit beside it in one of radius 3r + g. Touching (g = 0):
// 6 and 14 (the kissing numbers are 6 and 12).
int most_neighbours(int dimension, double gap_over_radius) {
    const double g = gap_over_radius;
    double bound = dimension == 3 ? (3 + g) * (3 + g) * (3 + g) - 1 : (3 + g) * (3 + g) - 1;
    if (g < 2.0) bound = std::min(bound, most_around(dimension, std::sqrt(4.0 - g * g) / (2.0 * (2.0 + g))));
    return int(std::floor(bound + 1e-9));
}

// The explicit heat steps' limits (issue 30). Contact conduction and the gas lens advance each particle by
// T += dt_heat sum H (T_o - T) / (m c_p,p) (dem/contact_heat.cpp), the gas-wall exchange each gas cell by
// T += dt_energy h A (T_s - T) / (rho c eps V), held over the energy interval
// (GasEnergyPart::wall_convection, parts/gas_energy_part.cpp).
// Forward Euler keeps a temperature between those it exchanges with (no overshoot, no growing oscillation)
// while dt sum H / C <= 1 for every body; beyond 2 the error grows each step. So each is refused above 1, for
// the worst body the case allows (docs/physics.md, "Stability of the explicit heat steps").
void check_heat_stability(const Case& c, double dt) {
    const HeatSpec& h = c.heat;
    auto kind = [&](const std::string& own) { return own.empty() ? h.walls : own; };
    const bool side = kind(h.side_walls) != "adiabatic", plate = kind(h.plate) != "adiabatic",
               front_back = kind(h.front_back) != "adiabatic";
    const int dim = c.bed.dimension == 3 ? 3 : 2;
    if (h.contact_conduction || h.gas_lens) {
        // The smallest particle is the worst: its heat capacity falls as r^3, its conductances as r or r^2.
        // A contact's radius is at most the smaller sphere's (or heat.contact_radius): H <= 4 a k1 k2 / (k1 + k2);
        // the lens never conducts across less than heat.min_gap S over r_out <= R*, H <= pi k_g R*^2 / S, and
        // reaches pairs 2 (1 + f) R* - r_i - r_j apart (R* = 2 r_i r_j / (r_i + r_j)), walls f R away.
        const double r = 0.5 * smallest_diameter(c), r_max = 0.5 * largest_diameter(c);
        const double capacity = smallest_particle_mass(c) * c.particles.specific_heat;  // J/K
        const double dt_heat = dt * h.step_interval;
        const double a = h.contact_radius.value_or(r);
        const double f = h.lens_thickness, s = h.min_gap, kg = c.gas.thermal_conductivity;
        const int side_walls = c.bed.width < 2.0 * (1.0 + f) * 2.0 * r ? 2 : 1;
        const int walls = (side ? side_walls : 0) + (plate ? 1 : 0) + (dim == 3 && front_back ? 1 : 0);
        const int contacts = most_neighbours(dim, 0.0);
        // the lens's widest gap: at r_j = r (2 sqrt(1 + f) - 1), where d/dr_j of 2 (1 + f) R* - r - r_j is 0
        const double r_j = std::clamp(r * (2.0 * std::sqrt(1.0 + f) - 1.0), r, r_max);
        const double lens_gap = 4.0 * (1.0 + f) * r * r_j / (r + r_j) - r - r_j;
        const int lens_pairs = most_neighbours(dim, std::max(lens_gap, 0.0) / r);
        const double r_lens = 2.0 * r * r_max / (r + r_max);
        auto conduction_rate = [&](double kp) {  // 1/s: sum H / C over the contacts and walls
            if (!h.contact_conduction) return 0.0;
            return (contacts * 4.0 * a * kp * kp / (kp + kp) + walls * 4.0 * a * kp * h.wall_conductivity /
                                                                   (kp + h.wall_conductivity)) / capacity;
        };
        const double lens_rate =
            h.gas_lens ? kPi * kg * (lens_pairs * r_lens * r_lens + walls * r * r) / s / capacity : 0.0;
        const double n_cond = dt_heat * conduction_rate(h.conductivity), n_lens = dt_heat * lens_rate;
        const double number = n_cond + n_lens;
        if (!(number <= 1.0)) {
            std::string largest;
            if (h.contact_conduction && n_cond >= n_lens && n_lens < 1.0) {
                double lo = 0.0, hi = h.conductivity;  // the conduction part grows with k_p: bisect
                for (int k = 0; k < 200; ++k) {
                    const double mid = 0.5 * (lo + hi);
                    (dt_heat * conduction_rate(mid) + n_lens <= 1.0 ? lo : hi) = mid;
                }
                largest = fmt::format("the largest stable heat.conductivity is {:.3g} W/m/K",
                                      three_digits(lo, true));
            } else if (h.gas_lens && n_cond < 1.0) {
                const double room = 1.0 - n_cond;  // the lens part is k_g / S times a constant
                largest = fmt::format("the largest stable gas.thermal_conductivity is {:.3g} W/m/K, or the "
                                      "smallest stable heat.min_gap {:.3g} m",
                                      three_digits(kg * room / n_lens, true),
                                      three_digits(s * n_lens / room, false));
            } else {
                largest = "no value of heat.conductivity alone makes it stable";
            }
            const int interval = int(std::floor(h.step_interval / number));
            throw Error(fmt::format(
                "{}: the explicit conduction step is unstable: a particle of {:.4g} m ({:.4g} J/K) may have "
                "{} contacts{} and {} conducting walls, up to dt sum H / (m c_p,p) = {:.4g} > 1 over the "
                "conduction step {:.4g} s (heat.step_interval = {}); {}, {}",
                where_set(c, {"heat.conductivity", "heat.contact_conduction", "heat.gas_lens", "heat.min_gap",
                              "gas.thermal_conductivity", "heat.step_interval"}),
                2.0 * r, capacity, h.contact_conduction ? contacts : 0,
                h.gas_lens ? fmt::format(", {} gas-lens neighbours", lens_pairs) : "", walls, number, dt_heat,
                h.step_interval, largest,
                interval >= 1 ? fmt::format("or heat.step_interval = {} or less", interval)
                              : std::string("and even heat.step_interval = 1 is unstable: lower time.step")));
        }
    }
    if (c.gas.enabled && h.gas_wall_coefficient > 0) {
        // The corner cell of the bottom row is the worst: its side wall (both when the grid is one column
        // wide), the plate, and in a 2-D bed the front and back at every cell; its gas at the voidage's floor.
        const double dx = c.bed.width / c.grid.nx, dy = c.bed.height / c.grid.ny, depth = slab_depth(c);
        const double area = (side ? (c.grid.nx == 1 ? 2.0 : 1.0) * dy * depth : 0.0) +
                            (plate ? dx * depth : 0.0) + (front_back ? 2.0 * dx * dy : 0.0);  // m^2
        const double eps_min = CouplingProperties{}.min_voidage;
        const double capacity = c.gas.density * c.gas.specific_heat * eps_min * dx * dy * depth;  // J/K
        const double dt_energy = dt * c.time.energy_interval;
        const double number = dt_energy * h.gas_wall_coefficient * area / capacity;
        if (area > 0 && !(number <= 1.0))
            throw Error(fmt::format(
                "{}: heat.gas_wall_coefficient = {} W/m^2/K makes the explicit gas-wall exchange unstable: the "
                "gas of a corner cell ({:.4g} J/K at the voidage floor {}) exchanges h A = {:.4g} W/K with its "
                "walls over the energy step {:.4g} s (time.energy_interval = {}), dt h A / (rho c eps V) = "
                "{:.4g} > 1; the largest stable heat.gas_wall_coefficient is {:.3g} W/m^2/K",
                where_set(c, {"heat.gas_wall_coefficient"}), h.gas_wall_coefficient, capacity, eps_min,
                h.gas_wall_coefficient * area, dt_energy, c.time.energy_interval, number,
                three_digits(capacity / (dt_energy * area), true)));
    }
}

}  // namespace

// Before any check that draws the particles' sizes (one value per particle): a count whose particles cannot
// fit the bed even at the smallest diameter the distribution allows is refused at once (a case of 2^31
// particles would otherwise draw 17 GB of diameters to be refused later). Only where that bound is known
// without drawing (mono, discrete, normal, a given diameter_min); a necessary condition, never stricter than
// the placement.
void check_count_fits(const Case& c) {
    const ParticleSpec& p = c.particles;
    double d_lo = 0.0;
    if (p.size_distribution == "mono") d_lo = p.diameter;
    else if (p.diameter_min) d_lo = *p.diameter_min;
    else if (p.size_distribution == "discrete" && !p.diameters.empty())
        d_lo = *std::min_element(p.diameters.begin(), p.diameters.end());
    else if (p.size_distribution == "normal") d_lo = p.diameter - 4.0 * p.diameter_std;
    if (!(d_lo > 0.0) || !(c.bed.width > 0.0) || !(c.bed.height > 0.0)) return;
    const bool slab = c.bed.dimension == 3 && c.bed.depth > 0.0;
    const double room = slab ? c.bed.width * c.bed.height * c.bed.depth : c.bed.width * c.bed.height;
    const double least = slab ? kPi * d_lo * d_lo * d_lo / 6.0 : kPi * d_lo * d_lo / 4.0;  // each particle's
    if (double(p.count) * least > room)
        throw Error(fmt::format("{}: particles.count = {} particles of at least {} m do not fit in the bed: their "
                                "own {} is at least {:.4g} {}, the bed's is {:.4g} {}",
                                where_set(c, {"particles.count"}), p.count, d_lo, slab ? "volume" : "area",
                                double(p.count) * least, slab ? "m^3" : "m^2", room, slab ? "m^3" : "m^2"));
}

void check_contact_law(const Case& c) {
    with_normal_law(c.contact.normal, [&]<class Law>() {
        for (const NormalLawKey& k : Law::kKeys)
            if (k.required && !(k.value(c) > 0))
                throw Error(fmt::format("{}: contact.normal = \"{}\" needs {} > 0{} (got {})",
                                        where_set(c, {k.key, "contact.normal"}), Law::kName, k.key,
                                        k.unit.empty() ? "" : fmt::format(" {}", k.unit), k.value(c)));
        if constexpr (Law::kHistory) {
            // a contact that has touched holds until its surfaces are hold_distance apart (JKR: -delta_c, largest
            // for the largest pair): the neighbour list must keep it (pairs closer than r_i + r_j + skin)
            const double d_max = largest_diameter(c), skin = c.particles.neighbour_skin * d_max;
            const double reach = Law::hold_distance(c, 0.25 * d_max);
            if (!(reach < skin))
                throw Error(fmt::format(
                    "{}: contact.normal = \"{}\" holds a contact until its surfaces are {:.4g} m apart (the largest "
                    "pair's separation, from contact.surface_energy and contact.youngs_modulus), beyond the "
                    "neighbour skin of {:.4g} m (particles.neighbour_skin = {} largest diameters): raise "
                    "particles.neighbour_skin or lower contact.surface_energy",
                    where_set(c, {"contact.surface_energy", "contact.youngs_modulus", "particles.neighbour_skin"}),
                    Law::kName, reach, skin, c.particles.neighbour_skin));
        }
    });
}

// grid.nz > 1, the gas resolved through the depth (issue 27): only a 3-D bed has a depth to resolve, and only
// a gas phase uses the grid.
namespace {
void check_gas_depth(const Case& c) {
    if (c.bed.shape == "cylinder" && c.gas.enabled && c.grid.nz == 1)
        throw Error(fmt::format("{}: a cylinder's gas needs cells through the depth (its circle is cut into the 3-D "
                                "grid's cells), but grid.nz = 1 averages the gas over the whole depth: set grid.nz "
                                "to 2 or more (cells at least one particle diameter deep)",
                                where_set(c, {"grid.nz", "bed.shape"})));
    if (c.bed.shape == "cylinder" && c.gas.enabled && c.heat.gas_wall_coefficient > 0.0)
        throw Error(fmt::format("{}: heat.gas_wall_coefficient = {} W/m^2/K: the gas's convection to a cylinder's "
                                "round wall (the jacket's gas side, through the cut cells) is not built yet; set it to "
                                "0 (the particles' contacts still conduct to a fixed wall)",
                                where_set(c, {"heat.gas_wall_coefficient", "bed.shape"}), c.heat.gas_wall_coefficient));
    if (c.grid.nz == 1) return;
    if (c.bed.dimension != 3)
        throw Error(fmt::format("{}: grid.nz = {} resolves the gas through the depth, but bed.dimension = {} has "
                                "none (its particles move in x and y only): set bed.dimension = 3 or grid.nz = 1",
                                where_set(c, {"grid.nz", "bed.dimension"}), c.grid.nz, c.bed.dimension));
    if (!c.gas.enabled)
        throw Error(fmt::format("{}: grid.nz = {} but gas.enabled = false: there is no gas to resolve; set "
                                "grid.nz = 1 or gas.enabled = true",
                                where_set(c, {"grid.nz", "gas.enabled"}), c.grid.nz));
}
}  // namespace

std::vector<std::string> check_case_physics(const Case& c) {
    check_count_fits(c);
    std::vector<std::string> warnings;
    check_contact_law(c);
    check_contact_parts(c, warnings);
    check_heat(c, warnings);
    check_feed_disc(c, warnings);
    if (!c.distributor.blocked.empty() && (c.distributor.type == "none" || !c.gas.enabled))
        warnings.push_back("distributor.blocked is set but no gas enters the bed (distributor.type = \"none\" or "
                           "gas.enabled = false): there is nothing to block");
    check_wall_paths(c, warnings);
    check_gas_depth(c);
    if (c.bed.dimension != 3) {
        const ParticleSpec defaults;
        for (auto [given, key] : {std::pair{c.particles.front_back_friction != defaults.front_back_friction,
                                            "particles.front_back_friction"},
                                  std::pair{c.particles.front_back_restitution != defaults.front_back_restitution,
                                            "particles.front_back_restitution"}})
            if (given) warnings.push_back(fmt::format("{} is set but bed.dimension = 2 has no front and back walls: "
                                                      "it is not used", key));
    }
    for (const std::string& key : unused_size_keys(c.particles))
        warnings.push_back(fmt::format("{} is set but particles.size_distribution = \"{}\" does not use it (ignored)",
                                       key, c.particles.size_distribution));
    if (c.particles.diameter <= 0)
        throw Error(fmt::format("{}: particles.diameter must be > 0 m (got {})", c.source, c.particles.diameter));
    // Lengths against the largest particle, the time step and the contact against the smallest.
    const double d = largest_diameter(c), d_min = smallest_diameter(c);
    const std::string sizes = c.particles.size_distribution == "mono" ? "a particle" : "the largest particle";
    if (c.bed.width <= d || c.bed.height <= d)
        throw Error(fmt::format("{}: the bed ({} x {} m) must be larger than {} ({} m)", c.source, c.bed.width,
                                c.bed.height, sizes, d));
    check_coupling_physics(c);
    // The gas lens's cut-off is a gap far below a particle (a roughness, the gas's mean free path): at a
    // tenth of a diameter the lens is already flat over most of its area (its widest gap between touching
    // spheres, at the rim of a lens of thickness 0.2, is a quarter diameter), and beyond it the cut-off
    // decides the conductance alone.
    if (c.heat.gas_lens && !(c.heat.min_gap <= 0.1 * d_min))
        throw Error(
            fmt::format("{}: heat.min_gap = {} m must be <= 0.1 x the smallest particle diameter ({} m): the "
                        "gas lens's cut-off is a gap far below a particle (a roughness or the gas's mean "
                        "free path, micrometres)",
                        where_set(c, {"heat.min_gap"}), c.heat.min_gap, d_min));
    const LatticeFit lattice = fit_lattice(c);  // throws if the particles do not fit
    // The degree of mixing (Eqs. 9-12) needs tracers and others: with every placed particle below the tracer
    // height, all are tracers, sigma_0 = 0 and its columns are NaN for the whole run.
    if (c.mixing.enabled && c.mixing.tracer_height >= lattice.fill_height)
        warnings.push_back(fmt::format(
            "{}: mixing.tracer_height = {} m is above the placed bed (particles up to {:.4g} m, lower once settled): "
            "every particle is a tracer, and the degree of mixing (mixing_sigma_* columns) is NaN; set "
            "mixing.tracer_height within the bed (e.g. half its height) or mixing.enabled = false",
            where_set(c, {"mixing.tracer_height", "mixing.enabled"}), c.mixing.tracer_height, lattice.fill_height));
    // An outlet that no placed particle reaches: the settling only lowers the bed, so it holds none at t = 0.
    if (c.withdrawal.enabled && c.withdrawal.region.size() == 4) {
        const std::vector<double>& g = c.withdrawal.region;
        if (g[1] > lattice.fill_height || g[0] > c.bed.width || g[2] < 0.0 || g[3] < 0.0)
            throw Error(fmt::format("{}: withdrawal.region = [{}, {}, {}, {}] (m) lies outside the placed bed (0 to {} m "
                                    "wide, particles up to {:.4g} m, lower once settled): it can hold no particle; put "
                                    "the outlet where the bed is",
                                    where_set(c, {"withdrawal.region"}), g[0], g[1], g[2], g[3], c.bed.width,
                                    lattice.fill_height));
    }

    const double dt = time_step(c);
    const double m = smallest_particle_mass(c);
    if (!(m > 0) || !std::isfinite(m))  // d^3 rho under- or overflows: no time step, NaN steps per contact
        throw Error(fmt::format("{}: particles of {} m at {} kg/m^3 have no usable mass ({} kg); check "
                                "particles.diameter and particles.density",
                                c.source, d_min, c.particles.density, m));
    // The shortest contact: two of the smallest particles, m_eff = m_min / 2.
    const double t_pair = contact_duration(c.particles.restitution, 0.5 * m, time_step_stiffness(c));
    const double per_contact = t_pair / dt;
    if (!(per_contact >= 2.0))  // NaN (inf / inf) is refused too
        throw Error(fmt::format(
            "{}: the time step {:.4g} s cannot resolve a contact: a particle-particle collision lasts {:.4g} s, "
            "{:.2f} steps (at least 2 needed, 10 or more advised); lower time.step or time.step_fraction",
            c.source, dt, t_pair, per_contact));
    if (per_contact < 10.0)
        warnings.push_back(fmt::format(
            "time step {:.4g} s resolves a collision ({:.4g} s) with only {:.2f} steps (< 10): restitution and "
            "friction are not accurate (the paper's Table 1 step gives about 3.6)",
            dt, t_pair, per_contact));
    if (c.gas.enabled) {
        const double dx = c.bed.width / c.grid.nx, dy = c.bed.height / c.grid.ny;
        if (dx < d || dy < d)
            throw Error(fmt::format("{}: a grid cell ({:.4g} x {:.4g} m from grid.nx = {}, grid.ny = {}) is smaller "
                                    "than {} ({} m); the voidage needs cells of at least one diameter",
                                    c.source, dx, dy, c.grid.nx, c.grid.ny, sizes, d));
        const double dz = slab_depth(c) / c.grid.nz;
        if (c.grid.nz > 1 && dz < d)
            throw Error(fmt::format("{}: a grid cell is {:.4g} m deep (bed.depth {:.4g} m over grid.nz = {}), smaller "
                                    "than {} ({} m); the voidage needs cells of at least one diameter: lower grid.nz "
                                    "to at most {}",
                                    where_key(c, "grid.nz"), dz, slab_depth(c), c.grid.nz, sizes, d,
                                    std::max(1, int(slab_depth(c) / d))));
    }
    check_heat_stability(c, dt);
    if (c.time.end < dt)
        throw Error(fmt::format("{}: time.end = {} s is shorter than one time step ({:.4g} s)", c.source, c.time.end, dt));
    if (!(c.time.end / dt < 9.0e18))  // the step count must fit the run's 64-bit counter
        throw Error(fmt::format("{}: time.end = {} s takes {:.4g} time steps of {:.4g} s, more than a run can count",
                                c.source, c.time.end, c.time.end / dt, dt));
    // More than 1e9 steps is weeks of wall time even for a small bed (the demo makes ~1e8 particle-steps/s):
    // most likely a time.step typo, said before the run starts rather than found out when it is killed.
    if (c.time.end / dt > kManySteps)
        warnings.push_back(fmt::format("time.end = {} s takes {:.4g} time steps of {:.4g} s (more than {:.0e}): at "
                                       "1e8 particle-steps/s that is {:.3g} days for {} particles; check time.step",
                                       c.time.end, c.time.end / dt, dt, kManySteps,
                                       c.time.end / dt * double(c.particles.count) / 1e8 / 86400.0,
                                       c.particles.count));
    return warnings;
}

}  // namespace hotbed
