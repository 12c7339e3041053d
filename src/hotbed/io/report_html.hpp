#pragma once
// The one-page run report, DIR/report.html: a self-contained page (inline CSS, no network, opens from
// file:// with no server) built only from what a run directory holds, so it can be regenerated for an old
// run. It shows the case's key parameters (case.resolved.toml), the whole summary (summary.json), the
// hot spots (summary.json and the peak of max_particle_temperature in timeseries.csv), the end pictures,
// the snapshot pictures as a gallery captioned with their times (from particles.pvd or grid.pvd), and
// links to the CSV, JSON, TOML and ParaView (.pvd) files. Pictures are referenced by relative paths
// (pictures/...); every <img> carries a one-line onload/onerror handler that sets data-loaded="yes"/"no",
// so a headless browser can tell which pictures actually loaded. Missing files are noted on the page, not
// errors. Every text taken from the files is HTML-escaped. Written atomically (write_file_atomic).
#include <filesystem>
#include <string>
#include <string_view>

#include "hotbed/io/output_files.hpp"

namespace hotbed {

// Builds run_dir/report.html; case_name titles the page (falls back to summary.json's "case" when empty).
// Throws hotbed::Error only when the page cannot be written.
void write_report_html(const std::filesystem::path& run_dir, const std::string& case_name);

// The page's HTML for run_dir (what write_report_html writes).
std::string report_html(const std::filesystem::path& run_dir, const std::string& case_name);

// &, <, >, " and ' as character references.
inline std::string html_escape(std::string_view s) { return markup_escape(s); }

}  // namespace hotbed
