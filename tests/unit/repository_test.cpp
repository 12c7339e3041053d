// The repository is self-contained (issue 26, item 6): whatever the code, the docs and the benchmarks use is
// in it. No text file may send its reader to the team's folder beside the checkout or to the notes that live
// only there; the paper's numbers are in docs/paper-numbers.md and the LIGGGHTS inputs in bench/liggghts/.
// And every citation of a numbered part of docs/paper-numbers.md ("reading 3", "choice 1", "2.12") must name
// a part that the document has, so that renumbering it cannot leave a comment pointing at nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource{HOTBED_SOURCE_DIR};

// What the repository's files are walked for: the top-level folders and files that git tracks (the build
// folders and .git are not among them).
const std::vector<std::string> kWalked = {"src",   "app",       "tests",          "bench",
                                          "cases", "docs",      "tools",          "scripts",
                                          ".ci",   "README.md", "CMakeLists.txt", "CMakePresets.json"};

// The forbidden mentions, built from pieces so that this file does not contain them.
std::vector<std::string> forbidden_mentions() {
    return {std::string("..") + "/shared", std::string("REFER") + "ENCE.md", std::string("DES") + "IGN.md",
            std::string("STY") + "LE.md"};
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Text files under root's walked entries, sorted; a file with a NUL byte (an image, a binary) is skipped.
std::vector<fs::path> text_files(const fs::path& root) {
    std::vector<fs::path> files;
    auto take = [&](const fs::path& p) {
        const std::string text = read_file(p);
        if (text.find('\0') == std::string::npos) files.push_back(p);
    };
    for (const std::string& entry : kWalked) {
        const fs::path p = root / entry;
        if (fs::is_regular_file(p)) take(p);
        if (!fs::is_directory(p)) continue;
        for (const auto& e : fs::recursive_directory_iterator(p))
            if (e.is_regular_file()) take(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

int line_of(const std::string& text, std::size_t pos) {
    return 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n'));
}

// "file:line: the forbidden string" for every mention under root.
std::vector<std::string> outside_mentions(const fs::path& root) {
    std::vector<std::string> found;
    for (const fs::path& f : text_files(root)) {
        const std::string text = read_file(f);
        for (const std::string& m : forbidden_mentions())
            for (std::size_t pos = text.find(m); pos != std::string::npos; pos = text.find(m, pos + 1))
                found.push_back(fs::relative(f, root).string() + ":" + std::to_string(line_of(text, pos)) +
                                ": " + m);
    }
    return found;
}

// The heading or label in docs/paper-numbers.md that a citation's part names: "reading 3" -> "**Reading 3:",
// "section 2" -> "## 2. ", "2.12" -> "### 2.12 ".
std::string anchor_of(const std::string& kind, const std::string& number) {
    if (kind == "reading") return "**Reading " + number + ":";
    if (kind == "choice") return "**Choice " + number + ":";
    if (kind == "result") return "**Result " + number + ":";
    if (number.find('.') != std::string::npos) return "### " + number + " ";
    return "## " + number + ". ";
}

// "file:line: the part" for every citation of docs/paper-numbers.md under root whose part the document at
// doc lacks. A citation may wrap: "paper-numbers.md," at a line's end, "// reading 1" on the next.
std::vector<std::string> dangling_citations(const fs::path& root, const fs::path& doc) {
    const std::string target = read_file(doc);
    const std::string name = "paper-numbers.md";
    // After the name: commas, blanks, quotes (a C++ string broken over lines) and comment markers, then an
    // optional kind and the number.
    const std::regex part(R"(^[,\s"#/]*(?:(reading|choice|result|section)\s+)?(\d+(?:\.\d+)?))");
    std::vector<std::string> found;
    for (const fs::path& f : text_files(root)) {
        const std::string text = read_file(f);
        for (std::size_t pos = text.find(name); pos != std::string::npos; pos = text.find(name, pos + 1)) {
            const std::string after = text.substr(pos + name.size(), 80);
            std::smatch m;
            if (!std::regex_search(after, m, part)) continue;
            const std::string kind = m[1].str(), number = m[2].str();
            if (target.find(anchor_of(kind, number)) == std::string::npos)
                found.push_back(fs::relative(f, root).string() + ":" + std::to_string(line_of(text, pos)) +
                                ": " + (kind.empty() ? "" : kind + " ") + number);
        }
    }
    return found;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
}

void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

// The scanners on a small tree made here: they find what was planted, where it was planted, and nothing in a
// binary file or outside the walked folders.
TEST(Repository, ScannersFindWhatWasPlanted) {
    const fs::path root = fs::temp_directory_path() / "hotbed_repository_test";
    fs::remove_all(root);
    write(root / "src/a.hpp", "// fine\n// see " + forbidden_mentions()[1] + " item 2\n");
    write(root / "bench/run", "#!/bin/sh\npeer=" + forbidden_mentions()[0] + "/peers/x.sh\n");
    write(root / "docs/img/picture.png", std::string("\x89PNG\0\0", 6) + forbidden_mentions()[2]);
    write(root / "build/notes.txt", forbidden_mentions()[3]);  // not a walked folder
    write(root / "docs/paper-numbers.md", "## 2. Derived\n### 2.1 Grid\n**Reading 1: units.**\n");
    write(
        root / "tests/b.cpp",
        "// docs/paper-numbers.md, reading 1\n// docs/paper-numbers.md 2.1 and docs/paper-numbers.md,\n"
        "// reading 4; docs/paper-numbers.md section 2, docs/paper-numbers.md 2.7, docs/paper-numbers.md\n");

    EXPECT_EQ(joined(outside_mentions(root)),
              "bench/run:2: " + forbidden_mentions()[0] + "\nsrc/a.hpp:2: " + forbidden_mentions()[1] + "\n");
    EXPECT_EQ(joined(dangling_citations(root, root / "docs/paper-numbers.md")),
              "tests/b.cpp:2: reading 4\ntests/b.cpp:3: 2.7\n");
    fs::remove_all(root);
}

TEST(Repository, MentionsNothingOutsideIt) {
    ASSERT_GT(text_files(kSource).size(), 100u);  // the walk did find the repository
    EXPECT_EQ(joined(outside_mentions(kSource)), "")
        << "the repository must be self-contained: the paper's numbers go in docs/paper-numbers.md, the "
           "design "
           "in docs/architecture.md, LIGGGHTS inputs in bench/liggghts/";
}

TEST(Repository, CitationsOfThePaperNumbersNameExistingParts) {
    EXPECT_EQ(joined(dangling_citations(kSource, kSource / "docs/paper-numbers.md")), "");
}

}  // namespace
