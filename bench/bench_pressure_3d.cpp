// The 3-D pressure solve's scaling (issue 27 item 2: "cost per cell per gas step flat within 1.5x from 1e4 to
// 1e6 cells, with an iteration count that does not grow with the grid; the set-up and solve times, and the
// share of the gas step"). Cubes of n = 22, 46, 100 cells a side (1.06e4, 9.7e4, 1e6 cells) of the paper's
// cells (3.756 x 3.643 x 3.756 mm), PP at 3.1 MPa (rho_g = 74.84 kg/m^3), dt = 1.3e-5 s (Table 1), 3 u_mf =
// 0.156 m/s through a porous plate. The voidage is bed-like and moves: a dense bed over the lower 60 % (eps ~
// 0.45, +-0.005 per cell at 20-200 Hz), three rising bubbles (eps ~ 0.95), a splash zone, the freeboard.
// beta from Ergun (eps < 0.8) or Wen-Yu. The pressure-correction coefficients are SIMPLE's
// (simple_solver_3d): k_f = eps_f^2 A_f / (a_f h_f), a_f = rho eps_f / dt + beta_f, the outlet's doubled,
// walls and distributor 0; the right-hand side the voidage change V deps/dt (scaled to 1) with 10 % noise.
//   bm_pressure_fill/n        set_coefficients (checks, hypre's matrix) with new coefficients
//   bm_pressure_setup/n       PFMG's set-up on new coefficients (set_up())
//   bm_pressure_solve/n       one CG solve (relative tolerance 1e-10, zero first guess) on a set-up matrix
//   bm_pressure_step/n/reuse  a gas step's pressure work on a new matrix: fill, set-up (unless reused) and
//   solve;
//                             reuse = Pressure3dSettings::reuse_setup (0: set up every matrix)
//   bm_simple_step_3d/n/reuse one whole SimpleSolver3d::step on the moving bed (after a short spin-up)
// Counters: s_per_cell (seconds per cell per iteration), its (CG iterations per solve), setups and outer
// (SIMPLE corrections) per step; for the whole step the shares of its wall-clock time spent in the pressure
// correction's matrix (set_coefficients), PFMG's set-up and the CG solves (GasStepReport3d's timers).
// Initializes MPI (hypre needs it) through core/mpi_session.hpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "hotbed/core/mpi_session.hpp"
#include "hotbed/gas/pressure_3d.hpp"
#include "hotbed/gas/simple_solver_3d.hpp"

namespace {

using namespace hotbed;

constexpr double kRhoG = 74.84, kMuG = 1.0e-5, kDp = 1.0e-3, kUsup = 0.156, kDt = 1.3e-5;
constexpr double kTwoPi = 6.283185307179586;

struct BedScene3d {
    StaggeredGrid3d grid;
    std::vector<double> freq, phase, eps, eps_next, beta, vx, vy, vz, inlet;

    explicit BedScene3d(int n) : grid{n, n, n, 3.756e-3, 3.643e-3, 3.756e-3} {
        const std::size_t cells = grid.cell_count();
        std::mt19937 rng(12345);
        std::uniform_real_distribution<double> uf(20.0, 200.0), up(0.0, kTwoPi);
        freq.resize(cells);
        phase.resize(cells);
        for (std::size_t c = 0; c < cells; ++c) {
            freq[c] = uf(rng);
            phase[c] = up(rng);
        }
        for (auto* v : {&eps, &eps_next, &beta, &vx, &vy, &vz}) v->assign(cells, 0.0);
        inlet.assign(std::size_t(n) * n, kUsup);
    }

    static double drag(double e) {
        const double u = kUsup / e;
        if (e >= 0.999) return 0.0;
        if (e < 0.8)
            return 150.0 * (1 - e) * (1 - e) * kMuG / (e * kDp * kDp) + 1.75 * (1 - e) * kRhoG * u / kDp;
        const double re = kRhoG * e * kDp * u / kMuG;
        const double cd = re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
        return 0.75 * cd * e * (1 - e) * kRhoG * u / kDp * std::pow(e, -2.65);
    }

    // Voidage at time t (s) into e; the drag and particle velocities per cell with it.
    void fill(double t, std::vector<double>& e_out) {
        const StaggeredGrid3d& g = grid;
        const double w = g.width(), h = g.height(), d = g.depth();
        const double bed_top = 0.6 * h, splash = 0.05 * h;
        const double bx[3] = {0.3 * w, 0.6 * w, 0.45 * w}, bz[3] = {0.4 * d, 0.6 * d, 0.3 * d};
        const double by0[3] = {0.1 * h, 0.25 * h, 0.4 * h}, br[3] = {0.08 * w, 0.1 * w, 0.06 * w};
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy, z = (k + 0.5) * g.dz;
                    const int c = g.cell(i, j, k);
                    double e = y < bed_top ? 0.45 : 0.45 + 0.55 * std::min(1.0, (y - bed_top) / splash);
                    double wy = 0.0;
                    for (int b = 0; b < 3; ++b) {
                        const double yb = by0[b] + std::fmod(0.3 * t, 0.2 * h);
                        const double r2 =
                            ((x - bx[b]) * (x - bx[b]) + (y - yb) * (y - yb) + (z - bz[b]) * (z - bz[b])) /
                            (br[b] * br[b]);
                        e = e + (0.95 - e) * std::exp(-r2 * r2);  // a flat-topped bubble
                        wy += 0.2 * std::exp(-0.5 * r2);
                    }
                    if (e < 0.9) e += 0.005 * std::sin(kTwoPi * freq[c] * t + phase[c]);
                    e = std::min(e, 1.0);
                    e_out[c] = e;
                    beta[c] = drag(e);
                    vy[c] = e < 0.99 ? wy : 0.0;
                }
    }
};

// SIMPLE's pressure-correction coefficients (simple_solver_3d.cpp: pressure_correction_coefficients) for the
// voidage eps and drag beta, and a right-hand side from the voidage change eps -> eps_next with 10 % noise.
struct PressureSystem3d {
    std::vector<double> a[7];  // W, E, S, N, B, F, P
    std::vector<double> b;
    PressureCoefficients3d coefficients() const { return {a[0], a[1], a[2], a[3], a[4], a[5], a[6]}; }

    void assemble(const StaggeredGrid3d& g, const std::vector<double>& eps, const std::vector<double>& beta) {
        const std::size_t cells = g.cell_count();
        for (auto& v : a) v.assign(cells, 0.0);
        const double area[3] = {g.dy * g.dz, g.dx * g.dz, g.dx * g.dy}, h[3] = {g.dx, g.dy, g.dz};
        const int step[3] = {1, g.nx, g.nx * g.ny};
        auto face_k = [&](int c, int nb, int d, double factor) {  // k_f of the face between c and nb
            const double e = nb < 0 ? eps[c] : 0.5 * (eps[c] + eps[nb]);
            const double bf = nb < 0 ? beta[c] : 0.5 * (beta[c] + beta[nb]);
            return factor * e * e * area[d] / ((kRhoG * e / kDt + bf) * h[d]);
        };
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const int c = g.cell(i, j, k);
                    const int idx[3] = {i, j, k}, n[3] = {g.nx, g.ny, g.nz};
                    for (int d = 0; d < 3; ++d) {
                        if (idx[d] + 1 < n[d]) {
                            const double kf = face_k(c, c + step[d], d, 1.0);
                            a[2 * d + 1][c] = kf;
                            a[2 * d][c + step[d]] = kf;
                        }
                    }
                    if (j + 1 == g.ny) a[3][c] = face_k(c, -1, 1, 2.0);  // the outlet, p = 0 at dy/2
                }
        for (std::size_t c = 0; c < cells; ++c)
            a[6][c] = a[0][c] + a[1][c] + a[2][c] + a[3][c] + a[4][c] + a[5][c];
    }

    void right_hand_side(const std::vector<double>& eps, const std::vector<double>& eps_next) {
        std::mt19937 rng(27);
        std::uniform_real_distribution<double> noise(-1.0, 1.0);
        b.resize(eps.size());
        double scale = 0.0;
        for (std::size_t c = 0; c < eps.size(); ++c) scale = std::max(scale, std::abs(eps_next[c] - eps[c]));
        if (!(scale > 0.0)) scale = 1.0;
        for (std::size_t c = 0; c < eps.size(); ++c)
            b[c] = -(eps_next[c] - eps[c]) / scale + 0.1 * noise(rng);
    }
};

void per_cell_counter(benchmark::State& state, std::size_t cells) {
    state.counters["cells"] = double(cells);
    state.counters["s_per_cell"] = benchmark::Counter(
        double(cells), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Two coefficient sets a step apart, to alternate between (each set_coefficients sees new coefficients).
struct TwoMatrices {
    BedScene3d scene;
    PressureSystem3d sys[2];
    explicit TwoMatrices(int n) : scene(n) {
        for (int q = 0; q < 2; ++q) {
            scene.fill(q * kDt, scene.eps);
            sys[q].assemble(scene.grid, scene.eps, scene.beta);
        }
        scene.fill(0.0, scene.eps);
        scene.fill(kDt, scene.eps_next);
        sys[0].right_hand_side(scene.eps, scene.eps_next);
    }
};

void bm_pressure_fill(benchmark::State& state) {
    const int n = int(state.range(0));
    TwoMatrices m(n);
    PressureSolver3d solver(n, n, n);
    long q = 0;
    for (auto _ : state) benchmark::DoNotOptimize(solver.set_coefficients(m.sys[q++ % 2].coefficients()));
    per_cell_counter(state, m.scene.grid.cell_count());
}

void bm_pressure_setup(benchmark::State& state) {
    const int n = int(state.range(0));
    TwoMatrices m(n);
    PressureSolver3d solver(n, n, n);
    long q = 0;
    for (auto _ : state) {
        state.PauseTiming();
        solver.set_coefficients(m.sys[q++ % 2].coefficients());
        state.ResumeTiming();
        benchmark::DoNotOptimize(solver.set_up());
    }
    per_cell_counter(state, m.scene.grid.cell_count());
}

void bm_pressure_solve(benchmark::State& state) {
    const int n = int(state.range(0));
    TwoMatrices m(n);
    PressureSolver3d solver(n, n, n);
    solver.set_coefficients(m.sys[0].coefficients());
    solver.set_up();
    std::vector<double> p(m.scene.grid.cell_count());
    long solves = 0, iterations = 0;
    bool converged = true;
    for (auto _ : state) {
        std::fill(p.begin(), p.end(), 0.0);
        const Pressure3dReport r = solver.solve(m.sys[0].b, p);
        iterations += r.iterations;
        converged = converged && r.converged;
        ++solves;
    }
    per_cell_counter(state, m.scene.grid.cell_count());
    state.counters["its"] = double(iterations) / double(std::max(solves, 1L));
    if (!converged) state.SkipWithError("a solve did not converge");
}

// A gas step's pressure work on a moving bed: new coefficients every iteration, the set-up (or its reuse) and
// one solve.
void bm_pressure_step(benchmark::State& state) {
    const int n = int(state.range(0));
    BedScene3d scene(n);
    Pressure3dSettings settings;
    settings.reuse_setup = int(state.range(1));
    PressureSolver3d solver(n, n, n, settings);
    PressureSystem3d sys;
    std::vector<double> p(scene.grid.cell_count());
    double t = 0.0;
    scene.fill(t, scene.eps);
    long steps = 0, iterations = 0;
    const int setups_before = solver.setups();
    bool converged = true;
    for (auto _ : state) {
        state.PauseTiming();
        scene.fill(t + kDt, scene.eps_next);
        sys.assemble(scene.grid, scene.eps_next, scene.beta);
        sys.right_hand_side(scene.eps, scene.eps_next);
        std::swap(scene.eps, scene.eps_next);
        t += kDt;
        std::fill(p.begin(), p.end(), 0.0);
        state.ResumeTiming();
        solver.set_coefficients(sys.coefficients());
        const Pressure3dReport r = solver.solve(sys.b, p);
        iterations += r.iterations;
        converged = converged && r.converged;
        ++steps;
    }
    per_cell_counter(state, scene.grid.cell_count());
    state.counters["its"] = double(iterations) / double(std::max(steps, 1L));
    state.counters["setups"] = double(solver.setups() - setups_before) / double(std::max(steps, 1L));
    if (!converged) state.SkipWithError("a solve did not converge");
}

void bm_simple_step_3d(benchmark::State& state) {
    const int n = int(state.range(0));
    BedScene3d scene(n);
    SimpleSettings3d settings;
    settings.pressure.reuse_setup = int(state.range(1));
    SimpleSolver3d solver(scene.grid, kRhoG, settings);
    GasFields3d f = GasFields3d::for_grid(scene.grid, 1.0);
    double t = 0.0;
    scene.fill(t, f.voidage);
    solver.initialise_hydrostatic(f, scene.inlet, 667.0);
    for (int s = 0; s < 5; ++s) {  // spin-up: the pressure and velocities the scene's own
        t += kDt;
        scene.fill(t, f.voidage);
        solver.step(f, scene.beta, scene.vx, scene.vy, scene.vz, scene.inlet, kDt);
    }
    long steps = 0, linear = 0, outer = 0;
    const int setups_before = solver.pressure_solver().setups();
    bool converged = true;
    double step_s = 0.0, matrix_s = 0.0, setup_s = 0.0, solve_s = 0.0;  // wall clock, for the shares
    for (auto _ : state) {
        state.PauseTiming();
        t += kDt;
        scene.fill(t, f.voidage);
        state.ResumeTiming();
        const auto t0 = std::chrono::steady_clock::now();
        const GasStepReport3d r = solver.step(f, scene.beta, scene.vx, scene.vy, scene.vz, scene.inlet, kDt);
        step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        benchmark::DoNotOptimize(f.pressure.data());
        matrix_s += r.pressure_matrix_seconds;
        setup_s += r.pressure_setup_seconds;
        solve_s += r.pressure_solve_seconds;
        linear += r.linear_iterations;
        outer += r.outer_iterations;
        converged = converged && r.converged;
        ++steps;
    }
    per_cell_counter(state, scene.grid.cell_count());
    state.counters["its"] = double(linear) / double(std::max(outer, 1L));
    state.counters["outer"] = double(outer) / double(std::max(steps, 1L));
    state.counters["setups"] =
        double(solver.pressure_solver().setups() - setups_before) / double(std::max(steps, 1L));
    // The pressure correction's parts as shares of the step's wall-clock time (GasStepReport3d's timers).
    state.counters["matrix_share"] = matrix_s / step_s;
    state.counters["setup_share"] = setup_s / step_s;
    state.counters["solve_share"] = solve_s / step_s;
    if (!converged) state.SkipWithError("a step did not converge");
}

BENCHMARK(bm_pressure_fill)->Arg(22)->Arg(46)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_pressure_setup)->Arg(22)->Arg(46)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_pressure_solve)->Arg(22)->Arg(46)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_pressure_step)->ArgsProduct({{22, 46, 100}, {0, 4}})->Unit(benchmark::kMillisecond);
BENCHMARK(bm_simple_step_3d)->ArgsProduct({{22, 46, 100}, {0, 4}})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    hotbed::ensure_mpi();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
