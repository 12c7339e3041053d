#pragma once
// A case run whole through run_case (one thread, quiet) into a fresh temporary directory, and the
// defluidization verdict its summary.json gives (analysis/defluidization.hpp): shared by the tests that
// flag a bed by its pressure drop and by a spanning agglomerate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "hotbed/io/run_directory.hpp"
#include "hotbed/run.hpp"
#include "support/test_files.hpp"

namespace hotbed::test {

struct DefluidizationVerdict {
    bool defluidized = false;
    double at = NAN;    // s, NaN when never flagged
    std::string cause;  // summary.json's defluidization_cause
};

// Runs c into temp_directory_path()/NAME (replacing what is there); returns the run's directory.
inline std::filesystem::path run_case_in_temp(const Case& c, const std::string& name) {
    RunOptions o;
    o.out_dir = std::filesystem::temp_directory_path() / name;
    o.quiet = true;
    o.force = true;
    o.threads = 1;
    std::ostringstream log;
    const RunResult r = run_case(c, o, log);
    EXPECT_TRUE(r.ok) << r.failure;
    return o.out_dir;
}

inline DefluidizationVerdict read_defluidization(const std::filesystem::path& run) {
    bool complete = false;
    const std::vector<JsonField> summary = read_flat_json(read_file(run / "summary.json"), complete);
    EXPECT_TRUE(complete);
    DefluidizationVerdict v;
    const JsonField* d = find_field(summary, "defluidized");
    v.defluidized = d && d->value == "true";
    if (const JsonField* f = find_field(summary, "defluidized_at"); f && f->value != "null") v.at = std::stod(f->value);
    if (const JsonField* f = find_field(summary, "defluidization_cause")) v.cause = f->value;
    return v;
}

}  // namespace hotbed::test
