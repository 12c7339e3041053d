#include "hotbed/gas/distributor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hotbed/core/error.hpp"

namespace hotbed {

double mean_superficial_velocity(const Case& c, double u_mf) {
    const DistributorSpec& d = c.distributor;
    if (d.type == "none") return 0.0;
    if (d.type == "profile") {
        const bool umf = !d.profile_umf.empty();
        const std::vector<double>& v = umf ? d.profile_umf : d.profile;
        const double mean = v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
        return umf ? mean * u_mf : mean;
    }
    return d.superficial_velocity_umf ? *d.superficial_velocity_umf * u_mf : d.superficial_velocity;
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

// Where the case set a key (file:line:column), or the file.
std::string where(const Case& c, const char* key) {
    const auto at = c.given.find(key);
    return at != c.given.end() ? at->second : c.source;
}

// A fouled plate: each cell's velocity times its open share (the part of [i dx, (i+1) dx] outside every
// blocked range), then all scaled so that the plate passes the flow it passed unblocked: the gas of a
// blocked range goes through the open part, each open cell in proportion to its own velocity.
void close_blocked(const Case& c, const StaggeredGrid& grid, std::vector<double>& u) {
    const std::vector<double>& b = c.distributor.blocked;
    double before = 0.0, after = 0.0;
    for (int i = 0; i < grid.nx; ++i) {
        const double lo = i * grid.dx, hi = (i + 1) * grid.dx;
        double closed = 0.0;
        for (std::size_t k = 0; k + 1 < b.size(); k += 2) closed += std::max(0.0, std::min(hi, b[k + 1]) - std::max(lo, b[k]));
        const double open = std::clamp(1.0 - closed / grid.dx, 0.0, 1.0);
        before += u[i];
        u[i] *= open > 1e-9 ? open : 0.0;  // a sliver of round-off size opens nothing
        after += u[i];
    }
    if (!(before > 0.0)) return;  // a closed bottom stays closed
    if (!(after > 0.0))
        throw Error(fmt::format("{}: distributor.blocked closes every part of the {} plate that passes gas (its "
                                "holes or open cells): no gas could enter the bed; leave part of it open",
                                where(c, "distributor.blocked"), c.distributor.type));
    const double scale = before / after;
    for (double& v : u) v *= scale;
}

std::vector<double> plate_velocities(const Case& c, const StaggeredGrid& grid, double u_mf);

}  // namespace

std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid, double u_mf) {
    std::vector<double> u = plate_velocities(c, grid, u_mf);
    if (!c.distributor.blocked.empty()) close_blocked(c, grid, u);
    return u;
}

namespace {
// The plate's velocity per bottom cell before any blocking.
std::vector<double> plate_velocities(const Case& c, const StaggeredGrid& grid, double u_mf) {
    const DistributorSpec& d = c.distributor;
    std::vector<double> u(grid.nx, 0.0);
    if (d.type == "none") return u;
    if (d.type == "porous") {
        std::fill(u.begin(), u.end(), mean_superficial_velocity(c, u_mf));
        return u;
    }
    if (d.type == "profile") {
        const bool umf = !d.profile_umf.empty();
        const std::vector<double>& v = umf ? d.profile_umf : d.profile;
        if (int(v.size()) != grid.nx)
            throw Error(fmt::format("{}: distributor.profile{} has {} values, grid.nx is {}", c.source,
                                    umf ? "_umf" : "", v.size(), grid.nx));
        const double scale = umf ? u_mf : 1.0;
        for (int i = 0; i < grid.nx; ++i) u[i] = v[i] * scale;
        return u;
    }
    if (d.type == "perforated") {
        const std::vector<double> centres =
            d.hole_positions.empty() ? default_hole_centres(d.holes, grid) : d.hole_positions;
        const double width = d.hole_width > 0 ? d.hole_width : grid.dx;
        const double total_flow = mean_superficial_velocity(c, u_mf) * grid.width();  // m^2/s per unit depth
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
}  // namespace

std::string describe_distributor(const Case& c, const StaggeredGrid& grid, double u_mf) {
    const double umf = u_mf;
    const double mean = mean_superficial_velocity(c, u_mf);
    std::string s = fmt::format("{}, mean superficial velocity {:.4g} m/s = {:.3g} u_mf (Wen-Yu u_mf {:.4g} m/s)",
                                c.distributor.type, mean, umf > 0 ? mean / umf : 0.0, umf);
    if (c.distributor.type == "perforated" || c.distributor.type == "profile" || !c.distributor.blocked.empty()) {
        const std::vector<double> u = inlet_superficial_velocities(c, grid, u_mf);
        const double peak = *std::max_element(u.begin(), u.end());
        const auto open = std::count_if(u.begin(), u.end(), [](double v) { return v > 0; });
        s += fmt::format("; {} of {} bottom cells open, peak {:.4g} m/s = {:.3g} u_mf", open, grid.nx, peak,
                         umf > 0 ? peak / umf : 0.0);
    }
    return s;
}

}  // namespace hotbed
