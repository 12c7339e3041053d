#pragma once
// The particle population of a continuous reactor as the initial bed (issue 13; docs/growth.md), with the
// placement of the DEM (particle_diameters() draws it; the growth law is the pure chem/growth.hpp). A
// well-mixed reactor fed with catalyst grains holds particles of every age: with a residence-time
// distribution E(a) (a CSTR: E(a) = exp(-a / tau) / tau; or one fixed age) and the growth law of
// chem/growth.hpp at the bed's temperature (rate factor k held, activity exp(-k_d a)), a grain of w_c kg
// aged a holds
//
//   m_pol(a) = k w_c (1 - exp(-k_d a)) / k_d   (k w_c a for k_d = 0),
//
// so that each particle's age, size, polymer and remaining activity follow from one draw of (grain, age),
// consistently. The smallest particles set the DEM's time step (a 50 um grain collides ~90 times faster than
// a 1 mm particle): the population is cut at a minimum diameter (the draws below it are drawn again), and
// the catalyst and heat release (proportional to w_c exp(-k_d a) at one temperature) that the cut leaves out
// are reported. For equal grains in a CSTR the cut is an age a_min, d(a_min) = d_min, and
//
//   catalyst left out = 1 - exp(-a_min / tau),   heat left out = 1 - exp(-(1 / tau + k_d) a_min),
//
// and the kept ages are a_min + an exponential of mean tau (memoryless).
#include <cstdint>
#include <vector>

#include "hotbed/chem/growth.hpp"
#include "hotbed/core/case.hpp"

namespace hotbed {

struct PopulationLaw {
    GrowthLaw growth;                 // densities and k_d
    double rate_factor = 0;           // k = k_p0 exp(-E / (R T)) p_r, kg polymer / s / kg catalyst at full activity
    double grain_diameter = 50e-6;    // m, the median catalyst grain
    double grain_gsd = 1.0;           // geometric standard deviation of the grains (lognormal; 1 = all equal)
    bool cstr = true;                 // residence times exponential of mean tau; false: every particle aged tau
    double residence_time = 3600.0;   // tau, s
    double min_diameter = 0.0;        // m, the cut
};

struct PopulationSample {
    std::vector<double> diameter, catalyst_mass, polymer_mass, age;  // per particle (id order)
    double catalyst_cut_fraction = 0;  // of the drawn catalyst, the part below the cut
    double heat_cut_fraction = 0;      // of the drawn heat release (w_c exp(-k_d a)), the part below the cut
    std::int64_t drawn = 0;            // draws made (kept + cut)
};

// The case's population ([population], the growth law's densities and k_d, the rate factor of Eq. (5) at
// particles.initial_temperature).
PopulationLaw population_law(const Case& c);

// Polymer (kg) a grain of w_c kg holds at age a (s).
double population_polymer(const PopulationLaw& law, double catalyst_mass, double age);
// The diameter (m) of a grain of diameter d_c (m) at age a (s).
double population_diameter(const PopulationLaw& law, double grain_diameter, double age);
// The age (s) at which a grain of diameter d_c reaches diameter d (0 when d <= d_c; infinity when it never
// does: with deactivation a grain's growth stops at k w_c / k_d of polymer).
double population_age_at(const PopulationLaw& law, double grain_diameter, double diameter);

// The catalyst feed and the bed mass that belong together (a reactor at steady state): the reactor fed F
// grains per second holds F tau particles (any residence-time distribution of mean tau; the draws, kept and
// cut, are a sample of them), so the bed of the kept n particles, out of `drawn` draws, is held by
//
//   F = drawn / tau  (particles per second),   catalyst F <w_c> (kg/s, <w_c> over all draws),
//   bed mass M = sum over the kept particles of w_c + m_pol(a)  (kg).
//
// For equal grains in a CSTR cut at the age a_min (tests/verification/population_test.cpp), drawn = n
// exp(a_min / tau) on average and the kept mean polymer is k w_c / k_d (1 - exp(-k_d a_min) / (1 + k_d tau))
// (k w_c (a_min + tau) for k_d = 0), so that M = F tau exp(-a_min / tau) (w_c + that mean).
struct PopulationFeed {
    double particles_per_second = 0;  // F, the grains fed per second
    double catalyst_per_second = 0;   // kg/s of catalyst
    double bed_mass = 0;              // kg, catalyst + polymer of the kept particles
};
PopulationFeed population_feed(const PopulationLaw& law, const PopulationSample& s);

// n particles of the population, reproducibly for the seed. Throws hotbed::Error when the cut leaves
// (almost) nothing: a minimum diameter that no particle, or fewer than one draw in 100, reaches.
PopulationSample draw_population(const PopulationLaw& law, int n, std::uint64_t seed);

}  // namespace hotbed
