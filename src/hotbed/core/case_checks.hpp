#pragma once
// Physical feasibility of a Case, checked before any run: impossible physics is refused (hotbed::Error),
// doubtful choices are returned as warnings.
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"

namespace hotbed {

// A temperature above this (K) is no polymer bed's: the case's temperatures must stay below it, and a run
// that reaches it (or 0 K) has blown up (Simulation::health_problem stops it before the row is written).
inline constexpr double kMaxTemperature = 1.0e4;

// Throws hotbed::Error naming the case file and the parameters involved; returns warnings.
std::vector<std::string> check_case_physics(const Case& c);

}  // namespace hotbed
