// SIMPLE for the Anderson-Jackson gas equations (A.1)-(A.2); see simple_solver.hpp for the scheme.
#include "hotbed/gas/simple_solver.hpp"

#include "hotbed/gas/gas_step_balance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/simd.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/gas/band_cholesky.hpp"

namespace hotbed {

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) { return hotbed::dot(a.data(), b.data(), a.size()); }

void require_size(std::size_t got, std::size_t want, const char* what) {
    if (got != want)
        throw Error(std::string("SimpleSolver::step: ") + what + " has " + std::to_string(got) +
                    " values, the grid needs " + std::to_string(want));
}

}  // namespace

SimpleSolver::SimpleSolver(const StaggeredGrid& grid, double gas_density, SimpleSettings settings)
    : grid_(grid), rho_(gas_density), settings_(settings) {
    if (grid.nx < 1 || grid.ny < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0) || !(grid.depth > 0.0))
        throw Error("SimpleSolver: the grid needs nx, ny >= 1 and positive dx, dy, depth");
    if (!(gas_density > 0.0)) throw Error("SimpleSolver: the gas density must be positive");
    const std::size_t nc = grid.cell_count(), nfx = grid.face_x_count(), nfy = grid.face_y_count();
    eps_x_.assign(nfx, 1.0);
    eps_y_.assign(nfy, 1.0);
    source_x_.assign(nfx, 0.0);
    source_y_.assign(nfy, 0.0);
    inv_a_x_.assign(nfx, 0.0);
    inv_a_y_.assign(nfy, 0.0);
    k_x_.assign(nfx, 0.0);
    k_y_.assign(nfy, 0.0);
    flux_x_.assign(nfx, 0.0);
    flux_y_.assign(nfy, 0.0);
    inlet_u_.assign(std::size_t(grid.nx), 0.0);
    zeros_.assign(std::size_t(grid.nx) + 1, 0.0);
    diag_.assign(nc, 0.0);
    east_.assign(nc, 0.0);
    north_.assign(nc, 0.0);
    for (auto* v : {&residual_, &correction_, &pcg_r_, &pcg_z_, &pcg_d_, &pcg_q_, &p_previous_, &p_last_})
        v->assign(nc, 0.0);
    if (settings_.preconditioner == PressurePreconditioner::mic0) {
        mic_inv_.assign(nc, 0.0);
    } else if (grid.nx > settings_.strip_above_nx) {
        strips_ = true;
        strip_.resize(grid.nx, grid.ny, settings_.strip_width, settings_.threads);
    } else {
        // the two parts and the separator row of factor_frozen
        split_ = grid.ny >= 3;
        split_row_ = split_ ? grid.ny / 2 : grid.ny;
        const int nb = grid.nx * split_row_, nt = split_ ? grid.nx * (grid.ny - split_row_ - 1) : 0;
        bottom_.resize(nb, grid.nx);
        top_.resize(nt, grid.nx);
        for (auto* v : {&part_diag_, &part_east_, &part_north_}) v->assign(std::size_t(nb + nt), 0.0);
        for (auto* v : {&w_bottom_, &w_top_, &schur_}) v->assign(std::size_t(grid.nx) * grid.nx, 0.0);
        separator_.assign(std::size_t(grid.nx), 0.0);
    }
}

// ---------------------------------------------------------------------------------------------------------
// Assembly: face voidages, the explicit part S_f and the diagonal a_f of every face momentum equation (A.2),
// and the pressure-correction matrix.
void SimpleSolver::assemble(const GasFields& f, std::span<const double> beta, std::span<const double> svx,
                            std::span<const double> svy, std::span<const double> inlet, double dt) {
    face_voidages_and_fluxes(f);
    x_face_momentum(f, beta, svx, dt);
    y_face_momentum(f, beta, svy, inlet, dt);
    pressure_correction_matrix();
}

void SimpleSolver::face_voidages_and_fluxes(const GasFields& f) {
    const int nx = grid_.nx, ny = grid_.ny;
    const double* eps = f.voidage.data();
    const double* eps0 = f.voidage_old.data();
    const double* ux = f.ux.data();
    const double* uy = f.uy.data();

    // Face voidages at t^{n+1} and superficial fluxes eps^n u^n at t^n (x faces: stride nx+1 per row).
    for (int j = 0; j < ny; ++j) {
        const int c0 = grid_.cell(0, j), f0 = grid_.face_x(0, j);
        eps_x_[f0] = eps[c0];
        eps_x_[f0 + nx] = eps[c0 + nx - 1];
        flux_x_[f0] = 0.0;
        flux_x_[f0 + nx] = 0.0;
        for (int i = 1; i < nx; ++i) {
            eps_x_[f0 + i] = 0.5 * (eps[c0 + i - 1] + eps[c0 + i]);
            flux_x_[f0 + i] = 0.5 * (eps0[c0 + i - 1] + eps0[c0 + i]) * ux[f0 + i];
        }
    }
    for (int i = 0; i < nx; ++i) {
        eps_y_[i] = eps[i];
        flux_y_[i] = eps0[i] * uy[i];
        const int ft = grid_.face_y(i, ny), ct = grid_.cell(i, ny - 1);
        eps_y_[ft] = eps[ct];
        flux_y_[ft] = eps0[ct] * uy[ft];
    }
    for (int j = 1; j < ny; ++j) {
        const int f0 = grid_.face_y(0, j);
        for (int i = 0; i < nx; ++i) {
            eps_y_[f0 + i] = 0.5 * (eps[f0 + i - nx] + eps[f0 + i]);  // cells (i, j-1), (i, j)
            flux_y_[f0 + i] = 0.5 * (eps0[f0 + i - nx] + eps0[f0 + i]) * uy[f0 + i];
        }
    }
}

void SimpleSolver::x_face_momentum(const GasFields& f, std::span<const double> beta, std::span<const double> svx,
                                   double dt) {
    const int nx = grid_.nx, ny = grid_.ny;
    const double rho = rho_, rdt = rho_ / dt;
    const double rdx = 1.0 / grid_.dx, rdy = 1.0 / grid_.dy;
    const double* eps0 = f.voidage_old.data();
    const double* ux = f.ux.data();

    // x faces, Eq. (A.2) x: a_f u = rho eps^n u^n/dt - rho C + (beta v_s)_f - eps_f dp/dx.
    for (int j = 0; j < ny; ++j) {
        const int c0 = grid_.cell(0, j), f0 = grid_.face_x(0, j);
        source_x_[f0] = source_x_[f0 + nx] = 0.0;  // walls: u_x = 0
        inv_a_x_[f0] = inv_a_x_[f0 + nx] = 0.0;
        const double* fxr = flux_x_.data() + f0;
        const double* uxr = ux + f0;
        // Upwind as F phi = max(F, 0) u_upstream + min(F, 0) u_downstream (branch-free). Above the top row:
        // zero gradient; below the bottom row: the distributor gas, u_x = 0.
        const double* uxn = j + 1 < ny ? ux + grid_.face_x(0, j + 1) : uxr;
        const double* uxs = j > 0 ? ux + grid_.face_x(0, j - 1) : zeros_.data();
        const double* fyn = flux_y_.data() + grid_.face_y(0, j + 1);
        const double* fys = flux_y_.data() + grid_.face_y(0, j);
        const double* bt = beta.data() + c0;
        const double* vs = svx.data() + c0;
        const double* ev = eps_x_.data() + f0;
        const double* e0v = eps0 + c0;
        double* src = source_x_.data() + f0;
        double* av = inv_a_x_.data() + f0;
#pragma omp simd
        for (int i = 1; i < nx; ++i) {
            // Momentum fluxes over the control volume [x_{i-1/2}, x_{i+1/2}] x [y_j, y_{j+1}].
            const double fe = 0.5 * (fxr[i] + fxr[i + 1]);
            const double fw = 0.5 * (fxr[i - 1] + fxr[i]);
            const double gn = 0.5 * (fyn[i - 1] + fyn[i]);
            const double gs = 0.5 * (fys[i - 1] + fys[i]);
            const double conv =
                (std::max(fe, 0.0) * uxr[i] + std::min(fe, 0.0) * uxr[i + 1] - std::max(fw, 0.0) * uxr[i - 1] -
                 std::min(fw, 0.0) * uxr[i]) * rdx +
                (std::max(gn, 0.0) * uxr[i] + std::min(gn, 0.0) * uxn[i] - std::max(gs, 0.0) * uxs[i] -
                 std::min(gs, 0.0) * uxr[i]) * rdy;
            const double beta_f = 0.5 * (bt[i - 1] + bt[i]);
            const double bvs = 0.5 * (bt[i - 1] * vs[i - 1] + bt[i] * vs[i]);
            const double e0 = 0.5 * (e0v[i - 1] + e0v[i]);
            src[i] = rdt * e0 * uxr[i] - rho * conv + bvs;
            av[i] = rdt * ev[i] + beta_f;  // a_f; inverted below
        }
    }
}

void SimpleSolver::y_face_momentum(const GasFields& f, std::span<const double> beta, std::span<const double> svy,
                                   std::span<const double> inlet, double dt) {
    const int nx = grid_.nx, ny = grid_.ny;
    const double dx = grid_.dx, dy = grid_.dy;
    const double rho = rho_, rdt = rho_ / dt;
    const double rdx = 1.0 / dx, rdy = 1.0 / dy;
    const double* eps0 = f.voidage_old.data();
    const double* uy = f.uy.data();
    const double gy = -kGravity;

    // y faces, Eq. (A.2) y: a_f u = rho eps^n u^n/dt - rho C + (beta v_s)_f + eps_f rho g_y - eps_f dp/dy.
    for (int i = 0; i < nx; ++i) {  // distributor: eps_f u_y = U_in
        inlet_u_[i] = inlet[i] / eps_y_[i];
        source_y_[i] = 0.0;
        inv_a_y_[i] = 0.0;
    }
    for (int j = 1; j < ny; ++j) {  // interior y faces, branch-free upwind as above
        const int f0 = grid_.face_y(0, j);
        const double* fyr = flux_y_.data() + f0;
        const double* uyr = uy + f0;
        const double* fxa = flux_x_.data() + grid_.face_x(0, j - 1);
        const double* fxb = flux_x_.data() + grid_.face_x(0, j);
        const double* bt = beta.data();
        const double* vs = svy.data();
        const double* ev = eps_y_.data();
        double* src = source_y_.data();
        double* av = inv_a_y_.data();
        // uyr[-1] and uyr[nx] lie in the neighbouring rows; they meet a zero wall flux there.
#pragma omp simd
        for (int i = 0; i < nx; ++i) {
            const int fc = f0 + i;  // cells fc - nx (below) and fc (above) share the face's index
            const double fn = 0.5 * (fyr[i] + fyr[i + nx]);
            const double fs = 0.5 * (fyr[i - nx] + fyr[i]);
            const double ge = 0.5 * (fxa[i + 1] + fxb[i + 1]);
            const double gw = 0.5 * (fxa[i] + fxb[i]);
            const double conv =
                (std::max(fn, 0.0) * uyr[i] + std::min(fn, 0.0) * uyr[i + nx] - std::max(fs, 0.0) * uyr[i - nx] -
                 std::min(fs, 0.0) * uyr[i]) * rdy +
                (std::max(ge, 0.0) * uyr[i] + std::min(ge, 0.0) * uyr[i + 1] - std::max(gw, 0.0) * uyr[i - 1] -
                 std::min(gw, 0.0) * uyr[i]) * rdx;
            const double beta_f = 0.5 * (bt[fc - nx] + bt[fc]);
            const double bvs = 0.5 * (bt[fc - nx] * vs[fc - nx] + bt[fc] * vs[fc]);
            const double e0 = 0.5 * (eps0[fc - nx] + eps0[fc]);
            src[fc] = rdt * e0 * uyr[i] - rho * conv + bvs + ev[fc] * rho * gy;
            av[fc] = rdt * ev[fc] + beta_f;  // a_f; inverted below
        }
    }
    {  // the outlet faces (half control volume), scalar: the general face code with top = true
        const int j = ny;
        const bool top = true;
        const double hy = top ? 0.5 * dy : dy;  // the outlet face has a half control volume
        for (int i = 0; i < nx; ++i) {
            const int fc = grid_.face_y(i, j);
            const int cs = grid_.cell(i, j - 1);
            const double fn = top ? flux_y_[fc] : 0.5 * (flux_y_[fc] + flux_y_[fc + nx]);
            const double fs = 0.5 * (flux_y_[fc - nx] + flux_y_[fc]);
            const double phn = top ? uy[fc] : (fn > 0.0 ? uy[fc] : uy[fc + nx]);
            const double phs = fs > 0.0 ? uy[fc - nx] : uy[fc];  // face j-1 = 0: the inflow velocity
            double ge = 0.0, gw = 0.0, phe = 0.0, phw = 0.0;
            if (i + 1 < nx) {
                ge = top ? flux_x_[grid_.face_x(i + 1, j - 1)]
                         : 0.5 * (flux_x_[grid_.face_x(i + 1, j - 1)] + flux_x_[grid_.face_x(i + 1, j)]);
                phe = ge > 0.0 ? uy[fc] : uy[fc + 1];
            }
            if (i > 0) {
                gw = top ? flux_x_[grid_.face_x(i, j - 1)]
                         : 0.5 * (flux_x_[grid_.face_x(i, j - 1)] + flux_x_[grid_.face_x(i, j)]);
                phw = gw > 0.0 ? uy[fc - 1] : uy[fc];
            }
            const double conv = (fn * phn - fs * phs) / hy + (ge * phe - gw * phw) / dx;
            double beta_f, bvs, e0;
            if (top) {
                beta_f = beta[cs];
                bvs = beta[cs] * svy[cs];
                e0 = eps0[cs];
            } else {
                const int cn = cs + nx;
                beta_f = 0.5 * (beta[cs] + beta[cn]);
                bvs = 0.5 * (beta[cs] * svy[cs] + beta[cn] * svy[cn]);
                e0 = 0.5 * (eps0[cs] + eps0[cn]);
            }
            const double e = eps_y_[fc];
            source_y_[fc] = rdt * e0 * uy[fc] - rho * conv + bvs + e * rho * gy;
            inv_a_y_[fc] = rdt * e + beta_f;  // a_f; inverted below
        }
    }
}

void SimpleSolver::pressure_correction_matrix() {
    const int nx = grid_.nx, ny = grid_.ny;
    const double dx = grid_.dx, dy = grid_.dy, depth = grid_.depth;
    const double area_x = dy * depth, area_y = dx * depth;  // m^2
    const double kx_factor = area_x / dx;
    const double ky_factor = area_y / dy;

    // 1/a_f (wall and distributor faces keep 0: nothing to solve there) and the couplings
    // k_f = eps_f^2 A_f / (a_f h_f) of the pressure-correction equation.
    auto invert_and_couple = [](std::vector<double>& inv_a, std::vector<double>& k, const std::vector<double>& eps,
                                double factor) {
        double* ia = inv_a.data();
        double* kk = k.data();
        const double* ee = eps.data();
        const std::size_t n = inv_a.size();
#pragma omp simd
        for (std::size_t q = 0; q < n; ++q) {
            const double a = ia[q];
            ia[q] = a > 0.0 ? 1.0 / (a > 0.0 ? a : 1.0) : 0.0;  // a division for every face: vectorises
            kk[q] = ee[q] * ee[q] * ia[q] * factor;
        }
    };
    invert_and_couple(inv_a_x_, k_x_, eps_x_, kx_factor);
    invert_and_couple(inv_a_y_, k_y_, eps_y_, ky_factor);
    for (int i = 0; i < nx; ++i) k_y_[grid_.face_y(i, ny)] *= 2.0;  // outlet: p = 0 at dy/2
    const int nxp = nx + 1;
    for (int j = 0; j < ny; ++j) {
        const int c0 = nx * j, fx0 = nxp * j;
        const double* kx = k_x_.data() + fx0;
        const double* ky = k_y_.data() + c0;
        double* dg = diag_.data() + c0;
        double* ea = east_.data() + c0;
        double* no = north_.data() + c0;
        const bool top_row = j == ny - 1;
#pragma omp simd
        for (int i = 0; i < nx; ++i) {
            dg[i] = kx[i] + kx[i + 1] + ky[i] + ky[i + nx];
            ea[i] = -kx[i + 1];  // 0 on the last column (wall face)
            no[i] = top_row ? 0.0 : -ky[i + nx];
        }
    }
}

// Predictor: u_f = (S_f - eps_f dp*/dn) / a_f on every solved face; the distributor faces get U_in / eps_f.
void SimpleSolver::predict(GasFields& f, const std::vector<double>& p) const {
    const int nx = grid_.nx, ny = grid_.ny;
    const double rdx = 1.0 / grid_.dx, rdy = 1.0 / grid_.dy;
    for (int j = 0; j < ny; ++j) {
        const int c0 = grid_.cell(0, j), f0 = grid_.face_x(0, j);
        for (int i = 1; i < nx; ++i) {
            const int fc = f0 + i;
            const double gp = (p[c0 + i] - p[c0 + i - 1]) * rdx;
            f.ux[fc] = (source_x_[fc] - eps_x_[fc] * gp) * inv_a_x_[fc];
        }
        f.ux[f0] = 0.0;
        f.ux[f0 + nx] = 0.0;
    }
    for (int i = 0; i < nx; ++i) f.uy[i] = inlet_u_[i];
    const std::size_t last = grid_.face_y(0, ny);
    for (std::size_t fc = std::size_t(nx); fc < last; ++fc) {
        const double gp = (p[fc] - p[fc - nx]) * rdy;  // cells (i, j) and (i, j-1) share the face's index
        f.uy[fc] = (source_y_[fc] - eps_y_[fc] * gp) * inv_a_y_[fc];
    }
    for (int i = 0; i < nx; ++i) {
        const std::size_t fc = last + i;
        const double gp = (0.0 - p[fc - nx]) * (2.0 * rdy);  // p = 0 on the outlet face
        f.uy[fc] = (source_y_[fc] - eps_y_[fc] * gp) * inv_a_y_[fc];
    }
}

// Continuity (A.1) per cell: r = V (eps^{n+1} - eps^n)/dt + sum of outward fluxes eps_f u_f A_f (m^3/s).
double SimpleSolver::continuity_residual(const GasFields& f, double dt) {
    const int nx = grid_.nx, ny = grid_.ny;
    const double area_x = grid_.dy * grid_.depth, area_y = grid_.dx * grid_.depth;
    const double v_dt = grid_.cell_volume() / dt;
    double sum_sq = 0.0;
    for (int j = 0; j < ny; ++j) {
        const int c0 = grid_.cell(0, j), fx0 = grid_.face_x(0, j), fy0 = grid_.face_y(0, j);
        for (int i = 0; i < nx; ++i) {
            const int c = c0 + i;
            const double r = v_dt * (f.voidage[c] - f.voidage_old[c]) +
                             area_x * (eps_x_[fx0 + i + 1] * f.ux[fx0 + i + 1] - eps_x_[fx0 + i] * f.ux[fx0 + i]) +
                             area_y * (eps_y_[fy0 + i + nx] * f.uy[fy0 + i + nx] - eps_y_[fy0 + i] * f.uy[fy0 + i]);
            residual_[c] = r;
            sum_sq += r * r;
        }
    }
    return std::sqrt(sum_sq);
}

// ---------------------------------------------------------------------------------------------------------
// Pressure-correction matrix A: (A x)_c = diag_c x_c + east_c x_{c+1} + east_{c-1} x_{c-1}
//                                         + north_c x_{c+nx} + north_{c-nx} x_{c-nx}.
void SimpleSolver::multiply(const std::vector<double>& x, std::vector<double>& y) const {
    const int nx = grid_.nx;
    const int n = int(grid_.cell_count());
    const double* d = diag_.data();
    const double* e = east_.data();
    const double* no = north_.data();
    const double* px = x.data();
    double* py = y.data();
    // east_ is 0 on the last column, so the row wrap-around of c+1 / c-1 contributes nothing.
    py[0] = d[0] * px[0] + (n > 1 ? e[0] * px[1] : 0.0) + (n > nx ? no[0] * px[nx] : 0.0);
    for (int c = 1; c < std::min(nx, n); ++c)
        py[c] = d[c] * px[c] + e[c - 1] * px[c - 1] + (c + 1 < n ? e[c] * px[c + 1] : 0.0) +
                (c + nx < n ? no[c] * px[c + nx] : 0.0);
    const int interior_end = n - nx;
#pragma omp simd
    for (int c = nx; c < interior_end; ++c)
        py[c] = d[c] * px[c] + e[c - 1] * px[c - 1] + e[c] * px[c + 1] + no[c] * px[c + nx] +
                no[c - nx] * px[c - nx];
    for (int c = std::max(interior_end, nx); c < n; ++c)
        py[c] = d[c] * px[c] + e[c - 1] * px[c - 1] + (c + 1 < n ? e[c] * px[c + 1] : 0.0) +
                no[c - nx] * px[c - nx];
}

// MIC(0): A ~ (E + L) E^{-2} (E + L^T), E diagonal, with Gustafsson's row-sum modification tau (Bridson's form).
void SimpleSolver::build_mic0() {
    const int nx = grid_.nx, n = int(grid_.cell_count());
    const double tau = settings_.mic_tau, sigma = 0.25;
    for (int c = 0; c < n; ++c) {
        double e = diag_[c];
        if (c % nx != 0) {
            const int w = c - 1;
            const double t = east_[w] * mic_inv_[w];
            e -= t * t + tau * east_[w] * north_[w] * mic_inv_[w] * mic_inv_[w];
        }
        if (c >= nx) {
            const int s = c - nx;
            const double t = north_[s] * mic_inv_[s];
            e -= t * t + tau * north_[s] * east_[s] * mic_inv_[s] * mic_inv_[s];
        }
        if (e < sigma * diag_[c]) e = diag_[c];
        mic_inv_[c] = 1.0 / std::sqrt(e);
    }
}

// The frozen factor in two parts and a separator (one level of nested dissection): the rows below the middle
// row h (ordered upwards), the rows above it (ordered downwards, so that both parts end next to row h), and
// row h last. Then L = [L_B 0 0; 0 L_T 0; W_B^T W_T^T L_S], with L_B, L_T the banded factors of the two
// parts, W = L^{-1} A(part, h), nonzero only in the part's last grid row (an nx x nx block), and L_S the
// dense Cholesky factor of the Schur complement S = A(h, h) - W_B^T W_B - W_T^T W_T. It is the exact
// Cholesky factor of the matrix in that order, as the single band was, and the two parts are factored and
// solved independently (on two threads when there are; the same operations for any number, so the same
// bits). Grids of fewer than 3 rows keep one part.
void SimpleSolver::factor_frozen() {
    if (strips_) {
        strip_.set_threads(settings_.threads);
        strip_.factor(diag_.data(), east_.data(), north_.data());
        have_factor_ = true;
        refactor_next_ = false;
        steps_since_factor_ = 0;
        ++factorizations_;
        return;
    }
    const int nx = grid_.nx;
    const int nb = bottom_.size();
    auto factor_part = [&](int part) {
        BandCholesky& f = part == 0 ? bottom_ : top_;
        const int n = f.size();
        if (n == 0) return;
        double* dg = part == 0 ? part_diag_.data() : part_diag_.data() + nb;
        double* ea = part == 0 ? part_east_.data() : part_east_.data() + nb;
        double* no = part == 0 ? part_north_.data() : part_north_.data() + nb;
        for (int l = 0; l < n; ++l) {
            const int c = part_cell(part, l);
            dg[l] = diag_[c];
            ea[l] = east_[c];
            // the coupling to the next row of the part: north_ of this row (bottom) or of the row below (top)
            no[l] = l + nx >= n ? 0.0 : part == 0 ? north_[c] : north_[c - nx];
        }
        f.factor(dg, ea, no);
    };
    bool failed[2] = {false, false};  // no exception may leave the parallel loop
#pragma omp parallel for schedule(static) num_threads(settings_.threads)
    for (int part = 0; part < 2; ++part) {
        try {
            factor_part(part);
        } catch (const Error&) {
            failed[part] = true;
        }
    }
    if (failed[0] || failed[1])
        throw Error("SimpleSolver: the pressure-correction matrix is not positive definite");
    if (split_) {
        // W of each part: L_last w_i = A(part, h) e_i on the part's last nx rows (lower triangular block).
        auto coupling = [&](const BandCholesky& f, int first_cell_of_h_coupling_row, bool bottom,
                            std::vector<double>& wm) {
            const int n = f.size(), base = n - nx;
            for (int i = 0; i < nx; ++i) {
                const double v = bottom ? north_[first_cell_of_h_coupling_row + i] : north_[h_row_cell(i)];
                for (int a = 0; a < nx; ++a) {
                    double s = a == i ? v : 0.0;
                    for (int k = i; k < a; ++k) s -= f.lower(base + a, base + k) * wm[std::size_t(k) * nx + i];
                    wm[std::size_t(a) * nx + i] = a < i ? 0.0 : s / f.lower(base + a, base + a);
                }
            }
        };
        coupling(bottom_, h_row_cell(0) - nx, true, w_bottom_);
        coupling(top_, 0, false, w_top_);
        // S = A(h, h) - W_B^T W_B - W_T^T W_T, then its dense Cholesky factor (lower, row-major).
        for (int i = 0; i < nx; ++i)
            for (int k = 0; k <= i; ++k) {
                const int ci = h_row_cell(i);
                double s = k == i ? diag_[ci] : k + 1 == i ? east_[ci - 1] : 0.0;
                for (int a = 0; a < nx; ++a)
                    s -= w_bottom_[std::size_t(a) * nx + i] * w_bottom_[std::size_t(a) * nx + k] +
                         w_top_[std::size_t(a) * nx + i] * w_top_[std::size_t(a) * nx + k];
                schur_[std::size_t(i) * nx + k] = s;
            }
        for (int i = 0; i < nx; ++i) {
            double* li = schur_.data() + std::size_t(i) * nx;
            for (int k = 0; k <= i; ++k) {
                const double* lk = schur_.data() + std::size_t(k) * nx;
                double s = li[k];
                for (int m = 0; m < k; ++m) s -= li[m] * lk[m];
                if (k < i) {
                    li[k] = s / lk[k];
                } else {
                    if (!(s > 0.0))
                        throw Error("SimpleSolver: the pressure-correction matrix is not positive definite");
                    li[i] = std::sqrt(s);
                }
            }
        }
    }
    have_factor_ = true;
    refactor_next_ = false;
    steps_since_factor_ = 0;
    ++factorizations_;
}

void SimpleSolver::apply_preconditioner(const std::vector<double>& r, std::vector<double>& z) {
    const int nx = grid_.nx, n = int(grid_.cell_count());
    if (settings_.preconditioner == PressurePreconditioner::mic0) {
        const double* m = mic_inv_.data();
        const double* ea = east_.data();
        const double* no = north_.data();
        for (int j = 0; j * nx < n; ++j) {  // forward: (E + L) E^{-1} q = r
            const int c0 = j * nx;
            for (int c = c0; c < c0 + nx; ++c) {
                double t = r[c];
                if (c > c0) t -= ea[c - 1] * m[c - 1] * z[c - 1];
                if (j > 0) t -= no[c - nx] * m[c - nx] * z[c - nx];
                z[c] = t * m[c];
            }
        }
        for (int c = n - 1; c >= 0; --c) {  // backward: (E + L^T) z = E q; east_ = 0 on the last column
            double t = z[c];
            if (c + 1 < n) t -= ea[c] * m[c] * z[c + 1];
            if (c + nx < n) t -= no[c] * m[c] * z[c + nx];
            z[c] = t * m[c];
        }
        return;
    }
    if (strips_) {
        strip_.set_threads(settings_.threads);
        strip_.solve(r.data(), z.data());
        return;
    }
    // Frozen Cholesky (see factor_frozen), the parts in single precision (a preconditioner; halves the
    // memory traffic), the separator in double.
    const int threads = split_ ? settings_.threads : 1;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int part = 0; part < 2; ++part) {
        BandCholesky& f = part == 0 ? bottom_ : top_;
        float* y = f.work();
        for (int l0 = 0; l0 < f.size(); l0 += nx) {  // grid row by grid row
            const double* src = r.data() + part_cell(part, l0);
            for (int i = 0; i < nx; ++i) y[l0 + i] = float(src[i]);
        }
        f.forward();
    }
    if (split_) {
        const int nb = bottom_.size(), nt = top_.size();
        const float* yb = bottom_.work() + (nb - nx);
        const float* yt = top_.work() + (nt - nx);
        double* s = separator_.data();
        for (int i = 0; i < nx; ++i) {  // L_S y_S = r_S - W_B^T y_B - W_T^T y_T
            double t = r[h_row_cell(i)];
            for (int a = 0; a < nx; ++a)
                t -= w_bottom_[std::size_t(a) * nx + i] * yb[a] + w_top_[std::size_t(a) * nx + i] * yt[a];
            const double* li = schur_.data() + std::size_t(i) * nx;
            for (int k = 0; k < i; ++k) t -= li[k] * s[k];
            s[i] = t / li[i];
        }
        for (int i = nx - 1; i >= 0; --i) {  // L_S^T x_S = y_S
            double t = s[i];
            for (int k = i + 1; k < nx; ++k) t -= schur_[std::size_t(k) * nx + i] * s[k];
            s[i] = t / schur_[std::size_t(i) * nx + i];
        }
        float* xb = bottom_.work() + (nb - nx);
        float* xt = top_.work() + (nt - nx);
        for (int a = 0; a < nx; ++a) {  // y_part -= W x_S on the part's last row
            double tb = 0.0, tt = 0.0;
            for (int i = 0; i < nx; ++i) {
                tb += w_bottom_[std::size_t(a) * nx + i] * s[i];
                tt += w_top_[std::size_t(a) * nx + i] * s[i];
            }
            xb[a] = float(double(xb[a]) - tb);
            xt[a] = float(double(xt[a]) - tt);
        }
        for (int i = 0; i < nx; ++i) z[h_row_cell(i)] = s[i];
    }
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int part = 0; part < 2; ++part) {
        BandCholesky& f = part == 0 ? bottom_ : top_;
        f.backward();
        const float* x = f.work();
        for (int l0 = 0; l0 < f.size(); l0 += nx) {
            double* dst = z.data() + part_cell(part, l0);
            for (int i = 0; i < nx; ++i) dst[i] = x[l0 + i];
        }
    }
}

// PCG on A p' = -r (r = residual_), p' starting from 0; stops when ||b - A p'||_2 <= abs_tolerance.
int SimpleSolver::solve_correction(double abs_tolerance) {
    const std::size_t n = grid_.cell_count();
    std::fill(correction_.begin(), correction_.end(), 0.0);
    for (std::size_t c = 0; c < n; ++c) pcg_r_[c] = -residual_[c];
    double rr = dot(pcg_r_, pcg_r_);
    if (std::sqrt(rr) <= abs_tolerance) return 0;
    apply_preconditioner(pcg_r_, pcg_z_);
    pcg_d_ = pcg_z_;
    double rz = dot(pcg_r_, pcg_z_);
    int it = 0;
    while (it < settings_.max_linear_iterations) {
        ++it;
        multiply(pcg_d_, pcg_q_);
        const double alpha = rz / dot(pcg_d_, pcg_q_);
        double* x = correction_.data();
        double* r = pcg_r_.data();
        const double* d = pcg_d_.data();
        const double* q = pcg_q_.data();
        double rr_new = 0.0;
#pragma omp simd reduction(+ : rr_new)
        for (std::size_t c = 0; c < n; ++c) {
            x[c] += alpha * d[c];
            r[c] -= alpha * q[c];
            rr_new += r[c] * r[c];
        }
        if (!(std::sqrt(rr_new) > abs_tolerance)) break;  // also stops on NaN
        apply_preconditioner(pcg_r_, pcg_z_);
        const double rz_new = dot(pcg_r_, pcg_z_);
        const double beta = rz_new / rz;
        rz = rz_new;
        double* dd = pcg_d_.data();
        const double* z = pcg_z_.data();
#pragma omp simd
        for (std::size_t c = 0; c < n; ++c) dd[c] = z[c] + beta * dd[c];
    }
    return it;
}

// ---------------------------------------------------------------------------------------------------------
GasStepReport SimpleSolver::step(GasFields& f, std::span<const double> beta, std::span<const double> svx,
                                 std::span<const double> svy, std::span<const double> inlet, double dt) {
    const std::size_t nc = grid_.cell_count();
    require_size(f.voidage.size(), nc, "voidage");
    require_size(f.voidage_old.size(), nc, "voidage_old");
    require_size(f.pressure.size(), nc, "pressure");
    require_size(f.ux.size(), grid_.face_x_count(), "ux");
    require_size(f.uy.size(), grid_.face_y_count(), "uy");
    require_size(beta.size(), nc, "beta_cell");
    require_size(svx.size(), nc, "solid_vx");
    require_size(svy.size(), nc, "solid_vy");
    require_size(inlet.size(), std::size_t(grid_.nx), "inlet_superficial_velocity");
    if (!(dt > 0.0)) throw Error("SimpleSolver::step: dt must be positive");

    GasStepReport rep;
    const int nx = grid_.nx, ny = grid_.ny;
    const double area_y = grid_.dx * grid_.depth;
    const double v_dt = grid_.cell_volume() / dt;

    // Flow scale for the relative residual (m^3/s).
    const GasFlowScale scale = gas_flow_scale(inlet, area_y, f.voidage, f.voidage_old, v_dt, beta,
                                              grid_.width() * grid_.depth * 1e-6, "SimpleSolver::step");
    q_ref_ = scale.q_ref;
    const double tol_abs = settings_.continuity_tolerance * q_ref_;

    assemble(f, beta, svx, svy, inlet, dt);

    // Warm start p*: the last pressure, extrapolated linearly in time when the previous step is known.
    const bool extrapolate =
        settings_.extrapolate_pressure && have_previous_pressure_ &&
        std::memcmp(f.pressure.data(), p_last_.data(), nc * sizeof(double)) == 0;
    warm_start_pressure(f.pressure, p_previous_, extrapolate, dt, dt_last_);

    if (settings_.preconditioner == PressurePreconditioner::mic0) {
        build_mic0();
    } else if (!have_factor_ || refactor_next_ || steps_since_factor_ >= settings_.refactor_interval ||
               dt != factor_dt_) {
        factor_frozen();
        factor_dt_ = dt;
        rep.refactored = true;
        fewest_iterations_ = -1;
        excess_iterations_ = 0.0;
    }
    ++steps_since_factor_;

    // SIMPLE: predictor, continuity check, pressure correction, velocity/pressure correction, repeat.
    predict(f, f.pressure);
    double res = continuity_residual(f, dt);
    rep.initial_residual = res / q_ref_;
    const int nxp = nx + 1;
    const double rdx = 1.0 / grid_.dx, rdy = 1.0 / grid_.dy;
    while (res > tol_abs && rep.outer_iterations < settings_.max_outer_iterations) {
        ++rep.outer_iterations;
        const int its = solve_correction(0.5 * tol_abs);
        rep.linear_iterations += its;
        if (settings_.preconditioner == PressurePreconditioner::frozen_cholesky &&
            its > settings_.refactor_iterations)
            refactor_next_ = true;
        const double* pc = correction_.data();
        for (std::size_t c = 0; c < nc; ++c) f.pressure[c] += pc[c];
        // Velocity correction u = u* - (eps_f / a_f) dp'/dn: exactly what the predictor gives with p* + p'.
        for (int j = 0; j < ny; ++j)
            for (int i = 1; i < nx; ++i) {
                const int fc = i + nxp * j, c = i + nx * j;
                f.ux[fc] -= eps_x_[fc] * inv_a_x_[fc] * (pc[c] - pc[c - 1]) * rdx;
            }
        const std::size_t last = grid_.face_y(0, ny);
        for (std::size_t fc = std::size_t(nx); fc < last; ++fc)
            f.uy[fc] -= eps_y_[fc] * inv_a_y_[fc] * (pc[fc] - pc[fc - nx]) * rdy;
        for (int i = 0; i < nx; ++i) {
            const std::size_t fc = last + i;
            f.uy[fc] -= eps_y_[fc] * inv_a_y_[fc] * (0.0 - pc[fc - nx]) * (2.0 * rdy);
        }
        res = continuity_residual(f, dt);
    }
    rep.continuity_residual = res / q_ref_;
    rep.converged = res <= tol_abs;
    if (settings_.preconditioner == PressurePreconditioner::frozen_cholesky) {
        // amortise the factor: refactor once the iterations beyond the fewest have cost as much as one
        const int its = rep.linear_iterations;
        if (fewest_iterations_ < 0 || its < fewest_iterations_) fewest_iterations_ = its;
        excess_iterations_ += double(its - fewest_iterations_);
        const double cost = settings_.refactor_cost_iterations > 0.0 ? settings_.refactor_cost_iterations
                            : strips_                                ? 40.0
                                                                     : 12.0;
        if (excess_iterations_ >= cost) refactor_next_ = true;
    }

    double q_out = 0.0;
    const std::size_t top = grid_.face_y(0, ny);
    for (int i = 0; i < nx; ++i) q_out += eps_y_[top + i] * f.uy[top + i] * area_y;
    close_gas_balance(rep, scale, q_out, res, f.pressure, dt, "SimpleSolver::step");

    std::copy(f.voidage.begin(), f.voidage.end(), f.voidage_old.begin());
    std::copy(f.pressure.begin(), f.pressure.end(), p_last_.begin());
    have_previous_pressure_ = true;
    dt_last_ = dt;
    return rep;
}

void SimpleSolver::save_state(StateWriter& w) const {
    w.tag("SIMP");
    w.i32(int(settings_.preconditioner));
    w.vec(p_previous_);
    w.vec(p_last_);
    w.f64(dt_last_);
    bottom_.save_state(w);
    top_.save_state(w);
    w.vec(w_bottom_);
    w.vec(w_top_);
    w.vec(schur_);
    strip_.save_state(w);
    w.boolean(have_factor_);
    w.boolean(refactor_next_);
    w.i32(steps_since_factor_);
    w.i32(fewest_iterations_);
    w.f64(excess_iterations_);
    w.f64(factor_dt_);
    w.i64(factorizations_);
    w.boolean(have_previous_pressure_);
    w.f64(q_ref_);
}

void SimpleSolver::load_state(StateReader& r) {
    r.expect_tag("SIMP");
    if (r.i32() != int(settings_.preconditioner)) r.fail("the gas solver's preconditioner differs");
    const std::size_t nc = grid_.cell_count();
    r.vec_exact(p_previous_, nc, "the previous pressure");
    r.vec_exact(p_last_, nc, "the last pressure");
    dt_last_ = r.f64();
    bottom_.load_state(r);
    top_.load_state(r);
    r.vec_exact(w_bottom_, w_bottom_.size(), "the pressure factor");
    r.vec_exact(w_top_, w_top_.size(), "the pressure factor");
    r.vec_exact(schur_, schur_.size(), "the pressure factor");
    strip_.load_state(r);
    have_factor_ = r.boolean();
    refactor_next_ = r.boolean();
    steps_since_factor_ = r.i32();
    fewest_iterations_ = r.i32();
    excess_iterations_ = r.f64();
    factor_dt_ = r.f64();
    factorizations_ = r.i64();
    have_previous_pressure_ = r.boolean();
    q_ref_ = r.f64();
}

void SimpleSolver::initialise_hydrostatic(GasFields& f, std::span<const double> inlet, double solid_density) {
    const int nx = grid_.nx, ny = grid_.ny;
    if (inlet.size() != std::size_t(nx))
        throw Error("SimpleSolver::initialise_hydrostatic: the inlet needs nx values");
    const double rho_s = solid_density > 0.0 ? solid_density : rho_;
    f.voidage_old = f.voidage;
    std::fill(f.ux.begin(), f.ux.end(), 0.0);
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j <= ny; ++j) {
            double e;
            if (j == 0) e = f.voidage[grid_.cell(i, 0)];
            else if (j == ny) e = f.voidage[grid_.cell(i, ny - 1)];
            else e = 0.5 * (f.voidage[grid_.cell(i, j - 1)] + f.voidage[grid_.cell(i, j)]);
            f.uy[grid_.face_y(i, j)] = inlet[i] / e;
        }
        // Mixture density per cell; p = 0 on the top face, integrated down to the cell centres.
        auto mix = [&](int j) {
            const double e = f.voidage[grid_.cell(i, j)];
            return e * rho_ + (1.0 - e) * rho_s;
        };
        double p = mix(ny - 1) * kGravity * 0.5 * grid_.dy;
        f.pressure[grid_.cell(i, ny - 1)] = p;
        for (int j = ny - 2; j >= 0; --j) {
            p += 0.5 * (mix(j) + mix(j + 1)) * kGravity * grid_.dy;
            f.pressure[grid_.cell(i, j)] = p;
        }
    }
    have_previous_pressure_ = false;
}

double bed_pressure_drop(const GasFields& f, const StaggeredGrid& grid) {
    double bottom = 0.0, top = 0.0;
    for (int i = 0; i < grid.nx; ++i) {
        bottom += f.pressure[grid.cell(i, 0)];
        top += f.pressure[grid.cell(i, grid.ny - 1)];
    }
    return (bottom - top) / grid.nx;
}

double bed_pressure_drop_less_gas_head(const GasFields& f, const StaggeredGrid& grid, double gas_density) {
    return bed_pressure_drop(f, grid) - gas_density * kGravity * (grid.ny - 1) * grid.dy;
}

}  // namespace hotbed

namespace hotbed {

double distributor_pressure_drop(const GasFields& f, const StaggeredGrid& grid, double gas_density) {
    // Pressure on the distributor faces, extrapolated linearly from the two lowest rows of cell centres;
    // the outlet face is at p = 0 by construction.
    double sum = 0.0;
    for (int i = 0; i < grid.nx; ++i) {
        const double p0 = f.pressure[grid.cell(i, 0)];
        const double p1 = grid.ny > 1 ? f.pressure[grid.cell(i, 1)] : p0;
        sum += 1.5 * p0 - 0.5 * p1;
    }
    return sum / grid.nx - gas_density * kGravity * grid.height();
}

}  // namespace hotbed
