#pragma once
// The gas energy balance, Eq. (1) (Kaneko, Shiojima & Horio 1999), on the cell centres of the staggered grid:
//
//   (1)  d(eps T_g)/dt + div(eps u T_g) = Q_g / (rho_g c_p,g)
//
// explicit in time with first-order upwind convection (Section 2.3), finite volume. Q_g is given per cell as
// a heat rate (W) from the particles to the gas, Eq. (2) integrated over the cell, in the linear form
//   Q_g = A - B T_g,   A = sum h S T_p (W), B = sum h S (W/K)   (or the step-consistent a, b of
//   coupling/particle_energy.hpp: exchange_terms), evaluated at T_g^n (explicit_gas) or T_g^{n+1}
//   (semi_implicit).
//
// Fluxes: the SAME face fluxes as the continuity equation of SimpleSolver (gas/simple_solver.hpp),
//   F_f = eps_f^{n+1} u_f^{n+1} A_f  (m^3/s, + along +x / +y), eps_f the mean of the two cells,
//   distributor faces F = U_in A_y (the superficial inlet velocity), top faces eps of the top cell,
//   side-wall faces F = 0 (impermeable; adiabatic, assumption 9).
// Update per cell c, the conservative form  V (eps^{n+1} T^{n+1} - eps^n T^n)/dt + sum_f F_f T_up = Q/(rho c)
// (outward F, T_up the upwind cell's temperature) plus T_c^n r_c, r_c = V (eps^{n+1} - eps^n)/dt + sum_f F_f
// the continuity residual of the cell (zero for a converged SimpleSolver step, ~1e-10 relative otherwise):
//   eps^{n+1} V (T^{n+1} - T^n)/dt = sum_{inflow f} |F_f| (T_up,f - T_c^n) + Q/(rho c).
// A uniform temperature therefore stays exactly uniform with Q = 0 whatever the voidage does, and the global
// energy balance closes with the term rho c sum T_c r_c reported as continuity_defect (W, ~1e-10 of the
// inflow). continuity_correction = false drops the T_c r_c term: the plain conservative form, in which a
// uniform temperature stays uniform to the continuity residual of the velocity field.
// Boundaries: the distributor brings inlet_temperature with the flux U_in A_y; the top is an outlet whose
// upwind value is the cell's own T for outflow and for back-flow alike (zero gradient: back-flow carries the
// cell's temperature in, so it neither heats nor cools the cell); side walls adiabatic.
//
// Stability: the coefficient of T_c^n stays >= 0 (monotone, bounded) when the cell number
//   N_c = dt (sum_{inflow} |F_f| + B_c/(rho c) [explicit_gas only]) / (eps^{n+1} V)  <= 1.
// step() throws hotbed::Error naming the cell and N_c above settings.max_cell_number (default 1).
// Paper's numbers (dt = 1.3e-5 s, V = 1.368e-8 m^3, a dense cell eps ~ 0.4 holds ~16 particles of
// h S = 1.38e-3 W/K): the gas time constant eps rho c V/(sum h S) is 0.032 s (PP at 3.1 MPa), 0.0095 s (PE),
// 1.6e-3 s (PP ambient, rho_g = 1.495, h ~ 175): the exchange part of N_c is 4e-4, 1.4e-3 and 8e-3; the
// advective part U dt/(eps dy) is ~1e-3 (3 u_mf) to ~1e-2 (a 15.7 u_mf jet). Explicit is stable with a margin
// of ~100 or more; semi_implicit is there for stiffer cases (it does not conserve energy exactly against
// the particle update, which holds T_g^n).
//
// Wiring in a coupled step (exactly conservative between the phases):
//   1. particles: advance_particle_temperatures_in_cells (coupling/particle_energy.hpp) with T_g^n per cell
//      -> T_p^{n+1}, and A, B per cell with A - B T_g^n = the particles' heat to the gas / dt;
//   2. gas flow: SimpleSolver::step (eps^n -> eps^{n+1}, u^{n+1});
//   3. gas energy: GasEnergySolver::step (explicit_gas) with eps^n (the overload without voidage_old
//      remembers it: call remember_voidage(fields.voidage) once before the first gas step).
// When the gas is solved every n-th particle step, sum the particles' heat over the n steps into A (as a
// mean rate) and advance the gas energy with the gas step's dt.
//
// Index layout: gas/staggered_grid.hpp; velocities: gas/gas_state.hpp (interstitial u on the faces).
#include <cstddef>
#include <span>
#include <vector>

#include "hotbed/gas/gas_state.hpp"
#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

enum class ExchangeTreatment {
    explicit_gas,   // Q_g = A - B T_g^n: the exact counterpart of the particle update (which holds T_g^n)
    semi_implicit,  // Q_g = A - B T_g^{n+1}: unconditionally stable exchange
};

struct GasEnergySettings {
    ExchangeTreatment exchange = ExchangeTreatment::explicit_gas;
    bool continuity_correction = true;  // add T_c^n r_c (uniform T stays exactly uniform); see above
    double max_cell_number = 1.0;       // throw above this stability number N_c
    // Throw when ||r||_2 / Q_ref exceeds this (velocities/voidage not the continuity's: e.g. eps^n lost);
    // Q_ref = inlet volume flow + sum V |deps/dt| (as SimpleSettings). <= 0: no check.
    double max_continuity_residual = 1e-4;
};

// Energies relative to 0 K, rho c T per unit gas volume (c_p,g constant, assumption 7).
// Balance: stored_change = energy_in - energy_out + exchange + continuity_defect (+ imbalance: round-off).
struct GasEnergyReport {
    double energy_in = 0.0;            // W, rho c sum F T over the distributor faces (T_in for inflow)
    double energy_out = 0.0;           // W, rho c sum F T over the top faces (net: back-flow counts negative)
    double exchange = 0.0;             // W, sum of Q_g applied (particles -> gas)
    double stored_change = 0.0;        // W, rho c sum V (eps^{n+1} T^{n+1} - eps^n T^n) / dt
    double continuity_defect = 0.0;    // W, rho c sum T_c^n r_c (0 when continuity_correction is false)
    double imbalance = 0.0;            // W, stored_change - (in - out + exchange + defect): round-off
    double max_cell_number = 0.0;      // max N_c (the error names the cell when it is too large)
    double continuity_residual = 0.0;  // ||r||_2 / Q_ref of the fluxes used
    double outlet_temperature = 0.0;   // K, flux-weighted over the outflowing top faces (after the step)
};

// eps^n kept between the calls of the step overload without voidage_old (both solvers, 2-D and 3-D); `who`
// names the solver's function in the errors.
class RememberedVoidage {
  public:
    explicit RememberedVoidage(std::size_t cells) : values_(cells, 0.0) {}
    void remember(std::span<const double> voidage, const char* who);  // throws on a wrong size
    std::span<const double> values(const char* who) const;            // throws when none was remembered
    void save(StateWriter& w) const;
    void load(StateReader& r);

  private:
    std::vector<double> values_;
    bool have_ = false;
};

class GasEnergySolver {
  public:
    // rho_g (kg/m^3), c_p,g (J/kg/K). Allocates all work arrays (no allocation in step()).
    GasEnergySolver(const StaggeredGrid& grid, double gas_density, double gas_specific_heat,
                    GasEnergySettings settings = {});

    // Advance T_g from t^n to t^{n+1} = t^n + dt (s). Call AFTER SimpleSolver::step of the same step:
    //   fields.voidage = eps^{n+1}, fields.ux/uy = u^{n+1} (the velocities that satisfy continuity);
    //   voidage_old = eps^n (SimpleSolver::step overwrites fields.voidage_old with eps^{n+1}: save eps^n
    //   before); temperature: T_g per cell (K), T^n in, T^{n+1} out; exchange_a (W), exchange_b (W/K): Q_g =
    //   A - B T_g per cell; b >= 0; inlet_superficial_velocity: per bottom cell (nx values), m/s, as given to
    //   SimpleSolver::step; inlet_temperature: T_g,i, K.
    // Throws hotbed::Error on wrong sizes, N_c > max_cell_number (naming the cell), a continuity residual
    // above max_continuity_residual, or a non-finite result; temperature is unchanged when it throws.
    GasEnergyReport step(const GasFields& fields, std::span<const double> voidage_old,
                         std::span<double> temperature, std::span<const double> exchange_a,
                         std::span<const double> exchange_b,
                         std::span<const double> inlet_superficial_velocity, double inlet_temperature,
                         double dt);

    // The same, with eps^n = fields.voidage of the previous call of THIS overload, or the voidage given to
    // remember_voidage() since. Throws hotbed::Error when neither exists.
    GasEnergyReport step(const GasFields& fields, std::span<double> temperature,
                         std::span<const double> exchange_a, std::span<const double> exchange_b,
                         std::span<const double> inlet_superficial_velocity, double inlet_temperature,
                         double dt);

    // Set eps^n for the next step() without voidage_old (e.g. fields.voidage before the first gas step).
    void remember_voidage(std::span<const double> voidage);

    const StaggeredGrid& grid() const { return grid_; }
    double gas_density() const { return rho_; }
    double gas_specific_heat() const { return cp_; }
    const GasEnergySettings& settings() const { return settings_; }
    GasEnergySettings& settings() { return settings_; }

    // Checkpoints: the remembered eps^n.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

  private:
    // The sizes and dt. The face fluxes, T^n with its ghost ring (t_pad_), the cell update, the errors of a
    // bad step and the balance: the kernels shared with the 3-D solver (gas/gas_energy_kernels.hpp).
    void check_step_inputs(const GasFields& f, std::span<const double> voidage_old,
                           std::span<const double> temperature, std::span<const double> exchange_a,
                           std::span<const double> exchange_b, std::span<const double> inlet,
                           double dt) const;

    StaggeredGrid grid_;
    double rho_, cp_;
    GasEnergySettings settings_;
    std::vector<double> flux_x_, flux_y_;  // F_f, m^3/s
    std::vector<double> t_pad_;            // T^n with a ring of ghost cells, (nx + 2) x (ny + 2)
    std::vector<double> number_;           // stability number N_c per cell
    RememberedVoidage voidage_prev_;       // eps^n for the overload without voidage_old
};

// Flux-weighted mean temperature (K) of the gas leaving through the top faces: sum F T / sum F over the top
// faces with F = eps u_y A_y > 0 (eps of the top cell). With no outflow: the mean of the top row.
double outlet_temperature(const StaggeredGrid& grid, const GasFields& fields,
                          std::span<const double> temperature);

}  // namespace hotbed
