#include "hotbed/io/output_files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hotbed/core/error.hpp"

namespace hotbed {

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
    const std::filesystem::path tmp = path.string() + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw Error(fmt::format("cannot write {}: {}", tmp.string(), std::strerror(errno)));
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
        if (w < 0) {
            if (errno == EINTR) continue;
            ::close(fd);
            throw Error(fmt::format("cannot write {}: {}", tmp.string(), std::strerror(errno)));
        }
        done += std::size_t(w);
    }
    ::fsync(fd);
    ::close(fd);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
}

namespace {
double wall_now() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

TimeSeriesFile::TimeSeriesFile(std::filesystem::path path, std::vector<std::string> columns,
                               double min_wall_seconds)
    : path_(std::move(path)), columns_(std::move(columns)), min_wall_seconds_(min_wall_seconds) {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        text_ += columns_[i];
        text_ += i + 1 < columns_.size() ? ',' : '\n';
    }
    text_.reserve(1 << 20);
    dirty_ = true;
}

double TimeSeriesFile::resume(std::string_view existing, double t_max) {
    const std::size_t header_end = text_.size();
    if (existing.substr(0, header_end) != std::string_view(text_))
        throw Error(fmt::format("{}: its columns differ from this run's; cannot continue it", path_.string()));
    std::size_t pos = header_end, kept_end = header_end;
    double last_t = NAN;
    rows_ = 0;
    while (pos < existing.size()) {
        const std::size_t nl = existing.find('\n', pos);
        if (nl == std::string_view::npos) break;  // an unterminated last line is dropped
        const std::string line(existing.substr(pos, nl - pos));
        char* end = nullptr;
        const double t = std::strtod(line.c_str(), &end);
        if (end == line.c_str() || !(t <= t_max)) break;
        last_t = t;
        ++rows_;
        pos = kept_end = nl + 1;
    }
    text_.assign(existing.substr(0, kept_end));
    dirty_ = true;
    return last_t;
}

void TimeSeriesFile::append(const std::vector<double>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) {
        // Shortest representation that reads back exactly.
        fmt::format_to(std::back_inserter(text_), "{}", row[i]);
        text_ += i + 1 < row.size() ? ',' : '\n';
    }
    ++rows_;
    dirty_ = true;
    const double now = wall_now();
    if (now - last_write_ >= min_wall_seconds_) flush();
}

void TimeSeriesFile::flush() {
    if (!dirty_) return;
    write_file_atomic(path_, text_);
    last_write_ = wall_now();
    dirty_ = false;
}

std::string markup_escape(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (char ch : s) {
        switch (ch) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += ch;
        }
    }
    return out;
}

std::string json_escape(std::string_view s) {
    std::string out;
    for (char ch : s) {
        switch (ch) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(ch) < 0x20) out += fmt::format("\\u{:04x}", int(ch));
                else out += ch;
        }
    }
    return out;
}

JsonObject& JsonObject::add(std::string_view key, double value) {
    fields_.emplace_back(std::string(key), std::isfinite(value) ? fmt::format("{}", value) : "null");
    return *this;
}
JsonObject& JsonObject::add(std::string_view key, long long value) {
    fields_.emplace_back(std::string(key), fmt::format("{}", value));
    return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::string_view value) {
    fields_.emplace_back(std::string(key), "\"" + json_escape(value) + "\"");
    return *this;
}
JsonObject& JsonObject::add_bool(std::string_view key, bool value) {
    fields_.emplace_back(std::string(key), value ? "true" : "false");
    return *this;
}
std::string JsonObject::str() const {
    std::string s = "{\n";
    for (std::size_t i = 0; i < fields_.size(); ++i)
        s += fmt::format("  \"{}\": {}{}\n", json_escape(fields_[i].first), fields_[i].second,
                         i + 1 < fields_.size() ? "," : "");
    return s + "}\n";
}

}  // namespace hotbed
