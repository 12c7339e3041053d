#pragma once
// Helpers for the tests that load hotbed's HTML pages in headless Chromium (the run report, the comparison):
// a temporary directory, the DOM after loading, and the state of every <img> (each sets data-loaded="yes"
// or "no" from its onload/onerror handler).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_files.hpp"

namespace hotbed::test {

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
  public:
    explicit TempDir(const std::string& tag) {
        std::string pattern =
            (std::filesystem::temp_directory_path() / ("hotbed_test_" + tag + "_XXXXXX")).string();
        if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

inline std::string find_on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "");
    std::string entry;
    while (std::getline(ss, entry, ':')) {
        if (entry.empty()) continue;
        const std::filesystem::path candidate = std::filesystem::path(entry) / program;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return "";
}

struct ImageState {
    std::string src;
    std::string loaded;  // "yes", "no" or "" (handler never ran)
};

// Loads `page` in headless Chromium and gives the DOM after loading (onload/onerror have run).
inline std::string dump_dom(const std::string& chromium, const std::filesystem::path& page) {
    TempDir profile("chromium_profile");
    const std::filesystem::path dom = profile.path() / "dom.html", log = profile.path() / "chromium.log";
    const std::string command =
        "timeout 120 '" + chromium +
        "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        "--disable-background-networking "
        "--disable-component-update --disable-sync --user-data-dir='" +
        (profile.path() / "profile").string() + "' --virtual-time-budget=3000 --dump-dom 'file://" +
        std::filesystem::absolute(page).string() + "' > '" + dom.string() + "' 2> '" + log.string() + "'";
    const int status = std::system(command.c_str());
    const std::string text = read_file(dom);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "chromium failed (status " << status << "): " << command << "\n"
        << read_file(log);
    EXPECT_NE(text.find("</html>"), std::string::npos) << "no DOM from chromium; its log:\n"
                                                       << read_file(log);
    return text;
}

inline std::vector<ImageState> images_in(const std::string& dom) {
    static const std::regex img(R"(<img\b[^>]*>)");
    static const std::regex src(R"re(\bsrc="([^"]*)")re");
    static const std::regex loaded(R"re(\bdata-loaded="([^"]*)")re");
    std::vector<ImageState> images;
    for (auto m = std::sregex_iterator(dom.begin(), dom.end(), img); m != std::sregex_iterator(); ++m) {
        const std::string tag = m->str();
        ImageState s;
        std::smatch a;
        if (std::regex_search(tag, a, src)) s.src = a[1].str();
        if (std::regex_search(tag, a, loaded)) s.loaded = a[1].str();
        images.push_back(s);
    }
    return images;
}

inline bool browser_tests_skipped() {
    const char* skip = std::getenv("HOTBED_SKIP_BROWSER_TESTS");
    return skip && std::string(skip) == "1";
}

// Skips when HOTBED_SKIP_BROWSER_TESTS=1, fails when there is no chromium; else `var` is its path.
#define HOTBED_REQUIRE_BROWSER(var)                                                                   \
    if (::hotbed::test::browser_tests_skipped()) GTEST_SKIP() << "HOTBED_SKIP_BROWSER_TESTS=1";       \
    const std::string var = ::hotbed::test::find_on_path("chromium");                                 \
    if (var.empty()) {                                                                                \
        FAIL() << "chromium is not on PATH: the browser tests need it. Run scripts/setup (it installs " \
                  "chromium), or set HOTBED_SKIP_BROWSER_TESTS=1 to skip them.";                      \
    }

}  // namespace hotbed::test
