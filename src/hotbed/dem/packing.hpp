#pragma once
// Initial placement: particles on a jittered lattice at the bottom of the bed, no two overlapping,
// reproducible for a given seed; the Simulation then settles them under gravity.
#include <cstdint>

#include "hotbed/core/case.hpp"
#include "hotbed/dem/particles.hpp"

namespace hotbed {

// A small, fast, portable generator (SplitMix64): the same seed gives the same numbers on every platform,
// unlike std::uniform_real_distribution, whose algorithm is implementation-defined.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    std::uint64_t state() const { return state_; }
    void set_state(std::uint64_t s) { state_ = s; }

private:
    std::uint64_t state_;
};

struct LatticeFit {
    int columns = 0, rows = 0;
    int layers = 1;                   // through a 3-D slab's depth (1 in 2-D)
    double pitch_x = 0, pitch_y = 0;  // m
    double pitch_z = 0;               // m, between layers
    double fill_height = 0;           // m, top of the highest row
};
// How the case's particles sit on the placement lattice (pitch initial.lattice_spacing x the largest
// diameter); throws hotbed::Error if they do not fit the bed.
LatticeFit fit_lattice(const Case& c);

// Places c.particles.count particles (sizes from particle_diameters(c), in its order; positions, zero
// velocity, initial temperature) on the lattice. `rng` gives the jitter only, two numbers per particle.
void place_particles(const Case& c, Random& rng, Particles& p);

}  // namespace hotbed
