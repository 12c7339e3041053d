#pragma once
// Continuous operation (issue 13; docs/growth.md): fresh particles fed into the bed and product withdrawn
// from it between steps. The pieces here are geometry on the particle arrays; the Simulation decides when
// and how many (the feed rate, the withdrawal rate or the bed-mass controller) and tells the DEM.
//
// Feed: a fresh sphere goes where it overlaps no particle and no wall, at a point drawn uniformly in the disc
// of radius `spread` about the feed position (in a slab, at a depth drawn across it); a few tries, else it
// waits for the next exchange. The particles that could touch the disc are gathered once per exchange
// (one pass over the bed), so a try costs a few distance tests.
//
// Withdrawal: the particles whose centre lies in the outlet region, oldest id first, so that the choice
// depends on the ids alone (not on the order the DEM sorted them into, nor on the number of threads).
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/dem/dem_solver.hpp"
#include "hotbed/core/random.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

struct FeedPoint {
    double x = 0, y = 0, z = 0;  // m, the feed position (z: a slab's; unused in 2-D)
    double spread = 0;           // m, radius of the disc in x-y where a fresh particle may go
};

// The particles that may touch a sphere of radius `r` placed anywhere in the feed disc: `near` receives
// their indices (cleared first; capacity kept).
void gather_near_feed(const Particles& p, const FeedPoint& f, double r, std::vector<std::int32_t>& near);

// A place for a sphere of radius r in the feed disc that overlaps none of the particles `near` (indices
// into p) and stays inside the box (walls at 0 and width, 0 and height, and a slab's 0 and depth): up to
// `tries` points drawn from rng. Returns false when every try overlapped. out: x, y, z (z = 0 in 2-D).
bool find_feed_place(const Particles& p, std::span<const std::int32_t> near, const FeedPoint& f, double r,
                     const Box& box, Random& rng, int tries, double out[3]);

// The indices of the particles whose centre lies in the rectangle [x0, x1] x [y0, y1] (m), in index order:
// `in` receives them (cleared first; capacity kept).
void particles_in_region(const Particles& p, const double region[4], std::vector<std::int32_t>& in);

// The withdrawal's choice: of the particles `in`, the oldest (lowest id) first, as many whole particles as
// the allowance (kg) holds, stopping at the first that would exceed it. Moves them, in that order, to the
// front of `in` and returns how many; `taken` receives their mass (kg). The same as sorting `in` by id and
// taking the prefix, but a withdrawal takes a few particles of many: they are selected one at a time (the
// rest sorted once if it goes on).
std::size_t take_oldest(const Particles& p, std::span<std::int32_t> in, double allowance, double& taken);

}  // namespace hotbed
