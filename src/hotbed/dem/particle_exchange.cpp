#include "hotbed/dem/particle_exchange.hpp"

#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

void gather_near_feed(const Particles& p, const FeedPoint& f, double r, std::vector<std::int32_t>& near) {
    near.clear();
    const double reach = f.spread + r + p.max_radius();
    const double reach2 = reach * reach;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double dx = p.x[k] - f.x, dy = p.y[k] - f.y;
        if (dx * dx + dy * dy < reach2) near.push_back(std::int32_t(k));
    }
}

bool find_feed_place(const Particles& p, std::span<const std::int32_t> near, const FeedPoint& f, double r,
                     const Box& box, Random& rng, int tries, double out[3]) {
    const bool slab = p.dimension == 3;
    for (int t = 0; t < tries; ++t) {
        // uniform in the disc: radius sqrt(u) spread, angle 2 pi v; a slab's depth uniform in [r, depth - r]
        const double rho = f.spread * std::sqrt(rng.uniform()), angle = 2.0 * kPi * rng.uniform();
        const double x = f.x + rho * std::cos(angle), y = f.y + rho * std::sin(angle);
        const double z = slab ? rng.uniform(r, box.depth - r) : 0.0;
        if (x < r || x > box.width - r || y < r || y > box.height - r) continue;
        if (box.cylinder) {  // wholly inside the round wall: rho + r <= R (the box's x and z are its bounding box)
            const double radius = 0.5 * box.width, dx = x - radius, dz = z - radius;
            if (dx * dx + dz * dz > (radius - r) * (radius - r)) continue;
        }
        bool free = true;
        for (const std::int32_t k : near) {
            const double dx = p.x[std::size_t(k)] - x, dy = p.y[std::size_t(k)] - y;
            const double dz = slab ? p.z[std::size_t(k)] - z : 0.0;
            const double c = p.radius[std::size_t(k)] + r;
            if (dx * dx + dy * dy + dz * dz < c * c) {
                free = false;
                break;
            }
        }
        if (!free) continue;
        out[0] = x, out[1] = y, out[2] = z;
        return true;
    }
    return false;
}

void particles_in_region(const Particles& p, const double region[4], std::vector<std::int32_t>& in) {
    in.clear();
    for (std::size_t k = 0; k < p.size(); ++k)
        if (p.x[k] >= region[0] && p.x[k] <= region[2] && p.y[k] >= region[1] && p.y[k] <= region[3])
            in.push_back(std::int32_t(k));
}

std::size_t take_oldest(const Particles& p, std::span<std::int32_t> in, double allowance, double& taken) {
    constexpr std::size_t kSelected = 16;  // one at a time up to this many, then the rest sorted once
    const auto older = [&p](std::int32_t a, std::int32_t b) { return p.id[std::size_t(a)] < p.id[std::size_t(b)]; };
    taken = 0;
    std::size_t used = 0;
    for (; used < in.size(); ++used) {
        if (used == kSelected) std::sort(in.begin() + std::ptrdiff_t(used), in.end(), older);
        if (used < kSelected) std::iter_swap(in.begin() + std::ptrdiff_t(used),
                                             std::min_element(in.begin() + std::ptrdiff_t(used), in.end(), older));
        const double m = p.mass[std::size_t(in[used])];
        if (taken + m > allowance) break;
        taken += m;
    }
    return used;
}

}  // namespace hotbed
