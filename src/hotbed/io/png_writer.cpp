#include "hotbed/io/png_writer.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "hotbed/core/error.hpp"
#include "hotbed/io/output_files.hpp"

namespace hotbed {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fonts (px) and colours shared by every picture.
constexpr double kTitleSize = 15.0, kLabelSize = 13.0, kTickSize = 12.0;
constexpr double kTitleLine = 20.0;
constexpr Rgb kInk{0.1, 0.1, 0.1};
constexpr Rgb kNoDataGrey{0.75, 0.75, 0.75};
constexpr Rgb kUpBlue{0.05, 0.25, 0.90};
constexpr Rgb kDownRed{0.85, 0.08, 0.08};

// Bed-picture margins (px).
constexpr double kMarginLeft = 78.0, kMarginBottom = 52.0, kMarginTopPad = 14.0;
constexpr double kBarGap = 22.0, kBarWidth = 20.0, kBarRight = 96.0;  // right of the bar: ticks + label
constexpr double kLegendRight = 150.0;                                // vector legend instead of a bar

Rgb lerp(const Rgb& a, const Rgb& b, double f) {
    return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

// ---- ticks -----------------------------------------------------------------------------------------------

struct Tick {
    double value;
    std::string label;  // empty: a minor tick
};

double nice_step(double span, int target) {
    const double raw = span / std::max(target, 1);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

// Ticks at the multiples of `step` in [lo, hi].
std::vector<Tick> linear_ticks_every(double lo, double hi, double step) {
    std::vector<Tick> ticks;
    if (!(hi > lo) || !(step > 0.0)) return ticks;
    const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
        double v = k * step;
        if (std::abs(v) < 1e-9 * step) v = 0.0;
        ticks.push_back({v, fmt::format("{:.{}f}", v, decimals)});
    }
    return ticks;
}

std::vector<Tick> linear_ticks(double lo, double hi, int target) {
    return hi > lo ? linear_ticks_every(lo, hi, nice_step(hi - lo, target)) : std::vector<Tick>{};
}

std::vector<Tick> log_ticks(double lo, double hi) {
    std::vector<Tick> ticks;
    const int e0 = int(std::floor(std::log10(lo) + 1e-9)), e1 = int(std::ceil(std::log10(hi) - 1e-9));
    const bool label_125 = e1 - e0 <= 2;  // few decades: label 1, 2, 5 too
    for (int e = e0; e <= e1; ++e)
        for (int m = 1; m <= 9; ++m) {
            const double v = m * std::pow(10.0, e);
            if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
            const bool labelled = m == 1 || (label_125 && (m == 2 || m == 5));
            ticks.push_back({v, labelled ? fmt::format("{:g}", v) : std::string()});
        }
    return ticks;
}

// ---- value range and colours -----------------------------------------------------------------------------

struct ValueRange {
    double lo, hi;
};

ValueRange value_range(std::span<const double> values, double given_min, double given_max) {
    double lo = given_min, hi = given_max;
    if (std::isnan(lo) || std::isnan(hi)) {
        double dmin = INFINITY, dmax = -INFINITY;
        for (double v : values)
            if (std::isfinite(v)) dmin = std::min(dmin, v), dmax = std::max(dmax, v);
        if (dmin > dmax) dmin = 0.0, dmax = 1.0;
        if (std::isnan(lo)) lo = dmin;
        if (std::isnan(hi)) hi = dmax;
    }
    if (!(hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi)))) {
        const double d = std::max(0.01 * std::abs(lo), 1e-6);
        lo -= d, hi += d;
    }
    return {lo, hi};
}

int colour_level(double v, const ValueRange& range) {
    const double t = (v - range.lo) / (range.hi - range.lo);
    return std::clamp(int(t * kColourLevels), 0, kColourLevels - 1);
}

Rgb level_colour(ColourMap map, int level) {
    return colour_map_rgb(map, (level + 0.5) / kColourLevels);
}

// ---- the Figure: a Cairo image with text, axes and colour-bar helpers ----------------------------------

struct Rect {
    double x0, y0, x1, y1;  // px, y down
    double w() const { return x1 - x0; }
    double h() const { return y1 - y0; }
};

// Data to pixels along one axis (linear or log10).
struct Axis {
    double lo, hi;      // data range
    double p_lo, p_hi;  // pixel positions of lo and hi
    bool log = false;
    double to_px(double v) const {
        const double a = log ? std::log10(v) : v, l = log ? std::log10(lo) : lo,
                     h = log ? std::log10(hi) : hi;
        return p_lo + (a - l) / (h - l) * (p_hi - p_lo);
    }
};

class Figure {
  public:
    Figure(int width, int height, const Rgb& background)
        : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
          cr_(cairo_create(surface_)) {
        if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS)
            throw Error(fmt::format("cannot create a {} x {} picture", width, height));
        set_colour(background);
        cairo_paint(cr_);
        cairo_select_font_face(cr_, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    }
    ~Figure() {
        cairo_destroy(cr_);
        cairo_surface_destroy(surface_);
    }
    Figure(const Figure&) = delete;
    Figure& operator=(const Figure&) = delete;

    cairo_t* cr() const { return cr_; }
    cairo_surface_t* surface() const { return surface_; }
    void set_colour(const Rgb& c) { cairo_set_source_rgb(cr_, c.r, c.g, c.b); }

    // Text anchored at (x, y): ax = 0 / 0.5 / 1 for left / centre / right, ay the same for top / middle /
    // baseline (cap height ~0.73 em). angle in radians (-pi/2: reading upwards).
    void text(double x, double y, std::string_view s, double size, double ax, double ay, bool bold = false,
              double angle = 0.0) {
        const std::string str(s);
        cairo_save(cr_);
        cairo_select_font_face(cr_, "sans", CAIRO_FONT_SLANT_NORMAL,
                               bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr_, size);
        cairo_text_extents_t e;
        cairo_text_extents(cr_, str.c_str(), &e);
        cairo_translate(cr_, x, y);
        cairo_rotate(cr_, angle);
        cairo_move_to(cr_, -ax * e.x_advance, (1.0 - ay) * 0.73 * size);
        cairo_show_text(cr_, str.c_str());
        cairo_restore(cr_);
    }

    // Title lines (split at '\n') centred on x, the first cap line at y_top.
    void title(std::string_view title, double x, double y_top) {
        set_colour(kInk);
        double y = y_top;
        for (const auto& line : split_lines(title)) {
            text(x, y, line, kTitleSize, 0.5, 0.0, true);
            y += kTitleLine;
        }
    }

    // A frame around `plot`, ticks and tick labels outside it along the bottom (x) and left (y), axis labels.
    void axes(const Rect& plot, const Axis& x, std::span<const Tick> x_ticks, std::string_view x_label,
              const Axis& y, std::span<const Tick> y_ticks, std::string_view y_label, bool grid) {
        cairo_save(cr_);
        cairo_set_line_width(cr_, 1.0);
        if (grid) {
            cairo_set_source_rgb(cr_, 0.88, 0.88, 0.88);
            for (const auto& t : x_ticks)
                if (!t.label.empty()) line(snap(x.to_px(t.value)), plot.y0, snap(x.to_px(t.value)), plot.y1);
            for (const auto& t : y_ticks)
                if (!t.label.empty()) line(plot.x0, snap(y.to_px(t.value)), plot.x1, snap(y.to_px(t.value)));
        }
        set_colour(kInk);
        cairo_rectangle(cr_, snap(plot.x0), snap(plot.y0), std::round(plot.w()), std::round(plot.h()));
        cairo_stroke(cr_);
        double label_right = plot.x0;  // leftmost edge of the y tick labels
        for (const auto& t : x_ticks) {
            const double px = snap(x.to_px(t.value));
            line(px, plot.y1, px, plot.y1 + (t.label.empty() ? 3.0 : 6.0));
            if (!t.label.empty()) text(px, plot.y1 + 9.0, t.label, kTickSize, 0.5, 0.0);
        }
        for (const auto& t : y_ticks) {
            const double py = snap(y.to_px(t.value));
            line(plot.x0 - (t.label.empty() ? 3.0 : 6.0), py, plot.x0, py);
            if (!t.label.empty()) {
                text(plot.x0 - 9.0, py, t.label, kTickSize, 1.0, 0.5);
                label_right = std::min(label_right, plot.x0 - 9.0 - text_width(t.label, kTickSize));
            }
        }
        text(0.5 * (plot.x0 + plot.x1), plot.y1 + 30.0, x_label, kLabelSize, 0.5, 0.0);
        text(label_right - 8.0, 0.5 * (plot.y0 + plot.y1), y_label, kLabelSize, 0.5, 1.0, false,
             -0.5 * std::numbers::pi);
        cairo_restore(cr_);
    }

    // A vertical colour bar in `bar` (low values at the bottom), ticks and labels on its right, and the
    // label reading upwards beyond them.
    void colour_bar(const Rect& bar, ColourMap map, const ValueRange& range, std::string_view label) {
        cairo_save(cr_);
        const int rows = int(std::round(bar.h()));
        for (int k = 0; k < rows; ++k) {  // one pixel row per step, exact map colours
            set_colour(colour_map_rgb(map, (rows - 1 - k + 0.5) / rows));
            cairo_rectangle(cr_, bar.x0, bar.y0 + k, bar.w(), 1.0);
            cairo_fill(cr_);
        }
        set_colour(kInk);
        cairo_set_line_width(cr_, 1.0);
        cairo_rectangle(cr_, snap(bar.x0), snap(bar.y0), std::round(bar.w()), std::round(bar.h()));
        cairo_stroke(cr_);
        const Axis axis{range.lo, range.hi, bar.y1, bar.y0};
        double widest = 0.0;
        for (const auto& t : linear_ticks(range.lo, range.hi, std::max(3, rows / 90))) {
            const double py = snap(axis.to_px(t.value));
            line(bar.x1, py, bar.x1 + 5.0, py);
            text(bar.x1 + 8.0, py, t.label, kTickSize, 0.0, 0.5);
            widest = std::max(widest, text_width(t.label, kTickSize));
        }
        text(bar.x1 + 8.0 + widest + 10.0, 0.5 * (bar.y0 + bar.y1), label, kLabelSize, 0.5, 0.0, false,
             -0.5 * std::numbers::pi);
        cairo_restore(cr_);
    }

    double text_width(std::string_view s, double size, bool bold = false) {
        return measure_text(cr_, s, size, bold);
    }

    void line(double x0, double y0, double x1, double y1) {
        cairo_move_to(cr_, x0, y0);
        cairo_line_to(cr_, x1, y1);
        cairo_stroke(cr_);
    }

    // An arrow from (x0, y0) to the tip (x1, y1) in the current colour.
    void arrow(double x0, double y0, double x1, double y1, double head) {
        const double a = std::atan2(y1 - y0, x1 - x0), spread = 0.45;
        cairo_move_to(cr_, x0, y0);
        cairo_line_to(cr_, x1, y1);
        cairo_stroke(cr_);
        cairo_move_to(cr_, x1, y1);
        cairo_line_to(cr_, x1 - head * std::cos(a - spread), y1 - head * std::sin(a - spread));
        cairo_line_to(cr_, x1 - head * std::cos(a + spread), y1 - head * std::sin(a + spread));
        cairo_close_path(cr_);
        cairo_fill(cr_);
    }

    // PNG-encodes into memory and writes the file atomically.
    void save(const std::filesystem::path& path) {
        cairo_surface_flush(surface_);
        std::string png;
        const auto sink = [](void* closure, const unsigned char* data, unsigned int length) {
            static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
            return CAIRO_STATUS_SUCCESS;
        };
        const cairo_status_t status = cairo_surface_write_to_png_stream(surface_, sink, &png);
        if (status != CAIRO_STATUS_SUCCESS)
            throw Error(fmt::format("cannot encode {}: {}", path.string(), cairo_status_to_string(status)));
        write_file_atomic(path, png);
    }

    static double measure_text(cairo_t* cr, std::string_view s, double size, bool bold) {
        const std::string str(s);
        cairo_save(cr);
        cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                               bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, size);
        cairo_text_extents_t e;
        cairo_text_extents(cr, str.c_str(), &e);
        cairo_restore(cr);
        return e.x_advance;
    }

    static std::vector<std::string> split_lines(std::string_view s) {
        std::vector<std::string> lines;
        std::size_t start = 0;
        while (start <= s.size()) {
            const std::size_t end = std::min(s.find('\n', start), s.size());
            lines.emplace_back(s.substr(start, end - start));
            start = end + 1;
        }
        return lines;
    }

    // Pixel centre for crisp 1-px lines.
    static double snap(double p) { return std::floor(p) + 0.5; }

  private:
    cairo_surface_t* surface_;
    cairo_t* cr_;
};

// Direct pixel access for many tiny shapes: 14,000 antialiased discs of ~1 px radius drawn here cost a few
// ms, against ~30 ms as Cairo paths. Coverage of a pixel = clamp(r + 0.5 - distance to its centre, 0, 1),
// so a pixel whose centre lies 0.5 px inside the rim takes the disc's colour exactly.
class PixelCanvas {
  public:
    PixelCanvas(cairo_surface_t* surface, const Rect& clip) : surface_(surface) {
        cairo_surface_flush(surface_);
        data_ = cairo_image_surface_get_data(surface_);
        stride_ = cairo_image_surface_get_stride(surface_);
        i0_ = std::max(0, int(std::ceil(clip.x0 - 1e-9)));
        j0_ = std::max(0, int(std::ceil(clip.y0 - 1e-9)));
        i1_ = std::min(cairo_image_surface_get_width(surface_), int(std::floor(clip.x1 + 1e-9)));
        j1_ = std::min(cairo_image_surface_get_height(surface_), int(std::floor(clip.y1 + 1e-9)));
    }
    // Call when done, before Cairo draws on the surface again.
    void finish() { cairo_surface_mark_dirty(surface_); }

    void fill_disc(double cx, double cy, double r, const Rgb& c) {
        const double cr = 255.0 * c.r, cg = 255.0 * c.g, cb = 255.0 * c.b;
        const int ia = std::max(i0_, int(std::floor(cx - r - 0.5))),
                  ib = std::min(i1_, int(std::ceil(cx + r + 0.5)));
        const int ja = std::max(j0_, int(std::floor(cy - r - 0.5))),
                  jb = std::min(j1_, int(std::ceil(cy + r + 0.5)));
        for (int j = ja; j < jb; ++j) {
            auto* row = reinterpret_cast<std::uint32_t*>(data_ + std::ptrdiff_t(j) * stride_);
            const double dy = j + 0.5 - cy;
            for (int i = ia; i < ib; ++i) {
                const double dx = i + 0.5 - cx;
                const double cov = std::clamp(r + 0.5 - std::sqrt(dx * dx + dy * dy), 0.0, 1.0);
                if (cov <= 0.0) continue;
                const std::uint32_t old = row[i];
                const auto mix = [cov](double src, std::uint32_t dst) {
                    return std::uint32_t(std::lround(src * cov + double(dst & 255u) * (1.0 - cov)));
                };
                row[i] = 0xff000000u | mix(cr, old >> 16) << 16 | mix(cg, old >> 8) << 8 | mix(cb, old);
            }
        }
    }

  private:
    cairo_surface_t* surface_;
    unsigned char* data_ = nullptr;
    int stride_ = 0, i0_ = 0, j0_ = 0, i1_ = 0, j1_ = 0;
};

// Width of the widest title line, measured on a scratch surface.
double title_width(std::string_view title) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    cairo_t* cr = cairo_create(s);
    double w = 0.0;
    for (const auto& line : Figure::split_lines(title))
        w = std::max(w, Figure::measure_text(cr, line, kTitleSize, true));
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return w;
}

std::size_t title_lines(std::string_view title) {
    return title.empty() ? 0 : Figure::split_lines(title).size();
}

// ---- bed pictures ----------------------------------------------------------------------------------------

// A bed picture: the Figure with the bed's rectangle, its axes in metres and the title drawn.
struct BedFigure {
    BedPictureLayout layout;
    Figure figure;
    Axis x, y;
    Rect bed;
    std::string vertical_label;

    BedFigure(const BedPictureOptions& o, bool colour_bar)
        : layout(bed_picture_layout(o, colour_bar)),
          figure(layout.width_px, layout.height_px, o.background),
          x{0.0, o.bed_width, layout.bed.x0, layout.bed.x1},
          y{0.0, o.bed_height, layout.bed.y1, layout.bed.y0},
          bed{layout.bed.x0, layout.bed.y0, layout.bed.x1, layout.bed.y1},
          vertical_label(o.vertical_axis_label) {
        figure.title(o.title, 0.5 * layout.width_px, kMarginTopPad);
    }

    // Clip drawing to the bed (call before drawing its content, then end_content()).
    void begin_content() {
        cairo_save(figure.cr());
        cairo_rectangle(figure.cr(), bed.x0, bed.y0, bed.w(), bed.h());
        cairo_clip(figure.cr());
    }
    void end_content() { cairo_restore(figure.cr()); }

    void decorate_axes() {
        const int target_y = std::max(4, int(bed.h() / 110.0)), target_x = std::max(3, int(bed.w() / 100.0));
        const auto xt = linear_ticks(x.lo, x.hi, target_x), yt = linear_ticks(y.lo, y.hi, target_y);
        figure.axes(bed, x, xt, "x (m)", y, yt, vertical_label, false);
    }
    // The blocked parts of the plate: a bar inside the bed's bottom edge, black and yellow stripes.
    void mark_blocked_plate(const BedPictureOptions& o) {
        cairo_t* cr = figure.cr();
        const double h = std::max(5.0, std::round(0.012 * bed.h()));
        for (std::size_t k = 0; k + 1 < o.blocked_plate.size(); k += 2) {
            const double a = std::max(bed.x0, x.to_px(o.blocked_plate[k]));
            const double b = std::min(bed.x1, x.to_px(o.blocked_plate[k + 1]));
            if (!(b > a)) continue;
            cairo_save(cr);
            cairo_rectangle(cr, a, bed.y1 - h, b - a, h);
            cairo_clip(cr);
            cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
            cairo_paint(cr);
            cairo_set_source_rgb(cr, 1.0, 0.82, 0.0);
            cairo_set_line_width(cr, 0.35 * h);
            for (double s = a - h; s < b + h; s += h) {
                cairo_move_to(cr, s, bed.y1);
                cairo_line_to(cr, s + h, bed.y1 - h);
            }
            cairo_stroke(cr);
            cairo_restore(cr);
        }
    }
    void decorate_bar(const BedPictureOptions& o, const ValueRange& range) {
        const Rect bar{bed.x1 + kBarGap, bed.y0, bed.x1 + kBarGap + kBarWidth, bed.y1};
        figure.colour_bar(bar, o.colour_map, range, o.value_label);
    }
};

void check_finite_options(const BedPictureOptions& o) {
    if (!(o.bed_width > 0.0) || !(o.bed_height > 0.0) || o.bed_height_px < 16 || o.bed_height_px > 8000)
        throw Error(fmt::format("bed picture: bad bed size {} x {} m at {} px", o.bed_width, o.bed_height,
                                o.bed_height_px));
}

void check_cells(std::string_view what, int nx, int ny, std::size_t got) {
    if (nx <= 0 || ny <= 0 || got != std::size_t(nx) * std::size_t(ny))
        throw Error(fmt::format("{}: {} values for a {} x {} grid", what, got, nx, ny));
}

// Draws the arrows of `v` over the bed; returns the scale used (px per m/s).
double draw_vectors(BedFigure& f, const CellVectors& v) {
    check_cells("vector picture", v.nx, v.ny, v.vx.size());
    check_cells("vector picture", v.nx, v.ny, v.vy.size());
    const double cw = f.bed.w() / v.nx, ch = f.bed.h() / v.ny;
    double scale = v.scale * f.layout.pixels_per_metre;
    if (!(scale > 0.0)) {
        double s_max = 0.0;
        for (std::size_t c = 0; c < v.vx.size(); ++c)
            if (std::isfinite(v.vx[c]) && std::isfinite(v.vy[c]))
                s_max = std::max(s_max, std::hypot(v.vx[c], v.vy[c]));
        scale = s_max > 0.0 ? 0.9 * std::min(cw, ch) / s_max : 0.0;
    }
    cairo_t* cr = f.figure.cr();
    cairo_save(cr);
    cairo_set_line_width(cr, std::clamp(0.12 * std::min(cw, ch), 0.8, 1.6));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int j = 0; j < v.ny; ++j)
        for (int i = 0; i < v.nx; ++i) {
            const std::size_t c = std::size_t(i) + std::size_t(v.nx) * j;
            if (!std::isfinite(v.vx[c]) || !std::isfinite(v.vy[c])) continue;
            const double x0 = f.bed.x0 + (i + 0.5) * cw, y0 = f.bed.y1 - (j + 0.5) * ch;
            const double dx = v.vx[c] * scale, dy = -v.vy[c] * scale, len = std::hypot(dx, dy);
            if (len < 0.5) continue;
            f.figure.set_colour(v.vy[c] >= 0.0 ? kUpBlue : kDownRed);
            f.figure.arrow(x0, y0, x0 + dx, y0 + dy, std::clamp(0.35 * len, 2.0, 0.5 * std::min(cw, ch)));
        }
    cairo_restore(cr);
    return scale;
}

}  // namespace

Rgb colour_map_rgb(ColourMap map, double t) {
    if (std::isnan(t)) return kNoDataGrey;
    t = std::clamp(t, 0.0, 1.0);
    if (map == ColourMap::kJet) {
        const auto ramp = [](double v) { return std::clamp(v, 0.0, 1.0); };
        return {ramp(1.5 - std::abs(4.0 * t - 3.0)), ramp(1.5 - std::abs(4.0 * t - 2.0)),
                ramp(1.5 - std::abs(4.0 * t - 1.0))};
    }
    // viridis (matplotlib), 11 stops, linear in between
    static constexpr std::array<std::array<int, 3>, 11> kStops{{{68, 1, 84},
                                                                {72, 36, 117},
                                                                {65, 68, 135},
                                                                {53, 95, 141},
                                                                {42, 120, 142},
                                                                {33, 145, 140},
                                                                {34, 168, 132},
                                                                {68, 191, 112},
                                                                {122, 209, 81},
                                                                {189, 223, 38},
                                                                {253, 231, 37}}};
    const double s = t * (kStops.size() - 1);
    const std::size_t k = std::min(std::size_t(s), kStops.size() - 2);
    const auto rgb = [](const std::array<int, 3>& c) {
        return Rgb{c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
    };
    return lerp(rgb(kStops[k]), rgb(kStops[k + 1]), s - double(k));
}

BedPictureLayout bed_picture_layout(const BedPictureOptions& o, bool colour_bar) {
    check_finite_options(o);
    BedPictureLayout l;
    l.pixels_per_metre = o.bed_height_px / o.bed_height;
    const double bed_w = std::round(o.bed_width * l.pixels_per_metre);
    const double top = kMarginTopPad + kTitleLine * double(title_lines(o.title)) + 6.0;
    const double right = colour_bar ? kBarGap + kBarWidth + kBarRight : kLegendRight;
    double width = kMarginLeft + bed_w + right;
    const double needed = title_width(o.title) + 24.0;
    const double extra = std::max(0.0, needed - width);
    width += extra;
    l.bed = {std::round(kMarginLeft + 0.5 * extra), std::round(top), 0.0, 0.0};
    l.bed.x1 = l.bed.x0 + bed_w;
    l.bed.y1 = l.bed.y0 + o.bed_height_px;
    l.width_px = int(std::ceil(width));
    l.height_px = int(std::ceil(l.bed.y1 + kMarginBottom));
    return l;
}

void render_particles_png(const std::filesystem::path& path, const BedPictureOptions& options,
                          std::span<const double> x, std::span<const double> y,
                          std::span<const double> radius, std::span<const double> values) {
    const std::size_t n = x.size();
    if (y.size() != n || values.size() != n || (radius.size() != n && radius.size() != 1))
        throw Error(fmt::format("particle picture: x, y, radius, values have {}, {}, {}, {} values", n,
                                y.size(), radius.size(), values.size()));
    BedFigure f(options, true);
    const ValueRange range = value_range(values, options.value_min, options.value_max);

    // Draw in order of colour level (counting sort), NaN (grey) first, so the hottest particles land on top
    // and hot spots stay visible where particles overlap.
    std::vector<int> level(n), start(kColourLevels + 2, 0);
    for (std::size_t p = 0; p < n; ++p) {
        level[p] = std::isnan(values[p]) ? 0 : 1 + colour_level(values[p], range);
        ++start[level[p] + 1];
    }
    for (int k = 0; k <= kColourLevels; ++k) start[k + 1] += start[k];
    std::vector<std::int32_t> order(n);
    for (std::size_t p = 0; p < n; ++p) order[start[level[p]]++] = std::int32_t(p);

    PixelCanvas canvas(f.figure.surface(), f.bed);
    const double ppm = f.layout.pixels_per_metre;
    for (const std::int32_t q : order) {
        const std::size_t p = std::size_t(q);
        const Rgb c = level[p] == 0 ? kNoDataGrey : level_colour(options.colour_map, level[p] - 1);
        const double r = std::max(0.5, (radius.size() == 1 ? radius[0] : radius[p]) * ppm);
        canvas.fill_disc(f.x.to_px(x[p]), f.y.to_px(y[p]), r, c);
    }
    canvas.finish();
    f.decorate_axes();
    f.mark_blocked_plate(options);
    f.decorate_bar(options, range);
    f.figure.save(path);
}

void render_cell_field_png(const std::filesystem::path& path, const BedPictureOptions& options, int nx,
                           int ny, std::span<const double> values, const CellVectors* overlay) {
    check_cells("cell picture", nx, ny, values.size());
    BedFigure f(options, true);
    const ValueRange range = value_range(values, options.value_min, options.value_max);
    cairo_t* cr = f.figure.cr();
    f.begin_content();
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);  // no seams between neighbouring cells
    const double cw = f.bed.w() / nx, ch = f.bed.h() / ny;
    for (int j = 0; j < ny; ++j) {
        const double y0 = std::round(f.bed.y1 - (j + 1) * ch), y1 = std::round(f.bed.y1 - j * ch);
        for (int i = 0; i < nx; ++i) {
            const double v = values[std::size_t(i) + std::size_t(nx) * j];
            if (std::isnan(v)) continue;
            const double x0 = std::round(f.bed.x0 + i * cw), x1 = std::round(f.bed.x0 + (i + 1) * cw);
            f.figure.set_colour(level_colour(options.colour_map, colour_level(v, range)));
            cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
            cairo_fill(cr);
        }
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    if (overlay) draw_vectors(f, *overlay);
    f.end_content();
    f.decorate_axes();
    f.mark_blocked_plate(options);
    f.decorate_bar(options, range);
    f.figure.save(path);
}

void render_vectors_png(const std::filesystem::path& path, const BedPictureOptions& options,
                        const CellVectors& vectors) {
    BedFigure f(options, false);
    f.begin_content();
    const double scale = draw_vectors(f, vectors);
    f.end_content();
    f.decorate_axes();
    f.mark_blocked_plate(options);

    // Legend on the right: what blue and red mean, and a reference arrow.
    Figure& fig = f.figure;
    const double lx = f.bed.x1 + 22.0;
    double ly = f.bed.y0 + 6.0;
    fig.set_colour(kInk);
    fig.text(lx, ly, "solid velocity", kLabelSize, 0.0, 0.0, true);
    ly += 30.0;
    cairo_set_line_width(fig.cr(), 1.6);
    for (const bool up : {true, false}) {
        fig.set_colour(up ? kUpBlue : kDownRed);
        fig.arrow(lx + 8.0, up ? ly + 10.0 : ly - 10.0, lx + 8.0, up ? ly - 10.0 : ly + 10.0, 6.0);
        fig.set_colour(kInk);
        fig.text(lx + 24.0, ly, up ? "upward" : "downward", kLabelSize, 0.0, 0.5);
        ly += 32.0;
    }
    if (scale > 0.0) {
        // A round speed whose arrow is about as long as the longest drawn.
        const double cell = std::min(f.bed.w() / vectors.nx, f.bed.h() / vectors.ny);
        const double s_ref = std::max(nice_step(0.9 * cell / scale, 1), 1e-12);
        const double len = s_ref * scale;
        fig.set_colour(kInk);
        fig.arrow(lx, ly, lx + len, ly, std::clamp(0.35 * len, 2.0, 8.0));
        fig.text(lx + len + 8.0, ly, fmt::format("{:g} m/s", s_ref), kLabelSize, 0.0, 0.5);
    }
    fig.save(path);
}

std::vector<double> cell_mean(int nx, int ny, double width, double height, std::span<const double> x,
                              std::span<const double> y, std::span<const double> values) {
    if (nx <= 0 || ny <= 0 || y.size() != x.size() || values.size() != x.size())
        throw Error(fmt::format("cell_mean: {} x {} grid, {} x, {} y, {} values", nx, ny, x.size(), y.size(),
                                values.size()));
    std::vector<double> sum(std::size_t(nx) * ny, 0.0);
    std::vector<int> count(sum.size(), 0);
    for (std::size_t p = 0; p < x.size(); ++p) {
        const int i = std::clamp(int(std::floor(x[p] / width * nx)), 0, nx - 1);
        const int j = std::clamp(int(std::floor(y[p] / height * ny)), 0, ny - 1);
        sum[std::size_t(i) + std::size_t(nx) * j] += values[p];
        ++count[std::size_t(i) + std::size_t(nx) * j];
    }
    for (std::size_t c = 0; c < sum.size(); ++c) sum[c] = count[c] > 0 ? sum[c] / count[c] : kNaN;
    return sum;
}

void render_line_plot_png(const std::filesystem::path& path, const LinePlotOptions& o,
                          std::span<const LineSeries> series) {
    static constexpr std::array<Rgb, 10> kPalette{{{0.122, 0.467, 0.706},
                                                   {1.000, 0.498, 0.055},
                                                   {0.173, 0.627, 0.173},
                                                   {0.839, 0.153, 0.157},
                                                   {0.580, 0.404, 0.741},
                                                   {0.549, 0.337, 0.294},
                                                   {0.890, 0.467, 0.761},
                                                   {0.498, 0.498, 0.498},
                                                   {0.737, 0.741, 0.133},
                                                   {0.090, 0.745, 0.812}}};
    if (o.width_px < 200 || o.height_px < 150 || o.width_px > 8000 || o.height_px > 8000)
        throw Error(fmt::format("line plot: bad size {} x {} px", o.width_px, o.height_px));
    const auto usable = [&](double xv, double yv) {
        return std::isfinite(xv) && std::isfinite(yv) && (!o.log_y || yv > 0.0);
    };
    // Data ranges.
    double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
    for (const auto& s : series) {
        if (s.x.size() != s.y.size())
            throw Error(
                fmt::format("line plot: series '{}' has {} x and {} y", s.name, s.x.size(), s.y.size()));
        for (std::size_t k = 0; k < s.x.size(); ++k)
            if (usable(s.x[k], s.y[k])) {
                x_lo = std::min(x_lo, s.x[k]), x_hi = std::max(x_hi, s.x[k]);
                y_lo = std::min(y_lo, s.y[k]), y_hi = std::max(y_hi, s.y[k]);
            }
    }
    if (x_lo > x_hi) x_lo = 0.0, x_hi = 1.0, y_lo = o.log_y ? 0.1 : 0.0, y_hi = 1.0;
    if (!std::isnan(o.x_min)) x_lo = o.x_min;
    if (!std::isnan(o.x_max)) x_hi = o.x_max;
    if (!(x_hi > x_lo)) x_lo -= 0.5, x_hi += 0.5;
    const double top = kMarginTopPad + kTitleLine * double(title_lines(o.title)) + 10.0;
    const Rect plot{std::round(kMarginLeft + 8.0), std::round(top), std::round(o.width_px - 28.0),
                    std::round(o.height_px - kMarginBottom - 6.0)};
    const int y_tick_target = std::max(3, int(plot.h() / 70.0));
    double y_step = 0.0;  // linear axis: the tick step; auto ends are snapped to it
    const bool y_auto_lo = std::isnan(o.y_min), y_auto_hi = std::isnan(o.y_max);
    if (!y_auto_lo) y_lo = o.y_min;
    if (!y_auto_hi) y_hi = o.y_max;
    if (o.log_y) {
        if (!(y_lo > 0.0)) y_lo = y_hi > 0.0 ? y_hi * 1e-3 : 0.1;
        if (!(y_hi > y_lo)) y_hi = y_lo * 10.0;
        if (y_auto_lo) y_lo = std::pow(10.0, std::floor(std::log10(y_lo) + 1e-9));
        if (y_auto_hi) y_hi = std::pow(10.0, std::ceil(std::log10(y_hi) - 1e-9));
        if (!(y_hi > y_lo)) y_hi = y_lo * 10.0;
    } else {
        if (!(y_hi - y_lo > 1e-12 * std::max(std::abs(y_lo), std::abs(y_hi)))) {
            const double d = std::max(0.05 * std::abs(y_lo), 1e-6);
            y_lo -= d, y_hi += d;
        }
        y_step = nice_step(y_hi - y_lo, y_tick_target);
        if (y_auto_lo) y_lo = std::floor(y_lo / y_step + 1e-9) * y_step;
        if (y_auto_hi) y_hi = std::ceil(y_hi / y_step - 1e-9) * y_step;
    }

    Figure fig(o.width_px, o.height_px, {1.0, 1.0, 1.0});
    fig.title(o.title, 0.5 * (plot.x0 + plot.x1), kMarginTopPad);
    const Axis ax{x_lo, x_hi, plot.x0, plot.x1};
    const Axis ay{y_lo, y_hi, plot.y1, plot.y0, o.log_y};
    const auto xt = linear_ticks(x_lo, x_hi, std::max(3, int(plot.w() / 100.0)));
    const auto yt = o.log_y ? log_ticks(y_lo, y_hi) : linear_ticks_every(y_lo, y_hi, y_step);
    fig.axes(plot, ax, xt, o.x_label, ay, yt, o.y_label, true);

    cairo_t* cr = fig.cr();
    cairo_save(cr);
    cairo_rectangle(cr, plot.x0, plot.y0, plot.w(), plot.h());
    cairo_clip(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (std::size_t s = 0; s < series.size(); ++s) {
        fig.set_colour(kPalette[s % kPalette.size()]);
        bool pen_down = false;
        const LineSeries& ls = series[s];
        if (ls.markers) {
            for (std::size_t k = 0; k < ls.x.size(); ++k)
                if (usable(ls.x[k], ls.y[k])) {
                    cairo_new_sub_path(cr);
                    cairo_arc(cr, ax.to_px(ls.x[k]), ay.to_px(ls.y[k]), 1.5, 0.0, 2.0 * std::numbers::pi);
                }
            cairo_fill(cr);
            continue;
        }
        for (std::size_t k = 0; k < ls.x.size(); ++k) {
            if (!usable(ls.x[k], ls.y[k])) {
                pen_down = false;
                continue;
            }
            const double px = ax.to_px(ls.x[k]), py = ay.to_px(ls.y[k]);
            if (pen_down)
                cairo_line_to(cr, px, py);
            else
                cairo_move_to(cr, px, py);
            pen_down = true;
        }
        cairo_stroke(cr);
    }
    cairo_restore(cr);

    // Legend inside the plot, in the corner that hides the fewest data points.
    if (!series.empty()) {
        double widest = 0.0;
        for (const auto& s : series) widest = std::max(widest, fig.text_width(s.name, kLabelSize));
        const double row = 20.0, bw = widest + 48.0, bh = row * double(series.size()) + 10.0;
        double bx = plot.x1 - bw - 10.0, by = plot.y0 + 10.0;
        std::size_t fewest = SIZE_MAX;
        for (const bool right : {true, false})
            for (const bool upper : {true, false}) {
                const double cx = right ? plot.x1 - bw - 10.0 : plot.x0 + 10.0;
                const double cy = upper ? plot.y0 + 10.0 : plot.y1 - bh - 10.0;
                std::size_t hidden = 0;
                for (const auto& ls : series)
                    for (std::size_t k = 0; k < ls.x.size(); ++k) {
                        if (!usable(ls.x[k], ls.y[k])) continue;
                        const double px = ax.to_px(ls.x[k]), py = ay.to_px(ls.y[k]);
                        hidden += px >= cx - 4 && px <= cx + bw + 4 && py >= cy - 4 && py <= cy + bh + 4;
                    }
                if (hidden < fewest) fewest = hidden, bx = cx, by = cy;
            }
        cairo_rectangle(cr, std::floor(bx) + 0.5, std::floor(by) + 0.5, std::round(bw), std::round(bh));
        cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        for (std::size_t s = 0; s < series.size(); ++s) {
            const double yy = by + 5.0 + row * (double(s) + 0.5);
            fig.set_colour(kPalette[s % kPalette.size()]);
            cairo_set_line_width(cr, 2.0);
            fig.line(bx + 8.0, yy, bx + 32.0, yy);
            fig.set_colour(kInk);
            fig.text(bx + 40.0, yy, series[s].name, kLabelSize, 0.0, 0.5);
        }
    }
    fig.save(path);
}

}  // namespace hotbed
