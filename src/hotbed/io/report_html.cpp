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

#include "hotbed/io/output_files.hpp"
#include "hotbed/io/run_directory.hpp"

namespace hotbed {

namespace fs = std::filesystem;


namespace {

// --- timeseries.csv: the hottest moment ------------------------------------------------------------------

struct PeakTemperature {
    bool found = false;
    double temperature = 0, t = 0, x = NAN, y = NAN;
    std::size_t rows = 0;
    double last_t = NAN;
};


PeakTemperature read_peak_temperature(const fs::path& csv) {
    PeakTemperature p;
    std::ifstream in(csv);
    std::string line;
    if (!std::getline(in, line)) return p;
    const std::vector<std::string> header = split_csv(line);
    auto column = [&](std::string_view name) {
        const auto it = std::find(header.begin(), header.end(), name);
        return it == header.end() ? -1 : int(it - header.begin());
    };
    const int it = column("t"), iT = column("max_particle_temperature");
    const int ix = column("max_particle_x"), iy = column("max_particle_y");
    auto cell = [](const std::vector<std::string>& cells, int i) {
        if (i < 0 || std::size_t(i) >= cells.size()) return double(NAN);
        return parse_number(cells[std::size_t(i)]).value_or(NAN);
    };
    while (std::getline(in, line)) {
        if (trim(line).empty()) continue;
        const std::vector<std::string> cells = split_csv(line);
        ++p.rows;
        p.last_t = cell(cells, it);
        const double temperature = cell(cells, iT);
        if (std::isfinite(temperature) && (!p.found || temperature > p.temperature)) {
            p.found = true;
            p.temperature = temperature;
            p.t = cell(cells, it);
            p.x = cell(cells, ix);
            p.y = cell(cells, iy);
        }
    }
    return p;
}

// --- timeseries.csv: the last row, by column name -------------------------------------------------------

std::map<std::string, double> read_last_row(const fs::path& csv) {
    std::map<std::string, double> last;
    std::ifstream in(csv);
    std::string line, previous;
    if (!std::getline(in, line)) return last;
    const std::vector<std::string> header = split_csv(line);
    while (std::getline(in, line))
        if (!trim(line).empty()) previous = line;
    if (previous.empty()) return last;
    const std::vector<std::string> cells = split_csv(previous);
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i)
        last[header[i]] = parse_number(cells[i]).value_or(NAN);
    return last;
}

// Where a point of the bed [0, width] x [0, height] lies, in words: near a wall means closer to it than
// near_x (side walls) or near_y (the distributor).
std::string place_in_words(double x, double y, double width, double near_x, double near_y) {
    const bool bottom = y < near_y, left = x < near_x, right = x > width - near_x;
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
    if (file == "temperature_by_size.png") return "particle temperature against diameter at the end, by class";
    return "";
}

// The "Lumps" section (issue 15): whether and when the bed was flagged defluidized, and the history of the
// largest agglomerate from timeseries.csv (at most 16 rows, evenly spaced, the last row included).
std::string lumps_section(const fs::path& run_dir, const std::vector<JsonField>& summary) {
    std::string h = "<section>\n<h2>Lumps</h2>\n";
    const JsonField* when = find_field(summary, "defluidized_at");
    const JsonField* cause = find_field(summary, "defluidization_cause");
    if (when && when->value != "null")
        h += fmt::format("<p class=\"headline\">The bed was flagged <b>defluidized at t = {} s</b> ({}).</p>\n",
                         html_escape(format_number(when->value)), html_escape(cause ? cause->value : ""));
    else if (summary.empty())
        h += "<p class=\"note\">No summary.json.</p>\n";
    else
        h += "<p class=\"headline\">The bed was not flagged defluidized.</p>\n";
    const CsvTable t = read_csv_table(run_dir / "timeseries.csv");
    const char* names[] = {"t", "bonds", "agglomerates", "largest_agglomerate_particles", "largest_agglomerate_mass",
                           "largest_agglomerate_x", "largest_agglomerate_y", "largest_agglomerate_formed",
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
    return h + "</table>\n<p class=\"note\">Every agglomerate at each snapshot: "
               "<code>snapshots/agglomerates_*.csv</code>; pictures coloured by agglomerate: "
               "<code>pictures/agglomerates_*.png</code>.</p>\n</section>\n";
}

// The hot spots by particle size (issue 13): the classes of size_distribution.csv at its last time, those
// holding particles, with the class of the hottest particle and the class of the hottest mean named.
std::string size_section(const fs::path& run_dir) {
    const CsvTable t = read_csv_table(run_dir / "size_distribution.csv");
    const char* names[] = {"t", "d_lower", "d_upper", "count", "mass_fraction", "mean_temperature",
                           "max_temperature", "hottest_id"};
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
    h += fmt::format("<p class=\"headline\">At t = {:.3g} s the hottest particle ({:.2f} K) is in the class "
                     "<b>{}&ndash;{} mm</b>; the class of the hottest mean ({:.2f} K) is {}&ndash;{} mm.</p>\n",
                     t_last, at(*hottest, 6), mm(at(*hottest, 1)), mm(at(*hottest, 2)), at(*warmest, 5),
                     mm(at(*warmest, 1)), mm(at(*warmest, 2)));
    h += "<table>\n<tr><th>diameter (mm)</th><th>particles</th><th>mass fraction</th><th>mean temperature (K)</th>"
         "<th>hottest particle (K)</th><th>its id</th></tr>\n";
    for (const std::vector<double>* row : last)
        h += fmt::format("<tr><td>{}&ndash;{}</td><td class=\"num\">{:.0f}</td><td class=\"num\">{:.4f}</td>"
                         "<td class=\"num\">{:.2f}</td><td class=\"num\">{:.2f}</td><td class=\"num\">{:.0f}</td>"
                         "</tr>\n",
                         mm(at(*row, 1)), mm(at(*row, 2)), at(*row, 3), at(*row, 4), at(*row, 5), at(*row, 6),
                         at(*row, 7));
    return h + "</table>\n<p class=\"note\">The classes holding particles at the last row of "
               "<code>size_distribution.csv</code> (every class at every output row there); pictures: "
               "<code>pictures/size_distribution.png</code>, <code>pictures/temperature_by_size.png</code>, "
               "<code>pictures/particles_d_*.png</code>.</p>\n</section>\n";
}

// --- the page --------------------------------------------------------------------------------------------

struct Parameter {
    const char* label;
    const char* key;
    const char* unit;
};

}  // namespace

std::string report_html(const fs::path& run_dir, const std::string& case_name) {
    std::error_code ec;
    const std::optional<std::string> toml_text = read_text_file(run_dir / "case.resolved.toml");
    const std::map<std::string, std::string> toml =
        toml_text ? read_toml_values(*toml_text) : std::map<std::string, std::string>{};
    std::vector<JsonField> summary;
    bool summary_complete = false;
    const std::optional<std::string> summary_text = read_text_file(run_dir / "summary.json");
    if (summary_text) summary = read_flat_json(*summary_text, summary_complete);
    auto summary_value = [&](std::string_view key) -> const JsonField* {
        for (const auto& f : summary)
            if (f.key == key) return &f;
        return nullptr;
    };
    auto toml_value = [&](const std::string& key) -> const std::string* {
        const auto it = toml.find(key);
        return it == toml.end() ? nullptr : &it->second;
    };

    std::string name = case_name;
    if (name.empty())
        if (const JsonField* f = summary_value("case")) name = f->value;
    if (name.empty())
        if (const std::string* v = toml_value("case.name")) name = *v;
    if (name.empty()) name = run_dir.filename().string();

    std::string h;
    auto out = [&](std::string_view s) { h += s; };
    out("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out(fmt::format("<title>{} - hotbed run report</title>\n<style>{}</style>\n</head>\n<body>\n",
                    html_escape(name), report_style()));
    out(fmt::format(
        "<h1>{}</h1>\n<p class=\"sub\">hotbed run report &middot; run directory <code>{}</code></p>\n",
        html_escape(name), html_escape(fs::absolute(run_dir, ec).string())));
    if (const JsonField* s = summary_value("status")) {
        const bool ok = s->value == "completed";
        out(fmt::format("<p>Status: <span class=\"{}\">{}</span>", ok ? "status-completed" : "status-failed",
                        html_escape(s->value)));
        if (const JsonField* f = summary_value("failure"); f && !f->value.empty())
            out(fmt::format(" &mdash; {}", html_escape(f->value)));
        out("</p>\n");
    } else {
        out("<p class=\"note\">No summary.json: the run has not finished (or was stopped).</p>\n");
    }

    // Key parameters and hot spots side by side.
    out("<div class=\"cols\">\n<section>\n<h2>Key parameters</h2>\n");
    if (!toml_text) {
        out("<p class=\"note\">No case.resolved.toml in this directory.</p>\n");
    } else {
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
            {"gas density", "gas.density", "kg/m\u00b3"},
            {"gas pressure", "gas.pressure", "Pa"},
            {"inlet gas temperature", "gas.inlet_temperature", "K"},
            {"reaction", "reaction.enabled", ""},
            {"softening temperature", "reaction.softening_temperature", "K"},
            {"time step", "time.step", "s"},
            {"end time", "time.end", "s"},
            {"snapshot interval", "output.snapshot_interval", "s"},
        };
        out("<table>\n<tr><th>parameter</th><th>value</th><th>unit</th><th>key</th></tr>\n");
        bool have_velocity = false;
        for (const Parameter& p : parameters) {
            std::string value, key = p.key;
            if (key.empty()) {
                const std::string *nx = toml_value("grid.nx"), *ny = toml_value("grid.ny");
                if (!nx || !ny) continue;
                value = html_escape(*nx) + " &times; " + html_escape(*ny);
                key = "grid.nx, grid.ny";
            } else {
                const std::string* v = toml_value(key);
                if (!v) continue;
                if (key == "distributor.superficial_velocity_umf" && have_velocity) continue;
                if (key == "distributor.superficial_velocity") have_velocity = true;
                value = html_escape(format_number(*v));
            }
            out(fmt::format(
                "<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td><td><code>{}</code></td></tr>\n", p.label,
                value, html_escape(p.unit), html_escape(key)));
        }
        out("</table>\n");
    }
    out("</section>\n");

    // Hot spots
    out("<section>\n<h2>Hot spots</h2>\n");
    const PeakTemperature peak = read_peak_temperature(run_dir / "timeseries.csv");
    {
        // The headline: how hot the hottest particle is at the end, above the bed's mean, and where.
        const std::map<std::string, double> last = read_last_row(run_dir / "timeseries.csv");
        auto at = [&](const char* column) {
            const auto it = last.find(column);
            return it == last.end() ? double(NAN) : it->second;
        };
        auto toml_number = [&](const std::string& key) {
            const std::string* v = toml_value(key);
            return v ? parse_number(*v).value_or(NAN) : double(NAN);
        };
        const double t_end = at("t"), t_max = at("max_particle_temperature"), t_mean = at("mean_particle_temperature");
        const double width = toml_number("bed.width"), d = toml_number("particles.diameter");
        if (std::isfinite(t_max) && std::isfinite(t_mean) && std::isfinite(width) && std::isfinite(d)) {
            out(fmt::format("<p class=\"headline\">At the end (t = {:.3g} s) the hottest particle is at <b>{:.2f} K, "
                            "{:.2f} K above the bed's mean</b> ({:.2f} K), {}.",
                            t_end, t_max, t_max - t_mean, t_mean,
                            html_escape(place_in_words(at("max_particle_x"), at("max_particle_y"), width, 2 * d, 2 * d))));
            const double cell = at("hottest_cell_mean_temperature");
            // a cell is near a wall when it is the one beside it
            const double columns = toml_number("mixing.columns"), rows = toml_number("mixing.rows");
            const double height = toml_number("bed.height");
            const double cell_dx = columns > 0 ? width / columns : 2 * d, cell_dy = rows > 0 ? height / rows : 2 * d;
            if (std::isfinite(cell))
                out(fmt::format(" The hottest sampling cell (Eqs. 9-12's cells, its mean particle temperature "
                                "averaged from output.average_start) is at {:.2f} K, {:.2f} K above the mean, {}.",
                                cell, cell - t_mean,
                                html_escape(place_in_words(at("hottest_cell_x"), at("hottest_cell_y"), width, cell_dx,
                                                           cell_dy))));
            const double p999 = at("p999_particle_temperature");
            if (std::isfinite(p999))
                out(fmt::format(" One particle in a thousand is above {:.2f} K.", p999));
            out("</p>\n");
        }
    }
    {
        std::string rows;
        auto row = [&](std::string_view label, const std::string& value, std::string_view unit) {
            rows +=
                fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n", label, value, unit);
        };
        auto summary_row = [&](std::string_view label, std::string_view key, std::string_view unit) {
            if (const JsonField* f = summary_value(key))
                row(label, html_escape(f->is_string ? f->value : format_number(f->value)), unit);
        };
        if (const std::string* v = toml_value("reaction.softening_temperature"))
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
        if (rows.empty()) {
            out("<p class=\"note\">No hot-spot data (no summary.json or timeseries.csv).</p>\n");
        } else {
            out("<table>\n<tr><th>quantity</th><th>value</th><th>unit</th></tr>\n");
            out(rows);
            out("</table>\n");
        }
        if (peak.rows > 0)
            out(fmt::format(
                "<p class=\"note\">timeseries.csv: {} rows, last at t = {} s.</p>\n", peak.rows,
                std::isfinite(peak.last_t) ? format_number(fmt::format("{}", peak.last_t)) : "?"));
    }
    out("</section>\n</div>\n");

    // Lumps: sintering's agglomerates and the defluidization watch
    const std::string* sintering = toml_value("sintering.enabled");
    if (sintering && *sintering == "true") out(lumps_section(run_dir, summary));

    // Hot spots by particle size (size_distribution.csv: where sizes vary)
    out(size_section(run_dir));

    // Pictures
    RunPictures listed = list_pictures(run_dir);
    std::vector<std::string>& end_pictures = listed.end_pictures;
    std::map<long, std::vector<Snapshot>>& snapshots = listed.snapshots;
    auto end_rank = [](const std::string& f) {
        return f == "temperature.png" ? 0 : f == "mixing.png" ? 1 : f == "solid_velocity.png" ? 2 : 3;
    };
    std::sort(end_pictures.begin(), end_pictures.end(), [&](const std::string& a, const std::string& b) {
        return std::pair(end_rank(a), a) < std::pair(end_rank(b), b);
    });
    out("<h2>End of run</h2>\n");
    if (end_pictures.empty()) {
        out("<p class=\"note\">No end-of-run pictures.</p>\n");
    } else {
        out("<div class=\"gallery end\">\n");
        for (const std::string& f : end_pictures) {
            const std::string label = end_picture_label(f);
            out(fmt::format("<figure>{}<figcaption><code>{}</code>{}{}</figcaption></figure>\n",
                            img_tag("pictures/" + f, label.empty() ? f : label), html_escape(f),
                            label.empty() ? "" : " &mdash; ", html_escape(label)));
        }
        out("</div>\n");
    }

    std::map<long, double> times = read_snapshot_times(run_dir / "particles.pvd");
    if (times.empty()) times = read_snapshot_times(run_dir / "grid.pvd");
    out("<h2>Snapshots</h2>\n");
    if (snapshots.empty()) out("<p class=\"note\">No snapshot pictures.</p>\n");
    for (auto& [index, pictures] : snapshots) {
        std::sort(pictures.begin(), pictures.end(), [](const Snapshot& a, const Snapshot& b) {
            return std::pair(snapshot_kind_rank(a.kind), a.kind) <
                   std::pair(snapshot_kind_rank(b.kind), b.kind);
        });
        const auto t = times.find(index);
        const std::string when =
            t == times.end() ? ""
                             : fmt::format("t = {:.4g} s", t->second);  // snapshots fall on the step grid
        out(fmt::format("<section class=\"snap\">\n<h3>snapshot {}{}{}</h3>\n<div class=\"gallery\">\n",
                        index, when.empty() ? "" : " &middot; ", when));
        for (const Snapshot& s : pictures) {
            const std::string label = snapshot_kind_label(s.kind);
            out(fmt::format("<figure>{}<figcaption><code>{}</code> &mdash; {}{}{}</figcaption></figure>\n",
                            img_tag("pictures/" + s.file, label + (when.empty() ? "" : ", " + when)),
                            html_escape(s.file), html_escape(label), when.empty() ? "" : ", ", when));
        }
        out("</div>\n</section>\n");
    }

    // Summary
    out("<h2>Summary</h2>\n");
    if (!summary_text) {
        out("<p class=\"note\">No summary.json.</p>\n");
    } else {
        if (!summary_complete) out("<p class=\"note\">summary.json could not be read to the end.</p>\n");
        out("<table>\n<tr><th>field</th><th>value</th></tr>\n");
        for (const JsonField& f : summary) {
            const bool number = !f.is_string && parse_number(f.value).has_value();
            out(fmt::format("<tr><td><code>{}</code></td><td{}{}>{}</td></tr>\n", html_escape(f.key),
                            number ? " class=\"num\"" : "",
                            number ? " title=\"" + html_escape(f.value) + "\"" : std::string(),
                            html_escape(number ? format_number(f.value) : f.value)));
        }
        out("</table>\n");
    }

    // Files
    out("<h2>Files</h2>\n<ul class=\"files\">\n");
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
        out(fmt::format("<li><a href=\"{}\">{}</a>{}</li>\n", html_escape(url_path(f)), html_escape(f),
                        note));
    };
    for (const char* f : {"case.resolved.toml", "summary.json"})
        if (fs::is_regular_file(run_dir / f, ec)) link(f, "");
    for (const std::string& f : data_files) link(f, "");
    for (const std::string& f : pvd_files)
        link(f, fmt::format(" &mdash; open in ParaView ({} time steps)",
                            read_snapshot_times(run_dir / f).size()));
    out("</ul>\n");
    if (data_files.empty() && pvd_files.empty()) out("<p class=\"note\">No CSV or ParaView files.</p>\n");
    out("</body>\n</html>\n");
    return h;
}

void write_report_html(const fs::path& run_dir, const std::string& case_name) {
    write_file_atomic(run_dir / "report.html", report_html(run_dir, case_name));
}

}  // namespace hotbed
