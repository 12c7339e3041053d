#pragma once
// The particle phase as a structure of arrays (DESIGN.md): every per-particle quantity is one contiguous
// array, so the force and integration loops stream through memory. All particles are spheres of one
// diameter (assumption 2) moving in the x-y plane (x horizontal, y up) and spinning about z.
//
// Hot arrays (touched every step): x, y, vx, vy, omega, fx, fy, torque.
// Warm: temperature, catalyst_mass, polymer_mass (energy issue). Cold: id, tracer.
// The order of particles changes when they are sorted by cell (see NeighborList); `id` is the persistent
// identity used in outputs.
#include <array>
#include <initializer_list>
#include <cstdint>
#include <span>
#include <vector>

namespace hotbed {

class StateReader;
class StateWriter;

// Walls of the box, in the order used for per-wall tangential spring history.
enum Wall : int { kWallLeft = 0, kWallRight = 1, kWallBottom = 2, kWallTop = 3, kWallCount = 4 };

struct Particles {
    std::vector<double> x, y;        // centre, m
    std::vector<double> vx, vy;      // velocity, m/s
    std::vector<double> omega;       // angular velocity about z, 1/s (counter-clockwise positive)
    std::vector<double> fx, fy;      // total force, N (contacts + gravity + gas)
    std::vector<double> torque;      // about z, N m
    std::vector<double> gas_fx, gas_fy;  // force of the gas (drag, pressure gradient, buoyancy), N
    std::vector<double> temperature;     // K
    std::vector<double> catalyst_mass;   // w_c, kg
    std::vector<double> polymer_mass;    // polymer produced since t = 0, kg
    std::vector<std::int32_t> id;        // persistent identity, 0..n-1
    std::vector<std::uint8_t> tracer;    // 1 = tracer particle of the mixing index
    // Tangential spring displacement against each wall (Eq. A.6 history), m.
    std::array<std::vector<double>, kWallCount> wall_spring;

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);

    // A second set of the arrays that permute() gathers into and then swaps with (kept between calls).
    struct Spares {
        std::array<std::vector<double>, 17> real;
        std::vector<std::int32_t> id;
        std::vector<std::uint8_t> tracer;
    };
    // Reorders every array so that new index k holds old particle order[k]. Thread t fills the new
    // indices [first[t], first[t+1]) of every array (first: threads + 1 bounds, the split its later passes
    // use, so that what it writes stays in its cache). The arrays' storage changes (swapped with the
    // spares): take data pointers again after a call. No allocation once the spares have size().
    void permute(std::span<const std::int32_t> order, Spares& spares, std::span<const std::int32_t> first);

    // Checkpoints: every array, in the current order. load_state requires `expected_count` particles.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r, std::size_t expected_count);
};

}  // namespace hotbed
