#pragma once
// The case-file reader: TOML text -> hotbed::Case, with `--set section.key=value` overrides, the resolved
// case (every parameter, defaults filled in) and the Markdown reference of every key
// (docs/case-reference.md). One table of parameter descriptors in case_file.cpp drives all four, so a new
// parameter is one new row. Every failure is a hotbed::CaseError whose message starts with
// "FILE:LINE:COLUMN:" (or "FILE: --set TEXT:" for an override), names the key as section.key and says what
// was expected, with the range and the unit.
#include <string>
#include <string_view>
#include <vector>

#include "hotbed/core/case.hpp"

namespace hotbed {

// Reads the case file at `path`, applies the overrides ("section.key=value", the value read as a TOML value,
// or as a string when it is not one) in order, checks every value and the cross-field rules, and returns the
// Case. Case::name is the file's stem unless [case] name is given; Case::source is `path`.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// As load_case, from TOML text; `source_name` stands for the file name in messages, Case::source and (its
// stem) the default Case::name.
Case parse_case_string(std::string_view toml_text, const std::string& source_name,
                       const std::vector<std::string>& overrides = {});

// The case as a complete TOML case file: every section and key, defaults filled in, a one-line unit/doc
// comment per key, unset optionals as comments. parse_case_string of this text gives back the same Case.
std::string resolved_case_toml(const Case& c);

// The Markdown reference of every section and key: type, unit, default, allowed values, meaning, and the
// rules that tie keys together (docs/case-reference.md is this text).
std::string case_reference_markdown();

}  // namespace hotbed
