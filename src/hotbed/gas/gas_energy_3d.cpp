// The gas energy balance, Eq. (1), on the 3-D grid; see gas_energy_3d.hpp. Each z layer is the 2-D solver's
// grid, so the per-layer kernels of gas/gas_energy_kernels.hpp do the work, with the z faces in the row
// update.
#include "hotbed/gas/gas_energy_3d.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/gas/gas_energy_kernels.hpp"

namespace hotbed {

namespace {

std::string cell_name(const StaggeredGrid3d& g, int c) {
    return "cell (" + std::to_string(c % g.nx) + ", " + std::to_string((c / g.nx) % g.ny) + ", " +
           std::to_string(c / (g.nx * g.ny)) + ")";
}

}  // namespace

GasEnergySolver3d::GasEnergySolver3d(const StaggeredGrid3d& grid, double gas_density,
                                     double gas_specific_heat, GasEnergySettings settings)
    : grid_(grid),
      rho_(gas_density),
      cp_(gas_specific_heat),
      settings_(settings),
      voidage_prev_(grid.cell_count()) {
    if (grid.nx < 1 || grid.ny < 1 || grid.nz < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0) || !(grid.dz > 0.0))
        throw Error("GasEnergySolver3d: the grid needs nx, ny, nz >= 1 and positive dx, dy, dz");
    if (!(gas_density > 0.0) || !(gas_specific_heat > 0.0))
        throw Error("GasEnergySolver3d: the gas density and specific heat must be positive");
    flux_x_.assign(grid.face_x_count(), 0.0);
    flux_y_.assign(grid.face_y_count(), 0.0);
    flux_z_.assign(grid.face_z_count(), 0.0);
    t_pad_.assign(std::size_t(grid.nx + 2) * (grid.ny + 2) * (grid.nz + 2), 0.0);
    number_.assign(grid.cell_count(), 0.0);
}

void GasEnergySolver3d::remember_voidage(std::span<const double> voidage) {
    voidage_prev_.remember(voidage, "GasEnergySolver3d::remember_voidage");
}

GasEnergyReport GasEnergySolver3d::step(const GasFields3d& fields, std::span<double> temperature,
                                        std::span<const double> exchange_a,
                                        std::span<const double> exchange_b, std::span<const double> inlet,
                                        double inlet_temperature, double dt) {
    const GasEnergyReport rep = step(fields, voidage_prev_.values("GasEnergySolver3d::step"), temperature,
                                     exchange_a, exchange_b, inlet, inlet_temperature, dt);
    voidage_prev_.remember(fields.voidage, "GasEnergySolver3d::step");  // eps^n of the next step
    return rep;
}

// Eq. (1): the fluxes, T^n padded, the cell update row by row, the checks and the balance.
GasEnergyReport GasEnergySolver3d::step(const GasFields3d& f, std::span<const double> voidage_old,
                                        std::span<double> temperature, std::span<const double> exchange_a,
                                        std::span<const double> exchange_b, std::span<const double> inlet,
                                        double inlet_temperature, double dt) {
    using namespace gas_energy_detail;
    check_step_inputs(f, voidage_old, temperature, exchange_a, exchange_b, inlet, dt);
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    double q_in = face_fluxes(f, inlet);
    const bool cut = !open_.empty();
    if (cut) q_in = open_parts(f, voidage_old, temperature, exchange_a, exchange_b, inlet_temperature);
    const double* eps_new = cut ? eps_open_.data() : f.voidage.data();  // phi eps on cut cells
    const double* eps_old = cut ? eps0_open_.data() : voidage_old.data();
    const double* a_in = cut ? a_open_.data() : exchange_a.data();
    const double* b_in = cut ? b_open_.data() : exchange_b.data();
    pad_temperature(temperature, inlet_temperature);
    const double volume = g.cell_volume();  // m^3
    const EnergyConstants k{volume, 1.0 / (rho_ * cp_), volume / dt,
                            settings_.continuity_correction ? 1.0 : 0.0, dt};
    const int px = nx + 2, pz = px * (ny + 2);
    CellSums sums;
    for (int l = 0; l < nz; ++l)
        for (int j = 0; j < ny; ++j) {
            const int c0 = g.cell(0, j, l);
            const EnergyRow row{t_pad_.data() + px * (j + 1) + pz * (l + 1) + 1,
                                px,
                                pz,
                                flux_x_.data() + g.face_x(0, j, l),
                                flux_y_.data() + g.face_y(0, j, l),
                                flux_z_.data() + g.face_z(0, j, l),
                                nx * ny,
                                eps_new + c0,
                                eps_old + c0,
                                a_in + c0,
                                b_in + c0,
                                temperature.data() + c0,
                                number_.data() + c0};
            update_energy_row<true>(settings_.exchange, row, nx, k, sums);
        }
    GasEnergyReport rep;
    rep.continuity_residual = relative_continuity_residual(sums, q_in, g.width() * g.depth() * 1e-6);
    rep.max_cell_number = sums.worst;
    const std::size_t layer = std::size_t(nx) * ny;
    refuse_bad_step(
        "GasEnergySolver3d::step", settings_, sums, rep.continuity_residual, number_, f.voidage, dt,
        [&] {
            for (int l = 0; l < nz; ++l)
                unpad_layer(t_pad_.data() + pz * (l + 1), nx, ny, temperature.data() + layer * l);
        },
        [&](int c) { return cell_name(g, c); });
    double e_in = 0.0, e_out = 0.0;
    for (int l = 0; l < nz; ++l)
        add_layer_boundary_flows(flux_y_.data() + g.face_y(0, 0, l), t_pad_.data() + pz * (l + 1), nx, ny,
                                 inlet_temperature, e_in, e_out);
    report_energy_flows(rep, sums, e_in, e_out, rho_ * cp_, dt);
    rep.outlet_temperature = outlet_temperature(g, f, temperature, open_);
    return rep;
}

void GasEnergySolver3d::set_open_fractions(const OpenFractions3d& fr) {
    const StaggeredGrid3d& g = grid_;
    if (!fr.empty() && (fr.cell.size() != g.cell_count() || fr.face_x.size() != g.face_x_count() ||
                        fr.face_y.size() != g.face_y_count() || fr.face_z.size() != g.face_z_count()))
        throw Error("GasEnergySolver3d::set_open_fractions: the fractions are not of this grid (" +
                    std::to_string(fr.cell.size()) + " cells, the grid has " + std::to_string(g.cell_count()) + ")");
    open_ = fr;
    for (auto* v : {&eps_open_, &eps0_open_, &a_open_, &b_open_}) v->assign(fr.empty() ? 0 : g.cell_count(), 0.0);
}

double GasEnergySolver3d::open_parts(const GasFields3d& f, std::span<const double> voidage_old,
                                     std::span<double> temperature, std::span<const double> exchange_a,
                                     std::span<const double> exchange_b, double inlet_temperature) {
    const StaggeredGrid3d& g = grid_;
    for (std::size_t q = 0; q < flux_x_.size(); ++q) flux_x_[q] *= open_.face_x[q];
    for (std::size_t q = 0; q < flux_y_.size(); ++q) flux_y_[q] *= open_.face_y[q];
    for (std::size_t q = 0; q < flux_z_.size(); ++q) flux_z_[q] *= open_.face_z[q];
    double q_in = 0.0;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) q_in += flux_y_[g.face_y(i, 0, k)];
    for (std::size_t c = 0; c < eps_open_.size(); ++c) {
        const double phi = open_.cell[c];
        const bool open = phi > 0.0;
        eps_open_[c] = open ? phi * f.voidage[c] : 1.0;
        eps0_open_[c] = open ? phi * voidage_old[c] : 1.0;
        a_open_[c] = open ? exchange_a[c] : 0.0;
        b_open_[c] = open ? exchange_b[c] : 0.0;
        if (!open) temperature[c] = inlet_temperature;
    }
    return q_in;
}

void GasEnergySolver3d::check_step_inputs(const GasFields3d& f, std::span<const double> voidage_old,
                                          std::span<const double> temperature,
                                          std::span<const double> exchange_a,
                                          std::span<const double> exchange_b, std::span<const double> inlet,
                                          double dt) const {
    const std::size_t nc = grid_.cell_count();
    gas_energy_detail::require_step_inputs(
        "GasEnergySolver3d::step",
        {{f.voidage.size(), nc, "voidage"},
         {voidage_old.size(), nc, "voidage_old"},
         {temperature.size(), nc, "temperature"},
         {exchange_a.size(), nc, "exchange_a"},
         {exchange_b.size(), nc, "exchange_b"},
         {f.ux.size(), grid_.face_x_count(), "ux"},
         {f.uy.size(), grid_.face_y_count(), "uy"},
         {f.uz.size(), grid_.face_z_count(), "uz"},
         {inlet.size(), std::size_t(grid_.nx) * grid_.nz, "inlet_superficial_velocity"}},
        dt);
}

// F_f = eps_f u_f A_f (m^3/s) as SimpleSolver3d's continuity: each layer's x and y faces as in 2-D (with
// A_x = dy dz, A_y = dx dz), the z faces between layers, the back and front walls 0.
double GasEnergySolver3d::face_fluxes(const GasFields3d& f, std::span<const double> inlet) {
    const StaggeredGrid3d& g = grid_;
    const int nx = g.nx, ny = g.ny, nz = g.nz;
    const double area_x = g.dy * g.dz, area_y = g.dx * g.dz, area_z = g.dx * g.dy;  // m^2
    double q_in = 0.0;
    for (int l = 0; l < nz; ++l) {
        const int c0 = g.cell(0, 0, l), fx0 = g.face_x(0, 0, l), fy0 = g.face_y(0, 0, l);
        q_in += gas_energy_detail::layer_face_fluxes(f.voidage.data() + c0, f.ux.data() + fx0,
                                                     f.uy.data() + fy0, inlet.data() + nx * l, nx, ny, area_x,
                                                     area_y, flux_x_.data() + fx0, flux_y_.data() + fy0);
    }
    const int layer = nx * ny;  // face_z(i, j, k) = cell(i, j, k): the back face
    std::fill(flux_z_.begin(), flux_z_.begin() + layer, 0.0);
    std::fill(flux_z_.end() - layer, flux_z_.end(), 0.0);
    const double* eps = f.voidage.data();
    for (int c = layer; c < layer * nz; ++c) flux_z_[c] = 0.5 * (eps[c - layer] + eps[c]) * f.uz[c] * area_z;
    return q_in;
}

// T^n with its ghost cells: each layer as the 2-D solver pads it; the ghost layers copy the back and front
// padded layers (finite values behind faces of zero flux).
void GasEnergySolver3d::pad_temperature(std::span<const double> temperature, double inlet_temperature) {
    const int nx = grid_.nx, ny = grid_.ny, nz = grid_.nz;
    const std::size_t pz = std::size_t(nx + 2) * (ny + 2), layer = std::size_t(nx) * ny;
    for (int l = 0; l < nz; ++l)
        gas_energy_detail::pad_layer(temperature.data() + layer * l, nx, ny, inlet_temperature,
                                     t_pad_.data() + pz * (l + 1));
    std::copy(t_pad_.begin() + pz, t_pad_.begin() + 2 * pz, t_pad_.begin());
    std::copy(t_pad_.begin() + pz * nz, t_pad_.begin() + pz * (nz + 1), t_pad_.begin() + pz * (nz + 1));
}

double outlet_temperature(const StaggeredGrid3d& grid, const GasFields3d& f,
                          std::span<const double> temperature) {
    gas_energy_detail::OutletSums s;
    for (int k = 0; k < grid.nz; ++k) {
        const int c0 = grid.cell(0, 0, k);
        gas_energy_detail::add_layer_outlet(f.voidage.data() + c0, f.uy.data() + grid.face_y(0, 0, k),
                                            temperature.data() + c0, grid.nx, grid.ny, s);
    }
    return gas_energy_detail::outlet_mean(s, std::size_t(grid.nx) * grid.nz);
}

void GasEnergySolver3d::save_state(StateWriter& w) const {
    w.tag("GEN3");
    w.i32(grid_.nx);
    w.i32(grid_.ny);
    w.i32(grid_.nz);
    voidage_prev_.save(w);
}

void GasEnergySolver3d::load_state(StateReader& r) {
    r.expect_tag("GEN3");
    const int nx = r.i32(), ny = r.i32(), nz = r.i32();
    if (nx != grid_.nx || ny != grid_.ny || nz != grid_.nz) r.fail("the 3-D gas energy grid differs");
    voidage_prev_.load(r);
}

double outlet_temperature(const StaggeredGrid3d& g, const GasFields3d& f, std::span<const double> temperature,
                          const OpenFractions3d& fr) {
    if (fr.empty()) return outlet_temperature(g, f, temperature);
    double flux = 0.0, flux_t = 0.0, t_sum = 0.0;
    int open_cells = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int i = 0; i < g.nx; ++i) {
            const int c = g.cell(i, g.ny - 1, k), ft = g.face_y(i, g.ny, k);
            if (!(fr.face_y[ft] > 0.0)) continue;
            const double fo = fr.face_y[ft] * f.voidage[c] * f.uy[ft];  // per unit area: A_y is common
            t_sum += temperature[c];
            ++open_cells;
            if (fo > 0.0) {
                flux += fo;
                flux_t += fo * temperature[c];
            }
        }
    return flux > 0.0 ? flux_t / flux : t_sum / std::max(open_cells, 1);
}

}  // namespace hotbed
