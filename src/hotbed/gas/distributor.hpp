#pragma once
// The distributor at the bottom of the bed (Section 4.3): the superficial gas velocity through each bottom
// cell, from the case's [distributor]:
//   porous      the mean superficial velocity through every bottom cell;
//   perforated  gas only through holes; each hole carries an equal share of the porous plate's total flow
//               (so a hole of width w among n holes has u = U W / (n w)), split among the bottom cells it
//               overlaps by overlap length; default: `holes` holes one cell wide, evenly spaced with half a
//               pitch to each side wall, centred on the nearest cell (docs/paper-numbers.md, choice 1);
//   profile     a superficial velocity per bottom cell (Fig. 9), in m/s or in multiples of u_mf;
//   none        no gas flow.
// Any of them with `blocked` x ranges (a fouled plate): the flow through a blocked range goes through the
// open part, in proportion to each open cell's own.
// u_mf comes in as a number (the coupling's Wen-Yu, coupling/umf.hpp): the gas does not depend on the drag.
//
// The distributor on a 2-D plate (the 3-D gas, grid.nz > 1; docs/physics.md): the bottom is nx x nz cells,
// cell (i, k) spanning x in [i dx, (i+1) dx], z in [k dz, (k+1) dz], index i + nx k:
//   porous      uniform over the plate;
//   perforated  without z keys the x holes above, each a slot through the depth; with round holes
//               (hole_positions_z, or a square or triangular `pattern` of `pitch` filling the plate) each hole
//               of diameter d carries an equal share of the porous plate's flow, U W D / n, split among the
//               bottom cells by the exact area of its circle inside each (circle_rectangle_area);
//   profile     nx nz values, or nx values the same through the depth;
// any with `blocked` x ranges (through the whole depth) and `blocked_regions` rectangles, closing each cell
// by the area fraction they cover; the open part takes the flow in proportion to its own, as in 1-D.
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/gas/staggered_grid.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

// The mean superficial velocity over the bottom, m/s (superficial_velocity, or the multiple of u_mf, m/s).
double mean_superficial_velocity(const Case& c, double u_mf);

// The superficial velocity per bottom cell (grid.nx values), m/s, >= 0, blocked ranges closed; their sum
// times dx is the plate's whole flow per unit depth. Throws hotbed::Error naming the key for holes outside
// the bed or a blocked range that leaves no gas through the plate. A plate that varies through the depth
// (the 2-D plate keys below, or a profile of nx nz values, with c.grid.nz > 1) gives the depth average of the
// 3-D function's values (grid.depth / c.grid.nz deep cells); with c.grid.nz = 1 its keys are refused.
std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid, double u_mf);

// One line describing the distributor, for `hotbed validate`.
std::string describe_distributor(const Case& c, const StaggeredGrid& grid, double u_mf);

// The superficial velocity per bottom cell of the 3-D grid: nx nz values, index i + nx k, m/s, >= 0; their
// sum times dx dz is the plate's whole flow, U W D (m^3/s). With grid.nz = 1 exactly the x-only values above.
// Throws hotbed::Error naming the key for round holes outside the plate or overlapping, a pattern leaving no
// hole or with a pitch below the hole diameter, a profile of neither nx nor nx nz values, blocking that
// leaves no gas through the plate, and 2-D plate keys with grid.nz = 1 (they could not act).
std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid3d& grid, double u_mf);

// One line describing the distributor on the 3-D grid, for `hotbed validate`.
std::string describe_distributor(const Case& c, const StaggeredGrid3d& grid, double u_mf);

// A round hole of a 2-D plate: its centre, m from the walls at x = 0 and z = 0.
struct PlateHole {
    double x = 0.0, z = 0.0;
};

// Whether the case has round holes (perforated with hole_positions_z or a pattern).
bool has_round_holes(const Case& c);

// The round holes' diameter, m: distributor.hole_diameter, 0 = the smaller of the bottom cell's dx and dz.
double round_hole_diameter(const Case& c, const StaggeredGrid3d& grid);

// The round holes' centres: (hole_positions, hole_positions_z), or the pattern's, row by row (z outer, x
// inner). A pattern is a lattice centred on the plate, holding every hole whose circle lies on the plate:
// "square" with spacing pitch in x and z; "triangular" with rows pitch sqrt(3)/2 apart in z, each row's
// holes pitch apart in x and the next row's offset by pitch / 2. Throws for a hole off the plate, two holes
// overlapping, a pitch below the diameter or a pattern leaving no hole.
std::vector<PlateHole> round_hole_centres(const Case& c, const StaggeredGrid3d& grid);

// The area of the disc x^2 + z^2 <= r^2 inside the rectangle [x0, x1] x [z0, z1] (x0 <= x1, z0 <= z1), m^2,
// in closed form (docs/physics.md, "The distributor on a 2-D plate").
double circle_rectangle_area(double r, double x0, double x1, double z0, double z1);

}  // namespace hotbed
