// SIMPLE for the Anderson-Jackson gas equations (A.1)-(A.2) in 3-D; see simple_solver_3d.hpp for the scheme
// and gas/simple_solver.cpp for the 2-D solver it follows face for face.
#include "hotbed/gas/simple_solver_3d.hpp"

#include "hotbed/gas/gas_step_balance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

namespace {

void require_size(std::size_t got, std::size_t want, const char* what) {
    if (got != want)
        throw Error(std::string("SimpleSolver3d::step: ") + what + " has " + std::to_string(got) +
                    " values, the grid needs " + std::to_string(want));
}

// First-order upwind momentum flux through the two opposite faces of a control volume along one axis:
// F_+ phi_+ - F_- phi_-, phi the upstream velocity (u_P, u_plus or u_minus), branch-free as in 2-D.
double upwind_difference(double f_plus, double f_minus, double u_p, double u_plus, double u_minus) {
    return std::max(f_plus, 0.0) * u_p + std::min(f_plus, 0.0) * u_plus - std::max(f_minus, 0.0) * u_minus -
           std::min(f_minus, 0.0) * u_p;
}

// The pressure correction solves the right-hand side scaled by 1/Q_ref, so that one absolute tolerance at
// construction (0.5 continuity_tolerance, as the 2-D PCG's 0.5 tol_abs) holds for every step's Q_ref.
Pressure3dSettings scaled_pressure_settings(const SimpleSettings3d& s) {
    Pressure3dSettings p = s.pressure;
    p.absolute_tolerance = 0.5 * s.continuity_tolerance;
    return p;
}

}  // namespace

SimpleSolver3d::SimpleSolver3d(const StaggeredGrid3d& grid, double gas_density, SimpleSettings3d settings)
    : grid_(grid),
      rho_(gas_density),
      settings_(settings),
      pressure_((grid.nx < 1 || grid.ny < 1 || grid.nz < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0) ||
                 !(grid.dz > 0.0))
                    ? throw Error("SimpleSolver3d: the grid needs nx, ny, nz >= 1 and positive dx, dy, dz")
                    : grid.nx,
                grid.ny, grid.nz, scaled_pressure_settings(settings)) {
    if (!(gas_density > 0.0)) throw Error("SimpleSolver3d: the gas density must be positive");
    const std::size_t nc = grid.cell_count(), nfx = grid.face_x_count(), nfy = grid.face_y_count(),
                      nfz = grid.face_z_count();
    for (auto* v : {&eps_x_, &source_x_, &inv_a_x_, &k_x_, &flux_x_}) v->assign(nfx, 0.0);
    for (auto* v : {&eps_y_, &source_y_, &inv_a_y_, &k_y_, &flux_y_}) v->assign(nfy, 0.0);
    for (auto* v : {&eps_z_, &source_z_, &inv_a_z_, &k_z_, &flux_z_}) v->assign(nfz, 0.0);
    inlet_u_.assign(std::size_t(grid.nx) * grid.nz, 0.0);
    phi_.assign(nc, 1.0);
    psi_x_.assign(nfx, 1.0);
    psi_y_.assign(nfy, 1.0);
    psi_z_.assign(nfz, 1.0);
    for (auto* v : {&a_w_, &a_e_, &a_s_, &a_n_, &a_b_, &a_f_, &a_p_, &residual_, &rhs_, &correction_, &p_previous_,
                    &p_last_})
        v->assign(nc, 0.0);
}

void SimpleSolver3d::set_open_fractions(const OpenFractions3d& fr) {
    const StaggeredGrid3d& g = grid_;
    if (fr.empty()) {
        open_ = fr;
        for (auto* v : {&phi_, &psi_x_, &psi_y_, &psi_z_}) std::fill(v->begin(), v->end(), 1.0);
        return;
    }
    auto check = [](const std::vector<double>& v, std::size_t n, const char* what) {
        if (v.size() != n)
            throw Error(std::string("SimpleSolver3d::set_open_fractions: ") + what + " has " + std::to_string(v.size()) +
                        " values, the grid needs " + std::to_string(n));
        for (const double x : v)
            if (!(x >= 0.0 && x <= 1.0))
                throw Error(std::string("SimpleSolver3d::set_open_fractions: ") + what + " holds " + std::to_string(x) +
                            ", expected a fraction in [0, 1]");
    };
    check(fr.cell, g.cell_count(), "cell");
    check(fr.face_x, g.face_x_count(), "face_x");
    check(fr.face_y, g.face_y_count(), "face_y");
    check(fr.face_z, g.face_z_count(), "face_z");
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                if (fr.cell[g.cell(i, j, k)] > 0.0) continue;
                const double open_faces = fr.face_x[g.face_x(i, j, k)] + fr.face_x[g.face_x(i + 1, j, k)] +
                                          fr.face_y[g.face_y(i, j, k)] + fr.face_y[g.face_y(i, j + 1, k)] +
                                          fr.face_z[g.face_z(i, j, k)] + fr.face_z[g.face_z(i, j, k + 1)];
                if (open_faces > 0.0)
                    throw Error("SimpleSolver3d::set_open_fractions: the blocked cell (" + std::to_string(i) + ", " +
                                std::to_string(j) + ", " + std::to_string(k) + ") has an open face");
            }
    open_ = fr;
    phi_ = fr.cell;
    psi_x_ = fr.face_x;
    psi_y_ = fr.face_y;
    psi_z_ = fr.face_z;
}

// ---------------------------------------------------------------------------------------------------------
// Face voidages at t^{n+1} (the mean of the two cells; the adjacent cell on a boundary face) and superficial
// fluxes eps^n u^n at t^n (0 through the walls).
void SimpleSolver3d::face_voidages_and_fluxes(const GasFields3d& f) {
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    const std::vector<double>& eps = f.voidage;
    const std::vector<double>& eps0 = f.voidage_old;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
            const int c0 = g.cell(0, j, k), f0 = g.face_x(0, j, k);
            eps_x_[f0] = eps[c0];
            eps_x_[f0 + nx] = eps[c0 + nx - 1];
            flux_x_[f0] = flux_x_[f0 + nx] = 0.0;
            for (int i = 1; i < nx; ++i) {
                eps_x_[f0 + i] = 0.5 * (eps[c0 + i - 1] + eps[c0 + i]);
                flux_x_[f0 + i] = 0.5 * (eps0[c0 + i - 1] + eps0[c0 + i]) * f.ux[f0 + i];
            }
        }
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j <= ny; ++j) {
                const int fc = g.face_y(i, j, k);
                const int cs = g.cell(i, std::max(j - 1, 0), k), cn = g.cell(i, std::min(j, ny - 1), k);
                if (j == 0 || j == ny) {
                    const int c = j == 0 ? cn : cs;
                    eps_y_[fc] = eps[c];
                    flux_y_[fc] = eps0[c] * f.uy[fc];
                } else {
                    eps_y_[fc] = 0.5 * (eps[cs] + eps[cn]);
                    flux_y_[fc] = 0.5 * (eps0[cs] + eps0[cn]) * f.uy[fc];
                }
            }
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            for (int k = 0; k <= nz; ++k) {
                const int fc = g.face_z(i, j, k);
                if (k == 0 || k == nz) {
                    eps_z_[fc] = eps[g.cell(i, j, k == 0 ? 0 : nz - 1)];
                    flux_z_[fc] = 0.0;
                } else {
                    const int cb = g.cell(i, j, k - 1), cf = g.cell(i, j, k);
                    eps_z_[fc] = 0.5 * (eps[cb] + eps[cf]);
                    flux_z_[fc] = 0.5 * (eps0[cb] + eps0[cf]) * f.uz[fc];
                }
            }
        }
}

// x faces, Eq. (A.2) x: a_f u = rho eps^n u^n/dt - rho C + (beta v_s)_f - eps_f dp/dx, on the control volume
// [x_{i-1/2}, x_{i+1/2}] x [y_j, y_{j+1}] x [z_k, z_{k+1}]. Above the top row: zero gradient; below the
// bottom row: the distributor gas, u_x = 0; beyond the back/front walls: no flux.
void SimpleSolver3d::x_face_momentum(const GasFields3d& f, std::span<const double> beta,
                                     std::span<const double> svx, double dt) {
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    const double rho = rho_, rdt = rho_ / dt;
    const double rdx = 1.0 / g.dx, rdy = 1.0 / g.dy, rdz = 1.0 / g.dz;
    const std::vector<double>& ux = f.ux;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
            const int f0 = g.face_x(0, j, k);
            source_x_[f0] = source_x_[f0 + nx] = 0.0;  // walls: u_x = 0
            inv_a_x_[f0] = inv_a_x_[f0 + nx] = 0.0;
            for (int i = 1; i < nx; ++i) {
                const int fc = f0 + i, cw = g.cell(i - 1, j, k), ce = cw + 1;
                const double u_p = ux[fc];
                const double fe = 0.5 * (flux_x_[fc] + flux_x_[fc + 1]);
                const double fw = 0.5 * (flux_x_[fc - 1] + flux_x_[fc]);
                const double gn = 0.5 * (flux_y_[g.face_y(i - 1, j + 1, k)] + flux_y_[g.face_y(i, j + 1, k)]);
                const double gs = 0.5 * (flux_y_[g.face_y(i - 1, j, k)] + flux_y_[g.face_y(i, j, k)]);
                const double hf = 0.5 * (flux_z_[g.face_z(i - 1, j, k + 1)] + flux_z_[g.face_z(i, j, k + 1)]);
                const double hb = 0.5 * (flux_z_[g.face_z(i - 1, j, k)] + flux_z_[g.face_z(i, j, k)]);
                const double u_n = j + 1 < ny ? ux[g.face_x(i, j + 1, k)] : u_p;
                const double u_s = j > 0 ? ux[g.face_x(i, j - 1, k)] : 0.0;
                const double u_f = k + 1 < nz ? ux[g.face_x(i, j, k + 1)] : u_p;
                const double u_b = k > 0 ? ux[g.face_x(i, j, k - 1)] : u_p;
                const double conv = upwind_difference(fe, fw, u_p, ux[fc + 1], ux[fc - 1]) * rdx +
                                    upwind_difference(gn, gs, u_p, u_n, u_s) * rdy +
                                    upwind_difference(hf, hb, u_p, u_f, u_b) * rdz;
                const double beta_f = 0.5 * (beta[cw] + beta[ce]);
                const double bvs = 0.5 * (beta[cw] * svx[cw] + beta[ce] * svx[ce]);
                const double e0 = 0.5 * (f.voidage_old[cw] + f.voidage_old[ce]);
                source_x_[fc] = rdt * e0 * u_p - rho * conv + bvs;
                inv_a_x_[fc] = rdt * eps_x_[fc] + beta_f;  // a_f; inverted in pressure_correction_coefficients
            }
        }
}

// y faces, Eq. (A.2) y: a_f u = rho eps^n u^n/dt - rho C + (beta v_s)_f + eps_f rho g_y - eps_f dp/dy. The
// distributor faces take eps_f u_y = U_in; the outlet faces a half control volume (hy = dy/2) whose outflow
// carries the face's own u_y, as in 2-D.
void SimpleSolver3d::y_face_momentum(const GasFields3d& f, std::span<const double> beta,
                                     std::span<const double> svy, std::span<const double> inlet, double dt) {
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    const double rho = rho_, rdt = rho_ / dt, gy = -kGravity;
    const double rdx = 1.0 / g.dx, rdy = 1.0 / g.dy, rdz = 1.0 / g.dz;
    const std::vector<double>& uy = f.uy;
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) {
            const int f0 = g.face_y(i, 0, k);
            inlet_u_[i + nx * k] = psi_y_[f0] > 0.0 ? inlet[i + nx * k] / eps_y_[f0] : 0.0;
            source_y_[f0] = inv_a_y_[f0] = 0.0;
            for (int j = 1; j <= ny; ++j) {
                const bool top = j == ny;
                const int fc = g.face_y(i, j, k), cs = g.cell(i, j - 1, k);
                const double u_p = uy[fc];
                const double fs = 0.5 * (flux_y_[fc - nx] + flux_y_[fc]);
                // The x and z fluxes through the sides: the mean of the two cells' faces (the top: the cell's).
                auto side = [&](const std::vector<double>& flux, int a, int b) {
                    return top ? flux[a] : 0.5 * (flux[a] + flux[b]);
                };
                const double ge = side(flux_x_, g.face_x(i + 1, j - 1, k), g.face_x(i + 1, std::min(j, ny - 1), k));
                const double gw = side(flux_x_, g.face_x(i, j - 1, k), g.face_x(i, std::min(j, ny - 1), k));
                const double hf = side(flux_z_, g.face_z(i, j - 1, k + 1), g.face_z(i, std::min(j, ny - 1), k + 1));
                const double hb = side(flux_z_, g.face_z(i, j - 1, k), g.face_z(i, std::min(j, ny - 1), k));
                const double u_e = i + 1 < nx ? uy[fc + 1] : u_p;
                const double u_w = i > 0 ? uy[fc - 1] : u_p;
                const double u_f = k + 1 < nz ? uy[g.face_y(i, j, k + 1)] : u_p;
                const double u_b = k > 0 ? uy[g.face_y(i, j, k - 1)] : u_p;
                double conv, beta_f, bvs, e0;
                if (top) {
                    const double phs = fs > 0.0 ? uy[fc - nx] : u_p;
                    conv = (flux_y_[fc] * u_p - fs * phs) * (2.0 * rdy) + upwind_difference(ge, gw, u_p, u_e, u_w) * rdx +
                           upwind_difference(hf, hb, u_p, u_f, u_b) * rdz;
                    beta_f = beta[cs];
                    bvs = beta[cs] * svy[cs];
                    e0 = f.voidage_old[cs];
                } else {
                    const int cn = g.cell(i, j, k);
                    const double fn = 0.5 * (flux_y_[fc] + flux_y_[fc + nx]);
                    conv = upwind_difference(fn, fs, u_p, uy[fc + nx], uy[fc - nx]) * rdy +
                           upwind_difference(ge, gw, u_p, u_e, u_w) * rdx + upwind_difference(hf, hb, u_p, u_f, u_b) * rdz;
                    beta_f = 0.5 * (beta[cs] + beta[cn]);
                    bvs = 0.5 * (beta[cs] * svy[cs] + beta[cn] * svy[cn]);
                    e0 = 0.5 * (f.voidage_old[cs] + f.voidage_old[cn]);
                }
                const double e = eps_y_[fc];
                source_y_[fc] = rdt * e0 * u_p - rho * conv + bvs + e * rho * gy;
                inv_a_y_[fc] = rdt * e + beta_f;  // a_f; inverted in pressure_correction_coefficients
            }
        }
}

// z faces, Eq. (A.2) z: a_f u = rho eps^n u^n/dt - rho C + (beta v_s)_f - eps_f dp/dz (no gravity along z).
// The back and front wall faces keep u_z = 0, as the side walls' u_x.
void SimpleSolver3d::z_face_momentum(const GasFields3d& f, std::span<const double> beta,
                                     std::span<const double> svz, double dt) {
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    const double rho = rho_, rdt = rho_ / dt;
    const double rdx = 1.0 / g.dx, rdy = 1.0 / g.dy, rdz = 1.0 / g.dz;
    const std::vector<double>& uz = f.uz;
    const int layer = nx * ny;  // face_z(i, j, k + 1) - face_z(i, j, k)
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            for (int k : {0, nz}) source_z_[g.face_z(i, j, k)] = inv_a_z_[g.face_z(i, j, k)] = 0.0;  // walls
            for (int k = 1; k < nz; ++k) {
                const int fc = g.face_z(i, j, k), cb = g.cell(i, j, k - 1), cf = g.cell(i, j, k);
                const double u_p = uz[fc];
                const double hf = 0.5 * (flux_z_[fc] + flux_z_[fc + layer]);
                const double hb = 0.5 * (flux_z_[fc - layer] + flux_z_[fc]);
                const double ge = 0.5 * (flux_x_[g.face_x(i + 1, j, k - 1)] + flux_x_[g.face_x(i + 1, j, k)]);
                const double gw = 0.5 * (flux_x_[g.face_x(i, j, k - 1)] + flux_x_[g.face_x(i, j, k)]);
                const double gn = 0.5 * (flux_y_[g.face_y(i, j + 1, k - 1)] + flux_y_[g.face_y(i, j + 1, k)]);
                const double gs = 0.5 * (flux_y_[g.face_y(i, j, k - 1)] + flux_y_[g.face_y(i, j, k)]);
                const double u_e = i + 1 < nx ? uz[fc + 1] : u_p;
                const double u_w = i > 0 ? uz[fc - 1] : u_p;
                const double u_n = j + 1 < ny ? uz[g.face_z(i, j + 1, k)] : u_p;
                const double u_s = j > 0 ? uz[g.face_z(i, j - 1, k)] : 0.0;
                const double conv = upwind_difference(hf, hb, u_p, uz[fc + layer], uz[fc - layer]) * rdz +
                                    upwind_difference(ge, gw, u_p, u_e, u_w) * rdx +
                                    upwind_difference(gn, gs, u_p, u_n, u_s) * rdy;
                const double beta_f = 0.5 * (beta[cb] + beta[cf]);
                const double bvs = 0.5 * (beta[cb] * svz[cb] + beta[cf] * svz[cf]);
                const double e0 = 0.5 * (f.voidage_old[cb] + f.voidage_old[cf]);
                source_z_[fc] = rdt * e0 * u_p - rho * conv + bvs;
                inv_a_z_[fc] = rdt * eps_z_[fc] + beta_f;  // a_f; inverted below
            }
        }
}

// Cut cells: a closed face (psi = 0) is out of the momentum equation, u = 0 there, as on a wall.
void SimpleSolver3d::close_blocked_faces() {
    if (open_.empty()) return;
    auto close = [](const std::vector<double>& psi, std::vector<double>& source, std::vector<double>& a) {
        for (std::size_t q = 0; q < psi.size(); ++q)
            if (psi[q] == 0.0) source[q] = a[q] = 0.0;
    };
    close(psi_x_, source_x_, inv_a_x_);
    close(psi_y_, source_y_, inv_a_y_);
    close(psi_z_, source_z_, inv_a_z_);
}

// 1/a_f (wall and distributor faces keep 0: nothing to solve there), k_f = eps_f^2 A_f / (a_f h_f), and per
// cell the coefficients of the 7-point pressure correction a_P p'_P = sum_nb a_nb p'_nb + b: a_nb the k of
// the face towards nb, a_P their sum (the outlet's k, doubled for p = 0 at dy/2, in a_P only).
void SimpleSolver3d::pressure_correction_coefficients() {
    const StaggeredGrid3d& g = grid_;
    // k_f = eps_f^2 A_f / (a_f h_f), times psi_f (1 in the box: the same bits)
    auto invert_and_couple = [](std::vector<double>& inv_a, std::vector<double>& k, const std::vector<double>& eps,
                                const std::vector<double>& psi, double factor) {
        for (std::size_t q = 0; q < inv_a.size(); ++q) {
            inv_a[q] = inv_a[q] > 0.0 ? 1.0 / inv_a[q] : 0.0;
            k[q] = eps[q] * eps[q] * inv_a[q] * factor * psi[q];
        }
    };
    invert_and_couple(inv_a_x_, k_x_, eps_x_, psi_x_, g.dy * g.dz / g.dx);
    invert_and_couple(inv_a_y_, k_y_, eps_y_, psi_y_, g.dx * g.dz / g.dy);
    invert_and_couple(inv_a_z_, k_z_, eps_z_, psi_z_, g.dx * g.dy / g.dz);
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) k_y_[g.face_y(i, g.ny, k)] *= 2.0;  // outlet: p = 0 at dy/2
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int c = g.cell(i, j, k);
                a_w_[c] = k_x_[g.face_x(i, j, k)];
                a_e_[c] = k_x_[g.face_x(i + 1, j, k)];
                a_s_[c] = k_y_[g.face_y(i, j, k)];
                a_n_[c] = k_y_[g.face_y(i, j + 1, k)];
                a_b_[c] = k_z_[g.face_z(i, j, k)];
                a_f_[c] = k_z_[g.face_z(i, j, k + 1)];
                a_p_[c] = a_w_[c] + a_e_[c] + a_s_[c] + a_n_[c] + a_b_[c] + a_f_[c];
                if (phi_[c] == 0.0) a_p_[c] = 1.0;  // a blocked cell: the identity row, p' = 0 (its r is 0)
            }
}

// Predictor: u_f = (S_f - eps_f dp*/dn) / a_f on every solved face (p = 0 on the outlet face); the
// distributor faces get U_in / eps_f, the walls 0.
void SimpleSolver3d::predict(GasFields3d& f) const {
    const StaggeredGrid3d& g = grid_;
    const std::vector<double>& p = f.pressure;
    const double rdx = 1.0 / g.dx, rdy = 1.0 / g.dy, rdz = 1.0 / g.dz;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j) {
            for (int i = 0; i <= g.nx; ++i) {
                const int fc = g.face_x(i, j, k);
                const double gp = i == 0 || i == g.nx ? 0.0 : (p[g.cell(i, j, k)] - p[g.cell(i - 1, j, k)]) * rdx;
                f.ux[fc] = (source_x_[fc] - eps_x_[fc] * gp) * inv_a_x_[fc];
            }
        }
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            f.uy[g.face_y(i, 0, k)] = inlet_u_[i + g.nx * k];
            for (int j = 1; j <= g.ny; ++j) {
                const int fc = g.face_y(i, j, k);
                const double below = p[g.cell(i, j - 1, k)];
                const double gp = j == g.ny ? (0.0 - below) * (2.0 * rdy) : (p[g.cell(i, j, k)] - below) * rdy;
                f.uy[fc] = (source_y_[fc] - eps_y_[fc] * gp) * inv_a_y_[fc];
            }
        }
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
            for (int k = 0; k <= g.nz; ++k) {
                const int fc = g.face_z(i, j, k);
                const double gp = k == 0 || k == g.nz ? 0.0 : (p[g.cell(i, j, k)] - p[g.cell(i, j, k - 1)]) * rdz;
                f.uz[fc] = (source_z_[fc] - eps_z_[fc] * gp) * inv_a_z_[fc];
            }
}

// Velocity correction u = u* - (eps_f / a_f) dp'/dn: what the predictor gives with p* + p'.
void SimpleSolver3d::correct_velocities(GasFields3d& f) const {
    const StaggeredGrid3d& g = grid_;
    const std::vector<double>& pc = correction_;
    const double rdx = 1.0 / g.dx, rdy = 1.0 / g.dy, rdz = 1.0 / g.dz;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 1; i < g.nx; ++i) {
                const int fc = g.face_x(i, j, k);
                f.ux[fc] -= eps_x_[fc] * inv_a_x_[fc] * (pc[g.cell(i, j, k)] - pc[g.cell(i - 1, j, k)]) * rdx;
            }
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i)
            for (int j = 1; j <= g.ny; ++j) {
                const int fc = g.face_y(i, j, k);
                const double below = pc[g.cell(i, j - 1, k)];
                const double gp = j == g.ny ? (0.0 - below) * (2.0 * rdy) : (pc[g.cell(i, j, k)] - below) * rdy;
                f.uy[fc] -= eps_y_[fc] * inv_a_y_[fc] * gp;
            }
    for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
            for (int k = 1; k < g.nz; ++k) {
                const int fc = g.face_z(i, j, k);
                f.uz[fc] -= eps_z_[fc] * inv_a_z_[fc] * (pc[g.cell(i, j, k)] - pc[g.cell(i, j, k - 1)]) * rdz;
            }
}

// Continuity (A.1) per cell: r = phi V (eps^{n+1} - eps^n)/dt + sum of outward fluxes psi_f eps_f u_f A_f
// (m^3/s; phi = psi = 1 in the box, the same bits).
double SimpleSolver3d::continuity_residual(const GasFields3d& f, double dt) {
    const StaggeredGrid3d& g = grid_;
    const double area_x = g.dy * g.dz, area_y = g.dx * g.dz, area_z = g.dx * g.dy;
    const double v_dt = g.cell_volume() / dt;
    double sum_sq = 0.0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int c = g.cell(i, j, k);
                const int xw = g.face_x(i, j, k), ys = g.face_y(i, j, k), zb = g.face_z(i, j, k);
                const int yn = g.face_y(i, j + 1, k), zf = g.face_z(i, j, k + 1);
                const double r =
                    v_dt * phi_[c] * (f.voidage[c] - f.voidage_old[c]) +
                    area_x * (psi_x_[xw + 1] * eps_x_[xw + 1] * f.ux[xw + 1] - psi_x_[xw] * eps_x_[xw] * f.ux[xw]) +
                    area_y * (psi_y_[yn] * eps_y_[yn] * f.uy[yn] - psi_y_[ys] * eps_y_[ys] * f.uy[ys]) +
                    area_z * (psi_z_[zf] * eps_z_[zf] * f.uz[zf] - psi_z_[zb] * eps_z_[zb] * f.uz[zb]);
                residual_[c] = r;
                sum_sq += r * r;
            }
    return std::sqrt(sum_sq);
}

GasFlowScale SimpleSolver3d::open_flow_scale(const GasFields3d& f, std::span<const double> inlet, double v_dt,
                                             std::span<const double> beta) const {
    const StaggeredGrid3d& g = grid_;
    GasFlowScale s;
    double acc_abs = 0.0;
    const double area_y = g.dx * g.dz;
    for (int k = 0; k < g.nz; ++k)  // (psi U) A: with psi = 1 the box's U A, bit for bit
        for (int i = 0; i < g.nx; ++i) s.q_in += psi_y_[g.face_y(i, 0, k)] * inlet[i + g.nx * k] * area_y;
    for (std::size_t c = 0; c < f.voidage.size(); ++c) {
        const double d = v_dt * phi_[c] * (f.voidage[c] - f.voidage_old[c]);
        s.accumulation += d;
        acc_abs += std::abs(d);
        if (!(beta[c] >= 0.0)) throw Error("SimpleSolver3d::step: beta_cell must be >= 0 and finite");
    }
    s.q_ref = std::max(std::abs(s.q_in) + acc_abs, g.width() * g.depth() * 1e-6);
    return s;
}

// ---------------------------------------------------------------------------------------------------------
GasStepReport3d SimpleSolver3d::step(GasFields3d& f, std::span<const double> beta, std::span<const double> svx,
                                     std::span<const double> svy, std::span<const double> svz,
                                     std::span<const double> inlet, double dt) {
    const StaggeredGrid3d& g = grid_;
    const std::size_t nc = g.cell_count();
    require_size(f.voidage.size(), nc, "voidage");
    require_size(f.voidage_old.size(), nc, "voidage_old");
    require_size(f.pressure.size(), nc, "pressure");
    require_size(f.ux.size(), g.face_x_count(), "ux");
    require_size(f.uy.size(), g.face_y_count(), "uy");
    require_size(f.uz.size(), g.face_z_count(), "uz");
    require_size(beta.size(), nc, "beta_cell");
    require_size(svx.size(), nc, "solid_vx");
    require_size(svy.size(), nc, "solid_vy");
    require_size(svz.size(), nc, "solid_vz");
    require_size(inlet.size(), std::size_t(g.nx) * g.nz, "inlet_superficial_velocity");
    if (!(dt > 0.0)) throw Error("SimpleSolver3d::step: dt must be positive");

    GasStepReport3d rep;
    const double area_y = g.dx * g.dz, v_dt = g.cell_volume() / dt;
    // flow scale for the relative residual (m^3/s)
    const GasFlowScale scale = open_.empty() ? gas_flow_scale(inlet, area_y, f.voidage, f.voidage_old, v_dt, beta,
                                                              g.width() * g.depth() * 1e-6, "SimpleSolver3d::step")
                                             : open_flow_scale(f, inlet, v_dt, beta);
    q_ref_ = scale.q_ref;
    const double tol_abs = settings_.continuity_tolerance * q_ref_;

    face_voidages_and_fluxes(f);
    x_face_momentum(f, beta, svx, dt);
    y_face_momentum(f, beta, svy, inlet, dt);
    z_face_momentum(f, beta, svz, dt);
    close_blocked_faces();
    pressure_correction_coefficients();
    using Clock = std::chrono::steady_clock;
    auto seconds_since = [](Clock::time_point t0) {
        return std::chrono::duration<double>(Clock::now() - t0).count();
    };
    Clock::time_point t0 = Clock::now();
    pressure_.set_coefficients({a_w_, a_e_, a_s_, a_n_, a_b_, a_f_, a_p_});
    rep.pressure_matrix_seconds = seconds_since(t0);

    // Warm start p*: the last pressure, extrapolated linearly in time when the previous step is known.
    const bool extrapolate = settings_.extrapolate_pressure && have_previous_pressure_ &&
                             std::memcmp(f.pressure.data(), p_last_.data(), nc * sizeof(double)) == 0;
    warm_start_pressure(f.pressure, p_previous_, extrapolate, dt, dt_last_);

    // SIMPLE: predictor, continuity check, pressure correction, velocity/pressure correction, repeat.
    predict(f);
    double res = continuity_residual(f, dt);
    rep.initial_residual = res / q_ref_;
    while (res > tol_abs && rep.outer_iterations < settings_.max_outer_iterations) {
        ++rep.outer_iterations;
        for (std::size_t c = 0; c < nc; ++c) rhs_[c] = -residual_[c] / q_ref_;  // scaled: see the settings
        std::fill(correction_.begin(), correction_.end(), 0.0);
        if (rep.outer_iterations == 1) {  // PFMG's set-up where the first solve would do it, timed apart
            t0 = Clock::now();
            pressure_.set_up();
            rep.pressure_setup_seconds = seconds_since(t0);
        }
        t0 = Clock::now();
        rep.last_pressure = pressure_.solve(rhs_, correction_);
        rep.pressure_solve_seconds += seconds_since(t0);
        rep.linear_iterations += rep.last_pressure.iterations;
        rep.pressure_converged = rep.pressure_converged && rep.last_pressure.converged;
        for (std::size_t c = 0; c < nc; ++c) {
            correction_[c] *= q_ref_;
            f.pressure[c] += correction_[c];
        }
        correct_velocities(f);
        res = continuity_residual(f, dt);
    }
    rep.continuity_residual = res / q_ref_;
    rep.converged = res <= tol_abs;

    double q_out = 0.0;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            const int fc = g.face_y(i, g.ny, k);
            q_out += psi_y_[fc] * eps_y_[fc] * f.uy[fc] * area_y;
        }
    close_gas_balance(rep, scale, q_out, res, f.pressure, dt, "SimpleSolver3d::step");

    std::copy(f.voidage.begin(), f.voidage.end(), f.voidage_old.begin());
    std::copy(f.pressure.begin(), f.pressure.end(), p_last_.begin());
    have_previous_pressure_ = true;
    dt_last_ = dt;
    return rep;
}

void SimpleSolver3d::save_state(StateWriter& w) const {
    w.tag("SIM3");
    w.i32(grid_.nx);
    w.i32(grid_.ny);
    w.i32(grid_.nz);
    w.vec(p_previous_);
    w.vec(p_last_);
    w.f64(dt_last_);
    w.boolean(have_previous_pressure_);
    w.f64(q_ref_);
}

void SimpleSolver3d::load_state(StateReader& r) {
    r.expect_tag("SIM3");
    const int nx = r.i32(), ny = r.i32(), nz = r.i32();
    if (nx != grid_.nx || ny != grid_.ny || nz != grid_.nz) r.fail("the 3-D gas grid differs");
    const std::size_t nc = grid_.cell_count();
    r.vec_exact(p_previous_, nc, "the previous pressure");
    r.vec_exact(p_last_, nc, "the last pressure");
    dt_last_ = r.f64();
    have_previous_pressure_ = r.boolean();
    q_ref_ = r.f64();
}

void SimpleSolver3d::initialise_hydrostatic(GasFields3d& f, std::span<const double> inlet, double solid_density) {
    const StaggeredGrid3d& g = grid_;
    if (inlet.size() != std::size_t(g.nx) * g.nz)
        throw Error("SimpleSolver3d::initialise_hydrostatic: the inlet needs nx nz values");
    const double rho_s = solid_density > 0.0 ? solid_density : rho_;
    f.voidage_old = f.voidage;
    std::fill(f.ux.begin(), f.ux.end(), 0.0);
    std::fill(f.uz.begin(), f.uz.end(), 0.0);
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            for (int j = 0; j <= g.ny; ++j) {
                double e;
                if (j == 0) e = f.voidage[g.cell(i, 0, k)];
                else if (j == g.ny) e = f.voidage[g.cell(i, g.ny - 1, k)];
                else e = 0.5 * (f.voidage[g.cell(i, j - 1, k)] + f.voidage[g.cell(i, j, k)]);
                f.uy[g.face_y(i, j, k)] = psi_y_[g.face_y(i, j, k)] > 0.0 ? inlet[i + g.nx * k] / e : 0.0;
            }
            // Mixture density per cell; p = 0 on the top face, integrated down to the cell centres.
            auto mix = [&](int j) {
                const double e = f.voidage[g.cell(i, j, k)];
                return e * rho_ + (1.0 - e) * rho_s;
            };
            double p = mix(g.ny - 1) * kGravity * 0.5 * g.dy;
            f.pressure[g.cell(i, g.ny - 1, k)] = p;
            for (int j = g.ny - 2; j >= 0; --j) {
                p += 0.5 * (mix(j) + mix(j + 1)) * kGravity * g.dy;
                f.pressure[g.cell(i, j, k)] = p;
            }
        }
    have_previous_pressure_ = false;
}

double bed_pressure_drop(const GasFields3d& f, const StaggeredGrid3d& g) {
    double bottom = 0.0, top = 0.0;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            bottom += f.pressure[g.cell(i, 0, k)];
            top += f.pressure[g.cell(i, g.ny - 1, k)];
        }
    return (bottom - top) / (double(g.nx) * g.nz);
}

double bed_pressure_drop(const GasFields3d& f, const StaggeredGrid3d& g, const OpenFractions3d& fr) {
    if (fr.empty()) return bed_pressure_drop(f, g);
    double bottom = 0.0, top = 0.0, area = 0.0;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            const double phi = fr.cell[g.cell(i, 0, k)];
            bottom += phi * f.pressure[g.cell(i, 0, k)];
            top += phi * f.pressure[g.cell(i, g.ny - 1, k)];
            area += phi;
        }
    return (bottom - top) / area;
}

}  // namespace hotbed
