#include "hotbed/dem/contact_heat.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hotbed/core/case.hpp"
#include "hotbed/core/derived.hpp"
#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"

namespace hotbed {

double gas_lens_pair_conductance(double radius, double distance, double k_gas, double lens_thickness,
                                 double min_gap) {
    const double r = radius, d = distance, lens = (1.0 + lens_thickness) * r;
    if (!(d < 2.0 * lens)) return 0.0;
    const double r_out = std::sqrt(std::min(r * r, lens * lens - 0.25 * d * d));
    const double r_in = d < 2.0 * r ? std::sqrt(r * r - 0.25 * d * d) : 0.0;  // the overlap circle
    const double u_s = 0.5 * (d - min_gap);  // where the gap is min_gap
    const double r_s = u_s < r ? std::sqrt(r * r - u_s * u_s) : 0.0;
    double h = 0.0;
    if (r_s > r_in) h += kPi * k_gas * (std::min(r_s, r_out) * std::min(r_s, r_out) - r_in * r_in) / min_gap;
    const double r_lo = std::max(r_in, r_s);
    if (r_out > r_lo) {
        const double u_lo = std::sqrt(r * r - r_lo * r_lo), u_out = std::sqrt(r * r - r_out * r_out);
        h += 2.0 * kPi * k_gas * (0.5 * (u_out - u_lo) + 0.25 * d * std::log((d - 2.0 * u_out) / (d - 2.0 * u_lo)));
    }
    return h;
}

double gas_lens_wall_conductance(double radius, double height, double k_gas, double lens_thickness, double min_gap) {
    const double r = radius, hc = height, lens = (1.0 + lens_thickness) * r;
    if (!(hc < lens)) return 0.0;
    const double r_out = std::sqrt(std::min(r * r, lens * lens - hc * hc));
    const double r_in = hc < r ? std::sqrt(r * r - hc * hc) : 0.0;
    const double u_s = hc - min_gap;
    const double r_s = u_s < r ? std::sqrt(r * r - std::max(u_s, 0.0) * std::max(u_s, 0.0)) : 0.0;
    double h = 0.0;
    if (r_s > r_in) h += kPi * k_gas * (std::min(r_s, r_out) * std::min(r_s, r_out) - r_in * r_in) / min_gap;
    const double r_lo = std::max(r_in, r_s);
    if (r_out > r_lo) {
        const double u_lo = std::sqrt(r * r - r_lo * r_lo), u_out = std::sqrt(r * r - r_out * r_out);
        h += 2.0 * kPi * k_gas * ((u_out - u_lo) + hc * std::log((hc - u_out) / (hc - u_lo)));
    }
    return h;
}

ContactHeat::ContactHeat(const ContactHeatSettings& settings, int threads) : s_(settings), threads_(threads) {
    for (int w = 0; w < kHeatWalls; ++w) surface_t_[std::size_t(w)] = s_.walls[std::size_t(w)].temperature;
}

bool ContactHeat::walls_exchange() const {
    return std::any_of(s_.walls.begin(), s_.walls.end(), [](const WallHeat& w) { return w.kind != WallHeatKind::adiabatic; });
}

double ContactHeat::heat_to_walls_rate() const {
    double total = 0;
    for (const double q : wall_rate_) total += q;
    return total;
}

void ContactHeat::set_gas_convection(int wall, double h_area, double h_area_t) {
    gas_ha_[std::size_t(wall)] = h_area;
    gas_hat_[std::size_t(wall)] = h_area_t;
}

void ContactHeat::keep_list(const DemSolver& dem) {
    old_row_.assign(dem.pair_row_starts().begin(), dem.pair_row_starts().end());
    old_partner_.assign(dem.pair_partners().begin(), dem.pair_partners().end());
    seen_rebuilds_ = dem.rebuild_count();
}

// After a rebuild: the time in touch of every pair and wall contact follows its particles through the
// permutation (pair (i, j) was pair (order[i], order[j]), in the row of the smaller old index), as the
// DEM carries its spring history. More than one rebuild since the last call: the history starts afresh.
void ContactHeat::carry_history(const Particles& p, const DemSolver& dem) {
    const std::size_t n = p.size(), pairs = dem.pair_partners().size();
    const bool carry = seen_rebuilds_ >= 0 && dem.rebuild_count() == seen_rebuilds_ + 1 && old_row_.size() == n + 1 &&
                       wall_age_.size() == n * kHeatWalls;
    scratch_.assign(pairs, 0.0);
    if (carry) {
        const auto order = dem.last_order();
        const auto row = dem.pair_row_starts();
        const auto partner = dem.pair_partners();
#pragma omp parallel for schedule(static) num_threads(threads_)
        for (std::size_t i = 0; i < n; ++i)
            for (std::int32_t m = row[i]; m < row[i + 1]; ++m) {
                std::int32_t a = order[i], b = order[std::size_t(partner[std::size_t(m)])];
                if (a > b) std::swap(a, b);
                for (std::int32_t q = old_row_[std::size_t(a)]; q < old_row_[std::size_t(a) + 1]; ++q)
                    if (old_partner_[std::size_t(q)] == b) {
                        scratch_[std::size_t(m)] = pair_age_[std::size_t(q)];
                        break;
                    }
            }
        std::vector<double> walls(n * kHeatWalls);
        for (std::size_t i = 0; i < n; ++i)
            for (int w = 0; w < kHeatWalls; ++w)
                walls[i * kHeatWalls + std::size_t(w)] = wall_age_[std::size_t(order[i]) * kHeatWalls + std::size_t(w)];
        wall_age_.swap(walls);
    } else {
        wall_age_.assign(n * kHeatWalls, 0.0);
    }
    pair_age_.swap(scratch_);
    pair_q_.assign(pairs, 0.0);
    pair_h_.assign(pairs, 0.0);
    keep_list(dem);
}

void ContactHeat::step(Particles& p, const DemSolver& dem, double dt) {
    const std::size_t n = p.size();
    const bool contacts = s_.conduction || s_.gas_lens;
    if (!contacts) {  // walls with gas convection only: their surfaces
        for (int w = 0; w < kHeatWalls; ++w) {
            const WallHeat& wall = s_.walls[std::size_t(w)];
            if (wall.kind != WallHeatKind::cooled) continue;
            const double ua = wall.coolant_coefficient * wall.area;
            surface_t_[std::size_t(w)] = (gas_hat_[std::size_t(w)] + ua * wall.temperature) / (gas_ha_[std::size_t(w)] + ua);
        }
        return;
    }
    if (dem.rebuild_count() != seen_rebuilds_ || pair_age_.size() != dem.pair_partners().size()) carry_history(p, dem);
    heat_flow_.resize(n);
    const bool slab = p.dimension == 3;
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* z = slab ? p.z.data() : nullptr;
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* vz = slab ? p.vz.data() : nullptr;
    const double* rad = p.radius.data();
    const double* mass = p.mass.data();
    double* temp = p.temperature.data();
    const std::int32_t* row = dem.pair_row_starts().data();
    const std::int32_t* partner = dem.pair_partners().data();
    const std::int32_t* col = dem.partner_pair_starts().data();
    const std::int32_t* col_pair = dem.partner_pairs().data();
    const double kp = s_.particle_conductivity, kw = s_.wall_conductivity, kg = s_.gas_conductivity;
    const double h_pp_factor = contact_conductance(1.0, kp, kp), h_pw_factor = contact_conductance(1.0, kp, kw);
    const bool fixed_radius = s_.contact_radius.has_value();
    const double radius_fixed = fixed_radius ? *s_.contact_radius : 0.0;
    const bool conduction = s_.conduction, lens = s_.gas_lens;
    double* age = pair_age_.data();
    double* q = pair_q_.data();
    double* hp = pair_h_.data();

    constexpr std::size_t chunk = 1024;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    constexpr int kSums = 3;  // heat out, sum H, sum H T
    partials_.resize(chunks * kHeatWalls * kSums);
    const double width = dem.box().width, height = dem.box().height, depth = dem.box().depth;
    std::array<bool, kHeatWalls> conducting{};
    bool any_wall = false;
    for (int w = 0; w < kHeatWalls; ++w) {
        const bool on = s_.walls[std::size_t(w)].kind != WallHeatKind::adiabatic && w != kWallTop &&
                        (slab || w < kWallFront);
        conducting[std::size_t(w)] = on;
        any_wall = any_wall || on;
    }
    if (wall_age_.size() != n * kHeatWalls) wall_age_.assign(n * kHeatWalls, 0.0);
    double* wall_age = wall_age_.data();
    const std::array<double, kHeatWalls> ts = surface_t_;
    const double cp = s_.specific_heat;
    // One parallel region, two passes (the barrier between them: pass 2 reads every pair's flow).
#pragma omp parallel num_threads(threads_)
    {
    // Pass 1: every pair of the half list once.
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            for (std::int32_t m = row[i]; m < row[i + 1]; ++m) {
                const std::size_t j = std::size_t(partner[m]);
                const double dx = x[j] - x[i], dy = y[j] - y[i], dz = slab ? z[j] - z[i] : 0.0;
                const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
                const double overlap = rad[i] + rad[j] - d;
                double h = 0.0;
                if (conduction && overlap > 0.0) {
                    double a = radius_fixed;
                    if (!fixed_radius) {
                        const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = slab ? vz[i] - vz[j] : 0.0;
                        const double v_n = (dvx * dx + dvy * dy + dvz * dz) / d;
                        a = corrected_contact_radius(s_.pair, overlap, v_n, effective(mass[i], mass[j]),
                                                     effective(rad[i], rad[j]), age[m]);
                    }
                    h += h_pp_factor * a;
                    age[m] += dt;
                } else {
                    age[m] = 0.0;
                }
                if (lens)
                    h += gas_lens_pair_conductance(2.0 * effective(rad[i], rad[j]), d, kg, s_.lens_thickness, s_.min_gap);
                hp[m] = h;
                q[m] = h * (temp[j] - temp[i]);
            }

    // Pass 2: each particle its pairs in a fixed order, its walls, then its temperature. Per-wall sums in
    // fixed chunks, added in chunk order.
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c) {
        double* part = partials_.data() + c * kHeatWalls * kSums;
        std::fill(part, part + kHeatWalls * kSums, 0.0);
        const std::size_t end = std::min(n, (c + 1) * chunk);
        for (std::size_t i = c * chunk; i < end; ++i) {
            double flow = 0.0;
            for (std::int32_t m = row[i]; m < row[i + 1]; ++m) flow += q[m];
            for (std::int32_t k = col[i]; k < col[i + 1]; ++k) flow -= q[col_pair[k]];
            if (any_wall) {
                const double ri = rad[i];
                // the distance from the centre to each wall and the particle's speed towards it
                const double gap[kHeatWalls] = {x[i], width - x[i], y[i], height - y[i], slab ? z[i] : 0.0,
                                                slab ? depth - z[i] : 0.0};
                const double toward[kHeatWalls] = {-vx[i], vx[i], -vy[i], vy[i], slab ? -vz[i] : 0.0,
                                                   slab ? vz[i] : 0.0};
                for (int w = 0; w < kHeatWalls; ++w) {
                    if (!conducting[std::size_t(w)]) continue;
                    double& a_w = wall_age[i * kHeatWalls + std::size_t(w)];
                    const double overlap = ri - gap[w];
                    double h = 0.0;
                    if (conduction && overlap > 0.0) {
                        const double a = fixed_radius ? radius_fixed
                                                      : corrected_contact_radius(s_.wall, overlap, toward[w], mass[i], ri, a_w);
                        h += h_pw_factor * a;
                        a_w += dt;
                    } else {
                        a_w = 0.0;
                    }
                    if (lens) h += gas_lens_wall_conductance(ri, gap[w], kg, s_.lens_thickness, s_.min_gap);
                    if (h == 0.0) continue;
                    const double into = h * (ts[std::size_t(w)] - temp[i]);
                    flow += into;
                    part[w * kSums] -= into;
                    part[w * kSums + 1] += h;
                    part[w * kSums + 2] += h * temp[i];
                }
            }
            heat_flow_[i] = flow;
            temp[i] += flow * dt / (mass[i] * cp);
        }
    }
    }  // omp parallel
    for (int w = 0; w < kHeatWalls; ++w) {
        double out = 0, sum_h = 0, sum_ht = 0;
        for (std::size_t c = 0; c < chunks; ++c) {
            const double* part = partials_.data() + c * kHeatWalls * kSums + w * kSums;
            out += part[0];
            sum_h += part[1];
            sum_ht += part[2];
        }
        const std::size_t k = std::size_t(w);
        wall_rate_[k] = out;
        particle_h_[k] = sum_h;
        particle_ht_[k] = sum_ht;
        // A cooled wall's surface for the next step: what the bed gives it equals what it gives the coolant.
        const WallHeat& wall = s_.walls[k];
        if (wall.kind == WallHeatKind::cooled) {
            const double ua = wall.coolant_coefficient * wall.area;
            surface_t_[k] = (sum_ht + gas_hat_[k] + ua * wall.temperature) / (sum_h + gas_ha_[k] + ua);
        }
    }
}

void ContactHeat::save_state(StateWriter& w) const {
    w.tag("HEAT");
    w.vec(pair_age_);
    w.vec(wall_age_);
    for (const auto* a : {&surface_t_, &gas_ha_, &gas_hat_, &wall_rate_})
        for (const double v : *a) w.f64(v);
}

void ContactHeat::load_state(StateReader& r, const DemSolver& dem, std::size_t particles) {
    r.expect_tag("HEAT");
    r.vec_exact(pair_age_, dem.pair_partners().size(), "the contact heat's pair history");
    r.vec_exact(wall_age_, particles * kHeatWalls, "the contact heat's wall history");
    for (auto* a : {&surface_t_, &gas_ha_, &gas_hat_, &wall_rate_})
        for (double& v : *a) v = r.f64();
    pair_q_.assign(pair_age_.size(), 0.0);
    pair_h_.assign(pair_age_.size(), 0.0);
    keep_list(dem);  // the list was restored as it was built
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
