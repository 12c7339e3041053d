#include "hotbed/io/report_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "hotbed/core/error.hpp"
#include "hotbed/io/output_files.hpp"
#include "hotbed/io/run_directory.hpp"

namespace hotbed {

namespace fs = std::filesystem;

namespace {

// --- what the run directory holds -----------------------------------------------------------------------

// case.resolved.toml, summary.json and timeseries.csv, read once for the whole page.
struct RunFiles {
    fs::path dir;
    bool has_case = false;
    std::map<std::string, std::string> values;  // case.resolved.toml
    std::string case_error;                     // where case.resolved.toml stops being TOML
    std::optional<std::string> summary_text;
    std::vector<JsonField> summary;
    std::string summary_error;  // where summary.json stops being a flat object
    CsvTable series;            // timeseries.csv

    const JsonField* field(std::string_view key) const { return find_field(summary, key); }
    const std::string* value(const std::string& key) const {
        const auto it = values.find(key);
        return it == values.end() ? nullptr : &it->second;
    }
    double number(const std::string& key) const {
        const std::string* v = value(key);
        return v ? parse_number(*v).value_or(NAN) : double(NAN);
    }
    bool is_on(const std::string& key) const {
        const std::string* v = value(key);
        return v && *v == "true";
    }
    double cell(std::size_t row, std::string_view column) const {
        const int c = series.column(column);
        return c < 0 ? double(NAN) : series.rows[row][std::size_t(c)];
    }
};

RunFiles read_run_files(const fs::path& dir) {
    RunFiles f;
    f.dir = dir;
    if (const std::optional<std::string> text = read_text_file(dir / "case.resolved.toml")) {
        f.has_case = true;
        try {
            f.values = read_toml_values(*text, (dir / "case.resolved.toml").string());
        } catch (const Error& e) {
            f.case_error = e.what();
        }
    }
    f.summary_text = read_text_file(dir / "summary.json");
    if (f.summary_text) {
        FlatJson j = read_flat_json(*f.summary_text, (dir / "summary.json").string());
        f.summary = std::move(j.fields);
        f.summary_error = std::move(j.error);
    }
    f.series = read_csv_table(dir / "timeseries.csv");
    return f;
}

// --- timeseries.csv: the hottest moment ------------------------------------------------------------------

struct PeakTemperature {
    bool found = false;
    double temperature = 0, t = 0, x = NAN, y = NAN;
    std::size_t rows = 0;
    double last_t = NAN;
};

PeakTemperature peak_temperature(const RunFiles& f) {
    PeakTemperature p;
    p.rows = f.series.rows.size();
    for (std::size_t r = 0; r < p.rows; ++r) {
        p.last_t = f.cell(r, "t");
        const double temperature = f.cell(r, "max_particle_temperature");
        if (std::isfinite(temperature) && (!p.found || temperature > p.temperature)) {
            p.found = true;
            p.temperature = temperature;
            p.t = p.last_t;
            p.x = f.cell(r, "max_particle_x");
            p.y = f.cell(r, "max_particle_y");
        }
    }
    return p;
}

// Where a point of the bed [0, width] x [0, height] lies, in words: near a wall means closer to it than
// near_x (side walls) or near_y (the distributor).
std::string place_in_words(double x, double y, double width, double near_x, double near_y) {
    const bool bottom = y < near_y, left = x<near_x, right = x> width - near_x;
    const std::string at = fmt::format("(x = {:.1f} mm, y = {:.1f} mm)", 1e3 * x, 1e3 * y);
    if (bottom && left) return "in the bottom left corner " + at;
    if (bottom && right) return "in the bottom right corner " + at;
    if (bottom) return "on the distributor " + at;
    if (left) return "at the left wall " + at;
    if (right) return "at the right wall " + at;
    return "inside the bed " + at;
}

// --- particles.pvd / grid.pvd: snapshot index -> time ----------------------------------------------------

// The trailing number of a file name's stem ("snapshots/particles_00012.vtp" -> 12).
std::optional<long> trailing_index(std::string_view name) {
    std::string stem = fs::path(std::string(name)).stem().string();
    std::size_t e = stem.size(), b = e;
    while (b > 0 && std::isdigit(static_cast<unsigned char>(stem[b - 1]))) --b;
    if (b == e) return std::nullopt;
    return std::strtol(stem.c_str() + b, nullptr, 10);
}

std::map<long, double> read_snapshot_times(const fs::path& pvd) {
    std::map<long, double> times;
    const std::optional<std::string> text = read_text_file(pvd);
    if (!text) return times;
    static const std::regex data_set(R"(<DataSet\b[^>]*>)");
    static const std::regex timestep(R"(\btimestep\s*=\s*"([^"]*)\")");
    static const std::regex file(R"(\bfile\s*=\s*"([^"]*)\")");
    for (auto m = std::sregex_iterator(text->begin(), text->end(), data_set); m != std::sregex_iterator();
         ++m) {
        const std::string tag = m->str();
        std::smatch t, f;
        if (!std::regex_search(tag, t, timestep) || !std::regex_search(tag, f, file)) continue;
        const std::optional<long> k = trailing_index(f[1].str());
        const std::optional<double> v = parse_number(t[1].str());
        if (k && v) times.emplace(*k, *v);
    }
    return times;
}

// --- pictures -------------------------------------------------------------------------------------------

std::string end_picture_label(const std::string& file) {
    if (file == "temperature.png") return "mean and hottest particle temperature";
    if (file == "mixing.png") return "degree of mixing (Eqs. 9-12)";
    if (file == "solid_velocity.png") return "time-averaged solid velocity (blue up, red down)";
    if (file == "lumps.png") return "the largest agglomerate's particles and the number of agglomerates";
    if (file == "size_distribution.png") return "mass fraction by diameter class, at the start and the end";
    if (file == "temperature_by_size.png")
        return "particle temperature against diameter at the end, by class";
    return "";
}

// The "Lumps" section (issue 15): whether and when the bed was flagged defluidized, and the history of the
// largest agglomerate from timeseries.csv (at most 16 rows, evenly spaced, the last row included).
std::string lumps_section(const RunFiles& f) {
    const std::vector<JsonField>& summary = f.summary;
    std::string h = "<section>\n<h2>Lumps</h2>\n";
    const JsonField* when = find_field(summary, "defluidized_at");
    const JsonField* cause = find_field(summary, "defluidization_cause");
    if (when && when->value != "null")
        h += fmt::format(
            "<p class=\"headline\">The bed was flagged <b>defluidized at t = {} s</b> ({}).</p>\n",
            html_escape(format_number(when->value)), html_escape(cause ? cause->value : ""));
    else if (summary.empty())
        h += "<p class=\"note\">No summary.json.</p>\n";
    else
        h += "<p class=\"headline\">The bed was not flagged defluidized.</p>\n";
    const CsvTable& t = f.series;
    const char* names[] = {"t",
                           "bonds",
                           "agglomerates",
                           "largest_agglomerate_particles",
                           "largest_agglomerate_mass",
                           "largest_agglomerate_x",
                           "largest_agglomerate_y",
                           "largest_agglomerate_formed",
                           "pressure_drop_over_weight"};
    int index[9];
    bool complete = !t.rows.empty();
    for (int k = 0; k < 9; ++k) complete = complete && (index[k] = t.column(names[k])) >= 0;
    if (!complete) return h + "<p class=\"note\">No agglomerate history (timeseries.csv).</p>\n</section>\n";
    h += "<p>The largest agglomerate (heaviest bonded cluster) over the run:</p>\n<table>\n<tr><th>t (s)</th>"
         "<th>bonds</th><th>agglomerates</th><th>largest: particles</th><th>mass (kg)</th><th>x (m)</th>"
         "<th>y (m)</th><th>formed (s)</th><th>pressure drop / weight</th></tr>\n";
    const std::size_t n = t.rows.size(), shown = std::min<std::size_t>(n, 16);
    for (std::size_t r = 0; r < shown; ++r) {
        const std::vector<double>& row = t.rows[shown == 1 ? n - 1 : r * (n - 1) / (shown - 1)];
        h += "<tr>";
        for (int k = 0; k < 9; ++k) {
            const double v = row[std::size_t(index[k])];
            h += fmt::format("<td class=\"num\">{}</td>",
                             std::isfinite(v) ? format_number(fmt::format("{:.4g}", v)) : "&ndash;");
        }
        h += "</tr>\n";
    }
    return h +
           "</table>\n<p class=\"note\">Every agglomerate at each snapshot: "
           "<code>snapshots/agglomerates_*.csv</code>; pictures coloured by agglomerate: "
           "<code>pictures/agglomerates_*.png</code>.</p>\n</section>\n";
}

// The hot spots by particle size (issue 13): the classes of size_distribution.csv at its last time, those
// holding particles, with the class of the hottest particle and the class of the hottest mean named.
std::string size_section(const fs::path& run_dir) {
    const CsvTable t = read_csv_table(run_dir / "size_distribution.csv");
    const char* names[] = {
        "t",         "d_lower", "d_upper", "count", "mass_fraction", "mean_temperature", "max_temperature",
        "hottest_id"};
    int index[8];
    bool complete = !t.rows.empty();
    for (int k = 0; k < 8; ++k) complete = complete && (index[k] = t.column(names[k])) >= 0;
    if (!complete) return "";
    auto at = [&](const std::vector<double>& row, int k) { return row[std::size_t(index[k])]; };
    const double t_last = at(t.rows.back(), 0);
    std::vector<const std::vector<double>*> last;
    for (const std::vector<double>& row : t.rows)
        if (at(row, 0) == t_last && at(row, 3) > 0) last.push_back(&row);
    std::string h = "<section>\n<h2>Hot spots by particle size</h2>\n";
    if (last.empty()) return h + "<p class=\"note\">No particles in size_distribution.csv.</p>\n</section>\n";
    const std::vector<double>* hottest = last.front();
    const std::vector<double>* warmest = last.front();
    for (const std::vector<double>* row : last) {
        if (at(*row, 6) > at(*hottest, 6)) hottest = row;
        if (at(*row, 5) > at(*warmest, 5)) warmest = row;
    }
    auto mm = [](double d) { return fmt::format("{:.3g}", d * 1e3); };
    h += fmt::format(
        "<p class=\"headline\">At t = {:.3g} s the hottest particle ({:.2f} K) is in the class "
        "<b>{}&ndash;{} mm</b>; the class of the hottest mean ({:.2f} K) is {}&ndash;{} mm.</p>\n",
        t_last, at(*hottest, 6), mm(at(*hottest, 1)), mm(at(*hottest, 2)), at(*warmest, 5),
        mm(at(*warmest, 1)), mm(at(*warmest, 2)));
    h += "<table>\n<tr><th>diameter (mm)</th><th>particles</th><th>mass fraction</th><th>mean temperature "
         "(K)</th>"
         "<th>hottest particle (K)</th><th>its id</th></tr>\n";
    for (const std::vector<double>* row : last)
        h += fmt::format(
            "<tr><td>{}&ndash;{}</td><td class=\"num\">{:.0f}</td><td class=\"num\">{:.4f}</td>"
            "<td class=\"num\">{:.2f}</td><td class=\"num\">{:.2f}</td><td class=\"num\">{:.0f}</td>"
            "</tr>\n",
            mm(at(*row, 1)), mm(at(*row, 2)), at(*row, 3), at(*row, 4), at(*row, 5), at(*row, 6),
            at(*row, 7));
    return h +
           "</table>\n<p class=\"note\">The classes holding particles at the last row of "
           "<code>size_distribution.csv</code> (every class at every output row there); pictures: "
           "<code>pictures/size_distribution.png</code>, <code>pictures/temperature_by_size.png</code>, "
           "<code>pictures/particles_d_*.png</code>.</p>\n</section>\n";
}

// --- the Events section: the run's story -----------------------------------------------------------------

// A hot spot: the hottest particle this far above the bed's mean (issue 26's mark for pe_reactor_short).
constexpr double kHotSpotExcess = 10.0;  // K

std::string time_text(double t) {
    return fmt::format("{:.4g}", t);
}

// Where a point is, in words, and whether it lies over a blocked part of the plate (distributor.blocked).
std::string where_text(const RunFiles& f, double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return "";
    const double width = f.number("bed.width"), d = f.number("particles.diameter");
    std::string s = std::isfinite(width) && std::isfinite(d)
                        ? place_in_words(x, y, width, 2 * d, 2 * d)
                        : fmt::format("at x = {:.1f} mm, y = {:.1f} mm", 1e3 * x, 1e3 * y);
    const std::string* blocked = f.value("distributor.blocked");
    const std::vector<double> ranges = blocked ? toml_number_list(*blocked) : std::vector<double>{};
    for (std::size_t k = 0; k + 1 < ranges.size(); k += 2)
        if (x >= ranges[k] && x <= ranges[k + 1]) return s + ", over the blocked plate";
    return s;
}

// The first row of the time series where `hit(row)` holds; npos when none.
template <class Hit>
std::size_t first_row(const RunFiles& f, Hit hit) {
    for (std::size_t r = 0; r < f.series.rows.size(); ++r)
        if (hit(r)) return r;
    return std::string::npos;
}

RunEvent event_at(const RunFiles& f, std::string kind, std::size_t row, double x, double y,
                  std::string what) {
    RunEvent e;
    e.kind = std::move(kind);
    e.happened = true;
    e.t = f.cell(row, "t");
    e.x = x, e.y = y;
    e.where = where_text(f, x, y);
    e.what = std::move(what);
    return e;
}

RunEvent not_seen(std::string kind, std::string what) {
    RunEvent e;
    e.kind = std::move(kind);
    e.what = std::move(what);
    return e;
}

// The first row where the hottest particle is kHotSpotExcess above the bed's mean.
void hot_spot_event(const RunFiles& f, std::vector<RunEvent>& events) {
    if (f.series.column("max_particle_temperature") < 0 || f.series.column("mean_particle_temperature") < 0)
        return;
    auto excess = [&](std::size_t r) {
        return f.cell(r, "max_particle_temperature") - f.cell(r, "mean_particle_temperature");
    };
    const std::size_t r = first_row(f, [&](std::size_t k) { return excess(k) >= kHotSpotExcess; });
    if (r != std::string::npos) {
        events.push_back(event_at(
            f, "hot spot", r, f.cell(r, "max_particle_x"), f.cell(r, "max_particle_y"),
            fmt::format(
                "hot spot: the hottest particle {:.2f} K above the bed's mean ({:.2f} K against {:.2f} K)",
                excess(r), f.cell(r, "max_particle_temperature"), f.cell(r, "mean_particle_temperature"))));
        return;
    }
    double most = -INFINITY, when = NAN;
    for (std::size_t k = 0; k < f.series.rows.size(); ++k)
        if (excess(k) > most) most = excess(k), when = f.cell(k, "t");
    events.push_back(
        not_seen("hot spot",
                 std::isfinite(most)
                     ? fmt::format("No hot spot: the hottest particle stayed within {:g} K of the bed's mean "
                                   "(at most {:.2f} K above it, at t = {} s).",
                                   kHotSpotExcess, most, time_text(when))
                     : "No hot spot: timeseries.csv has no particle temperatures."));
}

// The first row with a particle above reaction.softening_temperature (with the reaction or sintering on).
void softening_event(const RunFiles& f, std::vector<RunEvent>& events) {
    const double soft = f.number("reaction.softening_temperature");
    if (!(f.is_on("reaction.enabled") || f.is_on("sintering.enabled")) || !std::isfinite(soft) ||
        f.series.column("max_particle_temperature") < 0)
        return;
    const bool counted = f.series.column("particles_above_softening") >= 0;
    auto above = [&](std::size_t r) {
        return counted ? f.cell(r, "particles_above_softening") > 0
                       : f.cell(r, "max_particle_temperature") >= soft;
    };
    const std::size_t r = first_row(f, above);
    if (r == std::string::npos) {
        double hottest = -INFINITY;
        for (std::size_t k = 0; k < f.series.rows.size(); ++k)
            hottest = std::max(hottest, f.cell(k, "max_particle_temperature"));
        events.push_back(
            not_seen("softening", fmt::format("No particle passed the softening point ({:g} K); the "
                                              "hottest reached {:.2f} K.",
                                              soft, hottest)));
        return;
    }
    const std::string count =
        counted ? fmt::format("{:.0f} particle(s)", f.cell(r, "particles_above_softening")) : "a particle";
    events.push_back(event_at(f, "softening", r, f.cell(r, "max_particle_x"), f.cell(r, "max_particle_y"),
                              fmt::format("{} {} above the softening point ({:g} K); the hottest at {:.2f} K",
                                          r == 0 ? "from the start:" : "softening:", count, soft,
                                          f.cell(r, "max_particle_temperature"))));
}

// The first bond and the largest agglomerate's largest size (sintering runs).
void agglomerate_events(const RunFiles& f, std::vector<RunEvent>& events) {
    if (f.series.column("bonds") >= 0) {
        const std::size_t r = first_row(f, [&](std::size_t k) { return f.cell(k, "bonds") >= 1; });
        if (r == std::string::npos)
            events.push_back(not_seen("first bond", "No bond formed."));
        else
            events.push_back(event_at(
                f, "first bond", r, f.cell(r, "largest_agglomerate_x"), f.cell(r, "largest_agglomerate_y"),
                fmt::format("first bond: {:.0f} bond(s) by this row (where: its agglomerate)", f.cell(r, "bonds"))));
    }
    if (f.series.column("largest_agglomerate_particles") < 0) return;
    std::size_t best = std::string::npos;
    for (std::size_t k = 0; k < f.series.rows.size(); ++k)
        if (best == std::string::npos ||
            f.cell(k, "largest_agglomerate_particles") > f.cell(best, "largest_agglomerate_particles"))
            best = k;
    const double n = best == std::string::npos ? NAN : f.cell(best, "largest_agglomerate_particles");
    if (!(n >= 2)) {
        events.push_back(not_seen("largest agglomerate", "No agglomerate formed."));
        return;
    }
    const std::size_t last = f.series.rows.size() - 1;
    events.push_back(event_at(
        f, "largest agglomerate", best, f.cell(best, "largest_agglomerate_x"),
        f.cell(best, "largest_agglomerate_y"),
        fmt::format("largest agglomerate at its largest: {:.0f} particles (at the end {:.0f}, "
                    "in {:.0f} agglomerate(s))",
                    n, f.cell(last, "largest_agglomerate_particles"), f.cell(last, "agglomerates"))));
}

// Defluidization: summary.json's defluidized_at, else the first row of the `defluidized` column.
void defluidization_event(const RunFiles& f, std::vector<RunEvent>& events) {
    const JsonField* at = f.field("defluidized_at");
    const JsonField* cause = f.field("defluidization_cause");
    const bool column = f.series.column("defluidized") >= 0;
    if (!at && !column && !f.field("defluidized")) return;
    RunEvent e;
    e.kind = "defluidization";
    if (at && at->value != "null") {
        e.happened = true;
        e.t = parse_number(at->value).value_or(NAN);
    } else if (column) {
        const std::size_t r = first_row(f, [&](std::size_t k) { return f.cell(k, "defluidized") >= 0.5; });
        e.happened = r != std::string::npos;
        if (e.happened) e.t = f.cell(r, "t");
    }
    e.what = !e.happened ? "The bed was not flagged defluidized."
                         : "the bed flagged defluidized" +
                               (cause && !cause->value.empty() ? " (" + cause->value + ")" : std::string());
    events.push_back(std::move(e));
}

std::vector<RunEvent> find_events(const RunFiles& f) {
    std::vector<RunEvent> events;
    if (const std::string* blocked = f.value("distributor.blocked")) {
        const std::vector<double> ranges = toml_number_list(*blocked);
        std::string where;
        for (std::size_t k = 0; k + 1 < ranges.size(); k += 2)
            where += fmt::format("{}x = {:.1f}\u2013{:.1f} mm", where.empty() ? "" : ", ", 1e3 * ranges[k],
                                 1e3 * ranges[k + 1]);
        if (!where.empty()) {
            RunEvent e{
                "blocked plate", true, 0.0, NAN, NAN, "the distributor plate blocked (the fault)", where};
            events.push_back(std::move(e));
        }
    }
    if (f.series.column("t") >= 0 && !f.series.rows.empty()) {
        hot_spot_event(f, events);
        softening_event(f, events);
        agglomerate_events(f, events);
    }
    defluidization_event(f, events);
    std::stable_sort(events.begin(), events.end(), [](const RunEvent& a, const RunEvent& b) {
        return a.happened && (!b.happened || a.t < b.t);
    });
    return events;
}

// The chart of one quantity over the run (timeseries.csv), with an optional horizontal mark.
std::string event_chart(const RunFiles& f, const SeriesChart& chart, const std::vector<double>& v,
                        double mark, const std::string& mark_label) {
    std::vector<ChartLine> lines(1);
    for (std::size_t r = 0; r < f.series.rows.size(); ++r) lines[0].t.push_back(f.cell(r, "t"));
    lines[0].v = v;
    lines[0].colour = line_colour(1);
    lines[0].label = chart.title;
    if (std::isfinite(mark) && !lines[0].t.empty()) {
        ChartLine m{{lines[0].t.front(), lines[0].t.back()}, {mark, mark}, "#999", mark_label};
        lines.push_back(std::move(m));
    }
    return fmt::format("<figure>{}<figcaption>{}</figcaption></figure>\n", svg_chart(chart, lines),
                       html_escape(chart.title));
}

std::string events_charts(const RunFiles& f) {
    std::string h;
    const std::size_t n = f.series.rows.size();
    if (f.series.column("max_particle_temperature") >= 0 &&
        f.series.column("mean_particle_temperature") >= 0) {
        std::vector<double> excess(n);
        for (std::size_t r = 0; r < n; ++r)
            excess[r] = f.cell(r, "max_particle_temperature") - f.cell(r, "mean_particle_temperature");
        h += event_chart(f, {"", "hottest particle above the bed's mean", "K"}, excess, kHotSpotExcess,
                         fmt::format("{:g} K: a hot spot", kHotSpotExcess));
    }
    if (f.series.column("largest_agglomerate_particles") >= 0) {
        std::vector<double> size(n);
        for (std::size_t r = 0; r < n; ++r) size[r] = f.cell(r, "largest_agglomerate_particles");
        h += event_chart(f, {"", "largest agglomerate", "particles"}, size, NAN, "");
    }
    return h.empty() ? h : "<div class=\"gallery\">\n" + h + "</div>\n";
}

std::string events_section(const RunFiles& f) {
    std::string h = "<section>\n<h2>Events</h2>\n";
    const std::vector<RunEvent> events = find_events(f);
    if (events.empty())
        return h +
               "<p class=\"note\">No timeseries.csv or summary.json: no events to tell.</p>\n</section>\n";
    const double interval = f.number("output.interval");
    h += fmt::format(
        "<p class=\"note\">The first row of timeseries.csv that shows each{}; from the run's files "
        "only.</p>\n",
        std::isfinite(interval) ? fmt::format(" (a row every {:g} s)", interval) : std::string());
    h += "<table>\n<tr><th>t (s)</th><th>what</th><th>where</th></tr>\n";
    for (const RunEvent& e : events)
        if (e.happened)
            h += fmt::format("<tr><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                             std::isfinite(e.t) ? time_text(e.t) : "&ndash;", html_escape(e.what),
                             html_escape(e.where));
    h += "</table>\n";
    std::string missing;
    for (const RunEvent& e : events)
        if (!e.happened) missing += "<li>" + html_escape(e.what) + "</li>\n";
    if (!missing.empty()) h += "<ul>\n" + missing + "</ul>\n";
    return h + events_charts(f) + "</section>\n";
}

// --- the page --------------------------------------------------------------------------------------------

std::string page_name(const RunFiles& f, const std::string& case_name) {
    std::string name = case_name;
    if (name.empty())
        if (const JsonField* s = f.field("case")) name = s->value;
    if (name.empty())
        if (const std::string* v = f.value("case.name")) name = *v;
    if (name.empty()) name = f.dir.filename().string();
    return name;
}

// The page's head, the title and the run's status.
std::string page_head(const RunFiles& f, const std::string& name) {
    std::error_code ec;
    std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    h += fmt::format("<title>{} - hotbed run report</title>\n<style>{}</style>\n</head>\n<body>\n",
                     html_escape(name), report_style());
    h += fmt::format(
        "<h1>{}</h1>\n<p class=\"sub\">hotbed run report &middot; run directory <code>{}</code></p>\n",
        html_escape(name), html_escape(fs::absolute(f.dir, ec).string()));
    if (const JsonField* s = f.field("status")) {
        const bool ok = s->value == "completed";
        h += fmt::format("<p>Status: <span class=\"{}\">{}</span>", ok ? "status-completed" : "status-failed",
                         html_escape(s->value));
        if (const JsonField* failure = f.field("failure"); failure && !failure->value.empty())
            h += fmt::format(" &mdash; {}", html_escape(failure->value));
        h += "</p>\n";
    } else {
        h += "<p class=\"note\">No summary.json: the run has not finished (or was stopped).</p>\n";
    }
    return h;
}

struct Parameter {
    const char* label;
    const char* key;
    const char* unit;
};

std::string parameters_section(const RunFiles& f) {
    std::string h = "<section>\n<h2>Key parameters</h2>\n";
    if (!f.has_case)
        return h + "<p class=\"note\">No case.resolved.toml in this directory.</p>\n</section>\n";
    if (!f.case_error.empty())
        return h + fmt::format("<p class=\"note\">case.resolved.toml could not be read: {}</p>\n</section>\n",
                               html_escape(f.case_error));
    static const Parameter parameters[] = {
        {"particles", "particles.count", ""},
        {"particle diameter", "particles.diameter", "m"},
        {"particle density", "particles.density", "kg/m\u00b3"},
        {"bed width", "bed.width", "m"},
        {"bed height", "bed.height", "m"},
        {"grid", "", "cells"},
        {"gas phase", "gas.enabled", ""},
        {"distributor", "distributor.type", ""},
        {"superficial velocity", "distributor.superficial_velocity", "m/s"},
        {"superficial velocity", "distributor.superficial_velocity_umf", "\u00d7 u_mf (Wen-Yu)"},
        {"blocked plate", "distributor.blocked", "m (x ranges)"},
        {"gas density", "gas.density", "kg/m\u00b3"},
        {"gas pressure", "gas.pressure", "Pa"},
        {"inlet gas temperature", "gas.inlet_temperature", "K"},
        {"reaction", "reaction.enabled", ""},
        {"softening temperature", "reaction.softening_temperature", "K"},
        {"sintering", "sintering.enabled", ""},
        {"time step", "time.step", "s"},
        {"end time", "time.end", "s"},
        {"snapshot interval", "output.snapshot_interval", "s"},
    };
    h += "<table>\n<tr><th>parameter</th><th>value</th><th>unit</th><th>key</th></tr>\n";
    bool have_velocity = false;
    for (const Parameter& p : parameters) {
        std::string value, key = p.key;
        if (key.empty()) {
            const std::string *nx = f.value("grid.nx"), *ny = f.value("grid.ny");
            if (!nx || !ny) continue;
            value = html_escape(*nx) + " &times; " + html_escape(*ny);
            key = "grid.nx, grid.ny";
        } else {
            const std::string* v = f.value(key);
            if (!v) continue;
            if (key == "distributor.superficial_velocity_umf" && have_velocity) continue;
            if (key == "distributor.superficial_velocity") have_velocity = true;
            if (key == "distributor.blocked" && toml_number_list(*v).empty()) continue;
            value = html_escape(format_number(*v));
        }
        h += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
                         p.label, value, html_escape(p.unit), html_escape(key));
    }
    return h + "</table>\n</section>\n";
}

// The headline: how hot the hottest particle is at the end, above the bed's mean, and where.
std::string hot_spot_headline(const RunFiles& f) {
    if (f.series.rows.empty()) return "";
    const std::size_t last = f.series.rows.size() - 1;
    auto at = [&](const char* column) { return f.cell(last, column); };
    const double t_end = at("t"), t_max = at("max_particle_temperature"),
                 t_mean = at("mean_particle_temperature");
    const double width = f.number("bed.width"), d = f.number("particles.diameter");
    if (!std::isfinite(t_max) || !std::isfinite(t_mean) || !std::isfinite(width) || !std::isfinite(d))
        return "";
    std::string h = fmt::format(
        "<p class=\"headline\">At the end (t = {:.3g} s) the hottest particle is at <b>{:.2f} K, {:.2f} K "
        "above the "
        "bed's mean</b> ({:.2f} K), {}{}.",
        t_end, t_max, t_max - t_mean, t_mean,
        html_escape(place_in_words(at("max_particle_x"), at("max_particle_y"), width, 2 * d, 2 * d)),
        std::isfinite(at("max_particle_z"))  // the gas resolved through the depth
            ? fmt::format(", {:.3g} mm from the front wall", 1e3 * at("max_particle_z"))
            : std::string());
    const double cell = at("hottest_cell_mean_temperature");
    // a cell is near a wall when it is the one beside it
    const double columns = f.number("mixing.columns"), rows = f.number("mixing.rows");
    const double height = f.number("bed.height");
    const double cell_dx = columns > 0 ? width / columns : 2 * d, cell_dy = rows > 0 ? height / rows : 2 * d;
    if (std::isfinite(cell))
        h += fmt::format(
            " The hottest sampling cell (Eqs. 9-12's cells, its mean particle temperature averaged "
            "from output.average_start) is at {:.2f} K, {:.2f} K above the mean, {}.",
            cell, cell - t_mean,
            html_escape(place_in_words(at("hottest_cell_x"), at("hottest_cell_y"), width, cell_dx, cell_dy)));
    const double p999 = at("p999_particle_temperature");
    if (std::isfinite(p999)) h += fmt::format(" One particle in a thousand is above {:.2f} K.", p999);
    return h + "</p>\n";
}

std::string hot_spots_section(const RunFiles& f) {
    std::string h = "<section>\n<h2>Hot spots</h2>\n" + hot_spot_headline(f);
    const PeakTemperature peak = peak_temperature(f);
    std::string rows;
    auto row = [&](std::string_view label, const std::string& value, std::string_view unit) {
        rows += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n", label, value, unit);
    };
    auto summary_row = [&](std::string_view label, std::string_view key, std::string_view unit) {
        if (const JsonField* s = f.field(key))
            row(label, html_escape(s->is_string ? s->value : format_number(s->value)), unit);
    };
    if (const std::string* v = f.value("reaction.softening_temperature"))
        row("softening temperature", html_escape(format_number(*v)), "K");
    summary_row("hottest particle (id)", "hottest_particle_id", "");
    summary_row("peak particle temperature", "peak_particle_temperature", "K");
    summary_row("&hellip; at time", "peak_particle_temperature_time", "s");
    summary_row("final hottest particle temperature", "final_max_particle_temperature", "K");
    summary_row("particles above softening (end)", "particles_above_softening", "");
    summary_row("longest time above softening", "longest_time_above_softening", "s");
    summary_row("99.9th percentile particle temperature (end)", "final_p999_particle_temperature", "K");
    summary_row("hottest sampling cell, time-averaged mean", "hottest_cell_mean_temperature", "K");
    summary_row("&hellip; at x", "hottest_cell_x", "m");
    summary_row("&hellip; at y", "hottest_cell_y", "m");
    summary_row("hottest particle off the walls (end)", "final_hottest_interior_particle_temperature", "K");
    if (peak.found) {
        auto num = [](double v) {
            return std::isfinite(v) ? format_number(fmt::format("{}", v)) : "&ndash;";
        };
        row("peak of max_particle_temperature (timeseries.csv)", num(peak.temperature), "K");
        row("&hellip; at time", num(peak.t), "s");
        row("&hellip; at x", num(peak.x), "m");
        row("&hellip; at y", num(peak.y), "m");
    }
    if (rows.empty())
        h += "<p class=\"note\">No hot-spot data (no summary.json or timeseries.csv).</p>\n";
    else
        h += "<table>\n<tr><th>quantity</th><th>value</th><th>unit</th></tr>\n" + rows + "</table>\n";
    if (peak.rows > 0)
        h += fmt::format("<p class=\"note\">timeseries.csv: {} rows, last at t = {} s.</p>\n", peak.rows,
                         std::isfinite(peak.last_t) ? format_number(fmt::format("{}", peak.last_t)) : "?");
    return h + "</section>\n";
}

std::string end_pictures_section(std::vector<std::string> end_pictures) {
    auto end_rank = [](const std::string& f) {
        return f == "temperature.png" ? 0 : f == "mixing.png" ? 1 : f == "solid_velocity.png" ? 2 : 3;
    };
    std::sort(end_pictures.begin(), end_pictures.end(), [&](const std::string& a, const std::string& b) {
        return std::pair(end_rank(a), a) < std::pair(end_rank(b), b);
    });
    std::string h = "<h2>End of run</h2>\n";
    if (end_pictures.empty()) return h + "<p class=\"note\">No end-of-run pictures.</p>\n";
    h += "<div class=\"gallery end\">\n";
    for (const std::string& f : end_pictures) {
        const std::string label = end_picture_label(f);
        h += fmt::format("<figure>{}<figcaption><code>{}</code>{}{}</figcaption></figure>\n",
                         img_tag("pictures/" + f, label.empty() ? f : label), html_escape(f),
                         label.empty() ? "" : " &mdash; ", html_escape(label));
    }
    return h + "</div>\n";
}

std::string snapshots_section(const fs::path& run_dir, std::map<long, std::vector<Snapshot>> snapshots) {
    std::map<long, double> times = read_snapshot_times(run_dir / "particles.pvd");
    if (times.empty()) times = read_snapshot_times(run_dir / "grid.pvd");
    std::string h = "<h2>Snapshots</h2>\n";
    if (snapshots.empty()) h += "<p class=\"note\">No snapshot pictures.</p>\n";
    for (auto& [index, pictures] : snapshots) {
        std::sort(pictures.begin(), pictures.end(), [](const Snapshot& a, const Snapshot& b) {
            return std::pair(snapshot_kind_rank(a.kind), a.kind) <
                   std::pair(snapshot_kind_rank(b.kind), b.kind);
        });
        const auto t = times.find(index);
        const std::string when =
            t == times.end() ? ""
                             : fmt::format("t = {:.4g} s", t->second);  // snapshots fall on the step grid
        h += fmt::format("<section class=\"snap\">\n<h3>snapshot {}{}{}</h3>\n<div class=\"gallery\">\n",
                         index, when.empty() ? "" : " &middot; ", when);
        for (const Snapshot& s : pictures) {
            const std::string label = snapshot_kind_label(s.kind);
            h += fmt::format("<figure>{}<figcaption><code>{}</code> &mdash; {}{}{}</figcaption></figure>\n",
                             img_tag("pictures/" + s.file, label + (when.empty() ? "" : ", " + when)),
                             html_escape(s.file), html_escape(label), when.empty() ? "" : ", ", when);
        }
        h += "</div>\n</section>\n";
    }
    return h;
}

std::string summary_section(const RunFiles& f) {
    std::string h = "<h2>Summary</h2>\n";
    if (!f.summary_text) return h + "<p class=\"note\">No summary.json.</p>\n";
    if (!f.summary_error.empty())
        h += fmt::format("<p class=\"note\">summary.json could not be read to the end: {}</p>\n",
                         html_escape(f.summary_error));
    h += "<table>\n<tr><th>field</th><th>value</th></tr>\n";
    for (const JsonField& s : f.summary) {
        const bool number = !s.is_string && parse_number(s.value).has_value();
        h += fmt::format("<tr><td><code>{}</code></td><td{}{}>{}</td></tr>\n", html_escape(s.key),
                         number ? " class=\"num\"" : "",
                         number ? " title=\"" + html_escape(s.value) + "\"" : std::string(),
                         html_escape(number ? format_number(s.value) : s.value));
    }
    return h + "</table>\n";
}

std::string files_section(const fs::path& run_dir) {
    std::error_code ec;
    std::string h = "<h2>Files</h2>\n<ul class=\"files\">\n";
    std::vector<std::string> data_files, pvd_files;
    for (const auto& e : fs::directory_iterator(run_dir, ec)) {
        if (!e.is_regular_file(ec)) continue;
        const std::string ext = e.path().extension().string();
        if (ext == ".csv")
            data_files.push_back(e.path().filename().string());
        else if (ext == ".pvd")
            pvd_files.push_back(e.path().filename().string());
    }
    std::sort(data_files.begin(), data_files.end(), [](const std::string& a, const std::string& b) {
        return std::pair(a != "timeseries.csv", a) < std::pair(b != "timeseries.csv", b);
    });
    std::sort(pvd_files.begin(), pvd_files.end());
    auto link = [&](const std::string& f, std::string_view note) {
        h +=
            fmt::format("<li><a href=\"{}\">{}</a>{}</li>\n", html_escape(url_path(f)), html_escape(f), note);
    };
    for (const char* f : {"case.resolved.toml", "summary.json"})
        if (fs::is_regular_file(run_dir / f, ec)) link(f, "");
    for (const std::string& f : data_files) link(f, "");
    for (const std::string& f : pvd_files)
        link(f, fmt::format(" &mdash; open in ParaView ({} time steps)",
                            read_snapshot_times(run_dir / f).size()));
    h += "</ul>\n";
    if (data_files.empty() && pvd_files.empty()) h += "<p class=\"note\">No CSV or ParaView files.</p>\n";
    return h;
}

}  // namespace

std::vector<RunEvent> run_events(const fs::path& run_dir) {
    return find_events(read_run_files(run_dir));
}

std::string report_html(const fs::path& run_dir, const std::string& case_name) {
    const RunFiles f = read_run_files(run_dir);
    std::string h = page_head(f, page_name(f, case_name));
    h += events_section(f);
    // Key parameters and hot spots side by side.
    h += "<div class=\"cols\">\n" + parameters_section(f) + hot_spots_section(f) + "</div>\n";
    // Lumps: sintering's agglomerates and the defluidization watch
    if (f.is_on("sintering.enabled")) h += lumps_section(f);
    // Hot spots by particle size (size_distribution.csv: where sizes vary)
    h += size_section(run_dir);
    RunPictures pictures = list_pictures(run_dir);
    h += end_pictures_section(std::move(pictures.end_pictures));
    h += snapshots_section(run_dir, std::move(pictures.snapshots));
    h += summary_section(f);
    h += files_section(run_dir);
    return h + "</body>\n</html>\n";
}

void write_report_html(const fs::path& run_dir, const std::string& case_name) {
    write_file_atomic(run_dir / "report.html", report_html(run_dir, case_name));
}

}  // namespace hotbed
