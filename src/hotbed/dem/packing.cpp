#include "hotbed/dem/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/dem/size_distribution.hpp"

namespace hotbed {

namespace {

// A cylinder's sites in a row (bed.shape = "cylinder"): the (column, layer) of the box lattice f whose
// particle of diameter d lies wholly inside the circle, rho + d / 2 <= D / 2, in the box's order (columns, then
// layers within each).
std::vector<std::pair<int, int>> cylinder_sites(const Case& c, const LatticeFit& f, double d) {
    std::vector<std::pair<int, int>> sites;
    const double radius = 0.5 * c.bed.width, r = 0.5 * d;
    for (int col = 0; col < f.columns; ++col)
        for (int layer = 0; layer < f.layers; ++layer) {
            const double dx = r + col * f.pitch_x - radius, dz = r + layer * f.pitch_z - radius;
            if (std::sqrt(dx * dx + dz * dz) + r <= radius) sites.emplace_back(col, layer);
        }
    return sites;
}

// The lattice for particles of up to d_max: pitch initial.lattice_spacing d_max, the outer columns one radius
// from the walls.
LatticeFit fit_lattice_for(const Case& c, double d) {
    const double pitch = c.initial.lattice_spacing * d;
    LatticeFit f;
    // In doubles first: a tiny particle in a wide bed must not overflow the int (the count of particles is
    // an int, so more columns than it are never needed).
    const double columns = std::floor((c.bed.width - d) / pitch) + 1.0;
    f.columns = columns >= 1.0 ? int(std::min(columns, double(std::max(1, c.particles.count)))) : 0;
    if (c.bed.width < d || f.columns < 1)
        throw Error(fmt::format("{}: the bed ({} m wide) is narrower than one particle ({} m)", c.source,
                                c.bed.width, d));
    f.pitch_x = (c.bed.width - d) / std::max(1, f.columns - 1);
    if (f.columns == 1) f.pitch_x = pitch;
    f.pitch_y = pitch;
    if (c.bed.dimension == 3) {  // layers through the slab's depth, the outer ones one radius from the walls
        const double depth = slab_depth(c);
        const double layers = std::floor((depth - d) / pitch) + 1.0;
        f.layers = layers >= 1.0 ? int(std::min(layers, double(std::max(1, c.particles.count)))) : 1;
        f.pitch_z = f.layers > 1 ? (depth - d) / (f.layers - 1) : pitch;
    }
    const bool cylinder = c.bed.shape == "cylinder";
    const std::int64_t per_row = cylinder ? std::int64_t(cylinder_sites(c, f, d).size())
                                          : std::int64_t(f.columns) * f.layers;
    if (per_row == 0)
        throw Error(fmt::format("{}: the cylinder (bed.diameter = {} m) holds no particle of {}{} m on the lattice",
                                where_key(c, "bed.diameter"), c.bed.width,
                                c.particles.size_distribution == "mono" ? "" : "up to ", d));
    f.per_row = int(std::min<std::int64_t>(per_row, std::max(1, c.particles.count)));
    f.rows = int((std::int64_t(c.particles.count) + per_row - 1) / per_row);
    f.fill_height = d + (f.rows - 1) * f.pitch_y;
    if (f.fill_height > c.bed.height && cylinder)
        throw Error(fmt::format(
            "{}: particles.count = {} particles of {}{} m do not fit the cylinder of bed.diameter = {} m: {} rows of "
            "{} at a pitch of {} m reach {:.4g} m, above the bed height {} m (widen or heighten the bed, or lower "
            "initial.lattice_spacing)",
            where_key(c, "particles.count"), c.particles.count, c.particles.size_distribution == "mono" ? "" : "up to ",
            d, c.bed.width, f.rows, per_row, pitch, f.fill_height, c.bed.height));
    if (f.fill_height > c.bed.height)
        throw Error(fmt::format(
            "{}: {} particles of {}{} m do not fit the bed: {} rows of {} at a pitch of {} m reach {:.4g} m, "
            "above the bed height {} m (make the bed taller, or lower initial.lattice_spacing)",
            c.source, c.particles.count, c.particles.size_distribution == "mono" ? "" : "up to ", d, f.rows,
            f.columns, pitch, f.fill_height, c.bed.height));
    return f;
}

double largest_of(const std::vector<double>& d) { return *std::max_element(d.begin(), d.end()); }

// A cylinder's placement: particle n on site n % per_row of row n / per_row (cylinder_sites). The jitter (the
// same three draws per particle as in a box) is dropped in x-z where it would take a particle across the
// round wall, so that every particle starts wholly inside.
void place_in_cylinder(const Case& c, Random& rng, Particles& p, const LatticeFit& f,
                       const std::vector<double>& diameters, double d, double jitter) {
    const std::vector<std::pair<int, int>> sites = cylinder_sites(c, f, d);
    const double radius = 0.5 * c.bed.width, r = 0.5 * d;
    const int per_row = int(sites.size());
    for (int n = 0; n < c.particles.count; ++n) {
        const double ri = 0.5 * diameters[std::size_t(n)];
        p.set_sphere(std::size_t(n), ri, c.particles.density);
        const auto [col, layer] = sites[std::size_t(n % per_row)];
        const double x = r + col * f.pitch_x, y = r + (n / per_row) * f.pitch_y, z = r + layer * f.pitch_z;
        const double jx = rng.uniform(-jitter, jitter), jy = rng.uniform(-jitter, jitter);
        const double jz = rng.uniform(-jitter, jitter);
        const double dx = x + jx - radius, dz = z + jz - radius;
        const bool inside = std::sqrt(dx * dx + dz * dz) + ri <= radius;
        p.x[n] = inside ? x + jx : x;
        p.z[n] = inside ? z + jz : z;
        p.y[n] = std::max(ri, y + jy);
        p.temperature[n] = c.particles.initial_temperature;
    }
}

}  // namespace

LatticeFit fit_lattice(const Case& c) { return fit_lattice_for(c, largest_diameter(c)); }

void place_particles(const Case& c, Random& rng, Particles& p) {
    const std::vector<double> diameters = particle_diameters(c);
    const double d = diameters.empty() ? c.particles.diameter : largest_of(diameters), r = 0.5 * d;
    const LatticeFit f = fit_lattice_for(c, d);
    // Jitter only where neighbours leave room: the gap between lattice sites is pitch - d_max, so no two
    // particles overlap whatever their sizes.
    const double closest = std::min({f.pitch_x, f.pitch_y, f.layers > 1 ? f.pitch_z : f.pitch_y});
    const double jitter = std::min(c.initial.jitter * d, 0.49 * std::max(0.0, closest - d));
    p.dimension = c.bed.dimension;
    p.resize(std::size_t(c.particles.count));
    if (c.bed.shape == "cylinder") {
        place_in_cylinder(c, rng, p, f, diameters, d, jitter);
        return;
    }
    for (int n = 0; n < c.particles.count; ++n) {
        const double ri = 0.5 * diameters[std::size_t(n)];
        p.set_sphere(std::size_t(n), ri, c.particles.density);
        const int layer = n % f.layers, row = n / (f.columns * f.layers), col = (n / f.layers) % f.columns;
        const double x = r + col * f.pitch_x;
        const double y = r + row * f.pitch_y;
        p.x[n] = std::clamp(x + rng.uniform(-jitter, jitter), ri, c.bed.width - ri);
        p.y[n] = std::max(ri, y + rng.uniform(-jitter, jitter));
        if (p.dimension == 3)
            p.z[n] = std::clamp(r + layer * f.pitch_z + rng.uniform(-jitter, jitter), ri, slab_depth(c) - ri);
        p.temperature[n] = c.particles.initial_temperature;
    }
}

}  // namespace hotbed
