// StripCholesky (gas/strip_cholesky.hpp): the nested-dissection factor of the pressure-correction matrix
// against a sparse direct solve (Eigen), its single-precision application against A, the plain band factor
// when there is one strip, and bit-identical results for 1 and 2 threads.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/gas/band_cholesky.hpp"
#include "hotbed/gas/simple_solver.hpp"
#include "hotbed/gas/strip_cholesky.hpp"
#include "support/pressure_matrix.hpp"

namespace {

using namespace hotbed;

// A pressure-like matrix: couplings -k between neighbours, k from a per-cell "voidage" spanning 3 orders of
// magnitude in blobs (dense bed vs bubbles) times a random factor; diag = sum of the couplings, plus a
// Dirichlet part (2 k) on the top row. Symmetric positive definite, an M-matrix.
struct PressureMatrix {
    int nx, ny;
    std::vector<double> diag, east, north;

    PressureMatrix(int nx_, int ny_, unsigned seed) : nx(nx_), ny(ny_) {
        const std::size_t n = std::size_t(nx) * ny;
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const int blobs = 6;
        std::vector<double> bx(blobs), by(blobs), br(blobs);
        for (int b = 0; b < blobs; ++b) {
            bx[b] = u(rng) * nx;
            by[b] = u(rng) * ny;
            br[b] = 1.0 + u(rng) * 0.2 * std::max(nx, ny);
        }
        std::vector<double> g(n);
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                double w = 0.0;  // 0: dense bed (k ~ 1e-3), 1: bubble (k ~ 1)
                for (int b = 0; b < blobs; ++b) {
                    const double r2 = ((i - bx[b]) * (i - bx[b]) + (j - by[b]) * (j - by[b])) / (br[b] * br[b]);
                    w = std::max(w, std::exp(-r2 * r2));
                }
                g[i + nx * j] = std::pow(10.0, -3.0 + 3.0 * w) * (0.5 + u(rng));
            }
        test::assemble_pressure_matrix(nx, ny, g, diag, east, north);
    }

    std::vector<double> times(const std::vector<double>& x) const {
        std::vector<double> y(x.size());
        for (int c = 0; c < nx * ny; ++c) {
            double s = diag[c] * x[c];
            if (c % nx + 1 < nx) s += east[c] * x[c + 1];
            if (c % nx > 0) s += east[c - 1] * x[c - 1];
            if (c + nx < nx * ny) s += north[c] * x[c + nx];
            if (c >= nx) s += north[c - nx] * x[c - nx];
            y[c] = s;
        }
        return y;
    }

    Eigen::VectorXd direct(const std::vector<double>& r) const {
        std::vector<Eigen::Triplet<double>> t;
        for (int c = 0; c < nx * ny; ++c) {
            t.emplace_back(c, c, diag[c]);
            if (c % nx + 1 < nx) {
                t.emplace_back(c, c + 1, east[c]);
                t.emplace_back(c + 1, c, east[c]);
            }
            if (c + nx < nx * ny) {
                t.emplace_back(c, c + nx, north[c]);
                t.emplace_back(c + nx, c, north[c]);
            }
        }
        Eigen::SparseMatrix<double> a(nx * ny, nx * ny);
        a.setFromTriplets(t.begin(), t.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> llt(a);
        return llt.solve(Eigen::Map<const Eigen::VectorXd>(r.data(), Eigen::Index(r.size())));
    }
};

std::vector<double> random_vector(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v(n);
    for (double& x : v) x = u(rng);
    return v;
}

double norm(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
}

double relative_residual(const PressureMatrix& a, const std::vector<double>& z, const std::vector<double>& r) {
    std::vector<double> az = a.times(z);
    for (std::size_t c = 0; c < az.size(); ++c) az[c] -= r[c];
    return norm(az) / norm(r);
}

// Normwise backward error of the solve: ||A z - r||_inf / (||A||_inf ||z||_inf + ||r||_inf).
double backward_error(const PressureMatrix& a, const std::vector<double>& z, const std::vector<double>& r) {
    std::vector<double> az = a.times(z);
    double res = 0.0, an = 0.0, zn = 0.0, rn = 0.0;
    for (std::size_t c = 0; c < az.size(); ++c) {
        res = std::max(res, std::abs(az[c] - r[c]));
        zn = std::max(zn, std::abs(z[c]));
        rn = std::max(rn, std::abs(r[c]));
        an = std::max(an, 2.0 * std::abs(a.diag[c]));  // row sums of |A| <= 2 diag (diagonally dominant)
    }
    return res / (an * zn + rn);
}

struct Grid {
    int nx, ny, width;
};

class StripCholeskySizes : public ::testing::TestWithParam<Grid> {};

TEST_P(StripCholeskySizes, MatchesDirectSolveAndA) {
    const auto [nx, ny, width] = GetParam();
    const PressureMatrix a(nx, ny, unsigned(nx * 1000 + ny));
    StripCholesky f;
    f.resize(nx, ny, width, 1);
    // the strips: at most `width` columns, widths within 1 of each other, one separator column between
    int widest = 0, narrowest = nx;
    for (int s = 0; s < f.strips(); ++s) {
        widest = std::max(widest, f.strip_width(s));
        narrowest = std::min(narrowest, f.strip_width(s));
        if (s > 0) {
            EXPECT_EQ(f.strip_begin(s), f.strip_begin(s - 1) + f.strip_width(s - 1) + 1);
        }
    }
    EXPECT_EQ(f.strip_begin(f.strips() - 1) + f.strip_width(f.strips() - 1), nx);
    EXPECT_LE(widest, width);
    EXPECT_LE(widest - narrowest, 1);
    EXPECT_EQ(f.strips() == 1, nx <= width);

    f.factor(a.diag.data(), a.east.data(), a.north.data());
    const std::size_t n = std::size_t(nx) * ny;
    const std::vector<double> r = random_vector(n, 7);
    const Eigen::VectorXd ref = a.direct(r);
    std::vector<double> z(n);
    f.solve_double(r.data(), z.data());
    double err = 0.0;
    for (std::size_t c = 0; c < n; ++c) err = std::max(err, std::abs(z[c] - ref[Eigen::Index(c)]));
    EXPECT_LE(err, 1e-9 * ref.cwiseAbs().maxCoeff()) << "double factor vs Eigen";
    EXPECT_LE(relative_residual(a, z, r), 1e-11);

    f.solve(r.data(), z.data());
    const double strip_res = relative_residual(a, z, r), strip_err = backward_error(a, z, r);
    // the plain band factor of the whole grid in single precision, for scale
    BandCholesky b;
    b.resize(int(n), nx);
    b.factor(a.diag.data(), a.east.data(), a.north.data());
    float* y = b.work();
    for (std::size_t c = 0; c < n; ++c) y[c] = float(r[c]);
    b.forward();
    b.backward();
    for (std::size_t c = 0; c < n; ++c) z[c] = y[c];
    const double band_res = relative_residual(a, z, r), band_err = backward_error(a, z, r);
    std::printf("  nx %d ny %d W %d: float residual %.2e (band %.2e), backward error %.2e (band %.2e)\n", nx, ny,
                width, strip_res, band_res, strip_err, band_err);
    // float rounding, as good as the plain band factor's: A z = r to ~1e-7 of |A| |z| (the residual relative
    // to |r| is larger on these ill-conditioned matrices, for either factor)
    EXPECT_LE(strip_err, 1e-6) << "single-precision application";
    EXPECT_LE(strip_res, 3.0 * band_res + 1e-6) << "single-precision application";
}

INSTANTIATE_TEST_SUITE_P(Grids, StripCholeskySizes,
                         ::testing::Values(Grid{1, 7, 20}, Grid{2, 9, 20}, Grid{40, 30, 40}, Grid{41, 30, 40},
                                           Grid{41, 105, 20}, Grid{83, 40, 20}, Grid{164, 25, 20},
                                           Grid{164, 20, 40}, Grid{3, 8, 1}, Grid{5, 6, 1}, Grid{7, 5, 2},
                                           Grid{83, 1, 20}));

TEST(StripCholesky, OneStripIsThePlainBandFactor) {
    const int nx = 17, ny = 23;
    const PressureMatrix a(nx, ny, 3);
    StripCholesky f;
    f.resize(nx, ny, 20, 1);
    ASSERT_EQ(f.strips(), 1);
    f.factor(a.diag.data(), a.east.data(), a.north.data());
    BandCholesky b;
    b.resize(nx * ny, nx);
    b.factor(a.diag.data(), a.east.data(), a.north.data());
    const std::vector<double> r = random_vector(std::size_t(nx) * ny, 5);
    std::vector<double> z(r.size());
    f.solve(r.data(), z.data());
    float* y = b.work();
    for (std::size_t c = 0; c < r.size(); ++c) y[c] = float(r[c]);
    b.forward();
    b.backward();
    for (std::size_t c = 0; c < r.size(); ++c) ASSERT_EQ(z[c], double(y[c])) << c;
}

TEST(StripCholesky, ThreadCountDoesNotChangeTheBits) {
    const int nx = 130, ny = 37;
    const PressureMatrix a(nx, ny, 11);
    const std::vector<double> r = random_vector(std::size_t(nx) * ny, 9);
    std::vector<double> z1(r.size()), z2(r.size()), d1(r.size()), d2(r.size());
    StripCholesky f;
    f.resize(nx, ny, 20, 1);
    f.factor(a.diag.data(), a.east.data(), a.north.data());
    f.solve(r.data(), z1.data());
    f.solve_double(r.data(), d1.data());
    StripCholesky g;
    g.resize(nx, ny, 20, 2);
    g.factor(a.diag.data(), a.east.data(), a.north.data());
    g.solve(r.data(), z2.data());
    g.solve_double(r.data(), d2.data());
    EXPECT_EQ(std::memcmp(z1.data(), z2.data(), z1.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(d1.data(), d2.data(), d1.size() * sizeof(double)), 0);
    // and the same object again, refactored with another thread count
    f.set_threads(2);
    f.factor(a.diag.data(), a.east.data(), a.north.data());
    f.solve(r.data(), z2.data());
    EXPECT_EQ(std::memcmp(z1.data(), z2.data(), z1.size() * sizeof(double)), 0);
}

TEST(StripCholesky, RejectsAnIndefiniteMatrix) {
    const int nx = 50, ny = 10;
    PressureMatrix a(nx, ny, 2);
    StripCholesky f;
    f.resize(nx, ny, 20, 2);
    a.diag[std::size_t(f.strip_begin(1) - 1 + nx * 4)] = -1.0;  // a separator cell
    EXPECT_THROW(f.factor(a.diag.data(), a.east.data(), a.north.data()), Error);
    PressureMatrix b(nx, ny, 2);
    b.diag[3] = -1.0;  // a strip cell
    EXPECT_THROW(f.factor(b.diag.data(), b.east.data(), b.north.data()), Error);
}

// SimpleSolver on a wide grid takes StripCholesky as its frozen factor: the same pressure as the two-part
// band factor to the solver's tolerance, as few PCG iterations, and a restart from its saved state that is
// bit-identical.
struct WideBed {
    StaggeredGrid grid = StaggeredGrid::over_bed(100, 30, 0.4, 0.12, 1.0e-3);
    std::vector<double> beta, vx, vy, inlet;
    WideBed() : beta(grid.cell_count()), vx(grid.cell_count()), vy(grid.cell_count()), inlet(100, 0.15) {}
    void fill(double t, GasFields& f) {  // a dense bed with two rising bubbles
        for (int j = 0; j < grid.ny; ++j)
            for (int i = 0; i < grid.nx; ++i) {
                const double x = (i + 0.5) * grid.dx, y = (j + 0.5) * grid.dy;
                double w = 0.0;
                for (double x0 : {0.1, 0.27}) {
                    const double y0 = 0.03 + 0.3 * t, r = 0.012;
                    w = std::max(w, std::exp(-((x - x0) * (x - x0) + (y - y0) * (y - y0)) / (r * r)));
                }
                const int c = grid.cell(i, j);
                const double eps = y < 0.08 ? 0.45 + 0.5 * w : 1.0;
                f.voidage[c] = eps;
                beta[c] = eps < 0.999 ? 150.0 * (1 - eps) * (1 - eps) * 1e-5 / (eps * 1e-6) +
                                            1.75 * (1 - eps) * 74.84 * 0.15 / (eps * 1e-3)
                                      : 0.0;
                vy[c] = 0.2 * w;
            }
    }
};

TEST(StripCholesky, SimpleSolverOnAWideGrid) {
    WideBed bed;
    SimpleSettings strips, band;
    strips.threads = band.threads = 2;
    band.strip_above_nx = 1000;
    strips.refactor_cost_iterations = band.refactor_cost_iterations = 12.0;  // the same refactor schedule
    SimpleSolver a(bed.grid, 74.84, strips), b(bed.grid, 74.84, band);
    GasFields fa = GasFields::for_grid(bed.grid, 1.0), fb = fa;
    bed.fill(0.0, fa);
    bed.fill(0.0, fb);
    a.initialise_hydrostatic(fa, bed.inlet, 900.0);
    b.initialise_hydrostatic(fb, bed.inlet, 900.0);
    const double dt = 2e-5;
    int its_a = 0, its_b = 0;
    for (int n = 1; n <= 30; ++n) {
        bed.fill(n * dt, fa);
        bed.fill(n * dt, fb);
        const GasStepReport ra = a.step(fa, bed.beta, bed.vx, bed.vy, bed.inlet, dt);
        const GasStepReport rb = b.step(fb, bed.beta, bed.vx, bed.vy, bed.inlet, dt);
        ASSERT_TRUE(ra.converged && rb.converged) << n;
        its_a += ra.linear_iterations;
        its_b += rb.linear_iterations;
    }
    EXPECT_LE(its_a, its_b + 3);
    double dp = 0.0, pmax = 0.0;
    for (std::size_t c = 0; c < fa.pressure.size(); ++c) {
        dp = std::max(dp, std::abs(fa.pressure[c] - fb.pressure[c]));
        pmax = std::max(pmax, std::abs(fb.pressure[c]));
    }
    EXPECT_LE(dp, 1e-6 * pmax);

    // save, run on; restore into a fresh solver, run on: the same bits
    StateWriter w;
    a.save_state(w);
    GasFields saved = fa;
    std::vector<double> pressure_after;
    for (int pass = 0; pass < 2; ++pass) {
        SimpleSolver c(bed.grid, 74.84, strips);
        StateReader r(w.bytes(), "test state");
        c.load_state(r);
        GasFields fc = saved;
        for (int n = 31; n <= 40; ++n) {
            bed.fill(n * dt, fc);
            c.step(fc, bed.beta, bed.vx, bed.vy, bed.inlet, dt);
        }
        if (pass == 0) pressure_after = fc.pressure;
        else EXPECT_EQ(std::memcmp(pressure_after.data(), fc.pressure.data(), fc.pressure.size() * 8), 0);
    }
    for (int n = 31; n <= 40; ++n) {
        bed.fill(n * dt, fa);
        a.step(fa, bed.beta, bed.vx, bed.vy, bed.inlet, dt);
    }
    EXPECT_EQ(std::memcmp(pressure_after.data(), fa.pressure.data(), fa.pressure.size() * 8), 0);
}

}  // namespace
