#pragma once
// The voidage of a 3-D cell (issue 27): the exact volume of a sphere inside an axis-aligned box, and one
// sphere's volume split over the cells of a uniform 3-D grid. Appendix B of Kaneko, Shiojima & Horio (1999)
// splits a sphere over the 2-D cells of a one-diameter slab by the volume over each cell's x-y rectangle
// (coupling/voidage.hpp); this is the same idea for a box in x, y and z.
//
// The formula (docs/physics.md, "The voidage of a 3-D cell"). For the unit sphere and a corner (a, b, c)
// with a, b, c >= 0, the octant volume O(a, b, c) = |{x > a, y > b, z > c, |x| < 1}| is 0 when
// a^2 + b^2 + c^2 >= 1, else, by the divergence theorem over the region (V = 1/3 of the flux of the
// position vector through its boundary: the sphere's part, where x.n = 1, and the three flat faces, where
// x.n = -a, -b, -c),
//   O = (A_S - a A_a - b A_b - c A_c) / 3,
// with, writing s_ab = sqrt(1 - a^2 - b^2) (and s_bc, s_ac alike):
//   alpha_a = pi/2 - atan2(b, s_ab) - atan2(c, s_ac)   the angle of the arc of the circle x = a in the region
//                                                       (alpha_b, alpha_c alike);
//   A_a = (1 - a^2) alpha_a / 2 - (b s_ab + c s_ac) / 2 + b c   the flat face x = a: the disc of radius
//                                                       sqrt(1 - a^2) in the quadrant {y > b, z > c};
//   A_S = pi/2 - a alpha_a - b alpha_b - c alpha_c - atan2(a b, s_ab) - atan2(b c, s_bc) - atan2(a c, s_ac)
//       the spherical triangle's area by Gauss-Bonnet: 2 pi less the geodesic curvature of its three
//       small-circle sides (a / sqrt(1 - a^2) on the circle x = a, times its length sqrt(1 - a^2) alpha_a)
//       less its three exterior angles (pi/2 + asin(a b / sqrt((1 - a^2)(1 - b^2))) where x = a meets y = b;
//       that asin is atan2(a b, s_ab)).
// This is the standard octant-of-a-sphere integral (the sphere cut by three orthogonal planes) in a form
// with atan2 only, well conditioned up to the degenerate corner on the sphere. It gives pi/6 at the origin,
// a quarter of the cap pi (1 - a)^2 (2 + a) / 3 at b = c = 0, and half of Appendix B's 2-D quadrant function
// (voidage.cpp) at c = 0. A plane at a negative offset is turned into one at a positive offset by the
// sphere's mirror symmetry, {x > -t} = all less {x > t} mirrored, so every box is a signed sum of the cap
// (one plane), the wedge 2 O(0, b, c) (two), O (three) and the whole sphere, all with offsets >= 0:
// inclusion-exclusion over the box's six half-spaces.
//
// Cost: a box or a grid that cuts the sphere by p, q and r planes per axis (p, q, r <= 2) needs p q r
// evaluations of O (three sqrt, nine atan2), p q + q r + p r wedges and p + q + r caps; a sphere inside one
// cell none. No quadrature, no allocation.
#include <array>

namespace hotbed {

// O(a, b, c): the volume of the unit sphere in {x > a, y > b, z > c}, for any a, b, c (offsets beyond +-1
// are clamped: an offset <= -1 cuts nothing, one >= 1 leaves nothing).
double unit_sphere_octant_volume(double a, double b, double c);

// The volume (m^3) of the sphere of centre `centre` (m) and radius r (m, > 0) inside the box
// [lo[0], hi[0]] x [lo[1], hi[1]] x [lo[2], hi[2]] (m); 0 for an empty box (hi <= lo on an axis).
double sphere_box_volume(const std::array<double, 3>& centre, double r, const std::array<double, 3>& lo,
                         const std::array<double, 3>& hi);

// A uniform 3-D grid of n[0] x n[1] x n[2] cells of size h (m) from origin (m); cell (i, j, k) has index
// i + n[0] (j + n[1] k).
struct UniformGrid3d {
    std::array<int, 3> n{1, 1, 1};
    std::array<double, 3> h{1.0, 1.0, 1.0};
    std::array<double, 3> origin{0.0, 0.0, 0.0};
    int cell(int i, int j, int k) const { return i + n[0] * (j + n[1] * k); }
};

// One sphere's volume split over the cells it overlaps: at most 3 per axis (the radius is at most the cell
// size on every axis), `count` pieces in cell[] and volume[] (m^3, >= 0), x fastest, then y, then z. The
// cells at the grid's edges reach to infinity: the part of a sphere beyond the grid is counted in the
// nearest edge cell (as Appendix B's 2-D split does), so the pieces always add up to 4/3 pi r^3 to
// round-off, and equal the exact volume in each cell when the sphere is inside the grid.
struct SphereCellPieces {
    static constexpr int kMax = 27;
    int count = 0;
    int cell[kMax];
    double volume[kMax];
};

// The pieces of the sphere (centre m, radius r m) over grid g. Requires 0 < r <= min(g.h) (a larger sphere
// reaching a fourth cell on an axis has that cell's part counted in the third).
SphereCellPieces sphere_cell_pieces(const std::array<double, 3>& centre, double r, const UniformGrid3d& g);

}  // namespace hotbed
