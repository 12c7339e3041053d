#pragma once
// What every SIMPLE step does before and after its iterations, in 2-D (gas/simple_solver.cpp) and 3-D
// (gas/simple_solver_3d.cpp) alike: the flow scale of the relative continuity residual, the warm start of
// the pressure, and the closing of the step's gas volume balance (Eq. A.1 summed over the grid).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <span>
#include <string>

#include "hotbed/core/error.hpp"

namespace hotbed {

// Q_in = sum of the inlet's superficial velocities times a bottom face's area, the accumulation
// sum V (eps^{n+1} - eps^n) / dt, and Q_ref = max(|Q_in| + sum |V (eps^{n+1} - eps^n) / dt|, floor) (m^3/s).
struct GasFlowScale {
    double q_in = 0, accumulation = 0, q_ref = 0;
};

// v_dt = V_cell / dt; floor: the smallest Q_ref (m^3/s). Throws naming `who` where beta is negative or not a
// number.
inline GasFlowScale gas_flow_scale(std::span<const double> inlet, double face_area, std::span<const double> voidage,
                                   std::span<const double> voidage_old, double v_dt, std::span<const double> beta,
                                   double floor, const char* who) {
    GasFlowScale s;
    double acc_abs = 0.0;
    for (const double u : inlet) s.q_in += u * face_area;
    for (std::size_t c = 0; c < voidage.size(); ++c) {
        const double d = v_dt * (voidage[c] - voidage_old[c]);
        s.accumulation += d;
        acc_abs += std::abs(d);
        if (!(beta[c] >= 0.0)) throw Error(std::string(who) + ": beta_cell must be >= 0 and finite");
    }
    s.q_ref = std::max(std::abs(s.q_in) + acc_abs, floor);
    return s;
}

// The warm start p*: the last pressure, extrapolated linearly in time (p + dt / dt_last (p - p_previous))
// when `extrapolate`; p_previous takes the pressure before it.
inline void warm_start_pressure(std::span<double> pressure, std::span<double> p_previous, bool extrapolate, double dt,
                                double dt_last) {
    if (extrapolate) {
        const double ratio = dt / dt_last;
        for (std::size_t c = 0; c < pressure.size(); ++c) {
            const double pn = pressure[c];
            pressure[c] = pn + ratio * (pn - p_previous[c]);
            p_previous[c] = pn;
        }
    } else {
        std::copy(pressure.begin(), pressure.end(), p_previous.begin());
    }
}

// After the iterations: throws naming `who` when the residual, the pressure or the outflow is not finite (an
// unstable step), else writes the step's gas volume balance into the report (its mass_in, mass_out,
// mass_accumulation, relative_mass_imbalance: (in - out - accumulation) / in, or / Q_ref without inflow).
template <class Report>
void close_gas_balance(Report& rep, const GasFlowScale& s, double q_out, double residual,
                       std::span<const double> pressure, double dt, const char* who) {
    double p_sum = 0.0;
    for (const double p : pressure) p_sum += p;
    if (!std::isfinite(residual) || !std::isfinite(p_sum) || !std::isfinite(q_out))
        throw Error(std::string(who) + ": the gas solution is not finite (unstable step, dt = " + std::to_string(dt) +
                    " s)");
    rep.mass_in = s.q_in;
    rep.mass_out = q_out;
    rep.mass_accumulation = s.accumulation;
    rep.relative_mass_imbalance = (s.q_in - q_out - s.accumulation) / (s.q_in > 0.0 ? s.q_in : s.q_ref);
}

}  // namespace hotbed
