#pragma once
// The pieces of the gas energy step, Eq. (1), that the 2-D GasEnergySolver (gas/gas_energy.hpp, whose header
// gives the scheme) and the 3-D GasEnergySolver3d (gas/gas_energy_3d.hpp) share: a z layer of the 3-D grid
// has the 2-D grid's layout, so the x-y face fluxes, the padded temperature, the boundary flows and the
// outlet sums are computed per layer by the same code, and one row kernel updates the cells (with the z faces
// in 3-D). Internal to the two solvers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/gas/gas_energy.hpp"

namespace hotbed::gas_energy_detail {

// The sums of the cell update: exchange (W), stored (m^3 K, times dt), defect (m^3 K/s), res_sq
// ((m^3/s)^2), acc_abs (m^3/s), t_sum (K, a finiteness check), worst (the largest N_c).
struct CellSums {
    double exchange = 0.0, stored = 0.0, defect = 0.0, res_sq = 0.0, acc_abs = 0.0, t_sum = 0.0;
    double worst = 0.0;
};

// The step's inputs: each array's size (`what` names it) and dt > 0; `who` names the solver's step.
struct InputSize {
    std::size_t got, want;
    const char* what;
};
inline void require_step_inputs(const char* who, std::initializer_list<InputSize> sizes, double dt) {
    for (const InputSize& s : sizes)
        if (s.got != s.want)
            throw Error(std::string(who) + ": " + s.what + " has " + std::to_string(s.got) +
                        " values, the grid needs " + std::to_string(s.want));
    if (!(dt > 0.0)) throw Error(std::string(who) + ": dt must be positive, got " + std::to_string(dt));
}

// Face fluxes F = eps_f u_f A_f (m^3/s) of one layer of nx x ny cells, exactly as the continuity equation of
// SimpleSolver / SimpleSolver3d: eps_f the mean of the two cells, the distributor faces U_in A_y, the top
// faces eps of the top cell, the side walls 0. eps (nx ny), ux ((nx + 1) ny), uy (nx (ny + 1)) and inlet (nx)
// are the layer's; flux_x, flux_y in the layouts of ux, uy. Returns the inlet volume flow (m^3/s).
inline double layer_face_fluxes(const double* eps, const double* ux, const double* uy, const double* inlet,
                                int nx, int ny, double area_x, double area_y, double* flux_x,
                                double* flux_y) {
    for (int j = 0; j < ny; ++j) {
        const int c0 = nx * j, f0 = (nx + 1) * j;
        flux_x[f0] = 0.0;
        flux_x[f0 + nx] = 0.0;
        for (int i = 1; i < nx; ++i)
            flux_x[f0 + i] = 0.5 * (eps[c0 + i - 1] + eps[c0 + i]) * ux[f0 + i] * area_x;
    }
    double q_in = 0.0;
    for (int i = 0; i < nx; ++i) {
        flux_y[i] = inlet[i] * area_y;
        q_in += flux_y[i];
        const int ft = i + nx * ny;
        flux_y[ft] = eps[i + nx * (ny - 1)] * uy[ft] * area_y;
    }
    for (int j = 1; j < ny; ++j) {
        const int f0 = nx * j;  // face_y(0, j) = cell(0, j)
        for (int i = 0; i < nx; ++i)
            flux_y[f0 + i] = 0.5 * (eps[f0 + i - nx] + eps[f0 + i]) * uy[f0 + i] * area_y;
    }
    return q_in;
}

// T^n of one layer (nx ny values) into `pad`, (nx + 2) x (ny + 2) with a ring of ghost cells: the distributor
// row = T_in, the top row = the top cell's own T (zero gradient), the side columns = the edge cell's own T
// (their faces carry no flux). Makes the update loop branch-free.
inline void pad_layer(const double* t, int nx, int ny, double inlet_temperature, double* pad) {
    const int px = nx + 2;
    for (int j = 0; j < ny; ++j) {
        double* row = pad + px * (j + 1);
        const double* src = t + nx * j;
        std::copy(src, src + nx, row + 1);
        row[0] = src[0];
        row[nx + 1] = src[nx - 1];
    }
    std::fill(pad, pad + px, inlet_temperature);
    std::copy(pad + px * ny, pad + px * (ny + 1), pad + px * (ny + 1));
}

// T^n of the padded layer back into the layer's cells (a refused step).
inline void unpad_layer(const double* pad, int nx, int ny, double* t) {
    const int px = nx + 2;
    for (int j = 0; j < ny; ++j) {
        const double* row = pad + px * (j + 1) + 1;
        std::copy(row, row + nx, t + nx * j);
    }
}

// One row of cells of the update, Eq. (1) (T^n from the padded array; the layouts of the layer helpers
// above).
struct EnergyRow {
    const double* t_pad;   // T^n of the row's first cell in the padded array
    int row_stride;        // pad: + this is the cell above (nx + 2)
    int layer_stride;      // pad: + this is the cell in front (3-D only)
    const double* flux_x;  // the row's x faces: cell i between i and i + 1
    const double* flux_y;  // the row's bottom faces; the top faces at + nx
    const double* flux_z;  // the row's back faces; the front faces at + z_stride (3-D only)
    int z_stride;
    const double *eps, *eps0, *a, *b;  // the row's eps^{n+1}, eps^n, A (W), B (W/K)
    double *t_out, *number;            // T^{n+1}, N_c
};
struct EnergyConstants {
    double volume, inv_rho_c, v_dt, corr, dt;  // V (m^3), 1/(rho c), V/dt, 1 with the T r correction, dt (s)
};

// Cell update (Eq. 1) of a row: both exchange treatments in one expression,
//   T^{n+1} = T^n + dt (adv - (1 - corr) T r + (A - B T^n)/(rho c)) / (eps V + imp dt B/(rho c)),
// compiled once per treatment (one division per cell when explicit) and per dimension (kDepth: the back and
// front faces of the 3-D grid, after the four of the 2-D one). The sums carry over from row to row.
template <bool kImplicit, bool kDepth>
inline void update_energy_row(const EnergyRow& r, int nx, const EnergyConstants& k, CellSums& s) {
    const double volume = k.volume, inv_rho_c = k.inv_rho_c, v_dt = k.v_dt, corr = k.corr, dt = k.dt;
    const double* tp = r.t_pad;
    const double *fx = r.flux_x, *fy = r.flux_y, *fz = r.flux_z;
    const double *er = r.eps, *e0r = r.eps0, *ar = r.a, *br = r.b;
    double *to = r.t_out, *nr = r.number;
    const int px = r.row_stride, pz = r.layer_stride, nzf = r.z_stride;
    constexpr double imp = kImplicit ? 1.0 : 0.0;
    double exchange = s.exchange, stored = s.stored, defect = s.defect, res_sq = s.res_sq,
           acc_abs = s.acc_abs;
    double t_sum = s.t_sum, worst = s.worst;
#pragma omp simd reduction(+ : exchange, stored, defect, res_sq, acc_abs, t_sum) reduction(max : worst)
    for (int i = 0; i < nx; ++i) {
        const double tc = tp[i];
        const double fw = fx[i], fe = fx[i + 1], fs = fy[i], fn = fy[i + nx];
        const double in_w = std::max(fw, 0.0), in_e = std::max(-fe, 0.0);
        const double in_s = std::max(fs, 0.0), in_n = std::max(-fn, 0.0);
        double advection = in_w * (tp[i - 1] - tc) + in_e * (tp[i + 1] - tc) + in_s * (tp[i - px] - tc) +
                           in_n * (tp[i + px] - tc);          // m^3 K/s
        double inflow = in_w + in_e + in_s + in_n;            // m^3/s
        const double deps_v_dt = v_dt * (er[i] - e0r[i]);     // m^3/s
        double residual = deps_v_dt + (fe - fw) + (fn - fs);  // r_c, m^3/s
        if constexpr (kDepth) {
            const double fb = fz[i], ff = fz[i + nzf];
            const double in_b = std::max(fb, 0.0), in_f = std::max(-ff, 0.0);
            advection += in_b * (tp[i - pz] - tc) + in_f * (tp[i + pz] - tc);
            inflow += in_b + in_f;
            residual += ff - fb;
        }
        const double capacity = er[i] * volume;   // m^3
        const double bi = br[i] * inv_rho_c;      // m^3/s
        const double q_old = ar[i] - br[i] * tc;  // W
        const double inv = 1.0 / (capacity + imp * dt * bi);
        const double tn1 = tc + dt * (advection - (1.0 - corr) * tc * residual + q_old * inv_rho_c) * inv;
        const double number = kImplicit ? dt * inflow / capacity : dt * (inflow + bi) * inv;
        to[i] = tn1;
        nr[i] = number;
        worst = std::max(worst, number);
        t_sum += tn1;
        exchange += q_old - imp * br[i] * (tn1 - tc);
        // V (eps^{n+1} T^{n+1} - eps^n T^n)/dt as eps^{n+1} V dT/dt + T^n V deps/dt (accurate).
        stored += capacity * (tn1 - tc) + dt * tc * deps_v_dt;
        defect += corr * tc * residual;
        res_sq += residual * residual;
        acc_abs += std::abs(deps_v_dt);
    }
    s = CellSums{exchange, stored, defect, res_sq, acc_abs, t_sum, worst};
}

// The row update with the settings' exchange treatment.
template <bool kDepth>
inline void update_energy_row(ExchangeTreatment treatment, const EnergyRow& r, int nx,
                              const EnergyConstants& k, CellSums& s) {
    if (treatment == ExchangeTreatment::semi_implicit)
        update_energy_row<true, kDepth>(r, nx, k, s);
    else
        update_energy_row<false, kDepth>(r, nx, k, s);
}

// ||r||_2 / Q_ref of the step's fluxes: Q_ref = |inlet volume flow| + sum V |deps/dt| (at least the floor).
inline double relative_continuity_residual(const CellSums& s, double q_in, double q_floor) {
    return std::sqrt(s.res_sq) / std::max(std::abs(q_in) + s.acc_abs, q_floor);
}

// A step that is unstable, inconsistent with continuity or not finite: restore() puts T^n back, and the error
// names the cause (cell_name(c) the cell of the largest N_c when unstable). `who`: the solver's step.
template <class Restore, class CellName>
void refuse_bad_step(const char* who, const GasEnergySettings& settings, const CellSums& sums,
                     double continuity_residual, const std::vector<double>& number,
                     const std::vector<double>& voidage, double dt, Restore restore, CellName cell_name) {
    const bool unstable = !(sums.worst <= settings.max_cell_number);
    const bool inconsistent =
        settings.max_continuity_residual > 0.0 && !(continuity_residual <= settings.max_continuity_residual);
    if (!(unstable || inconsistent || !std::isfinite(sums.t_sum))) return;
    restore();
    std::size_t cell = 0;
    for (std::size_t c = 0; c < number.size(); ++c)
        if (!(number[c] <= number[cell])) cell = c;  // the largest, or the first NaN
    const std::string step = who;
    if (unstable || !std::isfinite(number[cell]))
        throw Error(step + ": the gas energy step is unstable in " + cell_name(int(cell)) +
                    ": stability number N = dt (inflow + B/(rho c) if explicit)/(eps V) = " +
                    std::to_string(number[cell]) + " > " + std::to_string(settings.max_cell_number) +
                    " (dt = " + std::to_string(dt) + " s, voidage " + std::to_string(voidage[cell]) + ")");
    if (inconsistent)
        throw Error(
            step + ": the velocities do not satisfy continuity with the voidages given (relative residual " +
            std::to_string(continuity_residual) + " > " + std::to_string(settings.max_continuity_residual) +
            "): pass eps^n as voidage_old and call after the gas flow's step");
    throw Error(
        step +
        ": the gas temperature is not finite (non-finite input: temperature, exchange terms or velocities)");
}

// The boundary energy flows (per rho c: m^3 K/s) of one layer with the upwind temperatures of the update
// (T^n: the padded layer), added to e_in (distributor faces) and e_out (top faces, net).
inline void add_layer_boundary_flows(const double* flux_y, const double* pad, int nx, int ny,
                                     double inlet_temperature, double& e_in, double& e_out) {
    const int px = nx + 2;
    const double* bottom = pad + px + 1;
    const double* top = pad + px * ny + 1;
    for (int i = 0; i < nx; ++i) {
        const double fb = flux_y[i];
        e_in += fb * (fb > 0.0 ? inlet_temperature : bottom[i]);
        e_out += flux_y[i + nx * ny] * top[i];
    }
}

// The balance's terms (W) from the boundary flows (m^3 K/s) and the sums of the cell update:
// imbalance = stored - (in - out + exchange + defect).
inline void report_energy_flows(GasEnergyReport& rep, const CellSums& sums, double e_in, double e_out,
                                double rho_c, double dt) {
    const double stored = sums.stored / dt;
    rep.energy_in = rho_c * e_in;
    rep.energy_out = rho_c * e_out;
    rep.exchange = sums.exchange;
    rep.stored_change = rho_c * stored;
    rep.continuity_defect = rho_c * sums.defect;
    rep.imbalance =
        rep.stored_change - (rep.energy_in - rep.energy_out + rep.exchange + rep.continuity_defect);
}

// The outlet sums of one layer's top cells: outflow sum F (per unit area, F = eps u_y > 0), sum F T, sum T.
struct OutletSums {
    double flux = 0.0, flux_t = 0.0, t_sum = 0.0;
};
inline void add_layer_outlet(const double* eps, const double* uy, const double* t, int nx, int ny,
                             OutletSums& s) {
    for (int i = 0; i < nx; ++i) {
        const int c = i + nx * (ny - 1);
        const double fo = eps[c] * uy[i + nx * ny];  // per unit area: A_y is common
        s.t_sum += t[c];
        if (fo > 0.0) {
            s.flux += fo;
            s.flux_t += fo * t[c];
        }
    }
}
// Flux-weighted over the outflow; with none the mean of the `cells` top cells.
inline double outlet_mean(const OutletSums& s, std::size_t cells) {
    return s.flux > 0.0 ? s.flux_t / s.flux : s.t_sum / double(cells);
}

}  // namespace hotbed::gas_energy_detail
