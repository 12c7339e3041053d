#include "hotbed/gas/distributor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hotbed/core/error.hpp"
#include "hotbed/coupling/drag.hpp"

namespace hotbed {

double case_wen_yu_umf(const Case& c) {
    return wen_yu_minimum_fluidization_velocity(c.gas.density, c.particles.density, c.gas.viscosity,
                                                c.particles.diameter);
}

double mean_superficial_velocity(const Case& c) {
    const DistributorSpec& d = c.distributor;
    if (d.type == "none") return 0.0;
    if (d.type == "profile") {
        const bool umf = !d.profile_umf.empty();
        const std::vector<double>& v = umf ? d.profile_umf : d.profile;
        const double mean = v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
        return umf ? mean * case_wen_yu_umf(c) : mean;
    }
    return d.superficial_velocity_umf ? *d.superficial_velocity_umf * case_wen_yu_umf(c) : d.superficial_velocity;
}

namespace {

std::vector<double> default_hole_centres(int holes, const StaggeredGrid& grid) {
    std::vector<double> centres;
    const double pitch = grid.width() / holes;
    for (int k = 0; k < holes; ++k) {
        const double x = (k + 0.5) * pitch;
        const int cell = grid.column_of(x);
        centres.push_back((cell + 0.5) * grid.dx);
    }
    return centres;
}

}  // namespace

std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid) {
    const DistributorSpec& d = c.distributor;
    std::vector<double> u(grid.nx, 0.0);
    if (d.type == "none") return u;
    if (d.type == "porous") {
        std::fill(u.begin(), u.end(), mean_superficial_velocity(c));
        return u;
    }
    if (d.type == "profile") {
        const bool umf = !d.profile_umf.empty();
        const std::vector<double>& v = umf ? d.profile_umf : d.profile;
        if (int(v.size()) != grid.nx)
            throw Error(fmt::format("{}: distributor.profile{} has {} values, grid.nx is {}", c.source,
                                    umf ? "_umf" : "", v.size(), grid.nx));
        const double scale = umf ? case_wen_yu_umf(c) : 1.0;
        for (int i = 0; i < grid.nx; ++i) u[i] = v[i] * scale;
        return u;
    }
    if (d.type == "perforated") {
        const std::vector<double> centres =
            d.hole_positions.empty() ? default_hole_centres(d.holes, grid) : d.hole_positions;
        const double width = d.hole_width > 0 ? d.hole_width : grid.dx;
        const double total_flow = mean_superficial_velocity(c) * grid.width();  // m^2/s per unit depth
        const double hole_velocity = total_flow / (double(centres.size()) * width);
        for (double xc : centres) {
            const double lo = xc - 0.5 * width, hi = xc + 0.5 * width;
            if (lo < -1e-12 || hi > grid.width() + 1e-12)
                throw Error(fmt::format("{}: a distributor hole at x = {} m, {} m wide, reaches outside the bed "
                                        "[0, {}] m",
                                        c.source, xc, width, grid.width()));
            for (int i = 0; i < grid.nx; ++i) {
                const double overlap = std::min(hi, (i + 1) * grid.dx) - std::max(lo, i * grid.dx);
                // Overlaps of round-off size (a hole's edge on a cell face) open no cell.
                if (overlap > 1e-9 * grid.dx) u[i] += hole_velocity * overlap / grid.dx;
            }
        }
        return u;
    }
    throw Error(fmt::format("{}: unknown distributor.type '{}'", c.source, d.type));
}

std::string describe_distributor(const Case& c, const StaggeredGrid& grid) {
    const double umf = case_wen_yu_umf(c);
    const double mean = mean_superficial_velocity(c);
    std::string s = fmt::format("{}, mean superficial velocity {:.4g} m/s = {:.3g} u_mf (Wen-Yu u_mf {:.4g} m/s)",
                                c.distributor.type, mean, umf > 0 ? mean / umf : 0.0, umf);
    if (c.distributor.type == "perforated" || c.distributor.type == "profile") {
        const std::vector<double> u = inlet_superficial_velocities(c, grid);
        const double peak = *std::max_element(u.begin(), u.end());
        const auto open = std::count_if(u.begin(), u.end(), [](double v) { return v > 0; });
        s += fmt::format("; {} of {} bottom cells open, peak {:.4g} m/s = {:.3g} u_mf", open, grid.nx, peak,
                         umf > 0 ? peak / umf : 0.0);
    }
    return s;
}

}  // namespace hotbed
