#include "hotbed/core/case_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/packing.hpp"
#include "hotbed/dem/size_distribution.hpp"

namespace hotbed {

namespace {
// The contact model's parts: a coefficient of a part that is not chosen is named (never silently ignored),
// and the chosen part must have its own.
void check_contact_parts(const Case& c, std::vector<std::string>& warnings) {
    const ContactSpec& k = c.contact;
    const ContactSpec defaults;
    auto unused = [&](bool given, std::string_view key, std::string_view why) {
        if (given) warnings.push_back(fmt::format("{} is set but {}: it is not used", key, why));
    };
    if (k.normal == "hertz") {
        if (!(k.youngs_modulus > 0))
            throw Error(fmt::format("{}: contact.normal = \"hertz\" needs contact.youngs_modulus > 0 Pa (got {})",
                                    c.source, k.youngs_modulus));
        unused(c.particles.spring_constant != ParticleSpec{}.spring_constant, "particles.spring_constant",
               "contact.normal = \"hertz\" (the stiffness follows from contact.youngs_modulus)");
    } else {
        const std::string_view why = "contact.normal = \"linear\" (it belongs to \"hertz\")";
        unused(k.youngs_modulus != defaults.youngs_modulus, "contact.youngs_modulus", why);
        unused(k.poisson_ratio != defaults.poisson_ratio, "contact.poisson_ratio", why);
        unused(k.impact_velocity != defaults.impact_velocity, "contact.impact_velocity", why);
    }
}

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
        throw Error(fmt::format("{}: particles.count = {} particles of at least {} m do not fit in the bed ({} of {} "
                                "{} at the least)",
                                where_set(c, {"particles.count"}), p.count, d_lo, slab ? "volume" : "area",
                                double(p.count) * least, room));
}

std::vector<std::string> check_case_physics(const Case& c) {
    check_count_fits(c);
    std::vector<std::string> warnings;
    check_contact_parts(c, warnings);
    check_heat(c, warnings);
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
    fit_lattice(c);  // throws if the particles do not fit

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
    }
    if (c.time.end < dt)
        throw Error(fmt::format("{}: time.end = {} s is shorter than one time step ({:.4g} s)", c.source, c.time.end, dt));
    if (!(c.time.end / dt < 9.0e18))  // the step count must fit the run's 64-bit counter
        throw Error(fmt::format("{}: time.end = {} s takes {:.4g} time steps of {:.4g} s, more than a run can count",
                                c.source, c.time.end, c.time.end / dt, dt));
    return warnings;
}

}  // namespace hotbed
