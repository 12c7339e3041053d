#pragma once
// The particles by diameter class, for size_distribution.csv and the report's hot-spot table by size
// (issue 13, outputs): where particle sizes vary (growth, or a polydisperse bed), which sizes run hottest.
//
// The classes are fixed for the whole run (a restart keeps them: RunOutputs checkpoints the edges), so rows
// of different times compare class by class. They are kSizeClasses classes of equal width in log(d) from
// the smallest diameter the run can hold (the smallest at the start, or the fed diameter when smaller) to
// 1.5 times the largest (at the start, or fed): growth only enlarges particles, and a grown bed usually
// stays within 1.5 times its largest. A particle outside the span counts in the first or last class (the
// bounds written are those of the class, so such a particle lies outside them; the count stays exact).
#include <cstdint>
#include <span>
#include <vector>

namespace hotbed {

inline constexpr int kSizeClasses = 20;

// The kSizeClasses + 1 class edges (diameters, m), log-spaced from d_low to d_high (> d_low > 0).
std::vector<double> size_class_edges(double d_low, double d_high, int classes = kSizeClasses);
// The edges for a bed whose diameters span [d_min, d_max] at the start, fed (when feed_diameter > 0) with
// particles of feed_diameter: from min(d_min, feed) to 1.5 max(d_max, feed).
std::vector<double> size_class_edges_for_bed(double d_min, double d_max, double feed_diameter);
// The class of diameter d (0 .. edges.size() - 2; below the first edge 0, above the last the last class).
int size_class_of(std::span<const double> edges, double d);

struct SizeClass {
    double lower = 0, upper = 0;  // diameter bounds, m
    long long count = 0;          // particles
    double mass = 0;              // kg
    double mass_fraction = 0;     // of the bed
    double mean_temperature = 0;  // K, NaN when empty
    double max_temperature = 0;   // K, the hottest particle of the class; NaN when empty
    std::int32_t hottest_id = -1;
};

// Fills `out` (one entry per class; no allocation once sized) from the particles' radii (m), masses (kg),
// temperatures (K) and ids. Ties for the hottest go to the first in the order given.
void size_class_statistics(std::span<const double> edges, std::span<const double> radius,
                           std::span<const double> mass, std::span<const double> temperature,
                           std::span<const std::int32_t> id, std::vector<SizeClass>& out);

}  // namespace hotbed
