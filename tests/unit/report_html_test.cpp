// The run report (report.html): built from a small fake run directory, it references every picture by a
// relative path, every file it references exists, text from the files is escaped, and in headless Chromium
// every <img> actually loads (each <img> sets data-loaded="yes"/"no" from onload/onerror; --dump-dom shows
// it). A deliberately missing picture proves the check catches a broken image.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hotbed/io/output_files.hpp"
#include "hotbed/io/report_html.hpp"
#include "support/browser.hpp"
#include "support/test_files.hpp"

namespace hotbed {
namespace {

namespace fs = std::filesystem;


void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << path;
}

using hotbed::test::read_file;
using hotbed::test::TempDir;
using hotbed::test::dump_dom;
using hotbed::test::images_in;
using hotbed::test::ImageState;

void write_png(const fs::path& path, int width, int height, double r, double g, double b) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_paint(cr);
    cairo_destroy(cr);
    const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
    cairo_surface_destroy(surface);
    ASSERT_EQ(status, CAIRO_STATUS_SUCCESS) << path;
}

const std::vector<std::string> kSnapshotPictures = {"particles_T_00000.png", "gas_T_00000.png",
                                                    "voidage_00000.png",     "particles_T_00001.png",
                                                    "gas_T_00001.png",       "voidage_00001.png"};
const std::vector<std::string> kEndPictures = {"temperature.png", "mixing.png", "solid_velocity.png"};
const std::string kCaseName = "fake <b>bed</b> & \"co\"";

// A run directory as `hotbed run` leaves it, in miniature.
void make_fake_run(const fs::path& dir) {
    fs::create_directories(dir / "pictures");
    fs::create_directories(dir / "snapshots");
    int k = 0;
    for (const auto& name : kSnapshotPictures)
        write_png(dir / "pictures" / name, 24, 16, 0.1 * k++, 0.5, 0.2);
    for (const auto& name : kEndPictures) write_png(dir / "pictures" / name, 32, 20, 0.9, 0.1 * k++, 0.3);
    write_text(dir / "case.resolved.toml",
               "# hotbed case, resolved\n\n"
               "[case]\nname = \"fake <b>bed</b> & \\\"co\\\"\"   # run name # not a value\n\n"
               "[bed]\nwidth = 0.154                # m\nheight = 0.3825\n\n"
               "[particles]\ncount = 1234              # number\ndiameter = 0.001\ndensity = 667.0\n\n"
               "[gas]\nenabled = true\ndensity = 74.84\npressure = 3.1e6\n\n"
               "[grid]\nnx = 41\nny = 105\n\n"
               "[distributor]\ntype = \"perforated\"     # comment\n"
               "# superficial_velocity = ...            # unset\n"
               "superficial_velocity_umf = 3.0\n\n"
               "[reaction]\nenabled = true\nsoftening_temperature = 430.0\n\n"
               "[time]\nstep = 1.298e-5\nend = 2.0\n");
    JsonObject summary;
    summary.add("case", kCaseName)
        .add("status", "completed")
        .add("failure", "")
        .add("wall_seconds", 12.3456789)
        .add("steps", 154083LL)
        .add("time_step", 1.298e-5)
        .add("particles", 1234)
        .add_bool("reaction", true)
        .add("catalyst_mass", std::numeric_limits<double>::quiet_NaN())
        .add("peak_particle_temperature", 431.25)
        .add("peak_particle_temperature_time", 1.5)
        .add("hottest_particle_id", 777)
        .add("particles_above_softening", 3LL)
        .add("longest_time_above_softening", 0.125);
    write_text(dir / "summary.json", summary.str());
    write_text(dir / "timeseries.csv",
               "t,bed_height,max_particle_temperature,max_particle_x,max_particle_y\n"
               "0,0.08,343,0.01,0.02\n"
               "0.5,0.09,401.5,0.0771,0.0432\n"
               "1,0.09,352,0.03,0.04\n");
    write_text(dir / "profiles.csv", "y,T\n0.1,343\n");
    write_text(
        dir / "particles.pvd",
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n  <Collection>\n"
        "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"snapshots/particles_00000.vtp\"/>\n"
        "    <DataSet timestep=\"0.2499948\" group=\"\" part=\"0\" file=\"snapshots/particles_00001.vtp\"/>\n"
        "  </Collection>\n</VTKFile>\n");
    write_text(dir / "snapshots" / "particles_00000.vtp", "<VTKFile/>\n");
    write_text(dir / "snapshots" / "particles_00001.vtp", "<VTKFile/>\n");
}

std::string percent_decode(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size()) {
            out += char(std::strtol(s.substr(i + 1, 2).c_str(), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

// The values of every src="..." and href="..." attribute.
std::vector<std::string> referenced(const std::string& html) {
    static const std::regex attribute(R"re(\b(?:src|href)="([^"]*)")re");
    std::vector<std::string> refs;
    for (auto m = std::sregex_iterator(html.begin(), html.end(), attribute); m != std::sregex_iterator(); ++m)
        refs.push_back((*m)[1].str());
    return refs;
}

TEST(ReportHtml, ReferencesEveryPictureAndEveryReferencedFileExists) {
    TempDir tmp("refs");
    const fs::path dir = tmp.path() / "run";
    make_fake_run(dir);
    write_report_html(dir, kCaseName);
    ASSERT_TRUE(fs::is_regular_file(dir / "report.html"));
    EXPECT_FALSE(fs::exists(dir / "report.html.tmp"));
    const std::string html = read_file(dir / "report.html");
    for (const auto& name : kSnapshotPictures)
        EXPECT_NE(html.find("<img src=\"pictures/" + name + "\""), std::string::npos) << name;
    for (const auto& name : kEndPictures)
        EXPECT_NE(html.find("<img src=\"pictures/" + name + "\""), std::string::npos) << name;
    const std::vector<std::string> refs = referenced(html);
    ASSERT_FALSE(refs.empty());
    for (const auto& ref : refs) {
        EXPECT_EQ(ref.find("://"), std::string::npos) << "not a relative path: " << ref;
        EXPECT_FALSE(!ref.empty() && ref.front() == '/') << "not a relative path: " << ref;
        EXPECT_TRUE(fs::is_regular_file(dir / percent_decode(ref))) << "referenced but missing: " << ref;
    }
    for (const char* f :
         {"timeseries.csv", "profiles.csv", "particles.pvd", "summary.json", "case.resolved.toml"})
        EXPECT_NE(html.find(std::string("href=\"") + f + "\""), std::string::npos) << f;
    EXPECT_NE(html.find("open in ParaView"), std::string::npos);
    // Self-contained: no external resources.
    EXPECT_EQ(html.find("http://"), std::string::npos);
    EXPECT_EQ(html.find("https://"), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
}

TEST(ReportHtml, ShowsParametersSummaryHotSpotsAndSnapshotTimes) {
    TempDir tmp("content");
    make_fake_run(tmp.path());
    const std::string html = report_html(tmp.path(), kCaseName);
    // Key parameters from case.resolved.toml (comments stripped, strings unquoted).
    EXPECT_NE(html.find(">1234<"), std::string::npos);
    EXPECT_NE(html.find("41 &times; 105"), std::string::npos);
    EXPECT_NE(html.find(">perforated<"), std::string::npos);
    EXPECT_NE(html.find(">3.1e+06<"), std::string::npos);
    EXPECT_NE(html.find(">1.298e-05<"), std::string::npos);
    EXPECT_EQ(html.find("superficial_velocity</code>"), std::string::npos) << "a commented-out key was read";
    EXPECT_EQ(html.find("not a value"), std::string::npos);
    // Summary: every field, numbers formatted.
    for (const char* key : {"case", "status", "wall_seconds", "steps", "time_step", "reaction",
                            "catalyst_mass", "hottest_particle_id", "longest_time_above_softening"})
        EXPECT_NE(html.find(std::string("<code>") + key + "</code>"), std::string::npos) << key;
    EXPECT_NE(html.find(">12.3457<"), std::string::npos);
    EXPECT_NE(html.find(">154083<"), std::string::npos);
    EXPECT_NE(html.find(">null<"), std::string::npos);
    EXPECT_NE(html.find("status-completed"), std::string::npos);
    // Hot spots: summary fields and the peak of timeseries.csv with its time and place.
    EXPECT_NE(html.find(">777<"), std::string::npos);
    EXPECT_NE(html.find(">431.25<"), std::string::npos);
    EXPECT_NE(html.find(">401.5<"), std::string::npos);
    EXPECT_NE(html.find(">0.0771<"), std::string::npos);
    EXPECT_NE(html.find(">0.0432<"), std::string::npos);
    // Snapshot captions carry the time from particles.pvd.
    EXPECT_NE(html.find("t = 0.25 s"), std::string::npos);
    EXPECT_NE(html.find("particles_T_00001.png</code>"), std::string::npos);
}

TEST(ReportHtml, EscapesTextFromFiles) {
    TempDir tmp("escape");
    make_fake_run(tmp.path());
    const std::string html = report_html(tmp.path(), kCaseName);
    EXPECT_EQ(html.find("<b>"), std::string::npos);
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_NE(
        html.find("<title>fake &lt;b&gt;bed&lt;/b&gt; &amp; &quot;co&quot; - hotbed run report</title>"),
        std::string::npos);
    // The name from the summary and from the TOML too (no case name given).
    EXPECT_NE(report_html(tmp.path(), "").find("<h1>fake &lt;b&gt;bed&lt;/b&gt; &amp; &quot;co&quot;</h1>"),
              std::string::npos);
    fs::remove(tmp.path() / "summary.json");
    EXPECT_NE(report_html(tmp.path(), "").find("<h1>fake &lt;b&gt;bed&lt;/b&gt; &amp; &quot;co&quot;</h1>"),
              std::string::npos);
}

TEST(ReportHtml, EmptyDirectoryGivesAPageWithNotes) {
    TempDir tmp("empty");
    ASSERT_NO_THROW(write_report_html(tmp.path(), "nothing_yet"));
    const std::string html = read_file(tmp.path() / "report.html");
    EXPECT_NE(html.find("<h1>nothing_yet</h1>"), std::string::npos);
    EXPECT_NE(html.find("No summary.json"), std::string::npos);
    EXPECT_EQ(html.find("<img"), std::string::npos);
}

// --- in a browser ----------------------------------------------------------------------------------------

TEST(ReportHtmlBrowser, EveryImageLoads) {
    HOTBED_REQUIRE_BROWSER(chromium)
    TempDir tmp("browser");
    make_fake_run(tmp.path());
    write_report_html(tmp.path(), kCaseName);
    const std::string dom = dump_dom(chromium, tmp.path() / "report.html");
    const std::vector<ImageState> images = images_in(dom);
    EXPECT_EQ(images.size(), kSnapshotPictures.size() + kEndPictures.size());
    for (const auto& image : images) EXPECT_EQ(image.loaded, "yes") << image.src << " did not load";
}

TEST(ReportHtmlBrowser, MissingImageIsCaught) {
    HOTBED_REQUIRE_BROWSER(chromium)
    TempDir tmp("browser_missing");
    make_fake_run(tmp.path());
    write_report_html(tmp.path(), kCaseName);
    fs::remove(tmp.path() / "pictures" / "gas_T_00001.png");  // referenced by the page, now gone
    const std::string dom = dump_dom(chromium, tmp.path() / "report.html");
    const std::vector<ImageState> images = images_in(dom);
    ASSERT_EQ(images.size(), kSnapshotPictures.size() + kEndPictures.size());
    int broken = 0;
    for (const auto& image : images) {
        if (image.src == "pictures/gas_T_00001.png") {
            EXPECT_EQ(image.loaded, "no") << "the missing picture was not reported as broken";
            ++broken;
        } else {
            EXPECT_EQ(image.loaded, "yes") << image.src;
        }
    }
    EXPECT_EQ(broken, 1);
}

}  // namespace
}  // namespace hotbed
