#pragma once
// The gas grid of Fig. 11: nx x ny cells over the bed, one particle diameter deep.
//   - cell centres (voidage, pressure, temperature): index cell(i, j) = i + nx * j,      0 <= i < nx, 0 <= j < ny
//   - vertical faces (u_x):   index face_x(i, j) = i + (nx + 1) * j, 0 <= i <= nx; face i is the LEFT face of cell i
//   - horizontal faces (u_y): index face_y(i, j) = i + nx * j,       0 <= j <= ny; face j is the BOTTOM face of cell j
// x is horizontal, y is up; the bed spans [0, width] x [0, height].
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hotbed {

struct StaggeredGrid {
    int nx = 0, ny = 0;
    double dx = 0.0, dy = 0.0;  // m
    double depth = 0.0;         // m, slab depth (the particle diameter)

    static StaggeredGrid over_bed(int nx, int ny, double width, double height, double depth) {
        return StaggeredGrid{nx, ny, width / nx, height / ny, depth};
    }
    double width() const { return nx * dx; }
    double height() const { return ny * dy; }
    double cell_volume() const { return dx * dy * depth; }  // m^3
    std::size_t cell_count() const { return std::size_t(nx) * ny; }
    std::size_t face_x_count() const { return std::size_t(nx + 1) * ny; }
    std::size_t face_y_count() const { return std::size_t(nx) * (ny + 1); }
    int cell(int i, int j) const { return i + nx * j; }
    int face_x(int i, int j) const { return i + (nx + 1) * j; }
    int face_y(int i, int j) const { return i + nx * j; }
    // Column / row of the cell holding x / y, clamped into the grid.
    int column_of(double x) const { return std::clamp(int(std::floor(x / dx)), 0, nx - 1); }
    int row_of(double y) const { return std::clamp(int(std::floor(y / dy)), 0, ny - 1); }
    int cell_of(double x, double y) const { return cell(column_of(x), row_of(y)); }
};

}  // namespace hotbed
