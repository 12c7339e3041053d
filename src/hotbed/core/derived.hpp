#pragma once
// Numbers derived from a Case alone: particle mass and volume, the largest and smallest diameters, the slab
// depth, the neighbour skin (the time step of Eq. 8 needs the contact law: setup/time_step.hpp).
// particle_radius, particle_volume and particle_mass are those of the `particles.diameter` sphere; with mixed
// sizes (particles.size_distribution) the time step and the collision time follow the smallest particle,
// lengths counted in diameters (lattice, jitter, skin, slab depth) the largest.
#include <cmath>

#include "hotbed/core/case.hpp"
#include "hotbed/core/constants.hpp"

namespace hotbed {

// The largest and smallest diameter of the case's particles, m: `particles.diameter` for "mono", else of the
// sample that the placement uses (defined in dem/size_distribution.cpp, which draws it; O(count)).
double largest_diameter(const Case& c);
double smallest_diameter(const Case& c);

inline double sphere_volume(double d) { return kPi * d * d * d / 6.0; }
inline double sphere_mass(double d, double density) { return density * sphere_volume(d); }

inline double particle_radius(const Case& c) { return 0.5 * c.particles.diameter; }
inline double particle_volume(const Case& c) { return sphere_volume(c.particles.diameter); }
inline double particle_mass(const Case& c) { return sphere_mass(c.particles.diameter, c.particles.density); }
// The mass of the smallest particle, kg: the pair of two of them has the shortest contact.
inline double smallest_particle_mass(const Case& c) { return sphere_mass(smallest_diameter(c), c.particles.density); }
// Slab depth: one particle diameter (the largest, for mixed sizes) unless given (assumption 3).
inline double slab_depth(const Case& c) { return c.bed.depth > 0 ? c.bed.depth : largest_diameter(c); }
// The distributor's area, m^2: width x depth (the slab's), or a cylinder's pi D^2 / 4.
inline double plate_area(const Case& c) {
    return c.bed.shape == "cylinder" ? 0.25 * kPi * c.bed.width * c.bed.width : c.bed.width * slab_depth(c);
}
// The gas volume flow through the plate at superficial velocity u, m^3/s (u W D as the box's runs have always
// multiplied it, left to right: the paper's cases keep their bits).
inline double plate_flow(const Case& c, double u) {
    return c.bed.shape == "cylinder" ? u * plate_area(c) : u * c.bed.width * slab_depth(c);
}
// Verlet skin, m (particles.neighbour_skin counts in largest diameters): the list is rebuilt when a particle
// has moved half of it.
inline double neighbour_skin(const Case& c) { return c.particles.neighbour_skin * largest_diameter(c); }

}  // namespace hotbed
