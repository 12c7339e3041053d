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
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

// u_mf by Wen-Yu for the case's particles and gas, m/s.
double case_wen_yu_umf(const Case& c);

// The mean superficial velocity over the bottom, m/s (superficial_velocity, or the u_mf multiple).
double mean_superficial_velocity(const Case& c);

// The superficial velocity per bottom cell (grid.nx values), m/s, >= 0.
std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid);

// One line describing the distributor, for `hotbed validate`.
std::string describe_distributor(const Case& c, const StaggeredGrid& grid);

}  // namespace hotbed
