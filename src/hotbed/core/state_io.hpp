#pragma once
// Binary state for checkpoints (io/checkpoint.hpp): each part of the state (particles, the DEM pair list,
// the gas solvers, the observers) writes its members into a StateWriter in a fixed order and reads them back
// from a StateReader in the same order. Values are stored as their bytes (the host's; little-endian is
// required), so a value read back is bit for bit the value written. Short 4-character tags between the parts
// catch a reader that is out of step with its writer. The reader throws hotbed::Error on truncated or
// inconsistent data; it never reads past its buffer.
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hotbed/core/error.hpp"

namespace hotbed {

static_assert(std::endian::native == std::endian::little, "checkpoints assume a little-endian host");

class StateWriter {
  public:
    void tag(std::string_view four) { raw(four.data(), 4); }
    void boolean(bool v) { value(std::uint8_t(v ? 1 : 0)); }
    void i32(std::int32_t v) { value(v); }
    void i64(std::int64_t v) { value(v); }
    void u64(std::uint64_t v) { value(v); }
    void f64(double v) { value(v); }
    void text(std::string_view s) {
        u64(s.size());
        raw(s.data(), s.size());
    }
    template <class T>
    void array(std::span<const T> a) {
        static_assert(std::is_arithmetic_v<T>);
        u64(a.size());
        raw(a.data(), a.size() * sizeof(T));
    }
    template <class T>
    void vec(const std::vector<T>& a) {
        array(std::span<const T>(a));
    }

    const std::string& bytes() const { return buf_; }
    std::string take() { return std::move(buf_); }

  private:
    template <class T>
    void value(T v) {
        raw(&v, sizeof v);
    }
    void raw(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
    std::string buf_;
};

class StateReader {
  public:
    // `what` names the data in messages (e.g. the checkpoint file).
    StateReader(std::string_view data, std::string what) : data_(data), what_(std::move(what)) {}

    void expect_tag(std::string_view four) {
        const std::string_view got = take(4);
        if (got != four.substr(0, 4))
            throw Error(what_ + ": state out of step: expected section '" + std::string(four) + "', found '" +
                        printable(got) + "'");
    }
    bool boolean() { return value<std::uint8_t>() != 0; }
    std::int32_t i32() { return value<std::int32_t>(); }
    std::int64_t i64() { return value<std::int64_t>(); }
    std::uint64_t u64() { return value<std::uint64_t>(); }
    double f64() { return value<double>(); }
    std::string text() {
        const std::uint64_t n = u64();
        if (n > remaining()) fail("a string longer than the data");
        return std::string(take(std::size_t(n)));
    }
    // Reads an array of any length into `out`.
    template <class T>
    void vec(std::vector<T>& out) {
        static_assert(std::is_arithmetic_v<T>);
        const std::uint64_t n = u64();
        if (n > remaining() / sizeof(T)) fail("an array longer than the data");
        out.resize(std::size_t(n));
        const std::string_view b = take(std::size_t(n) * sizeof(T));
        if (n) std::memcpy(out.data(), b.data(), b.size());
    }
    // Reads an array that must have exactly `expected` entries (sizes fixed by the case).
    template <class T>
    void vec_exact(std::vector<T>& out, std::size_t expected, std::string_view name) {
        vec(out);
        if (out.size() != expected)
            throw Error(what_ + ": " + std::string(name) + " has " + std::to_string(out.size()) +
                        " entries, the case needs " + std::to_string(expected));
    }

    std::size_t remaining() const { return data_.size() - pos_; }
    bool at_end() const { return pos_ == data_.size(); }
    const std::string& what() const { return what_; }
    [[noreturn]] void fail(std::string_view why) const {
        throw Error(what_ + ": corrupt state (" + std::string(why) + " at byte " + std::to_string(pos_) +
                    ")");
    }

  private:
    template <class T>
    T value() {
        T v;
        const std::string_view b = take(sizeof v);
        std::memcpy(&v, b.data(), sizeof v);
        return v;
    }
    std::string_view take(std::size_t n) {
        if (n > remaining()) fail("truncated");
        const std::string_view s = data_.substr(pos_, n);
        pos_ += n;
        return s;
    }
    static std::string printable(std::string_view s) {
        std::string out;
        for (char c : s) out += (c >= 32 && c < 127) ? c : '?';
        return out;
    }
    std::string_view data_;
    std::size_t pos_ = 0;
    std::string what_;
};

}  // namespace hotbed
