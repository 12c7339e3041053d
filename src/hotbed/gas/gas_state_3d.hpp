#pragma once
// The gas-phase fields on the 3-D staggered grid (layout: gas/staggered_grid_3d.hpp), as GasFields
// (gas/gas_state.hpp) with u_z on the z faces.
//   voidage, voidage_old, pressure:  per cell,   index grid.cell(i, j, k)
//   ux, uy, uz:                      per x, y, z face, index grid.face_x / face_y / face_z(i, j, k)
// ux, uy, uz are INTERSTITIAL gas velocities u (m/s, +x right, +y up, +z towards the back wall); the superficial
// velocity is eps * u. pressure is GAUGE pressure (Pa) relative to the outlet at the top face y = height
// (p = 0 there); it includes the gas's own hydrostatic head.
#include <cstddef>
#include <vector>

#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

struct GasFields3d {
    std::vector<double> voidage;      // eps at the new time t + dt (set by the caller)
    std::vector<double> voidage_old;  // eps at the old time t; SimpleSolver3d::step copies voidage into it at the end
    std::vector<double> pressure;     // Pa, gauge, cell centres
    std::vector<double> ux;           // m/s, x faces; the side-wall faces i = 0 and i = nx stay 0
    std::vector<double> uy;           // m/s, y faces; j = 0 is the distributor, j = ny the outlet
    std::vector<double> uz;           // m/s, z faces; the front and back wall faces k = 0 and k = nz stay 0

    static GasFields3d for_grid(const StaggeredGrid3d& grid, double initial_voidage) {
        GasFields3d f;
        f.voidage.assign(grid.cell_count(), initial_voidage);
        f.voidage_old.assign(grid.cell_count(), initial_voidage);
        f.pressure.assign(grid.cell_count(), 0.0);
        f.ux.assign(grid.face_x_count(), 0.0);
        f.uy.assign(grid.face_y_count(), 0.0);
        f.uz.assign(grid.face_z_count(), 0.0);
        return f;
    }
};

// Interstitial gas velocity at the centre of cell (i, j, k), Eqs. (A.13)-(A.14) with w: the mean of the two
// faces on each axis.
struct CellVelocity3d {
    double x = 0.0, y = 0.0, z = 0.0;  // m/s
};
inline CellVelocity3d cell_gas_velocity(const GasFields3d& f, const StaggeredGrid3d& grid, int i, int j, int k) {
    return {0.5 * (f.ux[grid.face_x(i, j, k)] + f.ux[grid.face_x(i + 1, j, k)]),
            0.5 * (f.uy[grid.face_y(i, j, k)] + f.uy[grid.face_y(i, j + 1, k)]),
            0.5 * (f.uz[grid.face_z(i, j, k)] + f.uz[grid.face_z(i, j, k + 1)])};
}

}  // namespace hotbed
