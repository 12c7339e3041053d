#include "hotbed/gas/gas_energy.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/gas/gas_energy_kernels.hpp"

namespace hotbed {

namespace {

std::string cell_name(const StaggeredGrid& g, int c) {
    return "cell (" + std::to_string(c % g.nx) + ", " + std::to_string(c / g.nx) + ")";
}

}  // namespace

GasEnergySolver::GasEnergySolver(const StaggeredGrid& grid, double gas_density, double gas_specific_heat,
                                 GasEnergySettings settings)
    : grid_(grid),
      rho_(gas_density),
      cp_(gas_specific_heat),
      settings_(settings),
      voidage_prev_(grid.cell_count()) {
    if (grid.nx < 1 || grid.ny < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0) || !(grid.depth > 0.0))
        throw Error("GasEnergySolver: the grid needs nx, ny >= 1 and positive dx, dy, depth");
    if (!(gas_density > 0.0) || !(gas_specific_heat > 0.0))
        throw Error("GasEnergySolver: the gas density and specific heat must be positive");
    flux_x_.assign(grid.face_x_count(), 0.0);
    flux_y_.assign(grid.face_y_count(), 0.0);
    t_pad_.assign(std::size_t(grid.nx + 2) * (grid.ny + 2), 0.0);
    number_.assign(grid.cell_count(), 0.0);
}

void RememberedVoidage::remember(std::span<const double> voidage, const char* who) {
    if (voidage.size() != values_.size())
        throw Error(std::string(who) + ": the voidage needs one value per cell (" +
                    std::to_string(values_.size()) + "), got " + std::to_string(voidage.size()));
    std::copy(voidage.begin(), voidage.end(), values_.begin());
    have_ = true;
}

std::span<const double> RememberedVoidage::values(const char* who) const {
    if (!have_)
        throw Error(
            std::string(who) +
            ": no previous voidage: call remember_voidage() before the first step or pass voidage_old");
    return values_;
}

void RememberedVoidage::save(StateWriter& w) const {
    w.vec(values_);
    w.boolean(have_);
}

void RememberedVoidage::load(StateReader& r) {
    r.vec_exact(values_, values_.size(), "the remembered voidage");
    have_ = r.boolean();
}

void GasEnergySolver::remember_voidage(std::span<const double> voidage) {
    voidage_prev_.remember(voidage, "GasEnergySolver::remember_voidage");
}

GasEnergyReport GasEnergySolver::step(const GasFields& fields, std::span<double> temperature,
                                      std::span<const double> exchange_a, std::span<const double> exchange_b,
                                      std::span<const double> inlet, double inlet_temperature, double dt) {
    const GasEnergyReport rep = step(fields, voidage_prev_.values("GasEnergySolver::step"), temperature,
                                     exchange_a, exchange_b, inlet, inlet_temperature, dt);
    voidage_prev_.remember(fields.voidage, "GasEnergySolver::step");  // eps^n of the next step
    return rep;
}

GasEnergyReport GasEnergySolver::step(const GasFields& f, std::span<const double> voidage_old,
                                      std::span<double> temperature, std::span<const double> exchange_a,
                                      std::span<const double> exchange_b, std::span<const double> inlet,
                                      double inlet_temperature, double dt) {
    using namespace gas_energy_detail;
    check_step_inputs(f, voidage_old, temperature, exchange_a, exchange_b, inlet, dt);
    const int nx = grid_.nx, ny = grid_.ny;
    const double q_in =
        layer_face_fluxes(f.voidage.data(), f.ux.data(), f.uy.data(), inlet.data(), nx, ny,
                          grid_.dy * grid_.depth, grid_.dx * grid_.depth, flux_x_.data(), flux_y_.data());
    pad_layer(temperature.data(), nx, ny, inlet_temperature, t_pad_.data());
    const double volume = grid_.cell_volume();  // m^3
    const EnergyConstants k{volume, 1.0 / (rho_ * cp_), volume / dt,
                            settings_.continuity_correction ? 1.0 : 0.0, dt};
    const int px = nx + 2;
    CellSums sums;
    for (int j = 0; j < ny; ++j) {  // Eq. (1), row by row
        const int c0 = grid_.cell(0, j);
        const EnergyRow row{t_pad_.data() + px * (j + 1) + 1,
                            px,
                            0,
                            flux_x_.data() + grid_.face_x(0, j),
                            flux_y_.data() + grid_.face_y(0, j),
                            nullptr,
                            0,
                            f.voidage.data() + c0,
                            voidage_old.data() + c0,
                            exchange_a.data() + c0,
                            exchange_b.data() + c0,
                            temperature.data() + c0,
                            number_.data() + c0};
        update_energy_row<false>(settings_.exchange, row, nx, k, sums);
    }
    GasEnergyReport rep;
    rep.continuity_residual = relative_continuity_residual(sums, q_in, grid_.width() * grid_.depth * 1e-6);
    rep.max_cell_number = sums.worst;
    refuse_bad_step(
        "GasEnergySolver::step", settings_, sums, rep.continuity_residual, number_, f.voidage, dt,
        [&] { unpad_layer(t_pad_.data(), nx, ny, temperature.data()); },
        [&](int c) { return cell_name(grid_, c); });
    double e_in = 0.0, e_out = 0.0;
    add_layer_boundary_flows(flux_y_.data(), t_pad_.data(), nx, ny, inlet_temperature, e_in, e_out);
    report_energy_flows(rep, sums, e_in, e_out, rho_ * cp_, dt);
    rep.outlet_temperature = outlet_temperature(grid_, f, temperature);
    return rep;
}

void GasEnergySolver::check_step_inputs(const GasFields& f, std::span<const double> voidage_old,
                                        std::span<const double> temperature, std::span<const double> exchange_a,
                                        std::span<const double> exchange_b, std::span<const double> inlet,
                                        double dt) const {
    const std::size_t nc = grid_.cell_count();
    gas_energy_detail::require_step_inputs(
        "GasEnergySolver::step",
        {{f.voidage.size(), nc, "voidage"},
         {voidage_old.size(), nc, "voidage_old"},
         {temperature.size(), nc, "temperature"},
         {exchange_a.size(), nc, "exchange_a"},
         {exchange_b.size(), nc, "exchange_b"},
         {f.ux.size(), grid_.face_x_count(), "ux"},
         {f.uy.size(), grid_.face_y_count(), "uy"},
         {inlet.size(), std::size_t(grid_.nx), "inlet_superficial_velocity"}},
        dt);
}

double outlet_temperature(const StaggeredGrid& grid, const GasFields& f,
                          std::span<const double> temperature) {
    gas_energy_detail::OutletSums s;
    gas_energy_detail::add_layer_outlet(f.voidage.data(), f.uy.data(), temperature.data(), grid.nx, grid.ny,
                                        s);
    return gas_energy_detail::outlet_mean(s, std::size_t(grid.nx));
}

void GasEnergySolver::save_state(StateWriter& w) const {
    w.tag("GENE");
    voidage_prev_.save(w);
}

void GasEnergySolver::load_state(StateReader& r) {
    r.expect_tag("GENE");
    voidage_prev_.load(r);
}

}  // namespace hotbed
