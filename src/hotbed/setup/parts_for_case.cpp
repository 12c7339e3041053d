#include "hotbed/setup/parts_for_case.hpp"

#include <fmt/format.h>

#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/setup/case_checks.hpp"

namespace hotbed {

ContactModel contact_model_for(const Case& c) {
    const ParticleSpec& p = c.particles;
    const ContactSpec& k = c.contact;
    check_contact_law(c);  // the chosen law's required keys (check_case_physics does the same first)
    ContactModel model;
    model.normal = k.normal;
    // the chosen law's stiffness and damping (the walls: its WallLaw, of the particles' material)
    with_normal_law(k.normal, [&]<class Law>() {
        using Wall = typename Law::WallLaw;
        Law::set_stiffness(c, model.pair);
        Wall::set_stiffness(c, model.wall);
        model.pair.damping = Law::damping(p.restitution);
        model.wall.damping = Wall::damping(p.wall_restitution);
        model.front_back.damping = Wall::damping(p.front_back_restitution);
    });
    model.pair.friction = p.friction;
    model.wall.friction = p.wall_friction;
    model.pair.rolling_friction = k.rolling_friction;
    model.wall.rolling_friction = k.wall_rolling_friction;
    // the front and back walls of a slab: the walls' part with their own restitution and friction
    const double front_back_damping = model.front_back.damping;
    model.front_back = model.wall;
    model.front_back.damping = front_back_damping;
    model.front_back.friction = p.front_back_friction;
    model.rolling = k.rolling_friction > 0 || k.wall_rolling_friction > 0;
    return model;
}

SinteringModel sintering_model_for(const Case& c) {
    const SinteringSpec& s = c.sintering;
    SinteringModel m;
    m.reference_viscosity = s.reference_viscosity;
    m.reference_temperature = s.reference_temperature;
    m.activation_energy = s.activation_energy;
    m.softening_temperature = c.reaction.softening_temperature;
    m.surface_tension = s.surface_tension;
    m.bridge_strength = s.bridge_strength;
    m.bridge_length = s.bridge_length * largest_diameter(c);
    m.neck_cap = s.neck_cap;
    // Necks grow in contacts that last longer than the run's longest binary collision, of the two largest
    // particles (the soft spring's: a real collision is far shorter, and grows no neck to speak of).
    const double m_eff = 0.5 * sphere_mass(largest_diameter(c), c.particles.density);
    const double r_eff = 0.25 * largest_diameter(c);
    m.enduring_time = with_normal_law(c.contact.normal, [&]<class Law>() { return Law::contact_time(c, m_eff, r_eff); });
    return m;
}

namespace {
WallHeatKind wall_kind(const std::string& s) {
    return s == "fixed" ? WallHeatKind::fixed : s == "cooled" ? WallHeatKind::cooled : WallHeatKind::adiabatic;
}
}  // namespace

bool case_has_contact_heat(const Case& c) {
    const HeatSpec& h = c.heat;
    auto kind = [&](const std::string& own) { return own.empty() ? h.walls : own; };
    return h.contact_conduction || h.gas_lens || kind(h.side_walls) != "adiabatic" || kind(h.plate) != "adiabatic" ||
           kind(h.front_back) != "adiabatic";
}

ContactHeatSettings contact_heat_for(const Case& c, const ContactModel& model) {
    const HeatSpec& h = c.heat;
    ContactHeatSettings s;
    s.conduction = h.contact_conduction;
    s.gas_lens = h.gas_lens;
    s.particle_conductivity = h.conductivity;
    s.wall_conductivity = h.wall_conductivity;
    s.gas_conductivity = c.gas.thermal_conductivity;
    s.contact_radius = h.contact_radius;
    s.lens_thickness = h.lens_thickness;
    s.min_gap = h.min_gap;
    s.specific_heat = c.particles.specific_heat;
    s.pair = {model.normal, model.pair.stiffness,
              effective_modulus(h.youngs_modulus, h.poisson_ratio, h.youngs_modulus, h.poisson_ratio)};
    s.wall = {model.normal, model.wall.stiffness,
              effective_modulus(h.youngs_modulus, h.poisson_ratio, h.wall_youngs_modulus, h.wall_poisson_ratio)};
    const double depth = slab_depth(c), w = c.bed.width, ht = c.bed.height;
    const double areas[kHeatWalls] = {ht * depth, ht * depth, w * depth, w * depth, w * ht, w * ht};
    const std::string* kinds[kHeatWalls] = {&h.side_walls, &h.side_walls, &h.plate, nullptr, &h.front_back,
                                            &h.front_back};
    for (int k = 0; k < kHeatWalls; ++k) {
        WallHeat& wall = s.walls[std::size_t(k)];
        if (kinds[k] == nullptr) continue;  // the top is the outlet: adiabatic
        wall.kind = wall_kind(kinds[k]->empty() ? h.walls : *kinds[k]);
        wall.area = areas[k];
        wall.coolant_coefficient = h.coolant_coefficient.value_or(0.0);
        wall.temperature = wall.kind == WallHeatKind::cooled ? h.coolant_temperature.value_or(c.gas.inlet_temperature)
                                                             : h.wall_temperature.value_or(c.gas.inlet_temperature);
        if (wall.kind == WallHeatKind::cooled && !(wall.coolant_coefficient > 0))
            throw Error(fmt::format("{}: cooled walls need heat.coolant_coefficient (W/m^2/K), the heat transfer "
                                    "coefficient from the wall to its coolant",
                                    c.source));
    }
    return s;
}

}  // namespace hotbed
