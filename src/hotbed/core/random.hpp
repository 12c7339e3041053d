#pragma once
// The project's random numbers: one generator for the placement, the size draws, the population and the
// feed, each on its own stream (a seed xor a stream constant).
#include <cstdint>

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

}  // namespace hotbed
