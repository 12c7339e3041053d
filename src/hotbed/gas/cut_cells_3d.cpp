// The cylinder's cut cells on the 3-D gas grid; see cut_cells_3d.hpp.
#include "hotbed/gas/cut_cells_3d.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"

namespace hotbed {

namespace {

// sqrt(r^2 - x^2) as sqrt((r - x)(r + x)): no cancellation near |x| = r.
double circle_height(double r, double x) { return std::sqrt(std::max(0.0, (r - x) * (r + x))); }

// I(x) = int_0^x sqrt(r^2 - t^2) dt for |x| <= r (the quarter disc's area at x = r: pi r^2 / 4), with
// asin(x / r) as atan2(x, sqrt(r^2 - x^2)): asin's slope is infinite at 1, so one rounding of x / r near 1
// would cost sqrt(2 2^-53) ~ 1e-8 of the angle.
double circle_integral(double r, double x) {
    const double xc = std::clamp(x, -r, r), s = circle_height(r, xc);
    return 0.5 * (xc * s + r * r * std::atan2(xc, s));
}

// F(a, b) = |disc of radius r cut {x < a, z < b}|: for b >= 0 the strip {x < a} less the part of the cap
// {z > b} inside it, int_{-w}^{min(a, w)} (sqrt(r^2 - t^2) - b) dt with w = sqrt(r^2 - b^2); for b < 0 the
// mirror image, the strip less F(a, -b).
double disc_quadrant_area(double r, double a, double b) {
    const double strip = 2.0 * circle_integral(r, a) + 0.5 * kPi * r * r;  // |disc cut {x < a}|
    if (b < 0.0) return strip - disc_quadrant_area(r, a, -b);
    if (b >= r) return strip;
    const double w = circle_height(r, b);
    if (a <= -w) return strip;
    const double m = std::min(a, w);
    return strip - (circle_integral(r, m) - circle_integral(r, -w) - b * (m + w));
}

// The length of [lo, hi] inside [-s, s].
double overlap(double lo, double hi, double s) { return std::max(0.0, std::min(hi, s) - std::max(lo, -s)); }

// Half the chord of the circle of radius r at the offset d from its centre (0 outside).
double half_chord(double r, double d) { return std::abs(d) >= r ? 0.0 : circle_height(r, d); }

}  // namespace

double disc_rectangle_area(double r, double x0, double x1, double z0, double z1) {
    const double full = (x1 - x0) * (z1 - z0);
    const double far_x = std::max(std::abs(x0), std::abs(x1)), far_z = std::max(std::abs(z0), std::abs(z1));
    if (far_x * far_x + far_z * far_z <= r * r) return full;  // wholly inside: exactly the rectangle
    const double near_x = x0 > 0.0 ? x0 : (x1 < 0.0 ? -x1 : 0.0), near_z = z0 > 0.0 ? z0 : (z1 < 0.0 ? -z1 : 0.0);
    if (near_x * near_x + near_z * near_z >= r * r) return 0.0;  // wholly outside (or touching)
    const double a = disc_quadrant_area(r, x1, z1) - disc_quadrant_area(r, x0, z1) - disc_quadrant_area(r, x1, z0) +
                     disc_quadrant_area(r, x0, z0);
    return std::clamp(a, 0.0, full);
}

OpenFractions3d cylinder_open_fractions(const StaggeredGrid3d& g, double diameter, double min_cell_fraction) {
    if (!(diameter > 0.0)) throw Error("cylinder_open_fractions: the diameter must be positive, got " + std::to_string(diameter));
    if (std::abs(g.width() - diameter) > 1e-9 * diameter || std::abs(g.depth() - diameter) > 1e-9 * diameter)
        throw Error("cylinder_open_fractions: the gas grid must span the cylinder's bounding box, width " +
                    std::to_string(g.width()) + " m and depth " + std::to_string(g.depth()) + " m, expected both = " +
                    "the diameter " + std::to_string(diameter) + " m");
    const double r = 0.5 * diameter;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    // per column (i, k): the cell fraction; per x face (i, k) and z face (i, k) of a layer: the chords
    std::vector<double> column(std::size_t(nx) * nz), fx(std::size_t(nx + 1) * nz), fz(std::size_t(nx) * (nz + 1));
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) {
            const double x0 = i * g.dx - r, z0 = k * g.dz - r, x1 = x0 + g.dx, z1 = z0 + g.dz;
            // over the same rectangle's area: exactly 1 wholly inside
            const double phi = disc_rectangle_area(r, x0, x1, z0, z1) / ((x1 - x0) * (z1 - z0));
            column[std::size_t(i + nx * k)] = phi < std::max(min_cell_fraction, kRoundOffFraction) ? 0.0 : phi;
        }
    auto blocked = [&](int i, int k) { return i < 0 || i >= nx || k < 0 || k >= nz || column[std::size_t(i + nx * k)] == 0.0; };
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i <= nx; ++i) {
            const double s = half_chord(r, i * g.dx - r), z0 = k * g.dz - r;
            const bool closed = blocked(i - 1, k) || blocked(i, k);
            fx[std::size_t(i + (nx + 1) * k)] = closed ? 0.0 : std::min(1.0, overlap(z0, z0 + g.dz, s) / g.dz);
        }
    for (int k = 0; k <= nz; ++k)
        for (int i = 0; i < nx; ++i) {
            const double s = half_chord(r, k * g.dz - r), x0 = i * g.dx - r;
            const bool closed = blocked(i, k - 1) || blocked(i, k);
            fz[std::size_t(i + nx * k)] = closed ? 0.0 : std::min(1.0, overlap(x0, x0 + g.dx, s) / g.dx);
        }
    OpenFractions3d f;
    f.cell.resize(g.cell_count());
    f.face_x.resize(g.face_x_count());
    f.face_y.resize(g.face_y_count());
    f.face_z.resize(g.face_z_count());
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) f.cell[std::size_t(g.cell(i, j, k))] = column[std::size_t(i + nx * k)];
            for (int i = 0; i <= nx; ++i) f.face_x[std::size_t(g.face_x(i, j, k))] = fx[std::size_t(i + (nx + 1) * k)];
        }
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i < nx; ++i) f.face_y[std::size_t(g.face_y(i, j, k))] = column[std::size_t(i + nx * k)];
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) f.face_z[std::size_t(g.face_z(i, j, k))] = fz[std::size_t(i + nx * k)];
    return f;
}

double open_volume(const StaggeredGrid3d& g, const OpenFractions3d& f) {
    if (f.empty()) return double(g.cell_count()) * g.cell_volume();
    double sum = 0.0;
    for (const double phi : f.cell) sum += phi;
    return sum * g.cell_volume();
}

double blocked_volume(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter) {
    return 0.25 * kPi * diameter * diameter * g.height() - open_volume(g, f);
}

bool put_plate_through_circle(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter,
                              double mean_superficial_velocity, std::span<double> plate) {
    if (f.empty()) return true;
    double flow = 0.0;  // sum psi u dx dz over the bottom faces, m^3/s
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i)
            flow += f.face_y[std::size_t(g.face_y(i, 0, k))] * plate[std::size_t(i + g.nx * k)] * g.dx * g.dz;
    if (!(flow > 0.0)) return false;
    const double scale = mean_superficial_velocity * (0.25 * kPi * diameter * diameter) / flow;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            double& u = plate[std::size_t(i + g.nx * k)];
            u = f.face_y[std::size_t(g.face_y(i, 0, k))] > 0.0 ? u * scale : 0.0;
        }
    return true;
}

std::vector<double> cylinder_inlet(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter,
                                   double mean_superficial_velocity) {
    std::vector<double> inlet(std::size_t(g.nx) * g.nz, mean_superficial_velocity);
    if (!put_plate_through_circle(g, f, diameter, mean_superficial_velocity, inlet))
        throw Error("cylinder_inlet: no bottom face is open");
    return inlet;
}

}  // namespace hotbed
