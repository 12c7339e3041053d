#pragma once
// Files a run writes, always atomically: the content goes to a temporary file beside the target, is
// flushed to disk (fsync), then renamed over it, so a killed run leaves either the old or the new file.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hotbed {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// A CSV time series kept in memory and rewritten atomically (at most once per `min_wall_seconds`, and on
// flush()). Rows are appended as preformatted text.
class TimeSeriesFile {
public:
    TimeSeriesFile(std::filesystem::path path, std::vector<std::string> columns, double min_wall_seconds = 1.0);
    // Continue an existing file: its rows with t (the first column) <= t_max are taken over as they are,
    // later rows are dropped. Throws hotbed::Error when its header differs from `columns`. Returns the t of
    // the last row taken over (NaN when none).
    double resume(std::string_view existing_text, double t_max);
    void append(const std::vector<double>& row);
    void flush();
    const std::vector<std::string>& columns() const { return columns_; }
    std::size_t rows() const { return rows_; }

private:
    std::filesystem::path path_;
    std::vector<std::string> columns_;
    std::string text_;
    std::size_t rows_ = 0;
    double min_wall_seconds_;
    double last_write_ = -1e300;
    bool dirty_ = false;
};

// A flat JSON object built key by key (numbers, strings, bools), for summary.json.
class JsonObject {
public:
    JsonObject& add(std::string_view key, double value);
    JsonObject& add(std::string_view key, long long value);
    JsonObject& add(std::string_view key, int value) { return add(key, static_cast<long long>(value)); }
    JsonObject& add(std::string_view key, std::string_view value);
    JsonObject& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
    JsonObject& add_bool(std::string_view key, bool value);
    std::string str() const;

private:
    std::vector<std::pair<std::string, std::string>> fields_;
};

std::string json_escape(std::string_view s);
// Escapes & < > " ' for HTML and XML text and attribute values.
std::string markup_escape(std::string_view s);

}  // namespace hotbed
