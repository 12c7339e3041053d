#pragma once
// A vertical cylinder on the Cartesian 3-D gas grid (issue 27 item 5, the gas side): the grid covers the
// cylinder's bounding box [0, D] x [0, H] x [0, D], axis (x, z) = (D/2, D/2), radius R = D/2, and each cell and
// face counts only its part inside the circle (cut cells, docs/physics.md "The gas in a cylinder"):
//   cell[c]    phi_c = |circle  cut  cell's x-z square| / (dx dz), the exact area (closed form below);
//   face_x[f]  psi   = the length of the x face's z interval inside the circle / dz (the chord);
//   face_z[f]  psi   = the length of the z face's x interval inside the circle / dx;
//   face_y[f]  psi   = phi of the cells of its column (the cylinder is vertical: every layer's x-z square is
//              the same, so a y face's open area is its cells' cross-section).
// A cell or face with fraction 0 is blocked. The same fractions in every row j.
// An empty OpenFractions3d (no values) means the whole box is open: the solvers then run the box's exact bits.
#include <cstddef>
#include <span>
#include <vector>

#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

struct OpenFractions3d {
    std::vector<double> cell;                  // phi_c per cell, grid.cell(i, j, k)
    std::vector<double> face_x, face_y, face_z;  // psi_f per face, in the layouts of u_x, u_y, u_z

    bool empty() const { return cell.empty(); }
    bool open_cell(int c) const { return cell.empty() || cell[std::size_t(c)] > 0.0; }
};

// The area of the disc of radius r centred at the origin inside the rectangle [x0, x1] x [z0, z1] (m^2),
// exact: inclusion-exclusion over the four corners of F(a, b) = |disc cut {x < a, z < b}|, F from the integral
// I(x) = int_0^x sqrt(r^2 - t^2) dt = (x sqrt(r^2 - x^2) + r^2 asin(x / r)) / 2.
double disc_rectangle_area(double r, double x0, double x1, double z0, double z1);

// The fractions of the cylinder of diameter D (m) on g (whose width and depth must be D). Cells whose
// fraction is below min_cell_fraction are blocked together with their faces (the volume so lost is
// blocked_volume(): about 1e-3 of the cylinder at 0.1 on 16 to 50 cells across, docs/physics.md). Below
// kRoundOffFraction always: a cell that touches the circle only at a corner gets an area of round-off
// (~1e-14) from the closed form. The default 0.1 keeps slivers out of the coupled run: a sphere pressed a
// little past the wall would overfill a cell with a percent of its volume open, and its explicit gas energy
// step would need dt ~ phi. Throws hotbed::Error naming the mismatch where g.width() or g.depth() differs
// from D by more than 1e-9 D, or D <= 0.
inline constexpr double kRoundOffFraction = 1e-9;
inline constexpr double kDefaultMinCellFraction = 0.1;
OpenFractions3d cylinder_open_fractions(const StaggeredGrid3d& g, double diameter,
                                        double min_cell_fraction = kDefaultMinCellFraction);

// The open volume sum phi_c V (m^3), and the volume of the cylinder (pi D^2/4 H) minus it: what blocking
// slivers has taken away (0 up to round-off with min_cell_fraction = 0).
double open_volume(const StaggeredGrid3d& g, const OpenFractions3d& f);
double blocked_volume(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter);

// The circular distributor: each bottom cell's superficial velocity (nx nz values, index i + nx k, m/s) so
// that the flow sum psi_y U_i dx dz through the open parts of the bottom faces is U pi R^2 (the plate's area
// times the mean superficial velocity), 0 under blocked cells: U_i = U pi R^2 / sum(psi dx dz) (= U up to
// round-off unless slivers were blocked, where the same flow goes through the rest of the plate).
std::vector<double> cylinder_inlet(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter,
                                   double mean_superficial_velocity);
// Any plate (nx nz superficial velocities, e.g. gas/distributor.hpp's for the square plate) put through the
// circle: 0 under blocked bottom faces, the rest scaled so that sum psi u dx dz is U pi R^2 (a hole outside the
// circle passes nothing, its share goes through the others). False, the plate untouched, when no open face
// passes gas; empty fractions (the box) leave the plate as it is.
bool put_plate_through_circle(const StaggeredGrid3d& g, const OpenFractions3d& f, double diameter,
                              double mean_superficial_velocity, std::span<double> plate);

}  // namespace hotbed
