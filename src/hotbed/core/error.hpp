#pragma once
// Errors: every failure a user can cause is a hotbed::Error with a message that says what and where.
#include <stdexcept>
#include <string>

namespace hotbed {

// Bad input, impossible physics, or a run that went unstable. The message is complete and user-facing.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A case-file problem: names the file, line, key and what was expected.
class CaseError : public Error {
public:
    using Error::Error;
};

}  // namespace hotbed
