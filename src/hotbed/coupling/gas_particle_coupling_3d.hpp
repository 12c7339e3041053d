#pragma once
// Two-way coupling of the particles and the gas on the 3-D gas grid (issue 27): the physics of the 2-D
// coupling (coupling/gas_particle_coupling.hpp, Appendix A-B) with the gas resolved through the depth, so
// that the gas has a velocity w (u_z) and every cell is a box:
//   1. deposit: each sphere's volume split exactly over the (at most 2 x 2 x 2) boxes it overlaps: a cap
//      (one face cuts it), Appendix B's quadrant function (two faces, coupling/voidage.hpp) or the octant
//      volume of coupling/sphere_box_volume.hpp (three); the edge cells reach to infinity, so the pieces add
//      up to the sphere's volume -> voidage (clamped at min_voidage), the volume-weighted mean particle
//      velocity in 3 components, and with mixed sizes the cell's Sauter mean d_32 = sum V / sum (V / d);
//   2. exchange coefficients from the gas velocity at the cell centres (Eqs. A.13-A.15 with w):
//        eps < 0.8  Ergun (Eq. A.9): beta_c from the cell's slip |u - v_bar| (3 components), the cell's drag
//                   beta_c V (u - v_bar) shared among its particles by their volume in the cell;
//        eps >= 0.8 Wen-Yu (Eqs. A.10-A.12): per particle, gamma_l (u - v_l) with its own 3-component
//                   velocity and diameter, weighted by V_k / V_l; beta_c = sum w gamma / V and
//                   v_s = sum w gamma v_l / sum w gamma;
//        gas.drag_law = "beetstra": every cell per particle (drag.hpp);
//   3. after the gas step, the force on every particle: its share of the drag at the new gas velocity (the
//      opposite of what the gas received) plus Eq. (A.16), -V_p grad p = V_p (f / eps - rho_g g), now with
//      a z component; buoyancy on y.
// Cut cells (set_open_fractions, gas/cut_cells_3d.hpp; docs/physics.md "The gas in a cylinder"): a cell's
// volume is its open part phi V, so eps = 1 - V_s/(phi V) and beta = sum w gamma/(phi V); a blocked cell
// (phi = 0) has eps = 1 and no drag: a sphere's piece there (the particles' wall is the true circle, and a
// soft sphere presses a little past it) goes whole to the nearest open cell of the same row (the least x-z
// distance between the cell centres, the lowest index on a tie), in the deposit, the forces and
// add_exchanged_voidage alike, so the total solid volume stays the particles'. Without fractions: the box.
// Equal particles of the case's diameter use V_p = pi d^3 / 6 computed once; otherwise each particle's own.
// The per-cell sums are made in fixed chunks of particles (ChunkedCellSums3d): independent of the number of
// threads. Nothing is allocated per step once the windows have grown to the bed's extent.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "hotbed/coupling/drag.hpp"
#include "hotbed/coupling/gas_particle_coupling.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/gas/cut_cells_3d.hpp"
#include "hotbed/gas/gas_state_3d.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

// Per particle: its volume over the (at most 2 x 2 x 2) cells it overlaps, m^3, x fastest, then y, then z;
// unused slots have volume 0 and a valid cell (the first slot's).
struct CellPieces3d {
    int cell[8];
    double volume[8];
};

// Per-cell sums of four quantities over the particles' pieces, independent of the number of threads: the
// particles in fixed chunks of kChunk, each chunk summed in particle order into its own window, then per cell
// the chunks added in chunk order. A chunk's window is the y rows its spheres reach, [y - r, y + r], over
// all x and z; the particles are sorted by DEM cell row (y-major), so a window is a row or two. Inside a
// window the cells are in row-major order (j, then k, then i; slots() below), 4 sums per cell. Storage:
// about (particles / kChunk) x (rows per window) x nx nz x 4 doubles.
class ChunkedCellSums3d {
public:
    static constexpr std::size_t kChunk = 1024;  // particles per chunk
    static constexpr int kSums = 4;              // quantities per cell

    ChunkedCellSums3d() = default;
    ChunkedCellSums3d(std::size_t particles, const StaggeredGrid3d& g);
    // The chunks of another number of particles; the storage is kept (it grows in prepare if needed).
    void resize(std::size_t particles);
    std::size_t chunks() const { return window_lo_.size(); }
    // The windows from the particles' heights y and radii r (m). Grows the storage only if the windows need
    // more than ever before (never in a steady run).
    void prepare(std::span<const double> y, std::span<const double> r, int threads);
    // Chunk k's window: cell c's sums at [kSums (slot(c) - first_slot(k)) .. + 3].
    double* chunk(std::size_t k) { return sums_.data() + offset_[k]; }
    int first_slot(std::size_t k) const { return window_lo_[k] * row_cells_; }
    // Whether slot s (slots()[c]) lies in chunk k's window (for assertions).
    bool in_window(std::size_t k, int s) const {
        return s >= first_slot(k) && s < (window_hi_[k] + 1) * row_cells_;
    }
    const int* slots() const { return slot_.data(); }
    // out0..out3 (cell_count values each) := the sums; the windows are zeroed for the next prepare.
    void reduce(double* out0, double* out1, double* out2, double* out3, int threads);

private:
    static constexpr int kPiece = 128;  // cells of a row reduced at once
    int nx_ = 0, ny_ = 0, nz_ = 0, row_cells_ = 0;
    double dy_ = 0;
    std::vector<int> slot_;  // per cell (i, j, k): (j nz + k) nx + i, its place in a row-major window
    std::vector<double> sums_;
    std::vector<std::size_t> offset_;         // per chunk: start of its window in sums_
    std::vector<int> window_lo_, window_hi_;  // per chunk: its window's rows
};

class GasParticleCoupling3d {
public:
    GasParticleCoupling3d(const StaggeredGrid3d& grid, const CouplingProperties& props, std::size_t particles);
    // The per-particle arrays for another number of particles (continuous operation).
    void resize_particles(std::size_t particles);
    // The open fractions of the gas grid's cells (gas/cut_cells_3d.hpp); empty: the box. Throws
    // hotbed::Error on wrong sizes or where no cell is open.
    void set_open_fractions(const OpenFractions3d& fractions);
    // The open cell that takes a cell's pieces: c itself when open (always, for the box).
    int receiving_cell(int c) const { return redirect_.empty() ? c : redirect_[std::size_t(c)]; }

    // Step 1: fields.voidage from p.x, p.y, p.z, p.radius (clamped at props.min_voidage); keeps the pieces.
    void deposit(const Particles& p, GasFields3d& fields);
    // Particles fed or withdrawn after the last deposit: solid_change holds their volumes as
    // add_sphere_volume splits them (m^3 per cell, + fed, - withdrawn); each cell's voidage moves by
    // eps(S + dS) - eps(S), S the last deposit's solid volume. solid_change is zeroed.
    void add_exchanged_voidage(std::span<double> solid_change, std::span<double> voidage) const;
    // Step 2: beta and v_s per cell from the gas velocity in `fields` (after deposit).
    void exchange_coefficients(const Particles& p, const GasFields3d& fields);
    // Step 3: the gas force on every particle, written to p.gas_fx, gas_fy, gas_fz (after the gas step).
    CouplingTotals particle_forces(Particles& p, const GasFields3d& fields);

    std::span<const double> beta() const { return beta_; }
    std::span<const double> drag_solid_vx() const { return drag_vx_; }
    std::span<const double> drag_solid_vy() const { return drag_vy_; }
    std::span<const double> drag_solid_vz() const { return drag_vz_; }
    std::span<const double> solid_volume() const { return solid_volume_; }
    std::span<const double> solid_vx() const { return solid_vx_; }
    std::span<const double> solid_vy() const { return solid_vy_; }
    std::span<const double> solid_vz() const { return solid_vz_; }
    std::span<const CellPieces3d> pieces() const { return pieces_; }
    // The diameter of the cell's Ergun law and Beetstra's <d>: the case's d_p when all particles have it,
    // else the Sauter mean d_32 of the cell's pieces (d_p in empty cells), m. Valid after deposit.
    double cell_diameter(int c) const { return equal_sizes_ ? props_.diameter : sauter_[c]; }
    bool equal_sizes() const { return equal_sizes_; }
    const StaggeredGrid3d& grid() const { return grid_; }

private:
    // The per-piece coefficients (coefficient_) and their per-cell sums, per_piece(l, c, slip) = gamma_l / V_l.
    template <class PerPiece>
    void piece_coefficients(const Particles& p, PerPiece per_piece);
    void cell_laws(const GasFields3d& fields);  // step 2's per-cell part
    void sauter_diameters(const Particles& p);   // d_32 per cell (mixed sizes)
    void cell_forces(const GasFields3d& fields); // step 3's per-cell part

    StaggeredGrid3d grid_;
    CouplingProperties props_;
    double particle_volume_;
    std::vector<double> solid_volume_, solid_vx_, solid_vy_, solid_vz_;  // per cell
    std::vector<double> beta_, drag_vx_, drag_vy_, drag_vz_;             // per cell, for the gas solver
    std::vector<double> gamma_sum_, gamma_vx_, gamma_vy_, gamma_vz_;     // per cell, Wen-Yu sums
    std::vector<double> gas_ux_, gas_uy_, gas_uz_;                       // cell-centre gas velocity
    std::vector<unsigned char> ergun_;                                   // per cell: Ergun (1) or not (0)
    std::vector<double> ergun_share_;        // per cell: beta V / V_s (Ergun; kg/m^3/s), else 0
    std::vector<WenYuCellFactors> wen_yu_;   // per cell (0 in Ergun cells)
    std::vector<BeetstraCellFactors> beetstra_;  // per cell (drag_law beetstra only)
    std::vector<double> sauter_;             // per cell: d_32 (mixed sizes only), m
    bool equal_sizes_ = true;
    struct CellForce {                            // per cell, what particle_forces reads
        double ux = 0, uy = 0, uz = 0;            // gas velocity at the centre, m/s
        double drag_x = 0, drag_y = 0, drag_z = 0;  // Ergun drag per unit piece volume, N/m^3 (0 in Wen-Yu cells)
        double press_x = 0, press_y = 0, press_z = 0;  // f / eps of Eq. (A.16), N/m^3
    };
    std::vector<CellForce> cell_force_;
    static constexpr int kBlock = 128;           // particles per block of the exchange loop
    std::vector<CellPieces3d> pieces_;           // per particle
    ChunkedCellSums3d sums_;
    std::vector<std::array<double, 8>> coefficient_;  // per particle and piece: Wen-Yu / Beetstra, kg/s (else 0)
    std::vector<CouplingTotals> chunk_totals_;
    // Cut cells (empty for the box): per cell its open volume phi V (m^3) and the cell taking its pieces.
    std::vector<double> open_volume_;
    std::vector<int> redirect_;
};

// sign x the sphere's volume (centre x, y, z m, radius r m) split as the deposit splits it, added to
// solid_volume (m^3, g.cell_count() values): a particle fed (+1) or withdrawn (-1).
void add_sphere_volume(double x, double y, double z, double r, double sign, const StaggeredGrid3d& g,
                       std::span<double> solid_volume);

// The first cell (lowest index) whose 1 - V_s / V_cell is not in (0, 1] (more solid than it holds, or not
// a number), or -1: what the voidage clamp hides; the run's health check reads it.
int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid3d& g);
// The same with the cells' open volumes phi V (blocked cells: no solid expected); empty fractions: the box's.
int first_cell_without_voidage(std::span<const double> solid_volume, const StaggeredGrid3d& g,
                               const OpenFractions3d& fractions);

}  // namespace hotbed
