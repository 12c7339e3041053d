#pragma once
// The gas energy balance as one part (issue 26): Eq. (1) for the gas temperature of every cell, advanced
// after each gas step with the flow's fields and inlet (parts/gas_part.hpp, read through const accessors),
// the particles' heat handed to the cells as the exchange terms A - B T_g (written by the particle energy
// update, parts/particle_energy_part.hpp), and the gas's convection to the fixed or cooled walls
// (heat.gas_wall_coefficient, with the wall surfaces' temperatures of dem/contact_heat.hpp). It exists with
// the gas phase, translates its keys (time.energy_interval in gas steps, gas.initial_temperature), owns the
// solver's remembered voidage, the gas temperature, the cells' exchange terms, the last report and the
// gas-wall rates, and its checkpoint section (TGAS). Simulation's energy stage calls it and keeps the bed's
// energy bookkeeping (EnergyTotals), which the particle energy and the contact heat share.
// With the 3-D gas (GasPart::resolved_depth()) Eq. (1) runs on the 3-D cells (gas/gas_energy_3d.hpp), and the
// front and back walls' convection acts on the first and last layer of cells.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"
#include "hotbed/dem/contact_heat.hpp"
#include "hotbed/gas/gas_energy.hpp"
#include "hotbed/gas/gas_energy_3d.hpp"
#include "hotbed/parts/gas_part.hpp"

namespace hotbed {

class StateReader;
class StateWriter;

class GasEnergyPart {
public:
    // The gas at t = 0 at gas.initial_temperature (or the inlet's), the flow's voidage remembered as eps^n.
    // Refused, naming the keys: a time.energy_interval that is not a multiple of gas.step_interval.
    GasEnergyPart(const Case& c, const GasPart& gas);
    GasEnergyPart(const GasEnergyPart&) = delete;
    GasEnergyPart& operator=(const GasEnergyPart&) = delete;

    // Gas steps per particle energy update (time.energy_interval / gas.step_interval), and whether the
    // update is due before gas step `gas_steps` (counted from 0).
    int gas_steps_per_update() const { return every_gas_steps_; }
    bool particle_update_due(std::int64_t gas_steps) const { return gas_steps % every_gas_steps_ == 0; }

    // The cells' exchange terms for the particle energy update to write: A (J per cell over the interval)
    // and the implicit part b; then deliver_particle_heat() makes A the constant source of Eq. (1).
    std::span<double> exchange_a() { return exchange_a_; }
    std::span<double> cell_heat_b() { return cell_heat_b_; }
    void deliver_particle_heat();
    // Gas-wall convection over the next energy interval, taken out of the cells' source; tells the walls
    // (ContactHeat::set_gas_convection). Returns the total rate, W.
    double wall_convection(ContactHeat& heat, const GasPart& gas);
    // Eq. (1) over this gas step (after the flow's SIMPLE step of the same step).
    const GasEnergyReport& step(const GasPart& gas, double dt_gas);
    // eps^n for the next step (feed and withdrawal changed the flow's eps^n).
    void remember_voidage(std::span<const double> voidage);

    // T_g per cell of the gas that moves (GasPart::cell_count()), K.
    std::span<const double> temperature() const { return temperature_; }
    // T_g on the x-y grid: temperature() with the depth-averaged gas; with the 3-D gas each column's mean
    // weighted by the gas volume, sum eps T / sum eps (the pictures and profiles read this). Not on the step's
    // path (a scratch of its own, refreshed per call).
    std::span<const double> depth_averaged_temperature(const GasPart& gas) const;
    // The flux-weighted temperature of the gas leaving through the top (gas/gas_energy.hpp), K.
    double outlet_temperature(const GasPart& gas) const;
    const GasEnergyReport& last_report() const { return report_; }
    // W from the gas to each wall over the last energy interval (left, right, plate, top, front, back)
    const std::array<double, 6>& wall_rates() const { return wall_rate_; }
    // A gas temperature outside (0, kMaxTemperature]: which cell, where and when; empty when healthy.
    std::string health_problem(const GasPart& gas, double time, std::int64_t step) const;

    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    double inlet_temperature_ = 0;   // T_g,i, K
    double wall_coefficient_ = 0;    // heat.gas_wall_coefficient, W/m^2/K
    double depth_ = 0;               // m, the slab's depth (the 2-D bed's one cell)
    int every_gas_steps_ = 1;
    std::unique_ptr<GasEnergySolver> solver_;      // the depth-averaged gas's, or
    std::unique_ptr<GasEnergySolver3d> solver_3d_;  // the 3-D gas's
    mutable std::vector<double> column_average_;    // depth_averaged_temperature's
    GasEnergyReport report_;
    std::vector<double> temperature_, exchange_a_, cell_heat_b_;  // per cell
    std::vector<double> exchange_b_zero_;  // Eq. (1)'s implicit source part B: zero (the heat is explicit)
    std::array<double, 6> wall_rate_{};
};

}  // namespace hotbed
