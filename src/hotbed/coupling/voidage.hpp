#pragma once
// Voidage of the gas cells from the particles (Kaneko, Shiojima & Horio 1999, Appendix B, Fig. 12): each
// particle's volume is split among the cells it overlaps by the exact part of the sphere inside each cell.
//
// Geometry: a sphere of radius r (each particle its own) centred at (x, y) in the mid-plane of the slab, which is one diameter deep,
// so the sphere spans the whole depth and a cell's share is the sphere's volume over the cell's x-y
// rectangle. Cells are at least one diameter of the largest particle wide and tall (dx, dy >= 2 r_max), so a sphere overlaps at most
// 2 x 2 cells. The split is computed from two normalized functions, in units of the particle volume V_p:
//   L(s)     the fraction left of (below) a face at signed distance s r from the centre (a cubic);
//   C(u, w)  the fraction in the quadrant {x < x_c + u r, y < y_c + w r} (closed form, see voidage.cpp);
// and the four cells receive C, L(w) - C, L(u) - C and 1 - L(u) - L(w) + C: the shares add up to V_p by
// construction, and they are C^1-continuous as the particle crosses a face (L'(+-1) = 0).
// A particle partly outside the grid (centre closer than r to the grid's edge, or beyond it) puts the outside
// part into the nearest cell, so the total volume is always conserved.
//
// The per-step functions take plain spans owned by the caller and allocate nothing.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

// V = 4/3 pi r^3, m^3 (the deposit's particle volume).
inline double sphere_volume_of_radius(double r) {
    return 4.0 / 3.0 * kPi * r * r * r;
}

// Whether every value is bit for bit `value` (true for none): the coupling's test for equal particles of the
// case's radius, which take the paths with the particle's 1/r, volume and diameter computed once. The bits
// are compared as integers: an OR reduction that vectorizes (a min/max one of doubles does not, and its
// dependency chain cost ~20 us for 14,000 particles).
inline bool all_equal_to(std::span<const double> v, double value) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
    std::uint64_t differ = 0;
    for (const double x : v) differ |= std::bit_cast<std::uint64_t>(x) ^ bits;
    return differ == 0;
}

// One particle's volume split over (at most) 4 cells. volume[] in m^3; slots 0..3 = (low x, low y),
// (high x, low y), (low x, high y), (high x, high y) of the 2 x 2 block around the cell face(s) nearest to
// the centre. Unused slots have volume exactly 0 and a valid cell index (a neighbour of the particle's cell);
// at the grid's edge two slots may name the same cell.
struct CellShare {
    int cell[4];
    double volume[4];
};

// L(s): fraction of a sphere's volume on the side x < s r of a plane at signed distance s r from its centre;
// 0 for s <= -1, 1 for s >= 1, (2 + 3 s - s^3) / 4 between (the spherical cap). Cost: 4 flops.
double sphere_fraction_below(double s);

// C(u, w): fraction of a sphere's volume in the quadrant {x < u r, y < w r} (coordinates from its centre,
// normalized by r). Closed form (derivation in voidage.cpp); costs one sqrt, four divisions and three
// rational-function atans (~30-50 ns) when the quadrant's corner lies inside the sphere's equatorial disc
// (u^2 + w^2 < 1), else only the polynomial L.
double sphere_quadrant_fraction(double u, double w);

// The split of the sphere (centre (x, y) m, radius r m) over the grid's cells. Requires g.dx, g.dy >= 2 r.
CellShare sphere_cell_shares(double x, double y, double r, const StaggeredGrid& g);

// sign x the sphere's volume, split as sphere_cell_shares (the deposit's split) splits it, added to the
// cells' solid_volume (m^3, g.cell_count() values): the volume of a particle fed (+1) or withdrawn (-1).
void add_sphere_volume(double x, double y, double r, double sign, const StaggeredGrid& g,
                       std::span<double> solid_volume);

// The solid volume of every cell over the cell's volume, (0, 1] for a voidage in [0, 1): the first cell
// (lowest index) where 1 - V_s / V_cell is not in (0, 1] (more solid than the cell holds, or not a number),
// or -1. What the voidage clamp of voidage_from_solids hides; the run's health check reads it.
int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid& g);

// Per cell (spans of g.cell_count()): the solid volume (m^3) and the solids' volume-weighted mean velocity
// (m/s; 0 in empty cells) of the particles at x, y (m) with velocity vx, vy (m/s) and radius r (m, one per
// particle; when all are equal, 1/r and the volume are computed once, so no division per particle).
// Overwrites the output spans. If shares is not empty (size = particle count), it receives each particle's
// split, so the same weights can bring cell quantities back to the particles (see gather_from_cells).
// Cost (measured on this project's shared 2-core AMD EPYC VM, g++ 12 -O2/-O3, 14,000 particles spread over
// the lower 0.15 m of the paper's 41 x 105 grid): ~185 us when the machine is quiet (~250 us under load),
// ~13 ns per particle, of which the 12 scattered read-modify-writes alone are ~65 us and the corner function
// (needed by the ~7 % of particles that reach a vertical and a horizontal face) ~45 us; ~+10 us when shares
// are kept. No allocation; no division per particle except in the corner function (and 1/r for mixed sizes).
void deposit_solids(std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                    std::span<const double> vy, std::span<const double> r, const StaggeredGrid& g,
                    std::span<double> solid_volume, std::span<double> solid_vx, std::span<double> solid_vy,
                    std::span<CellShare> shares = {});

// Per-cell sums of three quantities over the particles' shares that do not depend on the number of threads:
// the particles in fixed chunks of kChunk, each chunk summed in particle order into its own cell arrays over
// the grid rows it reaches (particles are sorted by DEM cell row, so a chunk reaches a few rows), then per
// cell the chunks added in chunk order. The chunk arrays are zero between calls. The windows of a prepare()
// serve any number of sums over the same positions (each reduce() zeroes them for the next).
class ChunkedCellSums {
public:
    static constexpr std::size_t kChunk = 1024;  // particles per chunk

    ChunkedCellSums() = default;
    ChunkedCellSums(std::size_t particles, const StaggeredGrid& g);
    std::size_t chunks() const { return window_lo_.size(); }
    // Each chunk's window: the rows of cells its particles can reach (their rows +- 1), from the particles'
    // heights y and radius r. Particles are sorted by cell row by row, so a chunk's window is a few rows:
    // the storage is about chunks x (a few rows), not chunks x cells. Grows the storage only if a window
    // is taller than ever before (allocation then, never in a steady run).
    void prepare(std::span<const double> y, const StaggeredGrid& g, int threads);
    // Chunk k's arrays: cell c's three sums at [3 (c - first_cell(k)) .. + 2], for c in the window.
    double* chunk(std::size_t k) { return sums_.data() + offset_[k]; }
    std::size_t first_cell(std::size_t k) const { return std::size_t(window_lo_[k]) * std::size_t(nx_); }
    // out0..out2 (cell_count values) := the sums; the windows are zeroed again (they stay as they are until
    // the next prepare). Runs on `threads`.
    void reduce(double* out0, double* out1, double* out2, int threads);

private:
    static constexpr int kMaxRow = 128;  // cells of a row reduced at once
    int nx_ = 0, ny_ = 0;
    std::vector<double> sums_;
    std::vector<std::size_t> offset_;        // per chunk: start of its window in sums_
    std::vector<int> window_lo_, window_hi_;  // per chunk: its window's rows
};

// deposit_solids for the coupling's per-step use: shares kept, the particles in sums' chunks on `threads`
// OpenMP threads; bit-identical for any number of threads (not to the serial version: another order of the
// sums per cell). No allocation. Returns whether all radii were equal (the fast path was taken).
bool deposit_solids(std::span<const double> x, std::span<const double> y, std::span<const double> vx,
                    std::span<const double> vy, std::span<const double> r, const StaggeredGrid& g,
                    std::span<double> solid_volume, std::span<double> solid_vx, std::span<double> solid_vy,
                    std::span<CellShare> shares, ChunkedCellSums& sums, int threads);

// After deposit_solids(..., shares, sums, threads) at the same positions: per cell, sum_k V_k / d_l (m^2)
// over the particles' shares (V_k m^3 of particle l of diameter d_l = 2 r_l inside the cell), the
// denominator of the cell's Sauter mean diameter d_32 = sum V / sum (V / d) (drag.hpp, mixed sizes). The same
// chunks as the deposit: bit-identical for any number of threads. scratch_a, scratch_b: cell_count() each,
// overwritten. One division per particle.
void deposit_volume_over_diameter(std::span<const CellShare> shares, std::span<const double> r,
                                  const StaggeredGrid& g, std::span<double> volume_over_diameter,
                                  std::span<double> scratch_a, std::span<double> scratch_b, ChunkedCellSums& sums,
                                  int threads);

// Voidage eps = 1 - V_s / V_cell per cell, clamped below at min_voidage. Why the clamp: soft spheres overlap
// while in contact, and particles pushed partly outside the grid are clamped into the edge cells, so a cell
// can momentarily report more solid than fits; eps -> 0 would make the drag (1/eps in Ergun) and the gas
// continuity equation singular. A perfect hexagonal monolayer of spheres in a one-diameter slab already has
// eps = 1 - pi / (3 sqrt 3) = 0.395, so a clamp such as 0.2 only guards against unphysical states.
void voidage_from_solids(std::span<const double> solid_volume, const StaggeredGrid& g,
                         std::span<double> voidage, double min_voidage = 0.2);
// One cell of voidage_from_solids: max(min_voidage, 1 - V_s / V_cell).
inline double voidage_of_solid(double solid_volume, double inv_cell_volume, double min_voidage) {
    return std::max(min_voidage, 1.0 - solid_volume * inv_cell_volume);
}

// A cell field interpolated to a particle with its volume shares as weights: sum_k V_k f(cell_k) / sum_k V_k.
inline double gather_from_cells(const CellShare& s, std::span<const double> cell_field) {
    const double total = s.volume[0] + s.volume[1] + s.volume[2] + s.volume[3];
    return (s.volume[0] * cell_field[s.cell[0]] + s.volume[1] * cell_field[s.cell[1]] +
            s.volume[2] * cell_field[s.cell[2]] + s.volume[3] * cell_field[s.cell[3]]) /
           total;
}

}  // namespace hotbed
