#include "hotbed/dem/population.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/random.hpp"

namespace hotbed {
namespace {
constexpr std::uint64_t kPopulationStream = 0x706f70756c617465ull;  // apart from the sizes' and the jitter's
double sphere_volume_of_diameter(double d) { return kPi * d * d * d / 6.0; }
}  // namespace

PopulationLaw population_law(const Case& c) {
    PopulationLaw law;
    law.growth = GrowthLaw{c.growth.catalyst_density, c.growth.polymer_density, c.growth.deactivation_rate,
                           c.growth.time_scale};
    law.rate_factor = arrhenius_rate_factor(c.reaction.rate_constant, c.reaction.activation_energy,
                                            c.particles.initial_temperature, c.gas.pressure);
    const PopulationSpec& s = c.population;
    law.grain_diameter = s.grain_diameter;
    law.grain_gsd = s.grain_gsd;
    law.cstr = s.residence == "cstr";
    law.residence_time = s.residence_time;
    law.min_diameter = s.min_diameter;
    return law;
}

double population_polymer(const PopulationLaw& law, double catalyst_mass, double age) {
    // k w_c (1 - exp(-k_d a)) / k_d = k w_c a phi(k_d a) (chem/growth.hpp's phi: exact for k_d -> 0)
    return law.rate_factor * catalyst_mass * age * decay_average(law.growth.deactivation_rate * age);
}

double population_diameter(const PopulationLaw& law, double grain_diameter, double age) {
    const double w_c = law.growth.catalyst_density * sphere_volume_of_diameter(grain_diameter);
    return 2.0 * radius_of_volume(grown_volume(law.growth, w_c, population_polymer(law, w_c, age)));
}

double population_age_at(const PopulationLaw& law, double grain_diameter, double diameter) {
    if (diameter <= grain_diameter) return 0.0;
    const double v_c = sphere_volume_of_diameter(grain_diameter), w_c = law.growth.catalyst_density * v_c;
    const double polymer = law.growth.polymer_density * (sphere_volume_of_diameter(diameter) - v_c);
    const double x = polymer / (law.rate_factor * w_c);  // (1 - exp(-k_d a)) / k_d, s
    const double k_d = law.growth.deactivation_rate;
    if (!(k_d > 0)) return x;
    if (k_d * x >= 1.0) return std::numeric_limits<double>::infinity();
    return -std::log1p(-k_d * x) / k_d;
}

PopulationFeed population_feed(const PopulationLaw& law, const PopulationSample& s) {
    PopulationFeed f;
    double catalyst = 0, mass = 0;
    for (std::size_t k = 0; k < s.age.size(); ++k) {
        catalyst += s.catalyst_mass[k];
        mass += s.catalyst_mass[k] + s.polymer_mass[k];
    }
    f.bed_mass = mass;
    f.particles_per_second = double(s.drawn) / law.residence_time;
    // the catalyst of every draw, kept and cut: the kept catalyst over the fraction kept
    f.catalyst_per_second = s.catalyst_cut_fraction < 1.0 ? catalyst / (1.0 - s.catalyst_cut_fraction) / law.residence_time : 0.0;
    return f;
}

PopulationSample draw_population(const PopulationLaw& law, int n, std::uint64_t seed) {
    PopulationSample s;
    const std::size_t count = std::size_t(std::max(0, n));
    for (auto* v : {&s.diameter, &s.catalyst_mass, &s.polymer_mass, &s.age}) v->reserve(count);
    Random rng(seed ^ kPopulationStream);
    const double log_gsd = std::log(law.grain_gsd), k_d = law.growth.deactivation_rate;
    double catalyst = 0, catalyst_cut = 0, heat = 0, heat_cut = 0;
    // equal grains that never reach the cut (with deactivation growth stops at k w_c / k_d): refused at once
    const double largest = population_diameter(law, law.grain_diameter, law.cstr ? 1e300 : law.residence_time);
    const std::int64_t limit = 100 * std::int64_t(count) + 10000;
    while (s.diameter.size() < count) {
        if (++s.drawn > limit || (log_gsd == 0 && !(largest >= law.min_diameter)))
            throw Error(fmt::format("population.min_diameter = {} m keeps fewer than one particle in 100 of the "
                                    "population (grains of {} m, gsd {}, residence time {} s, the largest a grain "
                                    "reaches {:.4g} m): lower it",
                                    law.min_diameter, law.grain_diameter, law.grain_gsd, law.residence_time,
                                    largest));
        double grain = law.grain_diameter;
        if (log_gsd > 0) {  // Box-Muller: a standard normal from two uniforms
            const double u = 1.0 - rng.uniform(), v = rng.uniform();
            grain *= std::exp(log_gsd * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v));
        }
        const double age = law.cstr ? -law.residence_time * std::log(1.0 - rng.uniform()) : law.residence_time;
        const double w_c = law.growth.catalyst_density * sphere_volume_of_diameter(grain);
        const double polymer = population_polymer(law, w_c, age);
        const double d = 2.0 * radius_of_volume(grown_volume(law.growth, w_c, polymer));
        const double h = w_c * catalyst_activity(k_d, age);
        catalyst += w_c;
        heat += h;
        if (d < law.min_diameter) {
            catalyst_cut += w_c;
            heat_cut += h;
            continue;
        }
        s.diameter.push_back(d);
        s.catalyst_mass.push_back(w_c);
        s.polymer_mass.push_back(polymer);
        s.age.push_back(age);
    }
    s.catalyst_cut_fraction = catalyst > 0 ? catalyst_cut / catalyst : 0.0;
    s.heat_cut_fraction = heat > 0 ? heat_cut / heat : 0.0;
    return s;
}

}  // namespace hotbed
