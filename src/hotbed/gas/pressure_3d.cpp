// The 3-D pressure correction through hypre's Struct interface. See pressure_3d.hpp.
#include "hotbed/gas/pressure_3d.hpp"

#include <HYPRE_struct_ls.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/core/mpi_session.hpp"

namespace hotbed {

struct PressureSolver3d::Hypre {
    HYPRE_StructGrid grid = nullptr;
    HYPRE_StructStencil stencil = nullptr;
    HYPRE_StructMatrix matrix = nullptr;
    HYPRE_StructVector rhs = nullptr, solution = nullptr;
    HYPRE_StructSolver pcg = nullptr, pfmg = nullptr;
    HYPRE_Int lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};
};

namespace {

// The stencil's entries in the order of PressureCoefficients3d: the cell, then W, E, S, N, B, F.
constexpr int kEntries = 7;
constexpr HYPRE_Int kOffsets[kEntries][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                             {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

void check_hypre(HYPRE_Int code, const char* what) {
    if (code != 0) {
        HYPRE_ClearAllErrors();
        throw Error(std::string("the 3-D pressure solve: hypre's ") + what + " failed (error " +
                    std::to_string(code) + ")");
    }
}

std::span<const double> coefficient(const PressureCoefficients3d& a, int e) {
    switch (e) {
        case 0: return a.a_p;
        case 1: return a.a_w;
        case 2: return a.a_e;
        case 3: return a.a_s;
        case 4: return a.a_n;
        case 5: return a.a_b;
        default: return a.a_f;
    }
}

std::string cell_name(int i, int j, int k) {
    return "(" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")";
}

}  // namespace

PressureSolver3d::PressureSolver3d(int nx, int ny, int nz, Pressure3dSettings settings)
    : nx_(nx), ny_(ny), nz_(nz), settings_(settings), hypre_(new Hypre) {
    if (nx < 1 || ny < 1 || nz < 1) {
        delete hypre_;
        throw Error("the 3-D pressure solve: the grid needs at least one cell on each axis");
    }
    ensure_mpi();
    Hypre& h = *hypre_;
    h.upper[0] = nx - 1;
    h.upper[1] = ny - 1;
    h.upper[2] = nz - 1;
    HYPRE_StructGridCreate(MPI_COMM_WORLD, 3, &h.grid);
    HYPRE_StructGridSetExtents(h.grid, h.lower, h.upper);
    HYPRE_StructGridAssemble(h.grid);
    HYPRE_StructStencilCreate(3, kEntries, &h.stencil);
    for (int e = 0; e < kEntries; ++e) HYPRE_StructStencilSetElement(h.stencil, e, const_cast<HYPRE_Int*>(kOffsets[e]));
    HYPRE_StructMatrixCreate(MPI_COMM_WORLD, h.grid, h.stencil, &h.matrix);
    HYPRE_StructMatrixInitialize(h.matrix);
    HYPRE_StructVectorCreate(MPI_COMM_WORLD, h.grid, &h.rhs);
    HYPRE_StructVectorInitialize(h.rhs);
    HYPRE_StructVectorCreate(MPI_COMM_WORLD, h.grid, &h.solution);
    HYPRE_StructVectorInitialize(h.solution);
    plane_.resize(std::size_t(kEntries) * std::size_t(nx) * std::size_t(ny));
    first_guess_.resize(cell_count());
}

PressureSolver3d::~PressureSolver3d() {
    Hypre& h = *hypre_;
    if (h.pcg) HYPRE_StructPCGDestroy(h.pcg);
    if (h.pfmg) HYPRE_StructPFMGDestroy(h.pfmg);
    HYPRE_StructVectorDestroy(h.solution);
    HYPRE_StructVectorDestroy(h.rhs);
    HYPRE_StructMatrixDestroy(h.matrix);
    HYPRE_StructStencilDestroy(h.stencil);
    HYPRE_StructGridDestroy(h.grid);
    delete hypre_;
}

void PressureSolver3d::check_coefficients(const PressureCoefficients3d& a) const {
    const std::size_t n = cell_count();
    for (int e = 0; e < kEntries; ++e) {
        if (coefficient(a, e).size() != n)
            throw Error("the 3-D pressure solve: " + std::to_string(coefficient(a, e).size()) +
                        " coefficients given for " + std::to_string(n) + " cells");
    }
    for (int k = 0; k < nz_; ++k) {
        for (int j = 0; j < ny_; ++j) {
            for (int i = 0; i < nx_; ++i) {
                const std::size_t c = std::size_t(i) + std::size_t(nx_) * (std::size_t(j) + std::size_t(ny_) * k);
                if (!(a.a_p[c] > 0.0) || !std::isfinite(a.a_p[c]))
                    throw Error("the 3-D pressure solve: a_P of cell " + cell_name(i, j, k) + " is " +
                                std::to_string(a.a_p[c]) + ", expected positive and finite");
                for (int e = 1; e < kEntries; ++e) {
                    const double v = coefficient(a, e)[c];
                    if (!(v >= 0.0) || !std::isfinite(v))
                        throw Error("the 3-D pressure solve: a neighbour coefficient of cell " + cell_name(i, j, k) +
                                    " is " + std::to_string(v) + ", expected >= 0 and finite");
                }
                // each face's coefficient seen from both of its cells (E-W, N-S, F-B)
                const std::size_t step[3] = {1, std::size_t(nx_), std::size_t(nx_) * std::size_t(ny_)};
                const bool inside[3] = {i + 1 < nx_, j + 1 < ny_, k + 1 < nz_};
                const std::span<const double> up[3] = {a.a_e, a.a_n, a.a_f}, down[3] = {a.a_w, a.a_s, a.a_b};
                for (int d = 0; d < 3; ++d) {
                    if (!inside[d]) continue;
                    const double x = up[d][c], y = down[d][c + step[d]];
                    if (std::abs(x - y) > 1e-12 * std::max(std::abs(x), std::abs(y)))
                        throw Error("the 3-D pressure solve: the matrix is not symmetric at cell " + cell_name(i, j, k) +
                                    " (its coefficient towards +" + "xyz"[d] + " is " + std::to_string(x) +
                                    ", its neighbour's back towards it " + std::to_string(y) + ")");
                }
            }
        }
    }
}

void PressureSolver3d::fill_matrix(const PressureCoefficients3d& a) {
    Hypre& h = *hypre_;
    HYPRE_Int entries[kEntries] = {0, 1, 2, 3, 4, 5, 6};
    const std::size_t plane = std::size_t(nx_) * std::size_t(ny_);
    for (int k = 0; k < nz_; ++k) {
        for (int j = 0; j < ny_; ++j) {
            for (int i = 0; i < nx_; ++i) {
                const std::size_t q = std::size_t(i) + std::size_t(nx_) * std::size_t(j);
                const std::size_t c = q + plane * std::size_t(k);
                // beyond the grid p' = 0 (a wall's coefficient is 0 anyway): those entries are dropped
                const bool beyond[kEntries] = {false, i == 0, i == nx_ - 1, j == 0, j == ny_ - 1, k == 0, k == nz_ - 1};
                double* v = plane_.data() + kEntries * q;
                v[0] = a.a_p[c];
                for (int e = 1; e < kEntries; ++e) v[e] = beyond[e] ? 0.0 : -coefficient(a, e)[c];
            }
        }
        HYPRE_Int lower[3] = {0, 0, k}, upper[3] = {nx_ - 1, ny_ - 1, k};
        check_hypre(HYPRE_StructMatrixSetBoxValues(h.matrix, lower, upper, kEntries, entries, plane_.data()),
                    "StructMatrixSetBoxValues");
    }
    check_hypre(HYPRE_StructMatrixAssemble(h.matrix), "StructMatrixAssemble");
}

bool PressureSolver3d::set_coefficients(const PressureCoefficients3d& a) {
    const std::size_t n = cell_count();
    if (have_matrix_) {
        bool same = true;
        for (int e = 0; e < kEntries && same; ++e) {
            const std::span<const double> v = coefficient(a, e);
            same = v.size() == n && std::memcmp(v.data(), last_[e].data(), n * sizeof(double)) == 0;
        }
        if (same) return false;
    }
    check_coefficients(a);
    fill_matrix(a);
    for (int e = 0; e < kEntries; ++e) last_[e].assign(coefficient(a, e).begin(), coefficient(a, e).end());
    have_matrix_ = true;
    // Keep the hierarchy of an earlier matrix while the settings allow it and it has not grown costly.
    if (hypre_->pcg && !need_setup_ && matrices_since_setup_ < settings_.reuse_setup) {
        ++matrices_since_setup_;
        matrix_newer_ = true;
    } else {
        need_setup_ = true;
    }
    return true;
}

// CG preconditioned by one PFMG V-cycle (zero first guess, no tolerance of its own), set up on the matrix.
void PressureSolver3d::set_up_solver() {
    Hypre& h = *hypre_;
    if (h.pcg) HYPRE_StructPCGDestroy(h.pcg);
    if (h.pfmg) HYPRE_StructPFMGDestroy(h.pfmg);
    h.pcg = h.pfmg = nullptr;
    HYPRE_StructPCGCreate(MPI_COMM_WORLD, &h.pcg);
    HYPRE_StructPCGSetTol(h.pcg, settings_.tolerance);
    HYPRE_StructPCGSetAbsoluteTol(h.pcg, settings_.absolute_tolerance);
    HYPRE_StructPCGSetMaxIter(h.pcg, settings_.max_iterations);
    HYPRE_StructPCGSetTwoNorm(h.pcg, 1);
    HYPRE_StructPCGSetRelChange(h.pcg, 0);
    HYPRE_StructPCGSetPrintLevel(h.pcg, 0);
    HYPRE_StructPCGSetLogging(h.pcg, 1);
    HYPRE_StructPFMGCreate(MPI_COMM_WORLD, &h.pfmg);
    HYPRE_StructPFMGSetMaxIter(h.pfmg, 1);
    HYPRE_StructPFMGSetTol(h.pfmg, 0.0);
    HYPRE_StructPFMGSetZeroGuess(h.pfmg);
    HYPRE_StructPFMGSetRelaxType(h.pfmg, settings_.pfmg_relax_type);
    HYPRE_StructPFMGSetNumPreRelax(h.pfmg, settings_.pfmg_pre_relax);
    HYPRE_StructPFMGSetNumPostRelax(h.pfmg, settings_.pfmg_post_relax);
    HYPRE_StructPFMGSetPrintLevel(h.pfmg, 0);
    HYPRE_StructPFMGSetLogging(h.pfmg, 0);
    HYPRE_StructPCGSetPrecond(h.pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, h.pfmg);
    check_hypre(HYPRE_StructPCGSetup(h.pcg, h.matrix, h.rhs, h.solution), "StructPCGSetup (PFMG's hierarchy)");
    ++setups_;
    need_setup_ = false;
    matrices_since_setup_ = 0;
    matrix_newer_ = false;
    baseline_pending_ = true;
}

bool PressureSolver3d::set_up() {
    if (!have_matrix_) throw Error("the 3-D pressure solve: set_up() before set_coefficients()");
    if (!need_setup_) return false;
    set_up_solver();
    return true;
}

// One CG solve of at most max_iterations from the first guess in p (the hierarchy set up already); p' into p.
Pressure3dReport PressureSolver3d::run_cg(std::span<const double> b, std::span<double> p, double rhs_norm,
                                          int max_iterations) {
    Hypre& h = *hypre_;
    HYPRE_StructPCGSetMaxIter(h.pcg, max_iterations);
    check_hypre(HYPRE_StructVectorSetBoxValues(h.rhs, h.lower, h.upper, const_cast<double*>(b.data())),
                "StructVectorSetBoxValues");
    check_hypre(HYPRE_StructVectorAssemble(h.rhs), "StructVectorAssemble");
    check_hypre(HYPRE_StructVectorSetBoxValues(h.solution, h.lower, h.upper, p.data()), "StructVectorSetBoxValues");
    check_hypre(HYPRE_StructVectorAssemble(h.solution), "StructVectorAssemble");
    const HYPRE_Int code = HYPRE_StructPCGSolve(h.pcg, h.matrix, h.rhs, h.solution);
    HYPRE_Int iterations = 0;
    double relative = 0.0;
    HYPRE_StructPCGGetNumIterations(h.pcg, &iterations);
    HYPRE_StructPCGGetFinalRelativeResidualNorm(h.pcg, &relative);
    if (code != 0) HYPRE_ClearAllErrors();  // not converged within max_iterations: reported, not thrown
    check_hypre(HYPRE_StructVectorGetBoxValues(h.solution, h.lower, h.upper, p.data()), "StructVectorGetBoxValues");
    Pressure3dReport report;
    report.rhs_norm = rhs_norm;
    report.iterations = int(iterations);
    report.relative_residual = relative;
    const double target = std::max(settings_.tolerance * rhs_norm, settings_.absolute_tolerance);
    report.converged = std::isfinite(relative) && relative * rhs_norm <= target * (1.0 + 1e-12);
    return report;
}

Pressure3dReport PressureSolver3d::solve(std::span<const double> b, std::span<double> p) {
    const std::size_t n = cell_count();
    if (!have_matrix_) throw Error("the 3-D pressure solve: solve() before set_coefficients()");
    if (b.size() != n || p.size() != n)
        throw Error("the 3-D pressure solve: " + std::to_string(b.size()) + " right-hand sides and " +
                    std::to_string(p.size()) + " unknowns given for " + std::to_string(n) + " cells");
    double bb = 0.0;
    for (const double v : b) bb += v * v;
    const double rhs_norm = std::sqrt(bb);
    if (rhs_norm == 0.0) {  // p' = 0 solves it exactly
        std::fill(p.begin(), p.end(), 0.0);
        Pressure3dReport report;
        report.converged = true;
        return report;
    }
    const bool set_up = need_setup_;
    if (set_up) set_up_solver();
    const bool reused = matrix_newer_;
    int limit = settings_.max_iterations;
    if (reused) {  // while it pays: at most reuse_max_growth times the iterations after the set-up
        std::copy(p.begin(), p.end(), first_guess_.begin());
        limit = std::min(limit, std::max(1, int(std::ceil(settings_.reuse_max_growth * setup_iterations_))));
    }
    Pressure3dReport report = run_cg(b, p, rhs_norm, limit);
    if (reused && !report.converged) {
        // the old hierarchy no longer pays: set up on this matrix, solve again from the same first guess
        const int spent = report.iterations;
        std::copy(first_guess_.begin(), first_guess_.end(), p.begin());
        set_up_solver();
        report = run_cg(b, p, rhs_norm, settings_.max_iterations);
        setup_iterations_ = report.iterations;
        baseline_pending_ = false;
        report.iterations += spent;
        report.set_up = true;
    } else if (baseline_pending_) {  // the first solve since the set-up (here or in set_up())
        setup_iterations_ = report.iterations;
        baseline_pending_ = false;
    }
    report.set_up = report.set_up || set_up;
    report.reused = reused;
    return report;
}

}  // namespace hotbed
