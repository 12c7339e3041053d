#include "hotbed/parts/gas_energy_part.hpp"

#include <fmt/format.h>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/setup/case_checks.hpp"  // kMaxTemperature

namespace hotbed {

static_assert(sizeof(GasEnergyReport) == 9 * sizeof(double), "save_state and load_state write every member");

GasEnergyPart::GasEnergyPart(const Case& c, const GasPart& gas)
    : inlet_temperature_(c.gas.inlet_temperature), wall_coefficient_(c.heat.gas_wall_coefficient),
      depth_(slab_depth(c)) {
    if (c.time.energy_interval % c.gas.step_interval != 0)
        throw Error(fmt::format("{}: time.energy_interval ({}) must be a multiple of gas.step_interval ({})", c.source,
                                c.time.energy_interval, c.gas.step_interval));
    every_gas_steps_ = c.time.energy_interval / c.gas.step_interval;
    const std::size_t cells = gas.cell_count();
    const double t_gas0 = c.gas.initial_temperature > 0 ? c.gas.initial_temperature : c.gas.inlet_temperature;
    temperature_.assign(cells, t_gas0);
    exchange_a_.assign(cells, 0.0);
    exchange_b_zero_.assign(cells, 0.0);
    cell_heat_b_.assign(cells, 0.0);
    if (gas.resolved_depth()) {
        solver_3d_ = std::make_unique<GasEnergySolver3d>(gas.grid_3d(), c.gas.density, c.gas.specific_heat);
        solver_3d_->set_open_fractions(gas.open_fractions());  // a cylinder's cut cells (empty: the box)
    } else
        solver_ = std::make_unique<GasEnergySolver>(gas.grid(), c.gas.density, c.gas.specific_heat);
    remember_voidage(gas.cell_voidage());
}

void GasEnergyPart::remember_voidage(std::span<const double> voidage) {
    if (solver_3d_)
        solver_3d_->remember_voidage(voidage);
    else
        solver_->remember_voidage(voidage);
}

// The particles' heat as a constant source over the energy interval: A_c = heat_c / dt_energy, B = 0
// (explicit in the gas).
void GasEnergyPart::deliver_particle_heat() {
    for (std::size_t cidx = 0; cidx < exchange_a_.size(); ++cidx)
        exchange_a_[cidx] -= cell_heat_b_[cidx] * temperature_[cidx];
}

// Gas-wall convection, h_gw A (T_g - T_s) from each fixed or cooled wall's cells (the side walls' edge
// columns, the plate's bottom row, the front and back walls' every cell), with the gas temperature at the
// update and the wall surface's temperature, held over the energy interval like the particles' source.
double GasEnergyPart::wall_convection(ContactHeat& heat, const GasPart& gas) {
    const double h = wall_coefficient_;
    const ContactHeatSettings& s = heat.settings();
    const StaggeredGrid& grid = gas.grid();
    // the 3-D gas: nz layers of cells dz deep; the front wall (z = 0) meets layer 0, the back wall the last
    const bool resolved = gas.resolved_depth();
    const int nz = resolved ? gas.grid_3d().nz : 1;
    const double depth = resolved ? gas.grid_3d().dz : depth_;  // of one layer
    const std::size_t layer = grid.cell_count();
    double total = 0;
    for (int w = 0; w < kHeatWalls; ++w) {
        wall_rate_[std::size_t(w)] = 0.0;
        if (s.walls[std::size_t(w)].kind == WallHeatKind::adiabatic || !(h > 0)) continue;
        const double ts = heat.surface_temperature(w);
        double ha = 0, hat = 0, rate = 0;
        auto cell = [&](int i, int j, int k, double area) {
            const std::size_t c = std::size_t(grid.cell(i, j)) + layer * std::size_t(k);
            const double q = h * area * (temperature_[c] - ts);
            exchange_a_[c] -= q;
            rate += q;
            ha += h * area;
            hat += h * area * temperature_[c];
        };
        for (int k = 0; k < nz; ++k) {
            if (w == kWallLeft || w == kWallRight)
                for (int j = 0; j < grid.ny; ++j) cell(w == kWallLeft ? 0 : grid.nx - 1, j, k, grid.dy * depth);
            else if (w == kWallBottom)
                for (int i = 0; i < grid.nx; ++i) cell(i, 0, k, grid.dx * depth);
            else if ((w == kWallFront && k == 0) || (w == kWallBack && k == nz - 1))
                for (int j = 0; j < grid.ny; ++j)
                    for (int i = 0; i < grid.nx; ++i) cell(i, j, k, grid.dx * grid.dy);
        }
        wall_rate_[std::size_t(w)] = rate;
        heat.set_gas_convection(w, ha, hat);
        total += rate;
    }
    return total;
}

const GasEnergyReport& GasEnergyPart::step(const GasPart& gas, double dt_gas) {
    if (solver_3d_)
        report_ = solver_3d_->step(gas.fields_3d(), temperature_, exchange_a_, exchange_b_zero_,
                                   gas.inlet_superficial_velocity(), inlet_temperature_, dt_gas);
    else
        report_ = solver_->step(gas.fields(), temperature_, exchange_a_, exchange_b_zero_,
                                gas.inlet_superficial_velocity(), inlet_temperature_, dt_gas);
    return report_;
}

std::span<const double> GasEnergyPart::depth_averaged_temperature(const GasPart& gas) const {
    if (!solver_3d_) return temperature_;
    const std::size_t layer = gas.grid().cell_count();
    const int nz = gas.grid_3d().nz;
    const std::span<const double> eps = gas.cell_voidage();
    const std::vector<double>& open = gas.open_fractions().cell;  // a cylinder's: its gas volume phi eps V
    column_average_.assign(layer, 0.0);
    for (std::size_t c = 0; c < layer; ++c) {
        double gas_volume = 0.0, heat = 0.0;
        for (int k = 0; k < nz; ++k) {
            const std::size_t at = c + layer * std::size_t(k);
            const double v = open.empty() ? eps[at] : open[at] * eps[at];
            gas_volume += v;
            heat += v * temperature_[at];
        }
        column_average_[c] = gas_volume > 0.0 ? heat / gas_volume : inlet_temperature_;
    }
    return column_average_;
}

double GasEnergyPart::outlet_temperature(const GasPart& gas) const {
    if (!solver_3d_) return hotbed::outlet_temperature(gas.grid(), gas.fields(), temperature_);
    return gas.open_fractions().empty()
               ? hotbed::outlet_temperature(gas.grid_3d(), gas.fields_3d(), temperature_)
               : hotbed::outlet_temperature(gas.grid_3d(), gas.fields_3d(), temperature_, gas.open_fractions());
}

std::string GasEnergyPart::health_problem(const GasPart& gas, double time, std::int64_t step) const {
    const StaggeredGrid& grid = gas.grid();
    const int layer = int(grid.cell_count());
    const double dz = gas.resolved_depth() ? gas.grid_3d().dz : 0.0;
    for (std::size_t cidx = 0; cidx < temperature_.size(); ++cidx)
        if (!(temperature_[cidx] > 0.0 && temperature_[cidx] <= kMaxTemperature)) {
            const int in_layer = int(cidx) % layer, k = int(cidx) / layer;
            const int i = in_layer % grid.nx, j = in_layer / grid.nx;
            const std::string where =
                gas.resolved_depth()
                    ? fmt::format("({}, {}, {}) at ({:.6g}, {:.6g}, {:.6g}) m", i, j, k, (i + 0.5) * grid.dx,
                                  (j + 0.5) * grid.dy, (k + 0.5) * dz)
                    : fmt::format("({}, {}) at ({:.6g}, {:.6g}) m", i, j, (i + 0.5) * grid.dx, (j + 0.5) * grid.dy);
            return fmt::format("the gas of cell {} has a temperature of {:.6g} K, outside (0, {:g}] K, at t = {:.6g} s "
                               "(step {}): the heat steps are unstable",
                               where, temperature_[cidx], kMaxTemperature, time, step);
        }
    return {};
}

// The TGAS section: the solver's remembered eps^n, the last report, the cells' temperature and exchange
// terms (not the implicit part of Eq. 1's source, which is zero: the particles' heat is explicit), the
// gas-wall rates.
void GasEnergyPart::save_state(StateWriter& w) const {
    w.tag("TGAS");
    if (solver_3d_)
        solver_3d_->save_state(w);
    else
        solver_->save_state(w);
    for (const double v : {report_.energy_in, report_.energy_out, report_.exchange, report_.stored_change,
                           report_.continuity_defect, report_.imbalance, report_.max_cell_number,
                           report_.continuity_residual, report_.outlet_temperature})
        w.f64(v);
    for (const auto* v : {&temperature_, &exchange_a_, &cell_heat_b_}) w.vec(*v);
    for (const double v : wall_rate_) w.f64(v);
}

void GasEnergyPart::load_state(StateReader& r) {
    r.expect_tag("TGAS");
    if (solver_3d_)
        solver_3d_->load_state(r);
    else
        solver_->load_state(r);
    for (double* v : {&report_.energy_in, &report_.energy_out, &report_.exchange, &report_.stored_change,
                      &report_.continuity_defect, &report_.imbalance, &report_.max_cell_number,
                      &report_.continuity_residual, &report_.outlet_temperature})
        *v = r.f64();
    const std::size_t cells = temperature_.size();
    for (auto* v : {&temperature_, &exchange_a_, &cell_heat_b_})
        r.vec_exact(*v, cells, "a per-cell energy array");
    for (double& v : wall_rate_) v = r.f64();
}

}  // namespace hotbed
