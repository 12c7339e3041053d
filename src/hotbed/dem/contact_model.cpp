#include "hotbed/dem/contact_model.hpp"

namespace hotbed {

namespace {
// Restitution of the dimensionless damped Hertz impact x'' = -x^(3/2) - a x^(1/4) x', x(0) = 0, x'(0) = 1
// (m* = 1, 4/3 E* sqrt(R*) = 1, a = alpha sqrt(3/2)): RK4 until the overlap returns to zero, the exit
// velocity interpolated at x = 0. The undamped contact lasts 3.218 in these units; 4,000 steps of it give
// e to ~1e-9.
double dimensionless_hertz_restitution(double a) {
    auto accel = [a](double x, double v) {
        const double xp = x > 0.0 ? x : 0.0;
        return -xp * std::sqrt(xp) - a * std::sqrt(std::sqrt(xp)) * v;
    };
    const double h = 3.218 / 4000.0;
    double x = 0.0, v = 1.0;
    for (int step = 0; step < 400000; ++step) {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if (xn <= 0.0 && step > 0) {
            const double f = x / (x - xn);  // linear interpolation of the crossing
            return -(v + f * (vn - v));
        }
        x = xn;
        v = vn;
    }
    return 0.0;  // over-damped: never leaves within the window
}
}  // namespace

double hertz_damping_for_restitution(double restitution) {
    if (restitution >= 1.0) return 0.0;
    // e(alpha) falls monotonically from 1 at alpha = 0; bracket, then bisect.
    const double s = std::sqrt(1.5);
    double lo = 0.0, hi = 0.5;
    while (dimensionless_hertz_restitution(hi * s) > restitution && hi < 1e3) hi *= 2.0;
    for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (dimensionless_hertz_restitution(mid * s) > restitution ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace hotbed
