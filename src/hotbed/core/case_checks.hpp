#pragma once
// Physical feasibility of a Case, checked before any run: impossible physics is refused (hotbed::Error),
// doubtful choices are returned as warnings.
#include <string>
#include <vector>

#include "hotbed/core/case.hpp"

namespace hotbed {

// Throws hotbed::Error naming the case file and the parameters involved; returns warnings.
std::vector<std::string> check_case_physics(const Case& c);

}  // namespace hotbed
