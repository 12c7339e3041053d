#pragma once
// Defluidization (issue 15): a bed is flagged defluidized when its pressure drop stays below a fraction
// (90 %) of its buoyant weight per distributor area for a set time (the gas no longer carries it: it
// channels through a bed that has locked or sits on the plate), or when bonded agglomerates span the bed's
// width for that time (a lump bridging the walls, analysis/agglomerates.hpp; a chain that bridges them for
// a moment in a bubbling bed does not count). Observed once per time-series row: a criterion has held for
// the time when every row since the first that met it has met it.
#include <limits>
#include <string>

namespace hotbed {

class StateReader;
class StateWriter;

struct DefluidizationCriteria {
    double fraction = 0.9;  // of the buoyant weight
    double duration = 0.5;  // s the pressure drop must stay below it, or an agglomerate span the width
};

struct DefluidizationState {
    bool now = false;  // the last row was defluidized (either criterion)
    double first_time = std::numeric_limits<double>::quiet_NaN();  // s, when first flagged; NaN = never
    std::string first_cause;  // "pressure drop", "spanning agglomerate" (both: "pressure drop and spanning agglomerate")
    double below_since = std::numeric_limits<double>::quiet_NaN();  // s, the current run of rows below; NaN = above
    double spanning_since = std::numeric_limits<double>::quiet_NaN();  // s, the current run of rows spanned
};

class DefluidizationWatch {
public:
    explicit DefluidizationWatch(DefluidizationCriteria c) : c_(c) {}
    // One row at time t: the pressure drop and the buoyant weight per distributor area (Pa), and whether an
    // agglomerate spans the width now.
    const DefluidizationState& update(double t, double pressure_drop, double buoyant_weight, bool spanning);
    const DefluidizationState& state() const { return s_; }
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    DefluidizationCriteria c_;
    DefluidizationState s_;
};

}  // namespace hotbed
