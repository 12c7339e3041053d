#pragma once
// The translators from the case to the DEM's parts (contact law, sintering, contact heat) (with setup/case_checks.hpp, the checks, and
// setup/time_step.hpp, Eq. 8): the layer above dem/, coupling/ and gas/, so that those take the numbers
// they need and include nothing of the case's keys' meaning beyond core/case.hpp.
#include "hotbed/core/case.hpp"
#include "hotbed/dem/contact_heat.hpp"
#include "hotbed/dem/contact_model.hpp"
#include "hotbed/dem/sintering.hpp"

namespace hotbed {

// The case's contact model (dem/contact_model.hpp); throws hotbed::Error for a part without its coefficients.
ContactModel contact_model_for(const Case& c);
// The [sintering] keys as the DEM takes them.
SinteringModel sintering_model_for(const Case& c);
// The case's heat part (throws hotbed::Error naming a key for inconsistent input); inlet_temperature is the
// default of the wall and coolant temperatures.
ContactHeatSettings contact_heat_for(const Case& c, const ContactModel& model);
// Whether the case asks for any heat through contacts or walls (otherwise nothing is built).
bool case_has_contact_heat(const Case& c);

}  // namespace hotbed
