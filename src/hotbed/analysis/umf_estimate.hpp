#pragma once
// u_mf from a decreasing-velocity sweep (Table 2, "estimated by simulation"): the plateau is the mean
// pressure drop of the levels carrying at least 95 % of the bed's buoyant weight; the falling line is the
// least-squares straight line through the levels below 85 % of the plateau; u_mf is where they meet.
#include <cmath>
#include <span>

namespace hotbed {

struct UmfEstimate {
    double u_mf = NAN;     // m/s (NaN when the sweep has no plateau level or fewer than two falling levels)
    double plateau = NAN;  // Pa
    int plateau_levels = 0, falling_levels = 0;
};

inline UmfEstimate estimate_umf(std::span<const double> velocity, std::span<const double> pressure_drop,
                                double buoyant_weight) {
    UmfEstimate e;
    double sum = 0;
    for (std::size_t k = 0; k < velocity.size(); ++k)
        if (pressure_drop[k] >= 0.95 * buoyant_weight) sum += pressure_drop[k], ++e.plateau_levels;
    if (e.plateau_levels == 0) return e;
    e.plateau = sum / e.plateau_levels;
    double su = 0, sp = 0;
    for (std::size_t k = 0; k < velocity.size(); ++k)
        if (pressure_drop[k] < 0.85 * e.plateau) su += velocity[k], sp += pressure_drop[k], ++e.falling_levels;
    if (e.falling_levels < 2) return e;
    const double u_mean = su / e.falling_levels, p_mean = sp / e.falling_levels;
    double num = 0, den = 0;
    for (std::size_t k = 0; k < velocity.size(); ++k)
        if (pressure_drop[k] < 0.85 * e.plateau) {
            num += (velocity[k] - u_mean) * (pressure_drop[k] - p_mean);
            den += (velocity[k] - u_mean) * (velocity[k] - u_mean);
        }
    if (den > 0 && num > 0) e.u_mf = u_mean + (e.plateau - p_mean) * den / num;
    return e;
}

}  // namespace hotbed
