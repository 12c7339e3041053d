#pragma once
// Initial placement: particles on a jittered lattice at the bottom of the bed, no two overlapping,
// reproducible for a given seed; the Simulation then settles them under gravity.
#include <cstdint>

#include "hotbed/core/case.hpp"
#include "hotbed/core/random.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

struct LatticeFit {
    int columns = 0, rows = 0;
    int layers = 1;                   // through a 3-D slab's depth (1 in 2-D)
    double pitch_x = 0, pitch_y = 0;  // m
    double pitch_z = 0;               // m, between layers
    double fill_height = 0;           // m, top of the highest row
    int per_row = 0;                  // sites in a row: columns x layers; a cylinder's those inside its circle
};
// How the case's particles sit on the placement lattice (pitch initial.lattice_spacing x the largest
// diameter); throws hotbed::Error if they do not fit the bed. In a cylinder (bed.shape) a row keeps only the
// sites of the box lattice whose particle lies wholly inside the circle (rho + d_max / 2 <= D / 2), and the
// rows fill upwards until the count is placed.
LatticeFit fit_lattice(const Case& c);

// Places c.particles.count particles (sizes from particle_diameters(c), in its order; positions, zero
// velocity, initial temperature) on the lattice. `rng` gives the jitter only, two numbers per particle.
void place_particles(const Case& c, Random& rng, Particles& p);

}  // namespace hotbed
