#pragma once
// The gas-phase fields on the staggered grid of Fig. 11 (layout: gas/staggered_grid.hpp).
//   voidage, voidage_old, pressure:  per cell,   index grid.cell(i, j)
//   ux:                              per x face, index grid.face_x(i, j) (face i = LEFT face of cell i)
//   uy:                              per y face, index grid.face_y(i, j) (face j = BOTTOM face of cell j)
// ux, uy are INTERSTITIAL gas velocities u (m/s, +x right, +y up); the superficial velocity is eps * u.
// pressure is GAUGE pressure (Pa) relative to the outlet at the top face y = height (p = 0 there);
// it includes the gas's own hydrostatic head. The caller adds the operating pressure.
#include <cstddef>
#include <vector>

#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

struct GasFields {
    std::vector<double> voidage;      // eps at the new time t + dt (set by the caller from the particles)
    std::vector<double> voidage_old;  // eps at the old time t; SimpleSolver::step copies voidage into it at the end
    std::vector<double> pressure;     // Pa, gauge, cell centres
    std::vector<double> ux;           // m/s, x faces; the wall faces i = 0 and i = nx stay 0
    std::vector<double> uy;           // m/s, y faces; j = 0 is the distributor, j = ny the outlet

    static GasFields for_grid(const StaggeredGrid& grid, double initial_voidage) {
        GasFields f;
        f.voidage.assign(grid.cell_count(), initial_voidage);
        f.voidage_old.assign(grid.cell_count(), initial_voidage);
        f.pressure.assign(grid.cell_count(), 0.0);
        f.ux.assign(grid.face_x_count(), 0.0);
        f.uy.assign(grid.face_y_count(), 0.0);
        return f;
    }
};

// Interstitial gas velocity at the centre of cell (i, j), Eqs. (A.13)-(A.14): the mean of the two faces.
struct CellVelocity {
    double x = 0.0, y = 0.0;  // m/s
};
inline CellVelocity cell_gas_velocity(const GasFields& f, const StaggeredGrid& grid, int i, int j) {
    return {0.5 * (f.ux[grid.face_x(i, j)] + f.ux[grid.face_x(i + 1, j)]),
            0.5 * (f.uy[grid.face_y(i, j)] + f.uy[grid.face_y(i, j + 1)])};
}

}  // namespace hotbed
