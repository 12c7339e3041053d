#pragma once
// Agglomerates (issue 15): the clusters of particles joined by sintering bonds, found by union-find over the
// bonded pairs of the DEM's half list (dem/dem_solver.hpp, necks() > 0). A particle without a bond is no
// agglomerate; an agglomerate has at least two particles.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hotbed {

struct AgglomerateStatistics {
    std::size_t bonds = 0;                // bonded pairs
    std::size_t agglomerates = 0;         // clusters of two or more bonded particles
    std::size_t largest_particles = 0;    // particles of the largest (by mass) agglomerate; 0 = none
    double largest_mass = 0;              // kg, its mass
};

// The pairs of particle i are [row_start[i], row_start[i+1]) with partners partner (j > i) and necks neck
// (empty = no sintering: no bonds). `parent` is scratch, resized to the particle count.
AgglomerateStatistics find_agglomerates(std::span<const std::int32_t> row_start, std::span<const std::int32_t> partner,
                                        std::span<const double> neck, std::span<const double> mass,
                                        std::vector<std::int32_t>& parent);

}  // namespace hotbed
