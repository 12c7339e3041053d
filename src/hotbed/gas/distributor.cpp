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

// The x-only distributor (one cell through the depth), as it always was.
std::vector<double> inlet_x_only(const Case& c, const StaggeredGrid& grid, double u_mf) {
    std::vector<double> u = plate_velocities(c, grid, u_mf);
    if (!c.distributor.blocked.empty()) close_blocked(c, grid, u);
    return u;
}

// Keys that shape a 2-D plate (they act only with grid.nz > 1).
const char* first_plate_key(const Case& c) {
    const DistributorSpec& d = c.distributor;
    if (!d.hole_positions_z.empty()) return "distributor.hole_positions_z";
    if (!d.pattern.empty()) return "distributor.pattern";
    if (d.pitch > 0.0) return "distributor.pitch";
    if (d.hole_diameter > 0.0) return "distributor.hole_diameter";
    if (!d.blocked_regions.empty()) return "distributor.blocked_regions";
    return nullptr;
}

// Whether the case's plate varies through the depth of its 3-D gas grid.
bool plate_varies_in_z(const Case& c) {
    if (first_plate_key(c) != nullptr) return true;
    const DistributorSpec& d = c.distributor;
    const std::size_t n = d.profile_umf.empty() ? d.profile.size() : d.profile_umf.size();
    return c.grid.nz > 1 && d.type == "profile" && n == std::size_t(c.grid.nx) * std::size_t(c.grid.nz);
}

}  // namespace

std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid& grid, double u_mf) {
    if (!plate_varies_in_z(c)) return inlet_x_only(c, grid, u_mf);
    // the depth average of the 2-D plate, each x column's mean over its nz cells
    const int nz = std::max(c.grid.nz, 1);
    const StaggeredGrid3d g3{grid.nx, grid.ny, nz, grid.dx, grid.dy, grid.depth / nz};
    const std::vector<double> u3 = inlet_superficial_velocities(c, g3, u_mf);
    std::vector<double> u(grid.nx, 0.0);
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < grid.nx; ++i) u[i] += u3[std::size_t(i) + std::size_t(grid.nx) * k];
    for (double& v : u) v /= nz;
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

// ---------------------------------------------------------------------------------------------------------
// The distributor on a 2-D plate

namespace {

// The area of the disc of radius r about the origin inside [0, a] x [0, b], 0 <= a <= b <= r (a corner
// rectangle of the first quadrant, its sides in order). The corner (a, b) inside the disc: the rectangle,
// a b. Outside: the circle crosses z = b at x_s = sqrt(r^2 - b^2) < a, and the area is the rectangle
// [0, x_s] x [0, b] plus the disc's part over [x_s, a], the integral of sqrt(r^2 - x^2):
//   Q = x_s b + (1/2)[x sqrt(r^2 - x^2) + r^2 asin(x / r)] from x_s to a
//     = (1/2)(x_s b + a sqrt(r^2 - a^2)) + (r^2 / 2)(asin(a / r) - asin(x_s / r)).
// Written with sqrt((r - a)(r + a)) and asin(a / r) = atan2(a, sqrt(r^2 - a^2)) (asin(x_s / r) =
// atan2(x_s, b)): well conditioned also for a side within round-off of r, where asin's slope is unbounded.
double ordered_corner_area(double r, double a, double b) {
    if (a * a + b * b <= r * r) return a * b;
    const double xs = std::sqrt(std::max(0.0, (r - b) * (r + b)));
    const double sa = std::sqrt(std::max(0.0, (r - a) * (r + a)));
    return 0.5 * (xs * b + a * sa) + 0.5 * r * r * (std::atan2(a, sa) - std::atan2(xs, b));
}

// The disc's signed area in [0, X] x [0, Z] (by its symmetry: the sign of X Z times the area in
// [0, |X|] x [0, |Z|]); bitwise symmetric in X and Z.
double corner_area(double r, double X, double Z) {
    const double a = std::min(std::abs(X), r), b = std::min(std::abs(Z), r);
    const double q = ordered_corner_area(r, std::min(a, b), std::max(a, b));
    return (X < 0) != (Z < 0) ? -q : q;
}

}  // namespace

double circle_rectangle_area(double r, double x0, double x1, double z0, double z1) {
    // inclusion-exclusion over the rectangle's four corners
    const double area =
        corner_area(r, x1, z1) - corner_area(r, x0, z1) - corner_area(r, x1, z0) + corner_area(r, x0, z0);
    return std::max(0.0, area);
}

bool has_round_holes(const Case& c) {
    const DistributorSpec& d = c.distributor;
    return d.type == "perforated" && (!d.pattern.empty() || !d.hole_positions_z.empty());
}

double round_hole_diameter(const Case& c, const StaggeredGrid3d& grid) {
    return c.distributor.hole_diameter > 0.0 ? c.distributor.hole_diameter : std::min(grid.dx, grid.dz);
}

namespace {

// Centres of a lattice of n sites `step` apart, centred on [0, length]: the most sites whose holes of
// diameter d lie inside (n = floor((length - d) / step) + 1, none when d > length).
std::vector<double> centred_sites(double length, double d, double step) {
    std::vector<double> s;
    if (d > length * (1.0 + 1e-12)) return s;
    const int n = int(std::floor(std::max(0.0, length - d) / step + 1e-9)) + 1;
    const double first = 0.5 * (length - (n - 1) * step);
    for (int j = 0; j < n; ++j) s.push_back(first + j * step);
    return s;
}

std::vector<PlateHole> pattern_centres(const Case& c, const StaggeredGrid3d& grid, double d) {
    const DistributorSpec& dist = c.distributor;
    const double p = dist.pitch;
    if (!(p > 0.0))
        throw Error(fmt::format(
            "{}: distributor.pattern = \"{}\" needs distributor.pitch > 0 (m), the spacing of its "
            "holes",
            where_key(c, "distributor.pattern"), dist.pattern));
    if (p < d * (1.0 - 1e-12))
        throw Error(
            fmt::format("{}: distributor.pitch = {} m is smaller than the hole diameter {} m "
                        "(distributor.hole_diameter; 0 = the smaller of dx and dz): the holes would overlap",
                        where_key(c, "distributor.pitch"), p, d));
    std::vector<PlateHole> holes;
    if (dist.pattern == "square") {
        const std::vector<double> xs = centred_sites(grid.width(), d, p),
                                  zs = centred_sites(grid.depth(), d, p);
        for (double z : zs)
            for (double x : xs) holes.push_back({x, z});
    } else if (dist.pattern == "triangular") {
        // rows pitch sqrt(3)/2 apart; along x the half-pitch sites, row r taking those of r's parity
        const std::vector<double> zs = centred_sites(grid.depth(), d, p * std::sqrt(3.0) / 2.0);
        const std::vector<double> xs = centred_sites(grid.width(), d, 0.5 * p);
        for (std::size_t r = 0; r < zs.size(); ++r)
            for (std::size_t j = r % 2; j < xs.size(); j += 2) holes.push_back({xs[j], zs[r]});
    } else {
        throw Error(fmt::format("{}: unknown distributor.pattern '{}' (\"square\" or \"triangular\")",
                                where_key(c, "distributor.pattern"), dist.pattern));
    }
    if (holes.empty())
        throw Error(
            fmt::format("{}: distributor.pattern = \"{}\" leaves no hole: a hole {} m across does not fit "
                        "on the plate, {} m by {} m",
                        where_key(c, "distributor.pattern"), dist.pattern, d, grid.width(), grid.depth()));
    return holes;
}

// Given holes: each on the plate, no two overlapping.
std::vector<PlateHole> given_centres(const Case& c, const StaggeredGrid3d& grid, double d) {
    const DistributorSpec& dist = c.distributor;
    const std::string at = where_key(c, "distributor.hole_positions_z");
    if (dist.hole_positions.size() != dist.hole_positions_z.size())
        throw Error(
            fmt::format("{}: distributor.hole_positions_z has {} values, distributor.hole_positions {}: give "
                        "one z for each hole's x",
                        at, dist.hole_positions_z.size(), dist.hole_positions.size()));
    const double r = 0.5 * d, slack = 1e-12 * std::max(grid.width(), grid.depth());
    std::vector<PlateHole> holes;
    for (std::size_t n = 0; n < dist.hole_positions.size(); ++n) {
        const PlateHole h{dist.hole_positions[n], dist.hole_positions_z[n]};
        if (h.x - r < -slack || h.x + r > grid.width() + slack || h.z - r < -slack ||
            h.z + r > grid.depth() + slack)
            throw Error(fmt::format(
                "{}: distributor hole {} at (x, z) = ({}, {}) m, {} m across, reaches outside the "
                "plate [0, {}] x [0, {}] m",
                at, n, h.x, h.z, d, grid.width(), grid.depth()));
        for (std::size_t m = 0; m < holes.size(); ++m)
            if (std::hypot(h.x - holes[m].x, h.z - holes[m].z) < d * (1.0 - 1e-12))
                throw Error(
                    fmt::format("{}: distributor holes {} at ({}, {}) m and {} at ({}, {}) m overlap: their "
                                "centres are closer than the hole diameter {} m",
                                at, m, holes[m].x, holes[m].z, n, h.x, h.z, d));
        holes.push_back(h);
    }
    return holes;
}

}  // namespace

std::vector<PlateHole> round_hole_centres(const Case& c, const StaggeredGrid3d& grid) {
    const double d = round_hole_diameter(c, grid);
    if (!c.distributor.pattern.empty()) {
        if (!c.distributor.hole_positions_z.empty())
            throw Error(fmt::format("{}: give distributor.pattern or distributor.hole_positions_z, not both",
                                    where_key(c, "distributor.hole_positions_z")));
        return pattern_centres(c, grid, d);
    }
    return given_centres(c, grid, d);
}

namespace {

// Each round hole carries U W D / n (m^3/s), split among the bottom cells by its circle's area in each.
void add_round_holes(const Case& c, const StaggeredGrid3d& grid, double u_mf, std::vector<double>& u) {
    const std::vector<PlateHole> holes = round_hole_centres(c, grid);
    const double r = 0.5 * round_hole_diameter(c, grid);
    const double total_flow = mean_superficial_velocity(c, u_mf) * grid.width() * grid.depth();  // m^3/s
    const double hole_flow = total_flow / double(holes.size());
    const double cell_area = grid.dx * grid.dz;
    std::vector<double> piece;
    for (const PlateHole& h : holes) {
        const int i0 = grid.column_of(h.x - r), i1 = grid.column_of(h.x + r);
        const int k0 = grid.layer_of(h.z - r), k1 = grid.layer_of(h.z + r);
        piece.assign(std::size_t(i1 - i0 + 1) * std::size_t(k1 - k0 + 1), 0.0);
        double whole = 0.0;
        for (int k = k0; k <= k1; ++k)
            for (int i = i0; i <= i1; ++i) {
                double a = circle_rectangle_area(r, i * grid.dx - h.x, (i + 1) * grid.dx - h.x,
                                                 k * grid.dz - h.z, (k + 1) * grid.dz - h.z);
                if (a < 1e-12 * r * r)
                    a = 0.0;  // a sliver of round-off size (an edge on a face) opens no cell
                piece[std::size_t(i - i0) + std::size_t(i1 - i0 + 1) * std::size_t(k - k0)] = a;
                whole += a;
            }
        // by the pieces' own sum (pi r^2 to round-off): the hole passes exactly its share
        for (int k = k0; k <= k1; ++k)
            for (int i = i0; i <= i1; ++i) {
                const double a = piece[std::size_t(i - i0) + std::size_t(i1 - i0 + 1) * std::size_t(k - k0)];
                if (a > 0.0)
                    u[std::size_t(i) + std::size_t(grid.nx) * k] += hole_flow * (a / whole) / cell_area;
            }
    }
}

// The plate's velocity per bottom cell (nz > 1) before any blocking.
std::vector<double> plate_velocities_3d(const Case& c, const StaggeredGrid3d& grid, double u_mf) {
    const DistributorSpec& d = c.distributor;
    const std::size_t nx = std::size_t(grid.nx), cells = nx * std::size_t(grid.nz);
    std::vector<double> u(cells, 0.0);
    if (d.type == "none") return u;
    if (has_round_holes(c)) {
        add_round_holes(c, grid, u_mf, u);
        return u;
    }
    std::vector<double> row;  // x-only: one value per column, the same through the depth
    if (d.type == "profile") {
        const bool umf = !d.profile_umf.empty();
        const std::vector<double>& v = umf ? d.profile_umf : d.profile;
        const double scale = umf ? u_mf : 1.0;
        if (v.size() == cells) {
            for (std::size_t n = 0; n < cells; ++n) u[n] = v[n] * scale;
            return u;
        }
        if (v.size() != nx)
            throw Error(
                fmt::format("{}: distributor.profile{} has {} values: give grid.nx = {} (the same through "
                            "the depth) or grid.nx grid.nz = {} (index i + nx k)",
                            where_key(c, umf ? "distributor.profile_umf" : "distributor.profile"),
                            umf ? "_umf" : "", v.size(), nx, cells));
    }
    const StaggeredGrid g2{grid.nx, grid.ny, grid.dx, grid.dy, grid.depth()};
    row = plate_velocities(c, g2, u_mf);  // porous, profile of nx values, slots
    for (int k = 0; k < grid.nz; ++k) std::copy(row.begin(), row.end(), u.begin() + std::ptrdiff_t(nx * k));
    return u;
}

// The blocked rectangles [x0, x1, z0, z1, ...]: the x ranges through the depth, then blocked_regions.
std::vector<double> blocked_rectangles(const Case& c, const StaggeredGrid3d& grid) {
    const DistributorSpec& d = c.distributor;
    std::vector<double> r;
    for (std::size_t k = 0; k + 1 < d.blocked.size(); k += 2)
        r.insert(r.end(), {d.blocked[k], d.blocked[k + 1], 0.0, grid.depth()});
    for (std::size_t k = 0; k + 3 < d.blocked_regions.size(); k += 4)
        r.insert(r.end(), d.blocked_regions.begin() + std::ptrdiff_t(k),
                 d.blocked_regions.begin() + std::ptrdiff_t(k + 4));
    return r;
}

// A fouled 2-D plate: each cell's velocity times its open area fraction (the rectangles do not overlap: the
// case reader's check), then all scaled so that the plate passes its unblocked flow.
void close_blocked_3d(const Case& c, const StaggeredGrid3d& grid, std::vector<double>& u) {
    const std::vector<double> b = blocked_rectangles(c, grid);
    const double cell_area = grid.dx * grid.dz;
    double before = 0.0, after = 0.0;
    for (int k = 0; k < grid.nz; ++k)
        for (int i = 0; i < grid.nx; ++i) {
            const double x0 = i * grid.dx, x1 = (i + 1) * grid.dx, z0 = k * grid.dz, z1 = (k + 1) * grid.dz;
            double closed = 0.0;
            for (std::size_t n = 0; n + 3 < b.size(); n += 4)
                closed += std::max(0.0, std::min(x1, b[n + 1]) - std::max(x0, b[n])) *
                          std::max(0.0, std::min(z1, b[n + 3]) - std::max(z0, b[n + 2]));
            const double open = std::clamp(1.0 - closed / cell_area, 0.0, 1.0);
            double& v = u[std::size_t(i) + std::size_t(grid.nx) * k];
            before += v;
            v *= open > 1e-9 ? open : 0.0;  // a sliver of round-off size opens nothing
            after += v;
        }
    if (!(before > 0.0)) return;
    if (!(after > 0.0)) {
        const char* key =
            c.distributor.blocked_regions.empty() ? "distributor.blocked" : "distributor.blocked_regions";
        throw Error(
            fmt::format("{}: {} closes every part of the {} plate that passes gas (its holes or open cells): "
                        "no gas could enter the bed; leave part of it open",
                        where_key(c, key), key, c.distributor.type));
    }
    const double scale = before / after;
    for (double& v : u) v *= scale;
}

}  // namespace

std::vector<double> inlet_superficial_velocities(const Case& c, const StaggeredGrid3d& grid, double u_mf) {
    if (grid.nz <= 1) {
        if (const char* key = first_plate_key(c))
            throw Error(
                fmt::format("{}: {} shapes a 2-D distributor plate, which needs the gas resolved through the "
                            "depth (grid.nz > 1, bed.dimension = 3); grid.nz is 1",
                            where_key(c, key), key));
        return inlet_x_only(c, StaggeredGrid{grid.nx, grid.ny, grid.dx, grid.dy, grid.dz}, u_mf);
    }
    std::vector<double> u = plate_velocities_3d(c, grid, u_mf);
    if (!c.distributor.blocked.empty() || !c.distributor.blocked_regions.empty())
        close_blocked_3d(c, grid, u);
    return u;
}

std::string describe_distributor(const Case& c, const StaggeredGrid3d& grid, double u_mf) {
    if (grid.nz <= 1)
        return describe_distributor(c, StaggeredGrid{grid.nx, grid.ny, grid.dx, grid.dy, grid.dz}, u_mf);
    const double mean = mean_superficial_velocity(c, u_mf);
    std::string s =
        fmt::format("{}, mean superficial velocity {:.4g} m/s = {:.3g} u_mf (Wen-Yu u_mf {:.4g} m/s)",
                    c.distributor.type, mean, u_mf > 0 ? mean / u_mf : 0.0, u_mf);
    if (has_round_holes(c)) {
        const std::size_t n = round_hole_centres(c, grid).size();
        s += fmt::format(
            "; {} round holes {:.4g} mm across{}", n, 1e3 * round_hole_diameter(c, grid),
            c.distributor.pattern.empty()
                ? ""
                : fmt::format(" ({} pitch {:.4g} mm)", c.distributor.pattern, 1e3 * c.distributor.pitch));
    }
    if (c.distributor.type == "perforated" || c.distributor.type == "profile" ||
        !c.distributor.blocked.empty() || !c.distributor.blocked_regions.empty()) {
        const std::vector<double> u = inlet_superficial_velocities(c, grid, u_mf);
        const double peak = *std::max_element(u.begin(), u.end());
        const auto open = std::count_if(u.begin(), u.end(), [](double v) { return v > 0; });
        s += fmt::format("; {} of {} bottom cells ({} x {}) open, peak {:.4g} m/s = {:.3g} u_mf", open,
                         u.size(), grid.nx, grid.nz, peak, u_mf > 0 ? peak / u_mf : 0.0);
    }
    return s;
}

}  // namespace hotbed
