#pragma once
// The gas energy balance, Eq. (1) (Kaneko, Shiojima & Horio 1999), on the cell centres of the 3-D grid
// (gas/staggered_grid_3d.hpp, issue 27):
//
//   (1)  d(eps T_g)/dt + div(eps u T_g) = Q_g / (rho_g c_p,g)
//
// the 2-D GasEnergySolver's scheme (gas/gas_energy.hpp gives it in full: explicit first-order upwind,
// the continuity correction T_c^n r_c, the exchange Q_g = A - B T_g explicit or semi-implicit, the stability
// number N_c, the report and its balance) with the back and front faces of each cell:
//   eps^{n+1} V (T^{n+1} - T^n)/dt = sum_{inflow f of the six} |F_f| (T_up,f - T_c^n) + Q/(rho c).
// Fluxes: the SAME face fluxes as the continuity equation of SimpleSolver3d (gas/simple_solver_3d.hpp),
//   F_f = eps_f^{n+1} u_f^{n+1} A_f (m^3/s; A_x = dy dz, A_y = dx dz, A_z = dx dy), eps_f the mean of the two
//   cells; distributor faces F = U_in A_y (U_in per bottom cell, index i + nx k); top faces eps of the top
//   cell; side walls (x) and back/front walls (z): F = 0 (impermeable, adiabatic).
// So the balance closes: stored_change = energy_in - energy_out + exchange + continuity_defect (+ round-off),
// and a uniform temperature stays exactly uniform with Q = 0 whatever the voidage does.
// A z-uniform problem (every layer the same, u_z = 0) gives every layer the 2-D solver's temperatures on the
// x-y grid with depth = nz dz (tests/gas3d/gas_energy_3d_test.cpp).
// Cut cells (set_open_fractions, gas/cut_cells_3d.hpp; docs/physics.md "The gas in a cylinder"): the fluxes
// are psi_f F_f (the inlet psi U_in A_y), the same as SimpleSolver3d's continuity, and a cell's capacity is
// phi eps V: the update above with eps -> phi eps. A blocked cell (phi = 0) holds the inlet temperature (set
// on entry), has no flux, no exchange (A = B = 0 there, whatever is given) and adds exact zeros to every sum.
// Without fractions: the box, bit for bit.
// Wiring in a coupled step: as in 2-D, after SimpleSolver3d::step, with eps^n (the overload without
// voidage_old remembers it: call remember_voidage(fields.voidage) once before the first gas step).
#include <span>
#include <vector>

#include "hotbed/gas/cut_cells_3d.hpp"
#include "hotbed/gas/gas_energy.hpp"
#include "hotbed/gas/gas_state_3d.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class GasEnergySolver3d {
  public:
    // rho_g (kg/m^3), c_p,g (J/kg/K). Allocates all work arrays (no allocation in step()).
    GasEnergySolver3d(const StaggeredGrid3d& grid, double gas_density, double gas_specific_heat,
                      GasEnergySettings settings = {});

    // Advance T_g from t^n to t^{n+1} = t^n + dt (s). Call AFTER SimpleSolver3d::step of the same step:
    //   fields.voidage = eps^{n+1}, fields.ux/uy/uz = u^{n+1}; voidage_old = eps^n (SimpleSolver3d::step
    //   overwrites fields.voidage_old: save eps^n before); temperature: T_g per cell (K), T^n in, T^{n+1}
    //   out; exchange_a (W), exchange_b (W/K) per cell: Q_g = A - B T_g, B >= 0; inlet_superficial_velocity:
    //   per bottom cell (nx nz values, index i + nx k), m/s, as given to SimpleSolver3d::step;
    //   inlet_temperature: T_g,i, K.
    // Throws hotbed::Error on wrong sizes, N_c > max_cell_number (naming the cell (i, j, k)), a continuity
    // residual above max_continuity_residual, or a non-finite result; temperature is unchanged when it
    // throws.
    GasEnergyReport step(const GasFields3d& fields, std::span<const double> voidage_old,
                         std::span<double> temperature, std::span<const double> exchange_a,
                         std::span<const double> exchange_b,
                         std::span<const double> inlet_superficial_velocity, double inlet_temperature,
                         double dt);

    // The same, with eps^n = fields.voidage of the previous call of THIS overload, or the voidage given to
    // remember_voidage() since. Throws hotbed::Error when neither exists.
    GasEnergyReport step(const GasFields3d& fields, std::span<double> temperature,
                         std::span<const double> exchange_a, std::span<const double> exchange_b,
                         std::span<const double> inlet_superficial_velocity, double inlet_temperature,
                         double dt);

    // Set eps^n for the next step() without voidage_old (e.g. fields.voidage before the first gas step).
    void remember_voidage(std::span<const double> voidage);

    // The open fractions (gas/cut_cells_3d.hpp), as SimpleSolver3d::set_open_fractions; empty: the box.
    // Throws hotbed::Error on wrong sizes.
    void set_open_fractions(const OpenFractions3d& fractions);
    const OpenFractions3d& open_fractions() const { return open_; }

    const StaggeredGrid3d& grid() const { return grid_; }
    double gas_density() const { return rho_; }
    double gas_specific_heat() const { return cp_; }
    const GasEnergySettings& settings() const { return settings_; }
    GasEnergySettings& settings() { return settings_; }

    // Checkpoints: the remembered eps^n (and the grid, checked on loading).
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

  private:
    // The sizes and dt; the face fluxes F_f (returns the inlet volume flow, m^3/s); T^n with its ghost cells
    // into t_pad_. The cell update, the errors and the balance: gas/gas_energy_kernels.hpp.
    void check_step_inputs(const GasFields3d& f, std::span<const double> voidage_old,
                           std::span<const double> temperature, std::span<const double> exchange_a,
                           std::span<const double> exchange_b, std::span<const double> inlet,
                           double dt) const;
    double face_fluxes(const GasFields3d& f, std::span<const double> inlet);
    void pad_temperature(std::span<const double> temperature, double inlet_temperature);
    // Cut cells: the fluxes times psi (returns the inlet flow sum psi U A); phi eps^{n+1}, phi eps^n and the
    // exchange into the *_open_ arrays (blocked cells: 1, 1, 0, 0), T = T_in in the blocked cells.
    double open_parts(const GasFields3d& f, std::span<const double> voidage_old, std::span<double> temperature,
                      std::span<const double> exchange_a, std::span<const double> exchange_b,
                      double inlet_temperature);

    StaggeredGrid3d grid_;
    double rho_, cp_;
    GasEnergySettings settings_;
    std::vector<double> flux_x_, flux_y_, flux_z_;  // F_f, m^3/s, in the layouts of ux, uy, uz
    // T^n with ghost cells, (nx + 2) x (ny + 2) x (nz + 2): each layer k as the 2-D solver's padded grid, at
    // layer k + 1; the ghost layers 0 and nz + 1 copy the back and front layers (their faces carry no flux).
    std::vector<double> t_pad_;
    std::vector<double> number_;      // stability number N_c per cell
    RememberedVoidage voidage_prev_;  // eps^n for the overload without voidage_old
    OpenFractions3d open_;            // empty: the box
    std::vector<double> eps_open_, eps0_open_, a_open_, b_open_;  // per cell, cut cells only
};

// Flux-weighted mean temperature (K) of the gas leaving through the top faces: sum F T / sum F over the top
// faces with F = eps u_y A_y > 0 (eps of the top cell). With no outflow: the mean of the nx nz top cells.
double outlet_temperature(const StaggeredGrid3d& grid, const GasFields3d& fields,
                          std::span<const double> temperature);
// The same over the open parts of the top faces (F = psi eps u_y A_y; the mean of the open top cells without
// outflow); the box's value for empty fractions.
double outlet_temperature(const StaggeredGrid3d& grid, const GasFields3d& fields,
                          std::span<const double> temperature, const OpenFractions3d& fractions);

}  // namespace hotbed
