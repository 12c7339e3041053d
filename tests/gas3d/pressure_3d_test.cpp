// The 3-D pressure correction through hypre (gas/pressure_3d.hpp): a manufactured solution with variable
// coefficients converges at second order, the solution satisfies the discrete equation to the tolerance,
// the iteration count does not grow with the grid, walls with one Dirichlet face or one reference cell,
// the set-up reused while the coefficients stay the same, bad coefficients refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/gas/pressure_3d.hpp"

namespace hotbed {
namespace {

std::string format(const char* f, double a, double b = 0.0, double c = 0.0) {
    char s[128];
    std::snprintf(s, sizeof s, f, a, b, c);
    return s;
}

// Coefficient arrays of an n x n x n grid.
struct System {
    int nx = 0, ny = 0, nz = 0;
    std::vector<double> a[7];  // W, E, S, N, B, F, P
    std::vector<double> b;
    std::size_t cell(int i, int j, int k) const { return std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k); }
    PressureCoefficients3d coefficients() const { return {a[0], a[1], a[2], a[3], a[4], a[5], a[6]}; }
    void resize(int x, int y, int z) {
        nx = x;
        ny = y;
        nz = z;
        for (auto& v : a) v.assign(std::size_t(x) * y * z, 0.0);
        b.assign(std::size_t(x) * y * z, 0.0);
    }
    // r = b - A p, with the matrix as pressure_3d.hpp reads the coefficients (p' = 0 beyond the grid)
    std::vector<double> residual(const std::vector<double>& p) const {
        std::vector<double> r(p.size());
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const std::size_t c = cell(i, j, k);
                    double ap = a[6][c] * p[c];
                    if (i > 0) ap -= a[0][c] * p[cell(i - 1, j, k)];
                    if (i + 1 < nx) ap -= a[1][c] * p[cell(i + 1, j, k)];
                    if (j > 0) ap -= a[2][c] * p[cell(i, j - 1, k)];
                    if (j + 1 < ny) ap -= a[3][c] * p[cell(i, j + 1, k)];
                    if (k > 0) ap -= a[4][c] * p[cell(i, j, k - 1)];
                    if (k + 1 < nz) ap -= a[5][c] * p[cell(i, j, k + 1)];
                    r[c] = b[c] - ap;
                }
        return r;
    }
};

double norm(const std::vector<double>& v) {
    double s = 0.0;
    for (const double x : v) s += x * x;
    return std::sqrt(s);
}

// The manufactured problem on the unit cube: -div(k grad p) = f, k = eps^2 with a voidage-like
// eps = 0.6 + 0.25 sin(pi x) sin(pi y) cos(pi z), p = (1 + 0.5 cos(pi x) cos(pi z)) cos(pi y / 2): zero normal
// derivative on the walls x = 0, 1, z = 0, 1 and the bottom y = 0, p = 0 at the outlet y = 1.
struct Manufactured {
    static double eps(double x, double y, double z) {
        return 0.6 + 0.25 * std::sin(kPi * x) * std::sin(kPi * y) * std::cos(kPi * z);
    }
    static double k(double x, double y, double z) { return eps(x, y, z) * eps(x, y, z); }
    static double p(double x, double y, double z) {
        return (1.0 + 0.5 * std::cos(kPi * x) * std::cos(kPi * z)) * std::cos(0.5 * kPi * y);
    }
    static double f(double x, double y, double z) {
        const double cx = std::cos(kPi * x), sx = std::sin(kPi * x), cy = std::cos(kPi * y), sy = std::sin(kPi * y);
        const double cz = std::cos(kPi * z), sz = std::sin(kPi * z);
        const double ch = std::cos(0.5 * kPi * y), sh = std::sin(0.5 * kPi * y);
        const double e = eps(x, y, z);
        const double ex = 0.25 * kPi * cx * sy * cz, ey = 0.25 * kPi * sx * cy * cz, ez = -0.25 * kPi * sx * sy * sz;
        const double px = -0.5 * kPi * sx * cz * ch, pz = -0.5 * kPi * cx * sz * ch;
        const double py = -0.5 * kPi * (1.0 + 0.5 * cx * cz) * sh;
        const double lap = -kPi * kPi * cx * cz * ch - 0.25 * kPi * kPi * (1.0 + 0.5 * cx * cz) * ch;
        return -(e * e * lap + 2.0 * e * (ex * px + ey * py + ez * pz));
    }
};

// Finite volumes on n^3 cells of h = 1/n: a_nb = k_face h^2 / h, the outlet's a_N = k h^2 / (h / 2) (the
// boundary value at half a cell, as the 2-D solver's outlet), walls 0; b = f V.
System manufactured_system(int n) {
    System s;
    s.resize(n, n, n);
    const double h = 1.0 / n;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::size_t c = s.cell(i, j, k);
                const double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
                s.a[0][c] = i > 0 ? Manufactured::k(x - 0.5 * h, y, z) * h : 0.0;
                s.a[1][c] = i + 1 < n ? Manufactured::k(x + 0.5 * h, y, z) * h : 0.0;
                s.a[2][c] = j > 0 ? Manufactured::k(x, y - 0.5 * h, z) * h : 0.0;
                s.a[3][c] = Manufactured::k(x, y + 0.5 * h, z) * h * (j + 1 < n ? 1.0 : 2.0);
                s.a[4][c] = k > 0 ? Manufactured::k(x, y, z - 0.5 * h) * h : 0.0;
                s.a[5][c] = k + 1 < n ? Manufactured::k(x, y, z + 0.5 * h) * h : 0.0;
                s.a[6][c] = s.a[0][c] + s.a[1][c] + s.a[2][c] + s.a[3][c] + s.a[4][c] + s.a[5][c];
                s.b[c] = Manufactured::f(x, y, z) * h * h * h;
            }
    return s;
}

struct ManufacturedResult {
    double rms_error = 0.0, max_error = 0.0, true_relative_residual = 0.0;
    Pressure3dReport report;
};

ManufacturedResult solve_manufactured(int n, double tolerance) {
    const System s = manufactured_system(n);
    Pressure3dSettings settings;
    settings.tolerance = tolerance;
    PressureSolver3d solver(n, n, n, settings);
    solver.set_coefficients(s.coefficients());
    std::vector<double> p(s.b.size(), 0.0);
    ManufacturedResult out;
    out.report = solver.solve(s.b, p);
    const double h = 1.0 / n;
    double sum = 0.0;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double e = p[s.cell(i, j, k)] - Manufactured::p((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h);
                sum += e * e;
                out.max_error = std::max(out.max_error, std::abs(e));
            }
    out.rms_error = std::sqrt(sum / double(p.size()));
    out.true_relative_residual = norm(s.residual(p)) / norm(s.b);
    return out;
}

// Second order, the discrete equation met to the tolerance, and iterations that do not grow with the grid.
TEST(Pressure3d, ManufacturedSolutionConvergesAtSecondOrderInFlatIterations) {
    const int sizes[3] = {16, 32, 64};
    const double tolerance = 1e-10;
    ManufacturedResult r[3];
    for (int g = 0; g < 3; ++g) {
        r[g] = solve_manufactured(sizes[g], tolerance);
        EXPECT_TRUE(r[g].report.converged) << sizes[g];
        EXPECT_TRUE(r[g].report.set_up);
        // hypre's recursive residual and the true one, both within the tolerance
        EXPECT_LE(r[g].report.relative_residual, tolerance) << sizes[g];
        EXPECT_LE(r[g].true_relative_residual, 1.5 * tolerance) << sizes[g];
        const std::string n = std::to_string(sizes[g]);
        RecordProperty("iterations_" + n, r[g].report.iterations);
        RecordProperty("relative_residual_" + n, format("%.3e", r[g].report.relative_residual));
        RecordProperty("true_relative_residual_" + n, format("%.3e", r[g].true_relative_residual));
        RecordProperty("rms_error_" + n, format("%.4e", r[g].rms_error));
        RecordProperty("max_error_" + n, format("%.4e", r[g].max_error));
        std::printf("n = %d: %d iterations, relative residual %.3e (true %.3e), rms error %.4e, max error %.4e\n",
                    sizes[g], r[g].report.iterations, r[g].report.relative_residual, r[g].true_relative_residual,
                    r[g].rms_error, r[g].max_error);
    }
    for (int g = 0; g + 1 < 3; ++g) {
        const double order = std::log2(r[g].rms_error / r[g + 1].rms_error);
        RecordProperty("observed_order_" + std::to_string(sizes[g + 1]), format("%.4f", order));
        std::printf("observed order %d -> %d: %.4f (max norm %.4f)\n", sizes[g], sizes[g + 1], order,
                    std::log2(r[g].max_error / r[g + 1].max_error));
        EXPECT_GE(order, 1.9);
        EXPECT_LE(order, 2.1);
    }
    // multigrid: the iteration count is about constant from 4,096 to 262,144 cells
    EXPECT_LE(r[1].report.iterations, r[0].report.iterations + 3);
    EXPECT_LE(r[2].report.iterations, r[0].report.iterations + 3);
}

// A random discrete solution recovered from its right-hand side: walls (Neumann) on five faces, the outlet
// (Dirichlet p' = 0 beyond the top face) the only reference, the coefficients varying by 100x.
TEST(Pressure3d, WallsWithOneDirichletFaceRecoverTheDiscreteSolution) {
    const int nx = 12, ny = 20, nz = 9;
    System s;
    s.resize(nx, ny, nz);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto face = [&] { return std::pow(10.0, 2.0 * u(rng) - 1.0); };  // 0.1 .. 10
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const std::size_t c = s.cell(i, j, k);
                if (i + 1 < nx) s.a[1][c] = s.a[0][s.cell(i + 1, j, k)] = face();
                if (j + 1 < ny) s.a[3][c] = s.a[2][s.cell(i, j + 1, k)] = face();
                if (k + 1 < nz) s.a[5][c] = s.a[4][s.cell(i, j, k + 1)] = face();
                if (j + 1 == ny) s.a[3][c] = 2.0 * face();  // the outlet
            }
    for (std::size_t c = 0; c < s.b.size(); ++c)
        s.a[6][c] = s.a[0][c] + s.a[1][c] + s.a[2][c] + s.a[3][c] + s.a[4][c] + s.a[5][c];
    std::vector<double> exact(s.b.size());
    for (auto& v : exact) v = u(rng) - 0.5;
    std::vector<double> zero(s.b.size(), 0.0);
    s.b = s.residual(zero);  // b - A 0 = b: start from b = 0 ...
    for (auto& v : s.b) v = 0.0;
    const std::vector<double> minus_ax = s.residual(exact);  // ... then b = A x_exact
    for (std::size_t c = 0; c < s.b.size(); ++c) s.b[c] = -minus_ax[c];
    Pressure3dSettings settings;
    settings.tolerance = 1e-12;
    PressureSolver3d solver(nx, ny, nz, settings);
    solver.set_coefficients(s.coefficients());
    std::vector<double> p(s.b.size(), 0.0);
    const Pressure3dReport rep = solver.solve(s.b, p);
    EXPECT_TRUE(rep.converged);
    double worst = 0.0;
    for (std::size_t c = 0; c < p.size(); ++c) worst = std::max(worst, std::abs(p[c] - exact[c]));
    RecordProperty("iterations", rep.iterations);
    RecordProperty("max_error", format("%.3e", worst));
    EXPECT_LT(worst, 1e-8);
    EXPECT_LE(norm(s.residual(p)) / norm(s.b), 1.5e-12);
}

// Pure Neumann (walls on all six faces) made definite by one Dirichlet row: a reference cell whose row is
// p'_ref = 0 and whose neighbours see it as a boundary value 0 (their coefficient towards it dropped, kept in
// a_P), as a closed box's pressure would be pinned. The solution is the Neumann problem's with p'_ref = 0.
TEST(Pressure3d, PureNeumannWithOneDirichletRow) {
    const int n = 10;
    System s;
    s.resize(n, n, n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::size_t c = s.cell(i, j, k);
                s.a[0][c] = i > 0 ? 1.0 : 0.0;
                s.a[1][c] = i + 1 < n ? 1.0 : 0.0;
                s.a[2][c] = j > 0 ? 1.0 : 0.0;
                s.a[3][c] = j + 1 < n ? 1.0 : 0.0;
                s.a[4][c] = k > 0 ? 1.0 : 0.0;
                s.a[5][c] = k + 1 < n ? 1.0 : 0.0;
                s.a[6][c] = s.a[0][c] + s.a[1][c] + s.a[2][c] + s.a[3][c] + s.a[4][c] + s.a[5][c];
            }
    const std::size_t ref = s.cell(3, 0, 7);
    // the exact discrete solution: p = (x - x_ref)-like smooth field with p(ref) = 0
    std::vector<double> exact(s.b.size());
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                exact[s.cell(i, j, k)] = std::cos(0.3 * i) * std::sin(0.2 * j + 0.1) * (1.0 + 0.05 * k);
    const double shift = exact[ref];
    for (auto& v : exact) v -= shift;
    const std::vector<double> minus_ax = s.residual(exact);  // b = 0 here: -A x
    for (std::size_t c = 0; c < s.b.size(); ++c) s.b[c] = -minus_ax[c];
    // pin the reference cell: its row the identity, its neighbours' couplings to it dropped
    const int ri = 3, rj = 0, rk = 7;
    const int di[6] = {-1, 1, 0, 0, 0, 0}, dj[6] = {0, 0, -1, 1, 0, 0}, dk[6] = {0, 0, 0, 0, -1, 1};
    for (int e = 0; e < 6; ++e) {
        const int i = ri + di[e], j = rj + dj[e], k = rk + dk[e];
        if (i < 0 || i >= n || j < 0 || j >= n || k < 0 || k >= n) continue;
        s.a[e ^ 1][s.cell(i, j, k)] = 0.0;  // the neighbour's coefficient back towards the reference
        s.a[e][ref] = 0.0;
    }
    s.a[6][ref] = 1.0;
    s.b[ref] = 0.0;
    Pressure3dSettings settings;
    settings.tolerance = 1e-12;
    PressureSolver3d solver(n, n, n, settings);
    solver.set_coefficients(s.coefficients());
    std::vector<double> p(s.b.size(), 0.0);
    const Pressure3dReport rep = solver.solve(s.b, p);
    EXPECT_TRUE(rep.converged);
    RecordProperty("iterations", rep.iterations);
    double worst = 0.0;
    for (std::size_t c = 0; c < p.size(); ++c) worst = std::max(worst, std::abs(p[c] - exact[c]));
    RecordProperty("max_error", format("%.3e", worst));
    EXPECT_LT(worst, 1e-9);
    EXPECT_NEAR(p[ref], 0.0, 1e-12);
}

TEST(Pressure3d, SetUpIsReusedWhileTheCoefficientsStayTheSame) {
    System s = manufactured_system(12);
    PressureSolver3d solver(12, 12, 12);
    EXPECT_TRUE(solver.set_coefficients(s.coefficients()));
    std::vector<double> p1(s.b.size(), 0.0), p2(s.b.size(), 0.0);
    const Pressure3dReport first = solver.solve(s.b, p1);
    EXPECT_TRUE(first.set_up);
    EXPECT_FALSE(solver.set_coefficients(s.coefficients()));  // the same bits: nothing to do
    const Pressure3dReport second = solver.solve(s.b, p2);
    EXPECT_FALSE(second.set_up);
    EXPECT_EQ(solver.setups(), 1);
    EXPECT_EQ(first.iterations, second.iterations);
    EXPECT_EQ(p1, p2);  // the same solve, bit for bit
    // a warm start from the solution takes no iteration beyond the check
    const Pressure3dReport warm = solver.solve(s.b, p2);
    EXPECT_LE(warm.iterations, 1);
    // new coefficients: the matrix refilled and PFMG set up again
    for (auto& v : s.a[6]) v *= 1.5;
    EXPECT_TRUE(solver.set_coefficients(s.coefficients()));
    std::vector<double> p3(s.b.size(), 0.0);
    const Pressure3dReport third = solver.solve(s.b, p3);
    EXPECT_TRUE(third.set_up);
    EXPECT_EQ(solver.setups(), 2);
    EXPECT_TRUE(third.converged);
    EXPECT_LE(norm(s.residual(p3)) / norm(s.b), 1.5 * solver.settings().tolerance);
    EXPECT_FALSE(solver.set_up());  // set up already
    // set_up() does ahead what the next solve would
    for (auto& v : s.a[6]) v *= 1.0 + 1e-3;
    EXPECT_TRUE(solver.set_coefficients(s.coefficients()));
    EXPECT_TRUE(solver.set_up());
    std::vector<double> p4(s.b.size(), 0.0);
    EXPECT_FALSE(solver.solve(s.b, p4).set_up);
    EXPECT_EQ(solver.setups(), 3);
}

// The manufactured system with every face's coefficient times the mean of its two cells' weights w (w of the
// cell on a boundary face): symmetric still, a_P the sum again, the matrix of a voidage that has moved.
System reweighted(const System& s, const std::vector<double>& w) {
    System out = s;
    const std::size_t step[3] = {1, std::size_t(s.nx), std::size_t(s.nx) * s.ny};
    for (int k = 0; k < s.nz; ++k)
        for (int j = 0; j < s.ny; ++j)
            for (int i = 0; i < s.nx; ++i) {
                const std::size_t c = s.cell(i, j, k);
                const bool down[3] = {i > 0, j > 0, k > 0},
                           up[3] = {i + 1 < s.nx, j + 1 < s.ny, k + 1 < s.nz};
                out.a[6][c] = 0.0;
                for (int d = 0; d < 3; ++d) {
                    out.a[2 * d][c] *= down[d] ? 0.5 * (w[c] + w[c - step[d]]) : w[c];
                    out.a[2 * d + 1][c] *= up[d] ? 0.5 * (w[c] + w[c + step[d]]) : w[c];
                    out.a[6][c] += out.a[2 * d][c] + out.a[2 * d + 1][c];
                }
            }
    return out;
}

// Set-up reuse (settings.reuse_setup): PFMG's hierarchy of an earlier matrix preconditions the solves of the
// next ones, which still meet the tolerance (CG iterates with the new matrix); for a matrix far from the one
// the hierarchy was set up on, the reused solve is abandoned at 1.5 times the set-up's iterations and
// repeated after a fresh set-up.
TEST(Pressure3d, ReusedSetUpStillMeetsTheTolerance) {
    constexpr int kN = 16;
    const System base = manufactured_system(kN);
    Pressure3dSettings settings;
    settings.reuse_setup = 3;
    PressureSolver3d solver(kN, kN, kN, settings);
    PressureSolver3d fresh(kN, kN, kN);  // sets up for every matrix
    std::vector<double> w(base.b.size());
    int reused = 0, iterations_reused = 0, iterations_fresh = 0;
    for (int m = 0; m < 9; ++m) {  // a voidage-like weight drifting by a few per cent per matrix
        for (int k = 0; k < kN; ++k)
            for (int j = 0; j < kN; ++j)
                for (int i = 0; i < kN; ++i)
                    w[base.cell(i, j, k)] =
                        1.0 + 0.3 * std::sin(0.4 * i + 0.3 * m) * std::cos(0.5 * j - 0.2 * k + 0.1 * m);
        const System s = reweighted(base, w);
        EXPECT_TRUE(solver.set_coefficients(s.coefficients()));
        fresh.set_coefficients(s.coefficients());
        std::vector<double> p(s.b.size(), 0.0), q(s.b.size(), 0.0);
        const Pressure3dReport r = solver.solve(s.b, p);
        const Pressure3dReport rf = fresh.solve(s.b, q);
        EXPECT_TRUE(r.converged) << "matrix " << m;
        EXPECT_LE(norm(s.residual(p)) / norm(s.b), 1.5 * settings.tolerance) << "matrix " << m;
        reused += r.reused ? 1 : 0;
        (r.reused ? iterations_reused : iterations_fresh) += r.iterations;
        EXPECT_EQ(r.reused, m % 4 != 0) << "matrix " << m;  // set up on matrices 0, 4 and 8
        EXPECT_LE(r.iterations, int(std::ceil(1.5 * rf.iterations)) + 1) << "matrix " << m;
    }
    std::printf(
        "[ report ] set-up reuse: %d set-ups for 9 matrices; CG iterations %.1f per reused solve, %.1f "
        "per solve after a set-up\n",
        solver.setups(), double(iterations_reused) / std::max(reused, 1),
        double(iterations_fresh) / std::max(9 - reused, 1));
    EXPECT_EQ(solver.setups(), 3);
    // A matrix far from the hierarchy's (a block a thousand times stiffer): the tolerance is still met.
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) w[base.cell(i, j, k)] = (i < kN / 2 && j < kN / 2) ? 1e3 : 1.0;
    const System far = reweighted(base, w);
    solver.set_coefficients(far.coefficients());
    std::vector<double> p(far.b.size(), 0.0);
    const Pressure3dReport r = solver.solve(far.b, p);
    std::printf(
        "[ report ] a matrix far from the hierarchy's: %d CG iterations, reused %d, set up again %d\n",
        r.iterations, int(r.reused), int(r.set_up));
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.reused);
    EXPECT_TRUE(r.set_up);
    EXPECT_EQ(solver.setups(), 4);
    EXPECT_LT(r.iterations, 3 * 16);  // the abandoned try (<= 1.5 x ~11) and the fresh solve
    EXPECT_LE(norm(far.residual(p)) / norm(far.b), 1.5 * settings.tolerance);
}

TEST(Pressure3d, NotConvergedIsReported) {
    const System s = manufactured_system(16);
    Pressure3dSettings settings;
    settings.tolerance = 1e-14;
    settings.max_iterations = 2;
    PressureSolver3d solver(16, 16, 16, settings);
    solver.set_coefficients(s.coefficients());
    std::vector<double> p(s.b.size(), 0.0);
    const Pressure3dReport rep = solver.solve(s.b, p);
    EXPECT_FALSE(rep.converged);
    EXPECT_EQ(rep.iterations, 2);
    EXPECT_GT(rep.relative_residual, 1e-14);
    // b = 0: p' = 0 at once
    std::vector<double> zero(s.b.size(), 0.0);
    const Pressure3dReport none = solver.solve(zero, p);
    EXPECT_TRUE(none.converged);
    EXPECT_EQ(none.iterations, 0);
    EXPECT_EQ(*std::max_element(p.begin(), p.end()), 0.0);
}

TEST(Pressure3d, BadCoefficientsAreRefusedNamingTheCell) {
    System s = manufactured_system(6);
    PressureSolver3d solver(6, 6, 6);
    s.a[1][s.cell(2, 3, 4)] *= 1.01;  // E of (2, 3, 4) no longer W of (3, 3, 4)
    try {
        solver.set_coefficients(s.coefficients());
        FAIL() << "an asymmetric matrix was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not symmetric at cell (2, 3, 4)"), std::string::npos) << e.what();
    }
    s = manufactured_system(6);
    s.a[6][s.cell(0, 5, 1)] = 0.0;
    try {
        solver.set_coefficients(s.coefficients());
        FAIL() << "a_P = 0 was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a_P of cell (0, 5, 1)"), std::string::npos) << e.what();
    }
    std::vector<double> p(10);
    EXPECT_THROW(PressureSolver3d(6, 6, 6).solve(s.b, p), Error);  // before any coefficients
    EXPECT_THROW(PressureSolver3d(0, 6, 6), Error);
}

}  // namespace
}  // namespace hotbed
