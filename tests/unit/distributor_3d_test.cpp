// The distributor on a 2-D plate (issue 27, gas/distributor.hpp): the 3-D gas's nx x nz bottom cells, round
// holes split by the exact area of their circle in each cell, square and triangular patterns, profiles and
// blocked rectangles; checked against closed forms and the plate's whole flow U W D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/gas/distributor.hpp"

namespace hotbed {
namespace {

constexpr double kU = 0.2;     // m/s, the mean superficial velocity
constexpr double kUmf = 0.05;  // m/s, a u_mf handed in (used only by *_umf keys)

// A plate W x D = 1/16 m x 1/16 m of 4 x 4 cells 1/64 m square: every face and centre below is exact.
Case dyadic_case(int nx = 4, int nz = 4) {
    Case c;
    c.bed.dimension = 3;
    c.bed.width = 0.0625;
    c.bed.depth = 0.0625;
    c.grid.nx = nx;
    c.grid.nz = nz;
    c.distributor.superficial_velocity_umf.reset();
    c.distributor.superficial_velocity = kU;
    return c;
}

StaggeredGrid3d grid_of(const Case& c) {
    return StaggeredGrid3d::over_bed(c.grid.nx, c.grid.ny, c.grid.nz, c.bed.width, c.bed.height, c.bed.depth);
}

double flow(const std::vector<double>& u, const StaggeredGrid3d& g) {  // m^3/s
    double sum = 0.0;
    for (double v : u) sum += v * g.dx * g.dz;
    return sum;
}

double at(const std::vector<double>& u, const StaggeredGrid3d& g, int i, int k) {
    return u[std::size_t(i) + std::size_t(g.nx) * std::size_t(k)];
}

// The message of the refusal inlet_superficial_velocities gives, or "" if it accepts.
std::string refusal(const Case& c) {
    try {
        (void)inlet_superficial_velocities(c, grid_of(c), kUmf);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(CircleRectangleArea, ClosedForms) {
    const double r = 0.3, pi = std::numbers::pi;
    EXPECT_NEAR(circle_rectangle_area(r, -1, 1, -1, 1), pi * r * r, 1e-16);       // the whole disc
    EXPECT_NEAR(circle_rectangle_area(r, 0, 1, -1, 1), 0.5 * pi * r * r, 1e-16);  // a half
    EXPECT_NEAR(circle_rectangle_area(r, 0, 1, 0, 1), 0.25 * pi * r * r, 1e-16);  // a quarter
    EXPECT_NEAR(circle_rectangle_area(r, 0.1, 0.2, -0.05, 0.1), 0.1 * 0.15,
                1e-17);                                       // a rectangle in the disc
    EXPECT_EQ(circle_rectangle_area(r, 0.4, 1, -1, 1), 0.0);  // beyond the disc
    // the band 0 <= z <= h across the disc: r^2 asin(h / r) + h sqrt(r^2 - h^2)
    const double h = 0.1;
    EXPECT_NEAR(circle_rectangle_area(r, -1, 1, 0, h),
                r * r * std::asin(h / r) + h * std::sqrt(r * r - h * h), 1e-16);
    // a segment x >= a: r^2 acos(a / r) - a sqrt(r^2 - a^2)
    const double a = 0.2;
    EXPECT_NEAR(circle_rectangle_area(r, a, 1, -1, 1),
                r * r * std::acos(a / r) - a * std::sqrt(r * r - a * a), 1e-16);
    // the quarter's part beyond x = a and z = a: the quarter less the two strips below a, plus their a x a
    // overlap
    const double corner = circle_rectangle_area(r, a, 1, a, 1);
    const double band = circle_rectangle_area(r, 0, a, 0, 1);  // [0, a] x [0, r] in the first quadrant
    EXPECT_NEAR(corner, 0.25 * pi * r * r - 2 * band + a * a, 1e-16);
    EXPECT_NEAR(circle_rectangle_area(r, -0.2, 0.1, -0.25, 0.05),
                circle_rectangle_area(r, -0.25, 0.05, -0.2, 0.1), 1e-17);
    // a side within round-off of the circle (an edge on a face): the sliver beyond it is below 1e-22 m^2 here
    for (double eps : {2e-16, 1e-15, 1e-13})
        EXPECT_NEAR(circle_rectangle_area(r, -1, r * (1 - eps), -r * (1 - eps), 1), pi * r * r, 2e-16) << eps;
}

TEST(Distributor3d, EveryTypeCarriesTheWholeFlow) {
    Case base = dyadic_case(8, 6);
    base.bed.width = 0.05;
    base.bed.depth = 0.03;
    std::vector<Case> cases;
    cases.push_back(base);  // porous
    Case profile = base;
    profile.distributor.type = "profile";
    for (int n = 0; n < 48; ++n) profile.distributor.profile.push_back(0.1 + 0.01 * (n % 7));
    cases.push_back(profile);
    Case row = base;  // nx values, the same through the depth
    row.distributor.type = "profile";
    row.distributor.profile_umf = {1, 2, 3, 4, 5, 6, 7, 8};
    cases.push_back(row);
    Case slots = base;  // x holes through the depth
    slots.distributor.type = "perforated";
    slots.distributor.holes = 3;
    cases.push_back(slots);
    Case given = base;
    given.distributor.type = "perforated";
    given.distributor.hole_diameter = 0.004;
    given.distributor.hole_positions = {0.01, 0.0117, 0.03, 0.045};
    given.distributor.hole_positions_z = {0.005, 0.015, 0.02, 0.0251};
    cases.push_back(given);
    for (const char* pattern : {"square", "triangular"}) {
        Case p = base;
        p.distributor.type = "perforated";
        p.distributor.pattern = pattern;
        p.distributor.pitch = 0.0071;
        p.distributor.hole_diameter = 0.003;
        cases.push_back(p);
        p.distributor.blocked = {0.0, 0.011};
        p.distributor.blocked_regions = {0.02, 0.0333, 0.004, 0.017, 0.04, 0.05, 0.025, 0.03};
        cases.push_back(p);
    }
    Case blocked = base;
    blocked.distributor.blocked = {0.011, 0.02};
    blocked.distributor.blocked_regions = {0.03, 0.041, 0.0, 0.013};
    cases.push_back(blocked);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.distributor.type + " " + c.distributor.pattern);
        const StaggeredGrid3d g = grid_of(c);
        const std::vector<double> u = inlet_superficial_velocities(c, g, kUmf);
        ASSERT_EQ(u.size(), 48u);
        for (double v : u) EXPECT_GE(v, 0.0);
        const double whole = mean_superficial_velocity(c, kUmf) * c.bed.width * c.bed.depth;
        EXPECT_NEAR(flow(u, g), whole, 1e-13 * whole);
    }
}

// A hole wholly inside one cell: its share U W D / n all through that cell, u = U W D / (n dx dz).
TEST(Distributor3d, HoleInsideOneCellPutsItsWholeFlowThere) {
    Case c = dyadic_case();
    c.distributor.type = "perforated";
    c.distributor.hole_diameter = 1.0 / 128;
    c.distributor.hole_positions = {1.5 / 64, 3.4 / 64};  // in cells (1, 2) and (3, 0)
    c.distributor.hole_positions_z = {2.5 / 64, 0.6 / 64};
    const StaggeredGrid3d g = grid_of(c);
    const std::vector<double> u = inlet_superficial_velocities(c, g, kUmf);
    const double expected = kU * g.width() * g.depth() / 2.0 / (g.dx * g.dz);  // = U 16 / 2
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < 4; ++i) {
            const bool open = (i == 1 && k == 2) || (i == 3 && k == 0);
            EXPECT_EQ(at(u, g, i, k), open ? expected : 0.0) << i << " " << k;
        }
    EXPECT_NEAR(expected, 8 * kU, 1e-15);
    // the default diameter is the smaller of dx and dz: a hole filling the inscribed circle of its cell
    c.distributor.hole_diameter = 0.0;
    c.distributor.hole_positions = {1.5 / 64};
    c.distributor.hole_positions_z = {2.5 / 64};
    const std::vector<double> one = inlet_superficial_velocities(c, g, kUmf);
    EXPECT_EQ(round_hole_diameter(c, g), 1.0 / 64);
    EXPECT_EQ(at(one, g, 1, 2), 16 * kU);
    EXPECT_EQ(std::count_if(one.begin(), one.end(), [](double v) { return v > 0; }), 1);
}

// A hole centred on a cell corner: four equal quarters, each U W D / 4 / (dx dz).
TEST(Distributor3d, HoleOnACellCornerSplitsIntoFourQuarters) {
    Case c = dyadic_case();
    c.distributor.type = "perforated";
    c.distributor.hole_diameter = 1.0 / 64;
    c.distributor.hole_positions = {2.0 / 64};
    c.distributor.hole_positions_z = {2.0 / 64};
    const StaggeredGrid3d g = grid_of(c);
    const std::vector<double> u = inlet_superficial_velocities(c, g, kUmf);
    const double quarter = at(u, g, 1, 1);
    EXPECT_EQ(at(u, g, 2, 1), quarter);
    EXPECT_EQ(at(u, g, 1, 2), quarter);
    EXPECT_EQ(at(u, g, 2, 2), quarter);
    EXPECT_NEAR(quarter, kU * g.width() * g.depth() / 4.0 / (g.dx * g.dz), 1e-15);  // = 4 U
    EXPECT_EQ(std::count_if(u.begin(), u.end(), [](double v) { return v > 0; }), 4);
}

// Square pattern over 40 mm x 12 mm, pitch 5 mm, holes 2 mm: floor(38 / 5) + 1 = 8 columns from x = 2.5 mm,
// floor(10 / 5) + 1 = 3 rows from z = 1 mm (touching the back and front walls), 24 holes.
TEST(Distributor3d, SquarePatternCountAndPositions) {
    Case c = dyadic_case(10, 3);
    c.bed.width = 0.04;
    c.bed.depth = 0.012;
    c.distributor.type = "perforated";
    c.distributor.pattern = "square";
    c.distributor.pitch = 0.005;
    c.distributor.hole_diameter = 0.002;
    const std::vector<PlateHole> h = round_hole_centres(c, grid_of(c));
    ASSERT_EQ(h.size(), 24u);
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 8; ++i) {
            EXPECT_NEAR(h[std::size_t(i + 8 * k)].x, 0.0025 + 0.005 * i, 1e-16);
            EXPECT_NEAR(h[std::size_t(i + 8 * k)].z, 0.001 + 0.005 * k, 1e-16);
        }
    const std::vector<double> u = inlet_superficial_velocities(c, grid_of(c), kUmf);
    EXPECT_NEAR(flow(u, grid_of(c)), kU * 0.04 * 0.012, 1e-13 * kU * 0.04 * 0.012);
}

// Triangular pattern, the same plate: rows h = 5 sqrt(3)/2 mm apart, floor(10 / h) + 1 = 3 rows centred in
// z; half-pitch sites floor(38 / 2.5) + 1 = 16 from x = 1.25 mm, rows 0 and 2 on the even sites, row 1 on
// the odd: 8 + 8 + 8 holes, each hole's neighbours in the next row one pitch away.
TEST(Distributor3d, TriangularPatternCountAndPositions) {
    Case c = dyadic_case(10, 3);
    c.bed.width = 0.04;
    c.bed.depth = 0.012;
    c.distributor.type = "perforated";
    c.distributor.pattern = "triangular";
    c.distributor.pitch = 0.005;
    c.distributor.hole_diameter = 0.002;
    const std::vector<PlateHole> h = round_hole_centres(c, grid_of(c));
    ASSERT_EQ(h.size(), 24u);
    const double row = 0.005 * std::sqrt(3.0) / 2.0, z0 = 0.5 * (0.012 - 2 * row);
    for (int r = 0; r < 3; ++r)
        for (int m = 0; m < 8; ++m) {
            const PlateHole& p = h[std::size_t(m + 8 * r)];
            EXPECT_NEAR(p.x, 0.00125 + 0.0025 * (2 * m + r % 2), 1e-16);
            EXPECT_NEAR(p.z, z0 + row * r, 1e-16);
        }
    EXPECT_NEAR(std::hypot(h[8].x - h[0].x, h[8].z - h[0].z), 0.005, 1e-16);
    EXPECT_NEAR(std::hypot(h[8].x - h[1].x, h[8].z - h[1].z), 0.005, 1e-16);
    const std::string line = describe_distributor(c, grid_of(c), kUmf);
    EXPECT_NE(line.find("; 24 round holes 2 mm across (triangular pitch 5 mm); "), std::string::npos) << line;
    EXPECT_NE(line.find(" of 30 bottom cells (10 x 3) open"), std::string::npos) << line;
}

// A blocked rectangle closes exactly the cells it covers (and half of one it half covers); the rest take the
// flow in proportion to their own: 16 cells' flow through 11.5 open.
TEST(Distributor3d, BlockedRectangleClosesTheCellsItCovers) {
    Case c = dyadic_case();
    const double h = 1.0 / 64;
    c.distributor.blocked_regions = {0.0, 2 * h, 0.0, h, 3 * h, 4 * h, 3 * h, 3.5 * h};
    c.distributor.blocked = {2.5 * h, 3 * h};  // half of column 2 through the depth
    const StaggeredGrid3d g = grid_of(c);
    const std::vector<double> u = inlet_superficial_velocities(c, g, kUmf);
    const double open = kU * 16.0 / (16.0 - 2.0 - 0.5 - 2.0);
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < 4; ++i) {
            double expected = open;
            if (k == 0 && i < 2) expected = 0.0;
            if (i == 2) expected = 0.5 * open;
            if (i == 3 && k == 3) expected = 0.5 * open;
            EXPECT_NEAR(at(u, g, i, k), expected, 1e-15) << i << " " << k;
        }
    EXPECT_NEAR(flow(u, g), kU * g.width() * g.depth(), 1e-13 * kU * g.width() * g.depth());
}

// One cell through the depth: the 3-D function gives the x-only function's bits.
TEST(Distributor3d, OneLayerIsTheXOnlyDistributor) {
    Case porous;
    Case holes;
    holes.distributor.type = "perforated";
    holes.distributor.blocked = {0.0, 0.03};
    Case profile;
    profile.distributor.type = "profile";
    profile.distributor.profile_umf.assign(41, 2.5);
    profile.distributor.profile_umf[20] = 9.0;
    for (const Case& c : {porous, holes, profile}) {
        const StaggeredGrid g2 =
            StaggeredGrid::over_bed(c.grid.nx, c.grid.ny, c.bed.width, c.bed.height, 3e-4);
        const StaggeredGrid3d g3 =
            StaggeredGrid3d::over_bed(c.grid.nx, c.grid.ny, 1, c.bed.width, c.bed.height, 3e-4);
        EXPECT_EQ(inlet_superficial_velocities(c, g3, kUmf), inlet_superficial_velocities(c, g2, kUmf));
        EXPECT_EQ(describe_distributor(c, g3, kUmf), describe_distributor(c, g2, kUmf));
    }
}

// With the gas resolved through the depth, the x-only function gives the depth average of the plate.
TEST(Distributor3d, XOnlyFunctionIsTheDepthAverage) {
    Case c = dyadic_case();
    c.distributor.type = "perforated";
    c.distributor.hole_diameter = 1.0 / 128;
    c.distributor.hole_positions = {1.5 / 64};
    c.distributor.hole_positions_z = {2.5 / 64};
    const StaggeredGrid g2 = StaggeredGrid::over_bed(4, c.grid.ny, c.bed.width, c.bed.height, c.bed.depth);
    const std::vector<double> u = inlet_superficial_velocities(c, g2, kUmf);
    ASSERT_EQ(u.size(), 4u);
    EXPECT_EQ(u[0], 0.0);
    EXPECT_EQ(u[1], 16 * kU / 4);
    EXPECT_NEAR((u[0] + u[1] + u[2] + u[3]) * g2.dx * g2.depth, kU * c.bed.width * c.bed.depth, 1e-17);
}

// Holes mirrored x <-> z on a square plate give the mirrored field.
TEST(Distributor3d, MirroredHolesGiveTheMirroredField) {
    Case c = dyadic_case(5, 5);
    c.bed.width = c.bed.depth = 0.05;
    c.distributor.type = "perforated";
    c.distributor.hole_diameter = 0.0073;
    c.distributor.hole_positions = {0.0061, 0.02, 0.0333, 0.041};
    c.distributor.hole_positions_z = {0.013, 0.0047, 0.029, 0.0431};
    Case m = c;
    std::swap(m.distributor.hole_positions, m.distributor.hole_positions_z);
    const StaggeredGrid3d g = grid_of(c);
    const std::vector<double> u = inlet_superficial_velocities(c, g, kUmf);
    const std::vector<double> w = inlet_superficial_velocities(m, g, kUmf);
    const double peak = *std::max_element(u.begin(), u.end());
    for (int k = 0; k < 5; ++k)
        for (int i = 0; i < 5; ++i)
            EXPECT_NEAR(at(w, g, k, i), at(u, g, i, k), 1e-15 * peak) << i << " " << k;
    EXPECT_GT(std::count_if(u.begin(), u.end(), [](double v) { return v > 0; }), 8);
}

TEST(Distributor3d, RefusesWhatCannotBeBuilt) {
    Case c = dyadic_case();
    c.distributor.type = "perforated";
    c.distributor.hole_diameter = 0.01;
    c.given["distributor.hole_positions_z"] = "plate.toml:7:1";
    c.given["distributor.pattern"] = "plate.toml:8:1";
    c.given["distributor.pitch"] = "plate.toml:9:1";
    c.given["distributor.profile"] = "plate.toml:10:1";
    c.given["distributor.blocked_regions"] = "plate.toml:11:1";
    c.distributor.hole_positions = {0.004};  // its circle beyond the left wall
    c.distributor.hole_positions_z = {0.03};
    EXPECT_EQ(refusal(c).rfind("plate.toml:7:1: distributor hole 0 at (x, z) = (0.004, 0.03) m", 0), 0u)
        << refusal(c);
    c.distributor.hole_positions = {0.03, 0.04};  // 10 mm holes 10 mm apart touch, 9.9 mm apart overlap
    c.distributor.hole_positions_z = {0.03, 0.03};
    EXPECT_EQ(refusal(c), "");
    c.distributor.hole_positions = {0.03, 0.0399};
    EXPECT_NE(refusal(c).find(
                  "plate.toml:7:1: distributor holes 0 at (0.03, 0.03) m and 1 at (0.0399, 0.03) m overlap"),
              std::string::npos)
        << refusal(c);
    c.distributor.hole_positions = {0.03};
    c.distributor.hole_positions_z = {0.03, 0.04};
    EXPECT_NE(refusal(c).find("give one z for each hole's x"), std::string::npos);

    Case p = dyadic_case();
    p.given = c.given;
    p.distributor.type = "perforated";
    p.distributor.pattern = "square";
    p.distributor.hole_diameter = 0.07;  // wider than the plate
    p.distributor.pitch = 0.08;
    EXPECT_EQ(refusal(p).rfind("plate.toml:8:1: distributor.pattern = \"square\" leaves no hole", 0), 0u)
        << refusal(p);
    p.distributor.hole_diameter = 0.01;
    p.distributor.pitch = 0.009;
    EXPECT_EQ(
        refusal(p).rfind("plate.toml:9:1: distributor.pitch = 0.009 m is smaller than the hole diameter", 0),
        0u)
        << refusal(p);
    p.distributor.pitch = 0.0;
    EXPECT_NE(refusal(p).find("needs distributor.pitch > 0"), std::string::npos);
    p.distributor.pitch = 0.02;
    p.distributor.hole_positions_z = {0.01};
    EXPECT_NE(refusal(p).find("give distributor.pattern or distributor.hole_positions_z, not both"),
              std::string::npos);
    p.distributor.hole_positions_z.clear();
    // the 3 x 3 holes, 20 mm apart about the centre, all under blocked rectangles: no gas through the plate
    EXPECT_EQ(round_hole_centres(p, grid_of(p)).size(), 9u);
    p.distributor.blocked_regions = {0.0, 0.0625, 0.0, 0.0625};
    EXPECT_EQ(
        refusal(p).rfind("plate.toml:11:1: distributor.blocked_regions closes every part of the perforated "
                         "plate that passes gas",
                         0),
        0u)
        << refusal(p);

    Case f = dyadic_case();
    f.given = c.given;
    f.distributor.type = "profile";
    f.distributor.profile.assign(15, 0.1);
    EXPECT_EQ(refusal(f).rfind("plate.toml:10:1: distributor.profile has 15 values: give grid.nx = 4", 0), 0u)
        << refusal(f);

    // 2-D plate keys with one gas cell through the depth: refused (they could not act), by both functions
    Case one;
    one.given = c.given;
    one.distributor.blocked_regions = {0.0, 0.01, 0.0, 0.0001};
    const StaggeredGrid3d g1 =
        StaggeredGrid3d::over_bed(one.grid.nx, one.grid.ny, 1, one.bed.width, one.bed.height, 3e-4);
    const StaggeredGrid g2 =
        StaggeredGrid::over_bed(one.grid.nx, one.grid.ny, one.bed.width, one.bed.height, 3e-4);
    for (int n = 0; n < 2; ++n) {
        try {
            if (n == 0) (void)inlet_superficial_velocities(one, g1, kUmf);
            if (n == 1) (void)inlet_superficial_velocities(one, g2, kUmf);
            ADD_FAILURE() << "accepted";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(
                          "plate.toml:11:1: distributor.blocked_regions shapes a 2-D "
                          "distributor plate, which needs the gas resolved through the depth",
                          0),
                      0u)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace hotbed
