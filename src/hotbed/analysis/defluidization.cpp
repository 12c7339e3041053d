#include "hotbed/analysis/defluidization.hpp"

#include <cmath>

#include "hotbed/core/state_io.hpp"

namespace hotbed {

namespace {
// The start of the current run of rows that meet a criterion (NaN when the row does not), and whether the
// run has lasted the duration (1e-9 s: rows land on multiples of the step).
bool lasted(double& since, bool holds, double t, double duration) {
    if (!holds) since = std::numeric_limits<double>::quiet_NaN();
    else if (std::isnan(since)) since = t;
    return holds && t - since >= duration - 1e-9;
}
}  // namespace

const DefluidizationState& DefluidizationWatch::update(double t, double pressure_drop, double buoyant_weight,
                                                      bool spanning) {
    const bool below = buoyant_weight > 0 && pressure_drop < c_.fraction * buoyant_weight;
    const bool by_pressure = lasted(s_.below_since, below, t, c_.duration);
    const bool by_lump = lasted(s_.spanning_since, spanning, t, c_.duration);
    s_.now = by_pressure || by_lump;
    if (s_.now && std::isnan(s_.first_time)) {
        s_.first_time = t;
        s_.first_cause = by_pressure && by_lump ? "pressure drop and spanning agglomerate"
                         : by_pressure         ? "pressure drop"
                                               : "spanning agglomerate";
    }
    return s_;
}

void DefluidizationWatch::save_state(StateWriter& w) const {
    w.tag("DEFL");
    w.boolean(s_.now);
    w.f64(s_.first_time);
    w.text(s_.first_cause);
    w.f64(s_.below_since);
    w.f64(s_.spanning_since);
}

void DefluidizationWatch::load_state(StateReader& r) {
    r.expect_tag("DEFL");
    s_.now = r.boolean();
    s_.first_time = r.f64();
    s_.first_cause = r.text();
    s_.below_since = r.f64();
    s_.spanning_since = r.f64();
}

}  // namespace hotbed
