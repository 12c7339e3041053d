#pragma once
// PNG pictures of the bed (Cairo), as plain functions over plain arrays:
//   - render_particles_png:  each particle a filled circle at true scale coloured by a scalar (Figs. 5, 8,
//   9);
//   - render_cell_field_png: a cell field (gas temperature, voidage) as coloured rectangles (Figs. 5, 8);
//   - render_vectors_png:    per-cell solid velocity arrows, blue upward, red downward (Fig. 9);
//   - render_line_plot_png:  time series with a legend, linear or log y axis (mixing curves, Fig. 10).
// The bed pictures share one layout: title on top, the bed at true aspect with axes in metres along the
// bottom and left, a labelled colour bar on the right. Files are written atomically (write_file_atomic).
// Coordinates: x horizontal, y up, metres; cell (i, j) of an nx x ny field is index i + nx * j.
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace hotbed {

enum class ColourMap {
    kJet,      // blue - cyan - green - yellow - red, like the paper's pictures (default)
    kViridis,  // perceptually uniform dark blue - green - yellow
};

struct Rgb {
    double r = 0.0, g = 0.0, b = 0.0;  // 0..1
};

// The colour map at t in [0, 1] (clamped; NaN gives mid grey).
Rgb colour_map_rgb(ColourMap map, double t);

// Pictures quantize the colour of a value to this many levels (the colour at the centre of a particle is
// colour_map_rgb at the level's centre: within 1/kColourLevels of t).
inline constexpr int kColourLevels = 1024;

constexpr double kAutoRange = std::numeric_limits<double>::quiet_NaN();

struct BedPictureOptions {
    std::string title;        // may hold '\n' for several lines, e.g. "fig8_pp_perforated  t = 6.20 s"
    std::string value_label;  // colour-bar label with units, e.g. "particle temperature (K)"
    double bed_width = 0.154, bed_height = 0.3825;  // m, the domain [0, bed_width] x [0, bed_height]
    std::string vertical_axis_label = "y (m)";     // "z (m)" for a horizontal slice of the 3-D gas
    int bed_height_px = 860;  // picture height of the bed; the width follows (true aspect)
    ColourMap colour_map = ColourMap::kJet;
    double value_min = kAutoRange, value_max = kAutoRange;  // colour range; NaN = from the (finite) data
    Rgb background{1.0, 1.0, 1.0};                          // the bed's empty space and the margins
    // Blocked distributor plate (distributor.blocked): x ranges [x0, x1, x2, x3, ...], m, drawn as a black
    // and yellow bar along the bed's bottom edge, so the fault shows in the same picture as the bed.
    std::vector<double> blocked_plate;
};

// Where the bed lands in a bed picture (pixels, x right, y DOWN; bed corner (0, 0) m is (x0, y1)) and the
// picture's size, for tests and for callers that annotate. `colour_bar`: false for render_vectors_png.
struct PixelRect {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
struct BedPictureLayout {
    int width_px = 0, height_px = 0;
    PixelRect bed;
    double pixels_per_metre = 0.0;
};
BedPictureLayout bed_picture_layout(const BedPictureOptions& options, bool colour_bar = true);

// radius: one value per particle, or a single value for all. Particles whose value is NaN are grey.
void render_particles_png(const std::filesystem::path& path, const BedPictureOptions& options,
                          std::span<const double> x, std::span<const double> y,
                          std::span<const double> radius, std::span<const double> values);

// Per-cell vectors on an nx x ny grid over the bed (e.g. the solid velocity from cell_mean). Arrows start at
// the cell centre, blue where vy >= 0 (upward) and red where vy < 0; cells with NaN are skipped.
struct CellVectors {
    int nx = 0, ny = 0;
    std::span<const double> vx, vy;  // m/s
    double scale = 0.0;              // arrow length per speed, m per (m/s); 0 = longest arrow 0.9 cell
};

// values: nx * ny cell values; NaN cells are left as background. `overlay` draws arrows on top.
void render_cell_field_png(const std::filesystem::path& path, const BedPictureOptions& options, int nx,
                           int ny, std::span<const double> values, const CellVectors* overlay = nullptr);

// Arrows alone on the background, with a legend (upward / downward, a reference arrow) instead of a
// colour bar. options.colour_map, value_* and value_label are not used.
void render_vectors_png(const std::filesystem::path& path, const BedPictureOptions& options,
                        const CellVectors& vectors);

// Mean of `values` over the particles whose centre lies in each cell of an nx x ny grid over
// [0, width] x [0, height] (NaN where a cell holds none): e.g. the solid velocity per cell for Fig. 9.
std::vector<double> cell_mean(int nx, int ny, double width, double height, std::span<const double> x,
                              std::span<const double> y, std::span<const double> values);

struct LineSeries {
    std::string name;  // legend entry
    std::span<const double> x, y;
    bool markers = false;  // a dot per point, no line (a scatter plot)
};

struct LinePlotOptions {
    std::string title;
    std::string x_label = "time (s)";
    std::string y_label;
    bool log_y = false;  // log10 y axis; points with y <= 0 are left out
    int width_px = 900, height_px = 560;
    double x_min = kAutoRange, x_max = kAutoRange;  // NaN = from the data
    double y_min = kAutoRange, y_max = kAutoRange;
};

// Non-finite points break a line. The series colours follow the Tableau-10 palette in order.
void render_line_plot_png(const std::filesystem::path& path, const LinePlotOptions& options,
                          std::span<const LineSeries> series);

}  // namespace hotbed
