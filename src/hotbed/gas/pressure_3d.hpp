#pragma once
// The 3-D pressure correction (issue 27 item 2): the 7-point equation with variable coefficients on an
// nx x ny x nz grid of cells, solved by hypre's structured-grid interface (HYPRE_Struct*): conjugate
// gradients preconditioned by one V-cycle of PFMG, hypre's semicoarsening multigrid, whose iteration count
// does not grow with the grid.
//
// The equation, per cell P (SIMPLE's pressure correction in Patankar's notation, as the 2-D solver poses it
// in gas/simple_solver.cpp: a_nb = k_f = eps_f^2 A_f / (a_f h_f) of each face, b the cell's mass imbalance):
//   a_P p'_P = a_W p'_W + a_E p'_E + a_S p'_S + a_N p'_N + a_B p'_B + a_F p'_F + b,
// with W/E the neighbours at -x/+x, S/N at -y/+y (y is the height, as in 2-D), B/F at -z/+z (the back and
// front walls). A coefficient towards a face on the grid's boundary multiplies the value beyond it, taken as
// p' = 0: a wall (impermeable) gives it 0, a Neumann condition; an outlet gives it its k (in 2-D: twice the
// face's, the outlet at half a cell), a Dirichlet reference p' = 0 there, which the caller also counts in
// a_P. The solver drops the boundary coefficients from the matrix (their p' is 0) and reads only a_P for
// them. The matrix must be symmetric (a_E of a cell = a_W of its east neighbour, and so on: both are the
// shared face's k) and positive definite (a_P >= the sum of its neighbours', with at least one Dirichlet
// face), which the conjugate gradients need.
//
// Set-up reuse: set_coefficients() compares the new coefficients with the last ones; when they are the same
// bits, nothing is done and the next solve reuses hypre's matrix and the PFMG hierarchy (its set-up costs a
// few solves' worth). When they differ, the matrix is refilled and, by default, the next solve sets PFMG up
// again. With settings.reuse_setup = n > 0 (the 2-D solver's frozen factor, in 3-D) the hierarchy set up on
// an earlier matrix stays the preconditioner for up to n later matrices while it pays: CG iterates with the
// new matrix, so the solution meets the same tolerance, and only the preconditioner is older (symmetric
// positive definite still: the smoothing on the finest level reads the new matrix, the coarse levels are the
// old one's Galerkin operators). A solve with the old hierarchy may take at most reuse_max_growth times the
// iterations of the first solve after its set-up; one that needs more is abandoned, PFMG set up on the new
// matrix and the solve repeated from the same first guess (its iterations count in the report's).
//
// MPI: hypre needs MPI_COMM_WORLD; the constructor calls ensure_mpi() (core/mpi_session.hpp). One process:
// the whole grid is this process's one box.
#include <cstddef>
#include <span>
#include <vector>

namespace hotbed {

struct Pressure3dSettings {
    double tolerance = 1e-10;          // stop when ||b - A p'||_2 <= tolerance ||b||_2 ...
    double absolute_tolerance = 0.0;   // ... or <= absolute_tolerance (whichever is larger)
    int max_iterations = 200;          // CG iterations
    // hypre's PFMG smoother: 1 weighted Jacobi, 2 symmetric red-black Gauss-Seidel; sweeps before and after
    // the coarse grid. With 2 and 2 sweeps the manufactured problem of tests/gas3d takes 11, 12, 13, 13 CG
    // iterations to 1e-10 on 16^3 .. 96^3 cells (1 and 1: 16, 17, 19, 19; Jacobi with 2 and 2: 14, 14, 13, 13).
    // Which costs least per solve is not measured yet.
    int pfmg_relax_type = 2;
    int pfmg_pre_relax = 2, pfmg_post_relax = 2;
    // PFMG's hierarchy kept for this many later matrices (0: set up for every new matrix); see above.
    int reuse_setup = 0;
    double reuse_max_growth = 1.5;  // CG iterations of a reused solve, at most, / those after the set-up
};

// The coefficients of every cell, cell (i, j, k) at index i + nx (j + ny k); each span nx ny nz values.
struct PressureCoefficients3d {
    std::span<const double> a_w, a_e, a_s, a_n, a_b, a_f, a_p;
};

struct Pressure3dReport {
    int iterations = 0;              // CG iterations of this solve
    double relative_residual = 0.0;  // ||b - A p'||_2 / ||b||_2 at the end (hypre's recursive residual; 0 for b = 0)
    double rhs_norm = 0.0;           // ||b||_2
    bool converged = false;          // the tolerance was met within max_iterations
    bool set_up = false;             // this solve set PFMG up (new coefficients; not after set_up())
    bool reused = false;             // this solve's preconditioner is the hierarchy of an earlier matrix
};

class PressureSolver3d {
public:
    PressureSolver3d(int nx, int ny, int nz, Pressure3dSettings settings = {});
    ~PressureSolver3d();
    PressureSolver3d(const PressureSolver3d&) = delete;
    PressureSolver3d& operator=(const PressureSolver3d&) = delete;

    std::size_t cell_count() const { return std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_); }
    // The matrix from the coefficients. Returns false (and does nothing) when they are bit for bit the last
    // ones. Throws hotbed::Error naming the cell when a_P is not positive and finite, a neighbour coefficient
    // is negative or not finite, or the matrix is not symmetric (to 1e-12 of the face's coefficient).
    bool set_coefficients(const PressureCoefficients3d& a);
    // Sets PFMG up now where the next solve() would (new coefficients, no reuse); returns whether it did.
    bool set_up();
    // Solves A p' = b, p' (cell_count() values) holding the first guess on entry and the solution on return.
    Pressure3dReport solve(std::span<const double> b, std::span<double> p);
    // How many times PFMG has been set up (once per change of the coefficients that was solved with).
    int setups() const { return setups_; }
    const Pressure3dSettings& settings() const { return settings_; }

private:
    struct Hypre;  // hypre's objects (kept out of this header: it would include mpi.h)
    void check_coefficients(const PressureCoefficients3d& a) const;
    void fill_matrix(const PressureCoefficients3d& a);
    void set_up_solver();
    Pressure3dReport run_cg(std::span<const double> b, std::span<double> p, double rhs_norm,
                            int max_iterations);

    int nx_, ny_, nz_;
    Pressure3dSettings settings_;
    Hypre* hypre_;
    std::vector<double> last_[7];  // the coefficients of the matrix, to see whether new ones differ
    bool have_matrix_ = false, need_setup_ = true;
    int setups_ = 0;
    // Set-up reuse: matrices since the hierarchy's set-up, whether the current matrix is newer than it, the
    // iterations of the first solve after the set-up (and whether that solve is still to come).
    int matrices_since_setup_ = 0;
    bool matrix_newer_ = false, baseline_pending_ = false;
    int setup_iterations_ = 0;
    std::vector<double> plane_;        // scratch: one z plane's values for hypre's box calls
    std::vector<double> first_guess_;  // scratch: p' on entry, for a reused solve that must be repeated
};

}  // namespace hotbed
