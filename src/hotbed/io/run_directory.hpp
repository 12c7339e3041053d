#pragma once
// Reading a run directory back (what `hotbed run` leaves): case.resolved.toml's values, summary.json's flat
// object, CSV tables, the pictures; and the pieces of the HTML pages built from them (the run report,
// report.html, and the comparison of runs, compare.html) share: number formatting, relative links,
// <img> tags a headless browser can check, the style sheet, inline SVG charts. The readers of the files
// use libraries (toml++ for the TOML, nlohmann-json for the JSON), and a damaged file is reported with its
// name, line and column and what was expected there: read_toml_values throws it, read_flat_json returns it
// beside the fields read before it; a missing file is nullopt or empty, for the pages to note.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hotbed {

// The whole file, or nullopt when it cannot be opened.
std::optional<std::string> read_text_file(const std::filesystem::path& path);

std::string trim(std::string_view s);
// A number as CSV/JSON/TOML write it ("+1.5", "3e-4"); nullopt for anything else (text, "nan", "").
std::optional<double> parse_number(std::string_view s);
// A number for people: integers as written, others to 6 significant digits, scientific when tiny or huge;
// text that is not a number as it is.
std::string format_number(std::string_view raw);
// Percent-encodes a relative path for href/src (keeps '/').
std::string url_path(std::string_view rel);

// case.resolved.toml: "section.key" -> value (strings unquoted, everything else as the file writes it:
// numbers, booleans, arrays and inline tables), read with toml++. Throws hotbed::Error
// "SOURCE:line:column: what was expected" when the text is not TOML.
std::map<std::string, std::string> read_toml_values(std::string_view text,
                                                    const std::string& source_name = "case.resolved.toml");

// The numbers of a TOML array as read_toml_values gives it ("[0.0, 0.02]"); empty for anything else.
std::vector<double> toml_number_list(const std::string& value_text);

// summary.json: one flat object, field by field in file order, read with nlohmann-json (SAX).
struct JsonField {
    std::string key;
    std::string value;  // strings unescaped; numbers, true, false and null as written
    bool is_string = false;
};
struct FlatJson {
    std::vector<JsonField> fields;  // up to the end, or up to the first thing a flat object does not hold
    std::string error;              // "" when read to the end; else "SOURCE:line:column: what was expected"
};
FlatJson read_flat_json(std::string_view text, const std::string& source_name);
// The same, with `complete` = read to the end (the error's place dropped).
std::vector<JsonField> read_flat_json(std::string_view text, bool& complete);
const JsonField* find_field(const std::vector<JsonField>& fields, std::string_view key);

// One CSV line's cells, trimmed (a trailing ',' gives an empty last cell).
std::vector<std::string> split_csv(const std::string& line);
// A numeric CSV file with a header: cells that are not numbers are NaN; short rows are padded with NaN.
struct CsvTable {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    int column(std::string_view name) const;  // -1 when absent
};
CsvTable read_csv_table(const std::filesystem::path& csv);

// The PNG pictures of DIR/pictures: the snapshots ("<kind>_<index>.png") by index, and the others (the
// end-of-run pictures).
struct Snapshot {
    std::string kind;  // "particles_T", "gas_T", ...
    std::string file;  // name in pictures/
};
struct RunPictures {
    std::vector<std::string> end_pictures;
    std::map<long, std::vector<Snapshot>> snapshots;
};
RunPictures list_pictures(const std::filesystem::path& run_dir);
std::string snapshot_kind_label(const std::string& kind);
int snapshot_kind_rank(const std::string& kind);  // particles, gas temperature, voidage, their slices, the others

// <a><img></a> for a relative path, with onload/onerror handlers that set data-loaded="yes"/"no" (so a
// headless browser can tell which pictures loaded).
std::string img_tag(const std::string& rel, const std::string& alt);

// An inline SVG chart of the HTML pages (no scripts): lines over t (s) with axes, ticks and a title; at
// most ~1,500 points per line; "no data" when no line has two finite points.
struct SeriesChart {
    std::string column;  // the timeseries.csv column
    std::string title;
    std::string unit;
};
struct ChartLine {
    std::vector<double> t, v;
    std::string colour;  // CSS colour
    std::string label;   // the line's tooltip
};
std::string svg_chart(const SeriesChart& chart, const std::vector<ChartLine>& lines);
// Colours of the lines, one per group (or per run): Tableau-10 in order, then again.
const char* line_colour(std::size_t k);

// The style sheet of hotbed's HTML pages.
std::string_view report_style();

}  // namespace hotbed
