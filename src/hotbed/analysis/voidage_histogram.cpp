#include "hotbed/analysis/voidage_histogram.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/io/output_files.hpp"

namespace hotbed {

VoidageHistogram::VoidageHistogram(double bin_width, double upper, TimeWindow window)
    : bin_width_(bin_width), upper_(upper), inv_width_(1.0 / bin_width), window_(window) {
    if (!(bin_width > 0.0) || !(upper >= bin_width))
        throw Error(
            fmt::format("VoidageHistogram: bin width {} must be positive and at most the upper limit {}",
                        bin_width, upper));
    // Tolerance so that 0.9 / 0.025 gives 36 bins, not 37.
    counts_.assign(std::size_t(std::ceil(upper / bin_width - 1e-9)), 0);
}

double VoidageHistogram::bin_high(int k) const {
    return std::min((k + 1) * bin_width_, upper_);
}

bool VoidageHistogram::sample(double t, std::span<const double> voidage) {
    if (!window_.contains(t)) return false;
    const int last = bin_count() - 1;
    std::int64_t counted = 0;
    for (const double eps : voidage) {
        if (!(eps <= upper_)) continue;  // Fig. 4: cells with eps > 0.9 excluded (NaN too)
        const int k = std::clamp(int(std::floor(eps * inv_width_)), 0, last);
        ++counts_[k];
        ++counted;
    }
    cells_counted_ += counted;
    ++samples_;
    return true;
}

void VoidageHistogram::reset() {
    std::fill(counts_.begin(), counts_.end(), 0);
    cells_counted_ = 0;
    samples_ = 0;
}

std::vector<double> VoidageHistogram::frequencies() const {
    std::vector<double> f(counts_.size(), 0.0);
    if (cells_counted_ == 0) return f;
    for (std::size_t k = 0; k < counts_.size(); ++k) f[k] = double(counts_[k]) / double(cells_counted_);
    return f;
}

double VoidageHistogram::peak_bin_centre() const {
    if (cells_counted_ == 0) return std::numeric_limits<double>::quiet_NaN();
    const auto it = std::max_element(counts_.begin(), counts_.end());  // first maximum
    return bin_centre(int(it - counts_.begin()));
}

void VoidageHistogram::write_csv(const std::filesystem::path& path) const {
    std::string text = "voidage_low,voidage_high,frequency\n";
    const std::vector<double> f = frequencies();
    for (int k = 0; k < bin_count(); ++k)
        fmt::format_to(std::back_inserter(text), "{:.6g},{:.6g},{}\n", bin_low(k), bin_high(k), f[k]);
    write_file_atomic(path, text);
}

void VoidageHistogram::save_state(StateWriter& w) const {
    w.tag("VHIS");
    w.vec(counts_);
    w.i64(cells_counted_);
    w.u64(samples_);
}

void VoidageHistogram::load_state(StateReader& r) {
    r.expect_tag("VHIS");
    r.vec_exact(counts_, counts_.size(), "the voidage histogram");
    cells_counted_ = r.i64();
    samples_ = std::size_t(r.u64());
}

}  // namespace hotbed
