#include "hotbed/core/case_checks.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/packing.hpp"

namespace hotbed {

namespace {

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

// The largest particle diameter of the case, m: with one size, particles.diameter.
double largest_diameter_of(const Case& c) { return c.particles.diameter; }

void check_coupling_physics(const Case& c) {
    const double d_max = largest_diameter_of(c);
    // The slab is one layer of particles (assumption 3): a depth below the largest diameter gives cells with
    // more solid than volume (a negative voidage, clamped), and a pressure drop of the wrong sign.
    if (c.bed.depth > 0 && c.bed.depth < d_max)
        throw Error(fmt::format("{}: bed.depth = {} m is thinner than the largest particle ({} m, particles.diameter): "
                                "the slab must be at least one particle deep (0 = one diameter)",
                                where_set(c, {"bed.depth"}), c.bed.depth, d_max));
    // A bed needs particles denser than the gas: else the gas carries them with no pressure drop to speak of
    // (and the hydrostatic start of the gas phase has no bed weight to carry).
    if (c.gas.enabled && !(c.gas.density < c.particles.density))
        throw Error(fmt::format("{}: gas.density = {} kg/m^3 is not below particles.density = {} kg/m^3: particles "
                                "lighter than the gas do not form a bed",
                                where_set(c, {"gas.density", "particles.density"}), c.gas.density,
                                c.particles.density));
}

}  // namespace

std::vector<std::string> check_case_physics(const Case& c) {
    std::vector<std::string> warnings;
    const double d = c.particles.diameter;
    if (d <= 0) throw Error(fmt::format("{}: particles.diameter must be > 0 m (got {})", c.source, d));
    if (c.bed.width <= d || c.bed.height <= d)
        throw Error(fmt::format("{}: the bed ({} x {} m) must be larger than a particle ({} m)", c.source,
                                c.bed.width, c.bed.height, d));
    check_coupling_physics(c);
    fit_lattice(c);  // throws if the particles do not fit

    const double dt = time_step(c);
    const double m = particle_mass(c);
    if (!(m > 0) || !std::isfinite(m))  // d^3 rho under- or overflows: no time step, NaN steps per contact
        throw Error(fmt::format("{}: particles of {} m at {} kg/m^3 have no usable mass ({} kg); check "
                                "particles.diameter and particles.density",
                                c.source, d, c.particles.density, m));
    const double t_pair = contact_duration(c.particles.restitution, 0.5 * m, c.particles.spring_constant);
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
                                    "than a particle ({} m); the voidage needs cells of at least one diameter",
                                    c.source, dx, dy, c.grid.nx, c.grid.ny, d));
    }
    if (c.time.end < dt)
        throw Error(fmt::format("{}: time.end = {} s is shorter than one time step ({:.4g} s)", c.source, c.time.end, dt));
    if (!(c.time.end / dt < 9.0e18))  // the step count must fit the run's 64-bit counter
        throw Error(fmt::format("{}: time.end = {} s takes {:.4g} time steps of {:.4g} s, more than a run can count",
                                c.source, c.time.end, c.time.end / dt, dt));
    return warnings;
}

}  // namespace hotbed
