// The exact volume of a sphere in a box and its split over a uniform 3-D grid. See sphere_box_volume.hpp for
// the formula and its derivation.
#include "hotbed/coupling/sphere_box_volume.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

namespace {

// O(a, b, c) of the header for a, b, c >= 0: the unit sphere in {x > a, y > b, z > c} (the octant volume).
double octant_volume_nonnegative(double a, double b, double c) {
    if (a * a + b * b + c * c >= 1.0) return 0.0;
    const double s_ab = std::sqrt(1.0 - a * a - b * b);
    const double s_bc = std::sqrt(1.0 - b * b - c * c);
    const double s_ac = std::sqrt(1.0 - a * a - c * c);
    const double alpha_a = 0.5 * kPi - std::atan2(b, s_ab) - std::atan2(c, s_ac);
    const double alpha_b = 0.5 * kPi - std::atan2(a, s_ab) - std::atan2(c, s_bc);
    const double alpha_c = 0.5 * kPi - std::atan2(a, s_ac) - std::atan2(b, s_bc);
    const double area_sphere = 0.5 * kPi - a * alpha_a - b * alpha_b - c * alpha_c - std::atan2(a * b, s_ab) -
                               std::atan2(b * c, s_bc) - std::atan2(a * c, s_ac);
    const double area_a = 0.5 * (1.0 - a * a) * alpha_a - 0.5 * (b * s_ab + c * s_ac) + b * c;
    const double area_b = 0.5 * (1.0 - b * b) * alpha_b - 0.5 * (a * s_ab + c * s_bc) + a * c;
    const double area_c = 0.5 * (1.0 - c * c) * alpha_c - 0.5 * (a * s_ac + b * s_bc) + a * b;
    return (area_sphere - a * area_a - b * area_b - c * area_c) / 3.0;
}

// The unit sphere beyond `bounded` planes at offsets t[0..bounded-1] >= 0 on distinct axes: the whole
// sphere, the cap pi (1 - t)^2 (2 + t) / 3, the wedge 2 O(0, t0, t1) or O(t0, t1, t2).
double beyond_planes(int bounded, double t0, double t1, double t2) {
    switch (bounded) {
        case 0: return 4.0 / 3.0 * kPi;
        case 1: return kPi * (1.0 - t0) * (1.0 - t0) * (2.0 + t0) / 3.0;
        case 2: return 2.0 * octant_volume_nonnegative(0.0, t0, t1);
        default: return octant_volume_nonnegative(t0, t1, t2);
    }
}

// The planes that cut the unit sphere on one axis (at most 2, offsets s in (-1, 1), ascending) and the
// pieces between them. The indicator of {x > s} is written with a plane at offset |s| >= 0 only:
// for s >= 0 it is h(|s|) = {x > |s|}; for s < 0 it is 1 - {x < -|s|}, the mirror image of h(|s|), whose
// volume against the sphere is the same. Piece k (between the planes k - 1 and k, the outer planes at -+1)
// is the indicator of {x > s_(k-1)} less that of {x > s_k}: coef[k][0] times the whole axis plus
// coef[k][1 + i] times plane i's h.
struct AxisCuts {
    int planes = 0;
    double t[2] = {0.0, 0.0};
    double coef[3][3] = {};
};

AxisCuts axis_cuts(const double* s, int planes) {
    AxisCuts a;
    a.planes = planes;
    double whole[4] = {}, sign[4] = {};  // per breakpoint -1, s_0.., +1: the constant part and the sign of h
    whole[0] = 1.0;
    whole[planes + 1] = 0.0;
    for (int i = 0; i < planes; ++i) {
        a.t[i] = std::abs(s[i]);
        whole[1 + i] = s[i] < 0.0 ? 1.0 : 0.0;
        sign[1 + i] = s[i] < 0.0 ? -1.0 : 1.0;
    }
    for (int k = 0; k <= planes; ++k) {
        a.coef[k][0] = whole[k] - whole[k + 1];
        if (k >= 1) a.coef[k][k] += sign[k];
        if (k < planes) a.coef[k][k + 1] -= sign[k + 1];
    }
    return a;
}

// The volumes beyond every combination of the three axes' planes: m[i][j][l] with index 0 for no plane on
// that axis and 1 + p for its plane p (offsets >= 0, in units of the unit sphere).
struct BeyondTable {
    double m[3][3][3];
};

BeyondTable beyond_table(const AxisCuts& ax, const AxisCuts& ay, const AxisCuts& az) {
    BeyondTable b;
    for (int i = 0; i <= ax.planes; ++i) {
        for (int j = 0; j <= ay.planes; ++j) {
            for (int l = 0; l <= az.planes; ++l) {
                double t[3];
                int bounded = 0;
                if (i > 0) t[bounded++] = ax.t[i - 1];
                if (j > 0) t[bounded++] = ay.t[j - 1];
                if (l > 0) t[bounded++] = az.t[l - 1];
                b.m[i][j][l] = beyond_planes(bounded, t[0], t[1], t[2]);
            }
        }
    }
    return b;
}

// Piece (kx, ky, kz) of the unit sphere: the product of the axes' indicators, expanded over the table.
double piece_volume(const AxisCuts& ax, const AxisCuts& ay, const AxisCuts& az, const BeyondTable& b, int kx,
                    int ky, int kz) {
    double v = 0.0;
    for (int i = 0; i <= ax.planes; ++i) {
        const double cx = ax.coef[kx][i];
        if (cx == 0.0) continue;
        for (int j = 0; j <= ay.planes; ++j) {
            const double cxy = cx * ay.coef[ky][j];
            if (cxy == 0.0) continue;
            for (int l = 0; l <= az.planes; ++l) v += cxy * az.coef[kz][l] * b.m[i][j][l];
        }
    }
    return std::max(0.0, v);  // a piece that only grazes a corner may come out -1e-17
}

// The cuts of the grid's interior faces through the sphere on one axis: the first cell it overlaps (the edge
// cells reach to infinity) and the faces strictly inside it, as offsets (face - centre) / r.
AxisCuts grid_axis(double centre, double r, double inv_r, int n, double h, double origin, int& first_cell) {
    int i = int(std::floor((centre - r - origin) / h));
    i = std::clamp(i, 0, n - 1);
    while (i + 1 <= n - 1 && (origin + (i + 1) * h - centre) * inv_r <= -1.0) ++i;  // round-off at the edge
    first_cell = i;
    double s[2];
    int planes = 0;
    for (int k = i + 1; k <= n - 1 && planes < 2; ++k) {
        const double sk = (origin + k * h - centre) * inv_r;
        if (sk >= 1.0) break;
        s[planes++] = sk;
    }
    return axis_cuts(s, planes);
}

// One axis of a box [lo, hi]: the box's faces strictly inside the sphere, and which piece is the box's.
// Returns false when the box misses the sphere on this axis.
bool box_axis(double centre, double inv_r, double lo, double hi, AxisCuts& cuts, int& piece) {
    const double s_lo = (lo - centre) * inv_r, s_hi = (hi - centre) * inv_r;
    if (!(hi > lo) || s_hi <= -1.0 || s_lo >= 1.0) return false;
    double s[2];
    int planes = 0;
    piece = 0;
    if (s_lo > -1.0) {
        s[planes++] = s_lo;
        piece = 1;
    }
    if (s_hi < 1.0) s[planes++] = s_hi;
    cuts = axis_cuts(s, planes);
    return true;
}

}  // namespace

double unit_sphere_octant_volume(double a, double b, double c) {
    AxisCuts ax[3];
    int piece[3];
    const double offsets[3] = {a, b, c};
    for (int d = 0; d < 3; ++d) {
        if (!box_axis(0.0, 1.0, offsets[d], 2.0, ax[d], piece[d])) return 0.0;
    }
    return piece_volume(ax[0], ax[1], ax[2], beyond_table(ax[0], ax[1], ax[2]), piece[0], piece[1], piece[2]);
}

double sphere_box_volume(const std::array<double, 3>& centre, double r, const std::array<double, 3>& lo,
                         const std::array<double, 3>& hi) {
    assert(r > 0.0);
    const double inv_r = 1.0 / r;
    AxisCuts ax[3];
    int piece[3];
    for (int d = 0; d < 3; ++d) {
        if (!box_axis(centre[d], inv_r, lo[d], hi[d], ax[d], piece[d])) return 0.0;
    }
    const double unit =
        piece_volume(ax[0], ax[1], ax[2], beyond_table(ax[0], ax[1], ax[2]), piece[0], piece[1], piece[2]);
    return unit * r * r * r;
}

SphereCellPieces sphere_cell_pieces(const std::array<double, 3>& centre, double r, const UniformGrid3d& g) {
    assert(r > 0.0 && r <= g.h[0] && r <= g.h[1] && r <= g.h[2]);
    const double inv_r = 1.0 / r, r3 = r * r * r;
    AxisCuts ax[3];
    int first[3];
    for (int d = 0; d < 3; ++d) ax[d] = grid_axis(centre[d], r, inv_r, g.n[d], g.h[d], g.origin[d], first[d]);
    SphereCellPieces out;
    if (ax[0].planes + ax[1].planes + ax[2].planes == 0) {  // inside one cell (most spheres)
        out.count = 1;
        out.cell[0] = g.cell(first[0], first[1], first[2]);
        out.volume[0] = 4.0 / 3.0 * kPi * r3;
        return out;
    }
    const BeyondTable b = beyond_table(ax[0], ax[1], ax[2]);
    for (int kz = 0; kz <= ax[2].planes; ++kz) {
        for (int ky = 0; ky <= ax[1].planes; ++ky) {
            for (int kx = 0; kx <= ax[0].planes; ++kx) {
                out.cell[out.count] = g.cell(first[0] + kx, first[1] + ky, first[2] + kz);
                out.volume[out.count] = r3 * piece_volume(ax[0], ax[1], ax[2], b, kx, ky, kz);
                ++out.count;
            }
        }
    }
    return out;
}

}  // namespace hotbed
