#include "hotbed/dem/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/dem/size_distribution.hpp"

namespace hotbed {

namespace {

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
    const std::int64_t per_row = std::int64_t(f.columns) * f.layers;
    f.rows = int((std::int64_t(c.particles.count) + per_row - 1) / per_row);
    f.fill_height = d + (f.rows - 1) * f.pitch_y;
    if (f.fill_height > c.bed.height)
        throw Error(fmt::format(
            "{}: {} particles of {}{} m do not fit the bed: {} rows of {} at a pitch of {} m reach {:.4g} m, "
            "above the bed height {} m (make the bed taller, or lower initial.lattice_spacing)",
            c.source, c.particles.count, c.particles.size_distribution == "mono" ? "" : "up to ", d, f.rows,
            f.columns, pitch, f.fill_height, c.bed.height));
    return f;
}

double largest_of(const std::vector<double>& d) { return *std::max_element(d.begin(), d.end()); }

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
