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


namespace {

// --- case.resolved.toml: the simple `key = value` lines under `[section]` headers ---------------------

// The line up to a '#' that is outside a string.
std::string strip_toml_comment(std::string_view line) {
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char ch = line[i];
        if (quote) {
            if (ch == '\\' && quote == '"')
                ++i;
            else if (ch == quote)
                quote = 0;
        } else if (ch == '"' || ch == '\'') {
            quote = ch;
        } else if (ch == '#') {
            return std::string(line.substr(0, i));
        }
    }
    return std::string(line);
}

std::string unquote_toml(const std::string& v) {
    if (v.size() >= 2 && v.front() == '\'' && v.back() == '\'') return v.substr(1, v.size() - 2);
    if (v.size() < 2 || v.front() != '"' || v.back() != '"') return v;
    std::string out;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
        if (v[i] == '\\' && i + 2 < v.size()) {
            const char e = v[++i];
            out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        } else {
            out += v[i];
        }
    }
    return out;
}

}  // namespace

// "section.key" -> value (strings unquoted, everything else as written).
std::map<std::string, std::string> read_toml_values(const std::string& text) {
    std::map<std::string, std::string> values;
    std::istringstream in(text);
    std::string line, section;
    while (std::getline(in, line)) {
        const std::string s = trim(strip_toml_comment(line));
        if (s.empty()) continue;
        if (s.front() == '[') {
            const auto close = s.find(']');
            section = trim(s.substr(1, close == std::string::npos ? std::string::npos : close - 1));
            continue;
        }
        const auto eq = s.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = unquote_toml(trim(s.substr(0, eq)));
        values[section.empty() ? key : section + "." + key] = unquote_toml(trim(s.substr(eq + 1)));
    }
    return values;
}

// --- summary.json: one flat object ----------------------------------------------------------------------

namespace {

class FlatJsonReader {
  public:
    explicit FlatJsonReader(std::string_view text) : s_(text) {}

    // The fields up to the end or the first thing that is not a flat object's (then `complete` is false).
    std::vector<JsonField> read(bool& complete) {
        std::vector<JsonField> fields;
        complete = false;
        skip_space();
        if (!eat('{')) return fields;
        skip_space();
        if (eat('}')) return complete = true, fields;
        while (true) {
            JsonField f;
            skip_space();
            if (!string(f.key)) return fields;
            skip_space();
            if (!eat(':')) return fields;
            skip_space();
            if (peek() == '"') {
                f.is_string = true;
                if (!string(f.value)) return fields;
            } else {
                const std::size_t b = i_;
                while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '}' &&
                       !std::isspace(static_cast<unsigned char>(s_[i_])))
                    ++i_;
                f.value = std::string(s_.substr(b, i_ - b));
                if (f.value.empty()) return fields;
            }
            fields.push_back(std::move(f));
            skip_space();
            if (eat(',')) continue;
            complete = eat('}');
            return fields;
        }
    }

  private:
    char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
    bool eat(char c) {
        if (peek() != c) return false;
        ++i_;
        return true;
    }
    void skip_space() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    static void append_utf8(std::string& out, unsigned cp) {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
    }
    bool string(std::string& out) {
        if (!eat('"')) return false;
        while (i_ < s_.size()) {
            const char ch = s_[i_++];
            if (ch == '"') return true;
            if (ch != '\\') {
                out += ch;
                continue;
            }
            if (i_ >= s_.size()) return false;
            const char e = s_[i_++];
            switch (e) {
                case 'n':
                    out += '\n';
                    break;
                case 't':
                    out += '\t';
                    break;
                case 'r':
                    out += '\r';
                    break;
                case 'b':
                    out += '\b';
                    break;
                case 'f':
                    out += '\f';
                    break;
                case 'u': {
                    if (i_ + 4 > s_.size()) return false;
                    unsigned cp = 0;
                    const auto [p, ec] = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, cp, 16);
                    if (ec != std::errc() || p != s_.data() + i_ + 4) return false;
                    i_ += 4;
                    append_utf8(out, cp);
                    break;
                }
                default:
                    out += e;
            }
        }
        return false;
    }

    std::string_view s_;
    std::size_t i_ = 0;
};

}  // namespace

std::vector<JsonField> read_flat_json(std::string_view text, bool& complete) {
    return FlatJsonReader(text).read(complete);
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
        for (std::size_t i = 0; i < row.size() && i < cells.size(); ++i) row[i] = parse_number(cells[i]).value_or(NAN);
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
    return kind;
}

int snapshot_kind_rank(const std::string& kind) {
    static const char* order[] = {"particles_T", "particles_vy", "gas_T", "voidage"};
    for (int i = 0; i < 4; ++i)
        if (kind == order[i]) return i;
    return 4;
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
)";
}  // namespace

std::string_view report_style() { return kStyle; }

}  // namespace hotbed
