#pragma once
// Two-way coupling of the particles and the gas (Appendix A-B):
//   1. deposit: each particle's volume split among the cells it overlaps (Appendix B) -> voidage, and the
//      volume-weighted mean particle velocity per cell; with mixed sizes also the cell's Sauter mean
//      diameter d_32 = sum V / sum (V / d) over the shares (the diameter of the cell's Ergun law);
//   2. exchange coefficients from the gas velocity at the cell centres (Eqs. A.13-A.15):
//        eps < 0.8  Ergun (Eq. A.9): beta_c from the cell's slip |u - v_bar|; the cell's drag
//                   beta_c V (u - v_bar) is shared among its particles by their volume in the cell;
//        eps >= 0.8 Wen-Yu (Eqs. A.10-A.12): per particle, gamma_l (u - v_l) with its own velocity and
//                   diameter d_l, weighted by the part of the particle inside the cell (V_k / V_l); the gas
//                   sees beta_c = sum w gamma / V and v_s = sum w gamma v_l / sum w gamma;
//        gas.drag_law = "beetstra": every cell as the Wen-Yu cells, with gamma_l of Beetstra et al. (2007)
//                   from the cell's voidage and d_32 and the particle's own d_l (drag.hpp);
//      the gas solver takes beta_c and v_s per cell (drag implicit);
//   3. after the gas step, the force on every particle: its share of the drag at the new gas velocity
//      (exactly the opposite of what the gas received), plus the pressure-gradient force of Eq. (A.16),
//      -V_p grad p = V_p (f / eps - rho_g g), which includes buoyancy, V_p each particle's own.
// Particle volumes: equal particles of the case's diameter (the paper's beds) use V_p = pi d^3 / 6 and d
// computed once (bit-identical to the monodisperse code); otherwise each particle's 4/3 pi r^3 and 2 r.
// The drag's voidage factor follows `gas.drag_law` (see coupling/drag.hpp).
#include <array>
#include <span>
#include <vector>

#include "hotbed/coupling/drag.hpp"
#include "hotbed/coupling/voidage.hpp"
#include "hotbed/dem/particles.hpp"
#include "hotbed/gas/gas_state.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

struct CouplingProperties {
    double gas_density = 0;    // rho_g, kg/m^3
    double gas_viscosity = 0;  // mu_g, Pa s
    double diameter = 0;       // d_p, m: the case's particle diameter (equal particles of it take the fast path)
    DragLaw drag_law = DragLaw::gidaspow;
    double min_voidage = 0.2;  // clamp of the deposited voidage (coupling/voidage.hpp)
    int threads = 1;           // OpenMP threads of the per-particle loops
};

struct CouplingTotals {
    double drag_x = 0, drag_y = 0;        // total drag on the particles, N
    double pressure_x = 0, pressure_y = 0;  // total pressure-gradient force (incl. buoyancy), N
    double drag_z = 0, pressure_z = 0;    // through the depth: the 3-D gas's (0 with the depth-averaged gas)
};

class GasParticleCoupling {
public:
    GasParticleCoupling(const StaggeredGrid& grid, const CouplingProperties& props, std::size_t particles);
    // The per-particle arrays for another number of particles (continuous operation); the chunked sums are
    // made again only when the number of chunks changes.
    void resize_particles(std::size_t particles);

    // Step 1: fields.voidage from the particles; keeps the shares for steps 2-3.
    void deposit(const Particles& p, GasFields& fields);
    // Particles fed or withdrawn after the last deposit (Simulation::exchange_particles): solid_change holds
    // their volumes as add_sphere_volume splits them (m^3 per cell, + fed, - withdrawn). Each cell's
    // voidage moves by eps(S + dS) - eps(S), S the last deposit's solid volume and eps its clamp
    // (voidage_from_solids): the change the last deposit would have shown had the exchange come before it.
    // solid_change is zeroed.
    void add_exchanged_voidage(std::span<double> solid_change, std::span<double> voidage) const;
    // Step 2: beta and v_s per cell from the gas velocity in `fields` (call after deposit).
    void exchange_coefficients(const Particles& p, const GasFields& fields);
    // Step 3: the gas force on every particle, written to p.gas_fx, p.gas_fy (call after the gas step).
    CouplingTotals particle_forces(Particles& p, const GasFields& fields);

    std::span<const double> beta() const { return beta_; }
    std::span<const double> drag_solid_vx() const { return drag_vx_; }
    std::span<const double> drag_solid_vy() const { return drag_vy_; }
    std::span<const double> solid_volume() const { return solid_volume_; }
    std::span<const double> solid_vx() const { return solid_vx_; }
    std::span<const double> solid_vy() const { return solid_vy_; }
    std::span<const CellShare> shares() const { return shares_; }
    // The diameter of each cell's Ergun law and Beetstra's <d>: the case's d_p when all particles have it,
    // else the Sauter mean d_32 of the cell's shares (d_p in empty cells), m. Valid after deposit.
    double cell_diameter(int c) const { return equal_sizes_ ? props_.diameter : sauter_[c]; }
    // Whether the last deposit found every particle of the case's diameter.
    bool equal_sizes() const { return equal_sizes_; }
    const StaggeredGrid& grid() const { return grid_; }

  private:
    // The per-particle shares' coefficients (coefficient_) and their per-cell sums into sums_, with
    // per_share(l, c, slip) = gamma_l / V_l of particle l in cell c (defined in the .cpp).
    template <class PerShare>
    void share_coefficients(const Particles& p, PerShare per_share);

    StaggeredGrid grid_;
    CouplingProperties props_;
    double particle_volume_;
    std::vector<double> solid_volume_, solid_vx_, solid_vy_;  // per cell
    std::vector<double> beta_, drag_vx_, drag_vy_;            // per cell, for the gas solver
    std::vector<double> gamma_sum_, gamma_vx_, gamma_vy_;     // per cell, Wen-Yu sums
    std::vector<double> gas_ux_, gas_uy_;                     // cell-centre gas velocity (A.13-A.14)
    std::vector<unsigned char> ergun_;                        // per cell: Ergun (1) or Wen-Yu (0)
    std::vector<double> ergun_share_;                      // per cell: beta V / V_s (Ergun; kg/m^3/s), else 0
    std::vector<WenYuCellFactors> wen_yu_;                 // per cell: Wen-Yu factors (0 in Ergun cells)
    std::vector<BeetstraCellFactors> beetstra_;            // per cell (drag_law beetstra only)
    std::vector<double> sauter_;                           // per cell: d_32 (mixed sizes only), m
    bool equal_sizes_ = true;                              // every particle of the case's diameter
    struct CellForce {                    // per cell, what particle_forces reads (one cache line's worth)
        double ux = 0, uy = 0;            // gas velocity at the centre, m/s
        double drag_x = 0, drag_y = 0;    // Ergun drag per unit share volume, N/m^3 (0 in Wen-Yu cells)
        double press_x = 0, press_y = 0;  // f / eps of Eq. (A.16), N/m^3
        double ergun = 0;                 // Ergun drag coefficient per unit share volume, kg/m^3/s (0 in Wen-Yu
                                          // cells): a slab's drag through the depth
    };
    std::vector<CellForce> cell_force_;
    static constexpr int kBlock = 128;                // particles per block of the exchange loop
    std::vector<CellShare> shares_;                   // per particle
    ChunkedCellSums sums_;                            // the per-cell sums of deposit and Wen-Yu
    std::vector<std::array<double, 4>> coefficient_;  // per particle and share: Wen-Yu, kg/s (else 0)
    std::vector<CouplingTotals> chunk_totals_;        // particle_forces' totals per chunk of particles
};

}  // namespace hotbed
