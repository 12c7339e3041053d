#pragma once
// Reading a run directory back (what `hotbed run` leaves): case.resolved.toml's values, summary.json's flat
// object, CSV tables, the pictures; and the pieces of the HTML pages built from them (the run report,
// report.html, and the comparison of runs, compare.html) share: number formatting, relative links,
// <img> tags a headless browser can check, the style sheet. Nothing here throws on a missing or torn file:
// the pages note what is missing.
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

// case.resolved.toml: "section.key" -> value (strings unquoted, everything else as written), from the
// simple `key = value` lines under `[section]` headers; comments are dropped.
std::map<std::string, std::string> read_toml_values(const std::string& text);

// summary.json: one flat object, field by field in file order.
struct JsonField {
    std::string key;
    std::string value;  // strings unescaped; numbers, true, false and null as written
    bool is_string = false;
};
// The fields up to the end or the first thing that is not a flat object's (then `complete` is false).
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
int snapshot_kind_rank(const std::string& kind);  // particles, gas temperature, voidage, then the others

// <a><img></a> for a relative path, with onload/onerror handlers that set data-loaded="yes"/"no" (so a
// headless browser can tell which pictures loaded).
std::string img_tag(const std::string& rel, const std::string& alt);

// The style sheet of hotbed's HTML pages.
std::string_view report_style();

}  // namespace hotbed
