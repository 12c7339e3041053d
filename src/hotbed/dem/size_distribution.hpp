#pragma once
// Each particle its own size: the n diameters of a case, drawn from `particles.size_distribution`
// reproducibly for `random.seed`, and their summary (smallest, largest, number and Sauter means, bed mass).
//
// The distributions (the fractions / the pdf count by `particles.fraction_basis`, number or mass):
//   mono       every particle `diameter` (no random numbers are drawn);
//   normal     mean `diameter`, standard deviation `diameter_std`;
//   lognormal  median `diameter`, geometric standard deviation `diameter_gsd`;
//   discrete   `diameters` with `fractions` (exact counts by the largest-remainder method, shuffled);
//   file       the diameters of `diameter_file` (see read_diameter_file): exactly `count` values by
//              number are used in the file's order; otherwise drawn with replacement, each value equally
//              likely by number (by mass: each value carries an equal mass, so its number weight 1/d^3).
// Normal and lognormal are cut at `diameter_min` / `diameter_max` and always at kNormalTail standard
// deviations around the mean (normal; the lower cut must stay > 0) or kLognormalTail geometric standard
// deviations below the number median and above the mass median (lognormal). By mass, the number density is
// the mass density times 1/d^3 (for the lognormal this is Hatch-Choate's: the number median is the mass
// median times exp(-3 ln^2 gsd), the gsd the same). Both are drawn by inverting the tabulated cumulative
// number distribution of the window (kTableIntervals intervals), one uniform number per particle.
// The sizes come from their own stream, Random(seed ^ kSizeStream), so the placement's jitter stream is the
// same as for a bed of equal spheres.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"

namespace hotbed {

inline constexpr std::uint64_t kSizeStream = 0xD1A3E7C95B2F4A61ull;
inline constexpr double kNormalTail = 4.0;     // standard deviations: 6.3e-5 of a normal lies beyond
inline constexpr double kLognormalTail = 6.0;  // geometric standard deviations: 2e-9 lies beyond
inline constexpr int kTableIntervals = 1 << 14;
inline constexpr double kSmallestWindow = 1e-6;  // a truncation window must hold this share, or it is refused

// The diameters (m) of the case's particles.count particles, in the order the placement gives them out.
// Throws hotbed::Error when the diameter file cannot be read (the case reader checked it before).
std::vector<double> particle_diameters(const Case& c);

// The diameters (m) in a CSV file: values separated by commas, blanks or line ends; `#` starts a comment to
// the end of the line; no header. Throws hotbed::Error naming the file (and the line) when the file is
// missing, holds no value, or a value that is not a finite number > 0.
std::vector<double> read_diameter_file(const std::string& path);

// The file `particles.diameter_file` names: relative paths are relative to the case file's directory.
std::string diameter_file_path(const Case& c);

// The truncation window [low, high] (m) of a normal or lognormal, the explicit and the implicit cuts.
struct SizeWindow {
    double low = 0.0, high = 0.0;
};
SizeWindow size_window(const ParticleSpec& p);
// The share of the distribution (by its basis, before truncation) inside the window; 1 for the others.
double window_probability(const ParticleSpec& p);

// Number fractions of a discrete distribution (mass fractions f_i become f_i / d_i^3, normalised).
std::vector<double> discrete_number_fractions(const ParticleSpec& p);
// n split by fractions (summing to 1) into whole counts by the largest-remainder method (ties: lower index).
std::vector<int> largest_remainder_counts(std::span<const double> fractions, int n);

// The size keys set away from their defaults that the chosen distribution does not use ("particles.KEY").
std::vector<std::string> unused_size_keys(const ParticleSpec& p);

struct SizeSummary {
    std::size_t count = 0;
    double smallest = 0.0, largest = 0.0;  // m
    double number_mean = 0.0;              // d_10 = sum d / n, m
    double sauter_mean = 0.0;              // d_32 = sum d^3 / sum d^2, m
    double bed_mass = 0.0;                 // sum of rho pi d^3 / 6, kg
};
SizeSummary summarize_sizes(std::span<const double> diameters, double density);
SizeSummary size_summary(const Case& c);

}  // namespace hotbed
