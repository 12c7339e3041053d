#pragma once
// The 3-D gas grid (issue 27): nx x ny x nz cells over the bed, the 2-D grid of Fig. 11 (gas/staggered_grid.hpp)
// resolved through the depth.
//   - cell centres (voidage, pressure):  index cell(i, j, k)   = i + nx (j + ny k),           0 <= k < nz
//   - x faces (u_x): index face_x(i, j, k) = i + (nx + 1) (j + ny k), 0 <= i <= nx; face i is the LEFT face of cell i
//   - y faces (u_y): index face_y(i, j, k) = i + nx (j + (ny + 1) k), 0 <= j <= ny; face j is the BOTTOM face of cell j
//   - z faces (u_z): index face_z(i, j, k) = i + nx (j + ny k),       0 <= k <= nz; face k is the face of cell k at the lower z
// x is horizontal (side walls x = 0, width), y is up (distributor y = 0, outlet y = height), z is the depth
// (front wall z = 0, back wall z = depth, as dem/particles.hpp names them). A z layer k of cells has the 2-D grid's layout, offset by nx ny k.
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hotbed {

struct StaggeredGrid3d {
    int nx = 0, ny = 0, nz = 0;
    double dx = 0.0, dy = 0.0, dz = 0.0;  // m

    static StaggeredGrid3d over_bed(int nx, int ny, int nz, double width, double height, double depth) {
        return StaggeredGrid3d{nx, ny, nz, width / nx, height / ny, depth / nz};
    }
    double width() const { return nx * dx; }
    double height() const { return ny * dy; }
    double depth() const { return nz * dz; }
    double cell_volume() const { return dx * dy * dz; }  // m^3
    std::size_t cell_count() const { return std::size_t(nx) * ny * nz; }
    std::size_t face_x_count() const { return std::size_t(nx + 1) * ny * nz; }
    std::size_t face_y_count() const { return std::size_t(nx) * (ny + 1) * nz; }
    std::size_t face_z_count() const { return std::size_t(nx) * ny * (nz + 1); }
    int cell(int i, int j, int k) const { return i + nx * (j + ny * k); }
    int face_x(int i, int j, int k) const { return i + (nx + 1) * (j + ny * k); }
    int face_y(int i, int j, int k) const { return i + nx * (j + (ny + 1) * k); }
    int face_z(int i, int j, int k) const { return i + nx * (j + ny * k); }
    // Column / row / layer of the cell holding x / y / z, clamped into the grid.
    int column_of(double x) const { return std::clamp(int(std::floor(x / dx)), 0, nx - 1); }
    int row_of(double y) const { return std::clamp(int(std::floor(y / dy)), 0, ny - 1); }
    int layer_of(double z) const { return std::clamp(int(std::floor(z / dz)), 0, nz - 1); }
    int cell_of(double x, double y, double z) const { return cell(column_of(x), row_of(y), layer_of(z)); }
};

}  // namespace hotbed
