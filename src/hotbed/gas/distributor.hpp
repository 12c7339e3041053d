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
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

// The mean superficial velocity over the bottom, m/s (superficial_velocity, or the multiple of u_mf, m/s).
double mean_superficial_velocity(const Case& c, double u_mf);

// The superficial velocity per bottom cell (grid.nx values), m/s, >= 0, blocked ranges closed; their sum
// times dx is the plate's whole flow per unit depth. Throws hotbed::Error naming the key for holes outside
// the bed or a blocked range that leaves no gas through the plate.
std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid, double u_mf);

// One line describing the distributor, for `hotbed validate`.
std::string describe_distributor(const Case& c, const StaggeredGrid& grid, double u_mf);

}  // namespace hotbed
