#pragma once
// The gas phase in 3-D (issue 27 item 1): the Anderson-Jackson equations (A.1)-(A.2) for an incompressible,
// inviscid gas of constant density rho_g on the 3-D staggered grid (gas/staggered_grid_3d.hpp), advanced by
// SIMPLE with explicit first-order upwind convection, as the 2-D SimpleSolver (gas/simple_solver.hpp, whose
// header gives the scheme in full) with u_z on the z faces:
//
//   (A.1)  d(eps)/dt + div(eps u) = 0
//   (A.2)  rho_g [d(eps u)/dt + div(eps u u)] = -eps grad p - f + eps rho_g g,    g = (0, -9.81, 0) m/s^2
//          f = beta (u - v_s), beta and v_s given PER CELL; on a face the mean of the two cells' drags at the
//          face velocity: f_face = beta_f u - (beta v_s)_f, beta_f = (beta_1 + beta_2)/2,
//          (beta v_s)_f = (beta_1 v_s,1 + beta_2 v_s,2)/2 (the 2-D solver's per-face coefficient).
//
// Discretisation: the 2-D solver's, with the areas A_x = dy dz, A_y = dx dz, A_z = dx dy, V = dx dy dz, the
// convection of each velocity through the six faces of its staggered control volume, and the 7-point
// pressure correction  sum_f k_f (p'_c - p'_nb) = -r_c,  k_f = eps_f^2 A_f/(a_f h_f), solved by
// PressureSolver3d (hypre, PFMG-preconditioned CG; gas/pressure_3d.hpp).
// Boundaries (the 2-D solver's, and the front and back walls as its side walls):
//   - side walls x = 0, width and front/back walls z = 0, depth: impermeable, free slip (the paper's gas has no
//     viscous stress): the normal velocity 0 on the wall faces, no momentum flux through them;
//   - top y = height: pressure outlet, p = 0 on the top face (gradient over dy/2), u_y there from a half
//     control volume, outflowing momentum eps u u with the face's own u;
//   - bottom y = 0: the distributor, eps_f u_y = inlet_superficial_velocity[i + nx k] on face (i, 0, k)
//     (0 = wall); the gas enters with u_x = u_z = 0.
// A z-uniform problem (every layer the same voidage, drag and inlet) has w = 0 and every layer equal to the
// 2-D solver's result on the x-y grid with depth = nz dz (tests/gas3d/simple_solver_3d_test.cpp).
// Cut cells (set_open_fractions, gas/cut_cells_3d.hpp; docs/physics.md "The gas in a cylinder"): continuity
// (A.1) and its pressure correction count the open parts, phi_c V deps/dt + sum_f psi_f A_f eps_f u_f = 0 and
// k_f = psi_f eps_f^2 A_f/(a_f h_f); the inlet of a bottom cell is the flow psi U_in A_y; a closed face
// (psi = 0) keeps u = 0; a blocked cell (phi = 0) has the identity row in the pressure correction (p' = 0)
// and no residual. The momentum equation (A.2) stays per unit volume with the box's convection on the open
// faces (the fluxes per open area; a closed face carries none). Without fractions: the box, bit for bit.
#include <span>
#include <vector>

#include "hotbed/gas/cut_cells_3d.hpp"
#include "hotbed/gas/gas_state_3d.hpp"
#include "hotbed/gas/gas_step_balance.hpp"
#include "hotbed/gas/pressure_3d.hpp"
#include "hotbed/gas/staggered_grid_3d.hpp"

namespace hotbed {

struct SimpleSettings3d {
    // Continuity residual: || V deps/dt + div(eps u) ||_2 over the cells (m^3/s) divided by the flow scale
    // Q_ref = inlet volume flow + sum_cells V |deps/dt| (m^3/s; at least width*depth*1e-6 m/s), as in 2-D.
    double continuity_tolerance = 1e-10;
    int max_outer_iterations = 10;  // SIMPLE pressure corrections per step
    // p* of the first predictor: p^n (false) or p^n + (p^n - p^{n-1}) (true, linear extrapolation in time).
    bool extrapolate_pressure = true;
    // The pressure correction's solve. Each correction stops at absolute_tolerance = 0.5 continuity_tolerance
    // Q_ref (set per step) or at pressure.tolerance relative to ||r||, whichever is larger.
    Pressure3dSettings pressure{};
};

struct GasStepReport3d {
    int outer_iterations = 0;          // SIMPLE pressure corrections performed
    int linear_iterations = 0;         // CG iterations, all corrections together
    bool converged = false;            // continuity_residual <= continuity_tolerance
    bool pressure_converged = true;    // every pressure-correction solve of the step met its tolerance
    Pressure3dReport last_pressure{};  // the report of the step's last pressure-correction solve
    double initial_residual = 0.0;     // continuity residual of the first predictor (relative, see Settings)
    double continuity_residual = 0.0;  // final continuity residual (relative)
    double mass_in = 0.0;              // m^3/s of gas volume entering through the distributor
    double mass_out = 0.0;             // m^3/s leaving through the top (negative: net back-flow)
    double mass_accumulation = 0.0;    // m^3/s: sum V (eps^{n+1} - eps^n)/dt
    double relative_mass_imbalance = 0.0;  // (in - out - accumulation) / in (or / Q_ref where in == 0)
    // Wall-clock seconds of the pressure correction's parts (for the cost's share of the step; not physics):
    double pressure_matrix_seconds = 0.0;  // set_coefficients: the checks and hypre's matrix
    double pressure_setup_seconds = 0.0;   // PFMG's set-up (0 where reused or unchanged)
    double pressure_solve_seconds = 0.0;  // the CG solves of all corrections (a reused set-up's redo in them)
};

class StateReader;
class StateWriter;

class SimpleSolver3d {
public:
    // gas_density: rho_g, kg/m^3. Allocates all work arrays and the hypre solver (no allocation in step()).
    SimpleSolver3d(const StaggeredGrid3d& grid, double gas_density, SimpleSettings3d settings = {});

    // Advance the gas from t^n to t^{n+1} = t^n + dt (s).
    //   fields.voidage: eps^{n+1}; fields.voidage_old: eps^n; fields.pressure, ux, uy, uz: state at t^n
    //   (pressure also the warm start). On return: pressure, ux, uy, uz at t^{n+1}, voidage_old = voidage.
    //   beta_cell: drag coefficient per cell, kg/m^3/s (>= 0); solid_vx, solid_vy, solid_vz: mean particle
    //   velocity per cell, m/s; inlet_superficial_velocity: per bottom cell (nx nz values, index i + nx k),
    //   m/s, >= 0 into the bed.
    // A pressure correction that does not converge is reported (pressure_converged, converged), not thrown.
    // Throws hotbed::Error on wrong sizes or a non-finite result.
    GasStepReport3d step(GasFields3d& fields, std::span<const double> beta_cell, std::span<const double> solid_vx,
                         std::span<const double> solid_vy, std::span<const double> solid_vz,
                         std::span<const double> inlet_superficial_velocity, double dt);

    // A consistent start: voidage_old = voidage, u_x = u_z = 0, u_y = inlet/eps_f up each column, pressure
    // hydrostatic from p = 0 at the top face, dp/dy = -(eps rho_g + (1 - eps) rho_s) g (rho_s = solid_density,
    // or rho_g where solid_density <= 0), as SimpleSolver::initialise_hydrostatic.
    void initialise_hydrostatic(GasFields3d& fields, std::span<const double> inlet_superficial_velocity,
                                double solid_density = 0.0);

    // The open fractions of the cells and faces (gas/cut_cells_3d.hpp); an empty one gives back the box. Throws
    // hotbed::Error on wrong sizes, a fraction outside [0, 1], or an open face beside a blocked cell.
    void set_open_fractions(const OpenFractions3d& fractions);
    const OpenFractions3d& open_fractions() const { return open_; }

    const StaggeredGrid3d& grid() const { return grid_; }
    double gas_density() const { return rho_; }
    const SimpleSettings3d& settings() const { return settings_; }
    const PressureSolver3d& pressure_solver() const { return pressure_; }

    // Checkpoints: the warm start between steps (p^{n-1}, p^n, dt^{n-1}, the extrapolation flag). hypre's
    // matrix and PFMG hierarchy are not saved: the coefficients change every step, so the next step sets them
    // up again from the same bits either way, and a restarted run takes the same iterates.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    // eps_f^{n+1} and the fluxes eps^n u^n on every face; S_f and a_f of the x, y and z faces, Eq. (A.2);
    // 1/a_f, k_f and the pressure-correction coefficients.
    void face_voidages_and_fluxes(const GasFields3d& f);
    void x_face_momentum(const GasFields3d& f, std::span<const double> beta, std::span<const double> svx, double dt);
    void y_face_momentum(const GasFields3d& f, std::span<const double> beta, std::span<const double> svy,
                         std::span<const double> inlet, double dt);
    void z_face_momentum(const GasFields3d& f, std::span<const double> beta, std::span<const double> svz, double dt);
    void pressure_correction_coefficients();
    void predict(GasFields3d& f) const;                 // u_f = (S_f - eps_f dp/dn)/a_f from f.pressure
    void correct_velocities(GasFields3d& f) const;      // u_f -= (eps_f/a_f) dp'/dn, p' = correction_
    double continuity_residual(const GasFields3d& f, double dt);  // fills residual_, returns ||r||_2
    void close_blocked_faces();  // S_f = 1/a_f = 0 on the faces with psi = 0 (cut cells only)
    // gas_flow_scale (gas/gas_step_balance.hpp) over the open parts: Q_in = sum psi U_in A_y, the storage
    // sum phi V deps/dt (cut cells only).
    GasFlowScale open_flow_scale(const GasFields3d& f, std::span<const double> inlet, double v_dt,
                                 std::span<const double> beta) const;

    StaggeredGrid3d grid_;
    double rho_;
    SimpleSettings3d settings_;
    PressureSolver3d pressure_;

    // Per face (x, y, z faces in their layouts).
    std::vector<double> eps_x_, eps_y_, eps_z_;        // eps_f^{n+1}
    std::vector<double> source_x_, source_y_, source_z_;  // S_f, N/m^3
    std::vector<double> inv_a_x_, inv_a_y_, inv_a_z_;     // 1/a_f (a_f first), m^3 s/kg
    std::vector<double> k_x_, k_y_, k_z_;                 // k_f = eps_f^2 A_f/(a_f h_f), m^4 s/kg
    std::vector<double> flux_x_, flux_y_, flux_z_;        // eps^n u^n (superficial, m/s) for the convection
    std::vector<double> inlet_u_;                         // u_y on the distributor faces, m/s
    // The pressure-correction equation per cell (PressureCoefficients3d), its right-hand side -r and p'.
    std::vector<double> a_w_, a_e_, a_s_, a_n_, a_b_, a_f_, a_p_;
    std::vector<double> residual_, rhs_, correction_;
    std::vector<double> p_previous_, p_last_;  // p^{n-1} and p^n as left by the last step (extrapolation)
    double dt_last_ = 0.0;
    bool have_previous_pressure_ = false;
    double q_ref_ = 1.0;
    // Cut cells: the fractions as given, and per cell / face phi and psi (all 1 for the box).
    OpenFractions3d open_;
    std::vector<double> phi_, psi_x_, psi_y_, psi_z_;
};

// Mean pressure of the bottom layer of cells minus that of the top layer (cell centres), Pa; it includes the
// gas head rho_g g (ny-1) dy (bed_pressure_drop in 3-D).
double bed_pressure_drop(const GasFields3d& fields, const StaggeredGrid3d& grid);
// The same with the open fractions: each layer's mean weighted by the open area phi of its cells (blocked
// cells out); the box's value for empty fractions.
double bed_pressure_drop(const GasFields3d& fields, const StaggeredGrid3d& grid, const OpenFractions3d& fractions);

}  // namespace hotbed
