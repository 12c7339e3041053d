#include "hotbed/io/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <system_error>
#include <utility>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "hotbed/core/error.hpp"
#include "hotbed/io/output_files.hpp"

namespace hotbed {

namespace fs = std::filesystem;

std::optional<std::string> read_text_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return std::string(s.substr(b, e - b));
}

std::optional<double> parse_number(std::string_view s) {
    const std::string t = trim(s);
    if (t.empty()) return std::nullopt;
    const char* first = t.data();
    if (*first == '+') ++first;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size()) return std::nullopt;
    return v;
}

// A number for people: integers as written, others to 6 significant digits, scientific when tiny or huge.
std::string format_number(std::string_view raw) {
    const std::string t = trim(raw);
    const std::optional<double> v = parse_number(t);
    if (!v) return t;
    if (t.find_first_of(".eE") == std::string::npos && std::fabs(*v) < 1e15) return t;
    const double a = std::fabs(*v);
    if (a == 0) return "0";
    if (!std::isfinite(*v)) return t;
    return a >= 1e-3 && a < 1e6 ? fmt::format("{:.6g}", *v) : fmt::format("{:.5g}", *v);
}

// Percent-encodes a relative path for href/src (keeps '/').
std::string url_path(std::string_view rel) {
    std::string out;
    for (char ch : rel) {
        const auto u = static_cast<unsigned char>(ch);
        if (std::isalnum(u) || ch == '-' || ch == '_' || ch == '.' || ch == '~' || ch == '/')
            out += ch;
        else
            out += fmt::format("%{:02X}", unsigned(u));
    }
    return out;
}

// --- case.resolved.toml (toml++) -----------------------------------------------------------------------

namespace {

// The text of a value as the file writes it: toml++'s region [begin, end) of the node, whose columns
// count code points (1-based), cut from the document's lines.
std::string source_text(const toml::source_region& region, const std::vector<std::string_view>& lines) {
    auto byte_of = [&](std::string_view line, toml::source_index column) {
        std::size_t i = 0;
        for (toml::source_index c = 1; c < column && i < line.size(); ++c) {
            ++i;
            while (i < line.size() && (static_cast<unsigned char>(line[i]) & 0xC0) == 0x80) ++i;
        }
        return i;
    };
    const std::size_t first = region.begin.line, last = region.end.line;
    if (first == 0 || last < first || last > lines.size()) return "";
    std::string out;
    for (std::size_t l = first; l <= last; ++l) {
        const std::string_view line = lines[l - 1];
        const std::size_t b = l == first ? byte_of(line, region.begin.column) : 0;
        const std::size_t e = l == last ? byte_of(line, region.end.column) : line.size();
        if (l > first) out += '\n';
        if (e > b) out += line.substr(b, e - b);
    }
    return trim(out);
}

void collect_toml_values(const toml::table& table, const std::string& prefix,
                         const std::vector<std::string_view>& lines,
                         std::map<std::string, std::string>& out) {
    for (const auto& [key, node] : table) {
        const std::string name =
            prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
        if (const toml::table* sub = node.as_table(); sub && !sub->is_inline())
            collect_toml_values(*sub, name, lines, out);
        else if (const toml::value<std::string>* text = node.as_string())
            out[name] = text->get();
        else
            out[name] = source_text(node.source(), lines);
    }
}

}  // namespace

std::map<std::string, std::string> read_toml_values(std::string_view text, const std::string& source_name) {
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(source_name));
    } catch (const toml::parse_error& e) {
        throw Error(fmt::format("{}:{}:{}: {} (expected the TOML that hotbed run writes: key = value lines under "
                                "[section] headers)",
                                source_name, e.source().begin.line, e.source().begin.column, e.description()));
    }
    std::vector<std::string_view> lines;
    for (std::size_t b = 0; b <= text.size();) {
        std::size_t e = text.find('\n', b);
        if (e == std::string_view::npos) e = text.size();
        std::string_view line = text.substr(b, e - b);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        lines.push_back(line);
        b = e + 1;
    }
    std::map<std::string, std::string> values;
    collect_toml_values(root, "", lines, values);
    return values;
}

std::vector<double> toml_number_list(const std::string& value_text) {
    std::vector<double> out;
    try {
        const toml::table t = toml::parse("v = " + value_text);
        if (const toml::array* a = t["v"].as_array())
            for (const toml::node& n : *a)
                if (const std::optional<double> v = n.value<double>()) out.push_back(*v);
    } catch (const toml::parse_error&) {
        out.clear();
    }
    return out;
}

// --- summary.json: one flat object (nlohmann-json's SAX parser) -----------------------------------------

namespace {

// Takes the fields of a flat object in file order, numbers as written; stops at the first thing a flat
// object does not hold, or at the parser's error, with `error` saying where and what was expected.
class FlatJsonSax : public nlohmann::json_sax<nlohmann::json> {
  public:
    FlatJsonSax(std::string_view text, const std::string& source_name) : text_(text), source_(source_name) {}

    std::vector<JsonField> fields;
    std::string error;

    bool null() override { return value("null", false); }
    bool boolean(bool v) override { return value(v ? "true" : "false", false); }
    bool number_integer(number_integer_t v) override { return value(std::to_string(v), false); }
    bool number_unsigned(number_unsigned_t v) override { return value(std::to_string(v), false); }
    bool number_float(number_float_t, const string_t& raw) override { return value(raw, false); }
    bool string(string_t& v) override { return value(v, true); }
    bool binary(binary_t&) override { return nested("binary data"); }
    bool start_object(std::size_t) override {
        if (depth_++ == 0) return true;
        return nested("an object");
    }
    bool key(string_t& k) override {
        key_ = k;
        return true;
    }
    bool end_object() override {
        --depth_;
        return true;
    }
    bool start_array(std::size_t) override { return nested(depth_ == 0 ? "" : "an array"); }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position, const std::string&,
                     const nlohmann::detail::exception& e) override {
        // e.what(): "[json.exception.parse_error.101] parse error at line L, column C: <what>"
        static const std::regex where(R"(at line ([0-9]+), column ([0-9]+): (.*)$)");
        std::cmatch m;
        const std::string what = e.what();
        if (std::regex_search(what.c_str(), m, where))
            error = fmt::format("{}:{}:{}: {}", source_, m[1].str(), m[2].str(), m[3].str());
        else
            error = fmt::format("{}: byte {}: {}", source_, position, what);
        return false;
    }

  private:
    bool value(std::string v, bool is_string) {
        if (depth_ == 0) return nested("");
        fields.push_back({key_, std::move(v), is_string});
        return true;
    }
    // A value a flat object does not hold (at the top: anything but an object).
    bool nested(const char* what) {
        if (depth_ == 0) {
            const std::size_t at = text_.find_first_not_of(" \t\r\n");
            error = fmt::format("{}:{}: expected a JSON object {{...}} of fields", source_, line_of(at));
        } else {
            const std::size_t at = text_.find(nlohmann::json(key_).dump());
            error = fmt::format(
                "{}:{}: the value of \"{}\" is {}; expected a number, a string, true, false or "
                "null (a flat object)",
                source_, line_of(at), key_, what);
        }
        return false;
    }
    std::size_t line_of(std::size_t at) const {
        if (at == std::string_view::npos) at = text_.size();
        return 1 + std::size_t(std::count(text_.begin(), text_.begin() + std::ptrdiff_t(at), '\n'));
    }

    std::string_view text_;
    std::string source_;
    std::string key_;
    int depth_ = 0;
};

}  // namespace

FlatJson read_flat_json(std::string_view text, const std::string& source_name) {
    FlatJsonSax sax(text, source_name);
    nlohmann::json::sax_parse(text, &sax);
    return {std::move(sax.fields), std::move(sax.error)};
}

std::vector<JsonField> read_flat_json(std::string_view text, bool& complete) {
    FlatJson j = read_flat_json(text, "summary.json");
    complete = j.error.empty();
    return std::move(j.fields);
}

const JsonField* find_field(const std::vector<JsonField>& fields, std::string_view key) {
    for (const auto& f : fields)
        if (f.key == key) return &f;
    return nullptr;
}

// --- CSV -------------------------------------------------------------------------------------------------

std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(trim(c));
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

CsvTable read_csv_table(const fs::path& csv) {
    CsvTable table;
    std::ifstream in(csv);
    std::string line;
    if (!std::getline(in, line)) return table;
    table.columns = split_csv(line);
    while (std::getline(in, line)) {
        if (trim(line).empty()) continue;
        const std::vector<std::string> cells = split_csv(line);
        std::vector<double> row(table.columns.size(), NAN);
        for (std::size_t i = 0; i < row.size() && i < cells.size(); ++i)
            row[i] = parse_number(cells[i]).value_or(NAN);
        table.rows.push_back(std::move(row));
    }
    return table;
}

int CsvTable::column(std::string_view name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : int(it - columns.begin());
}

// --- pictures -------------------------------------------------------------------------------------------

std::string snapshot_kind_label(const std::string& kind) {
    if (kind == "particles_T") return "particle temperature";
    if (kind == "particles_vy") return "vertical particle velocity";
    if (kind == "gas_T") return "gas temperature";
    if (kind == "voidage") return "voidage";
    if (kind == "particles_d") return "particle diameter";
    if (kind == "gas_T_mid") return "gas temperature, vertical slice at mid-depth";
    if (kind == "voidage_mid") return "voidage, vertical slice at mid-depth";
    if (kind == "gas_T_xz") return "gas temperature, horizontal slice";
    if (kind == "voidage_xz") return "voidage, horizontal slice";
    return kind;
}

int snapshot_kind_rank(const std::string& kind) {
    static const char* order[] = {"particles_T", "particles_vy", "gas_T",    "voidage",
                                  "gas_T_mid",   "voidage_mid",  "gas_T_xz", "voidage_xz"};
    for (int i = 0; i < 8; ++i)
        if (kind == order[i]) return i;
    return 8;
}

RunPictures list_pictures(const fs::path& run_dir) {
    RunPictures p;
    std::error_code ec;
    static const std::regex snapshot_name(R"(^(.+)_([0-9]+)\.png$)");
    if (!fs::is_directory(run_dir / "pictures", ec)) return p;
    for (const auto& e : fs::directory_iterator(run_dir / "pictures", ec)) {
        if (!e.is_regular_file(ec) || e.path().extension() != ".png") continue;
        const std::string file = e.path().filename().string();
        std::smatch m;
        if (std::regex_match(file, m, snapshot_name))
            p.snapshots[std::strtol(m[2].str().c_str(), nullptr, 10)].push_back({m[1].str(), file});
        else
            p.end_pictures.push_back(file);
    }
    return p;
}

std::string img_tag(const std::string& rel, const std::string& alt) {
    const std::string src = markup_escape(url_path(rel));
    return fmt::format(
        "<a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\" "
        "onload=\"this.dataset.loaded='yes'\" onerror=\"this.dataset.loaded='no'\"></a>",
        src, markup_escape(alt));
}

// --- charts ---------------------------------------------------------------------------------------------

namespace {

// Axis ticks at 1, 2 or 5 times a power of ten covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi) {
    const double span = hi - lo;
    const double raw = span / 4;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 1.5   ? mag
                        : raw / mag < 3.5 ? 2 * mag
                        : raw / mag < 7.5 ? 5 * mag
                                          : 10 * mag;
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step)
        ticks.push_back(std::fabs(t) < 1e-12 * span ? 0.0 : t);
    return ticks;
}

}  // namespace

// Colours of the lines, one per group (or per run).
const char* line_colour(std::size_t k) {
    static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
    return colours[k % 10];
}

// One chart as inline SVG: the lines over t with axes, ticks and a title; at most ~1,500 points per line.
std::string svg_chart(const SeriesChart& chart, const std::vector<ChartLine>& lines) {
    constexpr double W = 540, H = 270, left = 64, right = 12, top = 26, bottom = 40;
    double t0 = INFINITY, t1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    for (const ChartLine& l : lines)
        for (std::size_t i = 0; i < l.t.size(); ++i)
            if (std::isfinite(l.t[i]) && std::isfinite(l.v[i])) {
                t0 = std::min(t0, l.t[i]), t1 = std::max(t1, l.t[i]);
                v0 = std::min(v0, l.v[i]), v1 = std::max(v1, l.v[i]);
            }
    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" width=\"{}\" height=\"{}\" "
        "viewBox=\"0 0 {} {}\" role=\"img\" aria-label=\"{}\">\n",
        W, H, W, H, markup_escape(chart.title));
    s += fmt::format("<text x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>\n", left,
                     markup_escape(chart.title));
    if (!(t1 > t0) || !std::isfinite(v0)) {
        s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#777\">no data</text>\n</svg>\n",
                         left, H / 2);
        return s;
    }
    if (!(v1 > v0)) {
        const double pad = v0 == 0 ? 1.0 : 0.05 * std::fabs(v0);
        v0 -= pad, v1 += pad;
    } else {
        const double pad = 0.04 * (v1 - v0);
        v0 -= pad, v1 += pad;
    }
    const double pw = W - left - right, ph = H - top - bottom;
    auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * pw; };
    auto Y = [&](double v) { return top + (v1 - v) / (v1 - v0) * ph; };
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" stroke=\"#99a\"/>\n",
                     left, top, pw, ph);
    for (double tick : nice_ticks(v0, v1))
        s += fmt::format(
            "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#e4e4ee\"/>"
            "<text x=\"{3}\" y=\"{4:.1f}\" font-size=\"11\" text-anchor=\"end\">{5:.6g}</text>\n",
            left, left + pw, Y(tick), left - 4, Y(tick) + 4, tick);
    for (double tick : nice_ticks(t0, t1))
        s += fmt::format(
            "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#e4e4ee\"/>"
            "<text x=\"{0:.1f}\" y=\"{3}\" font-size=\"11\" text-anchor=\"middle\">{4:.6g}</text>\n",
            X(tick), top, top + ph, top + ph + 14, tick);
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">t (s)</text>\n",
                     left + pw / 2, H - 6);
    if (!chart.unit.empty())
        s += fmt::format("<text x=\"4\" y=\"{}\" font-size=\"11\">{}</text>\n", top - 4,
                         markup_escape(chart.unit));
    for (const ChartLine& l : lines) {
        const std::size_t stride = std::max<std::size_t>(1, l.t.size() / 1500);
        std::string points;
        for (std::size_t i = 0; i < l.t.size(); i += stride)
            if (std::isfinite(l.t[i]) && std::isfinite(l.v[i]))
                points += fmt::format("{:.1f},{:.1f} ", X(l.t[i]), Y(l.v[i]));
        if (points.empty()) continue;
        points.pop_back();
        s += fmt::format(
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.4\" stroke-opacity=\"0.85\" "
            "points=\"{}\">"
            "<title>{}</title></polyline>\n",
            l.colour, points, markup_escape(l.label));
    }
    s += "</svg>\n";
    return s;
}

// --- the page's look ------------------------------------------------------------------------------------

namespace {
constexpr std::string_view kStyle = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 1.5em auto;
       max-width: 1200px; padding: 0 1em; color: #222; background: #fff; line-height: 1.4; }
h1 { margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #ccd; padding-bottom: 0.15em; margin-top: 1.6em; }
h3 { margin: 1em 0 0.4em; font-size: 1.05em; }
.sub { color: #666; margin-top: 0; }
.status-completed { color: #176b2c; font-weight: bold; }
.status-failed { color: #b00020; font-weight: bold; }
.note { color: #777; font-style: italic; }
.cols { display: flex; flex-wrap: wrap; gap: 2em; align-items: flex-start; }
table { border-collapse: collapse; font-size: 0.92em; }
th, td { padding: 0.2em 0.7em; text-align: left; vertical-align: top; }
th { background: #eef; }
tr:nth-child(even) td { background: #f6f6fa; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
code { font-size: 0.95em; }
.gallery { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; padding: 0.4em; border: 1px solid #dde; border-radius: 4px; background: #fafafc; }
figure img { display: block; max-width: 100%; height: auto; }
.end figure { max-width: 560px; }
.snap figure { max-width: 360px; }
figcaption { font-size: 0.85em; color: #444; margin-top: 0.3em; }
ul.files li { margin: 0.15em 0; }
svg.chart { background: #fafafc; border: 1px solid #dde; border-radius: 4px; }
)";
}  // namespace

std::string_view report_style() {
    return kStyle;
}

}  // namespace hotbed
