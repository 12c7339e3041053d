#include "hotbed/dem/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hotbed/core/error.hpp"

namespace hotbed {

LatticeFit fit_lattice(const Case& c) {
    const double d = c.particles.diameter;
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
    f.rows = int((std::int64_t(c.particles.count) + f.columns - 1) / f.columns);
    f.fill_height = d + (f.rows - 1) * f.pitch_y;
    if (f.fill_height > c.bed.height)
        throw Error(fmt::format(
            "{}: {} particles of {} m do not fit the bed: {} rows of {} at a pitch of {} m reach {:.4g} m, "
            "above the bed height {} m (make the bed taller, or lower initial.lattice_spacing)",
            c.source, c.particles.count, d, f.rows, f.columns, pitch, f.fill_height, c.bed.height));
    return f;
}

void place_particles(const Case& c, Random& rng, Particles& p) {
    const LatticeFit f = fit_lattice(c);
    const double d = c.particles.diameter, r = 0.5 * d;
    // Jitter only where neighbours leave room: the gap between lattice sites is pitch - d.
    const double jitter = std::min(c.initial.jitter * d, 0.49 * std::max(0.0, std::min(f.pitch_x, f.pitch_y) - d));
    p.resize(std::size_t(c.particles.count));
    p.set_spheres(r, c.particles.density);
    for (int n = 0; n < c.particles.count; ++n) {
        const int row = n / f.columns, col = n % f.columns;
        const double x = r + col * f.pitch_x;
        const double y = r + row * f.pitch_y;
        p.x[n] = std::clamp(x + rng.uniform(-jitter, jitter), r, c.bed.width - r);
        p.y[n] = std::max(r, y + rng.uniform(-jitter, jitter));
        p.temperature[n] = c.particles.initial_temperature;
    }
}

}  // namespace hotbed
