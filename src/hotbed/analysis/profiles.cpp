#include "hotbed/analysis/profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

#include "hotbed/core/error.hpp"
#include "hotbed/core/state_io.hpp"
#include "hotbed/io/output_files.hpp"

namespace hotbed {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// A value for a CSV field: shortest exact representation, or empty for NaN.
void append_field(std::string& text, double v) {
    if (!std::isnan(v)) fmt::format_to(std::back_inserter(text), "{}", v);
}

void require_grid(const StaggeredGrid& grid, const char* who) {
    if (grid.nx < 1 || grid.ny < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0))
        throw Error(
            fmt::format("{}: grid of {} x {} cells of {} m x {} m", who, grid.nx, grid.ny, grid.dx, grid.dy));
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// VerticalProfiles

VerticalProfiles::VerticalProfiles(const StaggeredGrid& grid, int bands, TimeWindow window)
    : grid_(grid), window_(window) {
    require_grid(grid, "VerticalProfiles");
    if (bands < 0) throw Error(fmt::format("VerticalProfiles: {} bands", bands));
    const int n = bands == 0 ? grid.ny : bands;
    band_height_ = grid.height() / n;
    inv_band_height_ = n / grid.height();
    particle_sum_.assign(std::size_t(n), 0.0);
    particle_count_.assign(std::size_t(n), 0);
    gas_sum_.assign(std::size_t(n), 0.0);
    gas_count_.assign(std::size_t(n), 0);
    row_band_.resize(std::size_t(grid.ny));
    for (int j = 0; j < grid.ny; ++j) row_band_[j] = band_of_height((j + 0.5) * grid.dy);
}

int VerticalProfiles::band_of_height(double y) const {
    return std::clamp(int(std::floor(y * inv_band_height_)), 0, band_count() - 1);
}

bool VerticalProfiles::sample(double t, std::span<const double> particle_y,
                              std::span<const double> particle_temperature,
                              std::span<const double> gas_temperature) {
    if (particle_y.size() != particle_temperature.size())
        throw Error(fmt::format("VerticalProfiles::sample: {} heights but {} temperatures", particle_y.size(),
                                particle_temperature.size()));
    if (gas_temperature.size() != grid_.cell_count())
        throw Error(fmt::format("VerticalProfiles::sample: {} gas temperatures for {} cells",
                                gas_temperature.size(), grid_.cell_count()));
    if (!window_.contains(t)) return false;
    for (std::size_t k = 0; k < particle_y.size(); ++k) {
        const int b = band_of_height(particle_y[k]);
        particle_sum_[b] += particle_temperature[k];
        ++particle_count_[b];
    }
    for (int j = 0; j < grid_.ny; ++j) {
        double row_sum = 0.0;
        const double* row = gas_temperature.data() + std::size_t(grid_.cell(0, j));
        for (int i = 0; i < grid_.nx; ++i) row_sum += row[i];
        gas_sum_[row_band_[j]] += row_sum;
        gas_count_[row_band_[j]] += grid_.nx;
    }
    ++samples_;
    return true;
}

void VerticalProfiles::reset() {
    std::fill(particle_sum_.begin(), particle_sum_.end(), 0.0);
    std::fill(particle_count_.begin(), particle_count_.end(), 0);
    std::fill(gas_sum_.begin(), gas_sum_.end(), 0.0);
    std::fill(gas_count_.begin(), gas_count_.end(), 0);
    samples_ = 0;
}

double VerticalProfiles::particle_temperature(int b) const {
    return particle_count_[b] > 0 ? particle_sum_[b] / double(particle_count_[b]) : kNan;
}

double VerticalProfiles::gas_temperature(int b) const {
    return gas_count_[b] > 0 ? gas_sum_[b] / double(gas_count_[b]) : kNan;
}

double VerticalProfiles::mean_particles(int b) const {
    return samples_ > 0 ? double(particle_count_[b]) / double(samples_) : 0.0;
}

void VerticalProfiles::write_csv(const std::filesystem::path& path) const {
    std::string text = "y,particle_temperature,gas_temperature,particles\n";
    for (int b = 0; b < band_count(); ++b) {
        append_field(text, band_centre(b));
        text += ',';
        append_field(text, particle_temperature(b));
        text += ',';
        append_field(text, gas_temperature(b));
        text += ',';
        append_field(text, mean_particles(b));
        text += '\n';
    }
    write_file_atomic(path, text);
}

// ---------------------------------------------------------------------------------------------------------
// SolidVelocityField

SolidVelocityField::SolidVelocityField(const StaggeredGrid& grid, TimeWindow window)
    : grid_(grid), window_(window) {
    require_grid(grid, "SolidVelocityField");
    sum_vx_.assign(grid.cell_count(), 0.0);
    sum_vy_.assign(grid.cell_count(), 0.0);
    count_.assign(grid.cell_count(), 0);
    sum_voidage_.assign(grid.cell_count(), 0.0);
}

bool SolidVelocityField::sample(double t, std::span<const double> x, std::span<const double> y,
                                std::span<const double> vx, std::span<const double> vy,
                                std::span<const double> voidage) {
    if (x.size() != y.size() || x.size() != vx.size() || x.size() != vy.size())
        throw Error(fmt::format("SolidVelocityField::sample: spans of {}, {}, {} and {} particles", x.size(),
                                y.size(), vx.size(), vy.size()));
    if (!voidage.empty() && voidage.size() != grid_.cell_count())
        throw Error(fmt::format("SolidVelocityField::sample: {} voidage values for {} cells", voidage.size(),
                                grid_.cell_count()));
    if (!window_.contains(t)) return false;
    if (!voidage.empty()) {
        for (std::size_t c = 0; c < voidage.size(); ++c) sum_voidage_[c] += voidage[c];
        ++voidage_samples_;
    }
    for (std::size_t k = 0; k < x.size(); ++k) {
        const int c = grid_.cell_of(x[k], y[k]);
        sum_vx_[c] += vx[k];
        sum_vy_[c] += vy[k];
        ++count_[c];
    }
    ++samples_;
    return true;
}

void SolidVelocityField::reset() {
    std::fill(sum_vx_.begin(), sum_vx_.end(), 0.0);
    std::fill(sum_vy_.begin(), sum_vy_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(sum_voidage_.begin(), sum_voidage_.end(), 0.0);
    samples_ = voidage_samples_ = 0;
}

double SolidVelocityField::voidage(int c) const {
    return voidage_samples_ > 0 ? sum_voidage_[c] / double(voidage_samples_) : kNan;
}

double SolidVelocityField::solid_vx(int c) const {
    return count_[c] > 0 ? sum_vx_[c] / double(count_[c]) : kNan;
}
double SolidVelocityField::solid_vy(int c) const {
    return count_[c] > 0 ? sum_vy_[c] / double(count_[c]) : kNan;
}

void SolidVelocityField::write_csv(const std::filesystem::path& path) const {
    std::string text = "x,y,solid_vx,solid_vy,samples,voidage\n";
    text.reserve(text.size() + grid_.cell_count() * 64);
    for (int j = 0; j < grid_.ny; ++j) {
        for (int i = 0; i < grid_.nx; ++i) {
            const int c = grid_.cell(i, j);
            append_field(text, (i + 0.5) * grid_.dx);
            text += ',';
            append_field(text, (j + 0.5) * grid_.dy);
            text += ',';
            append_field(text, solid_vx(c));
            text += ',';
            append_field(text, solid_vy(c));
            fmt::format_to(std::back_inserter(text), ",{},", count_[c]);
            append_field(text, voidage(c));
            text += '\n';
        }
    }
    write_file_atomic(path, text);
}

void VerticalProfiles::save_state(StateWriter& w) const {
    w.tag("VPRO");
    w.vec(particle_sum_);
    w.vec(particle_count_);
    w.vec(gas_sum_);
    w.vec(gas_count_);
    w.u64(samples_);
}

void VerticalProfiles::load_state(StateReader& r) {
    r.expect_tag("VPRO");
    r.vec_exact(particle_sum_, particle_sum_.size(), "the temperature profile");
    r.vec_exact(particle_count_, particle_count_.size(), "the temperature profile");
    r.vec_exact(gas_sum_, gas_sum_.size(), "the temperature profile");
    r.vec_exact(gas_count_, gas_count_.size(), "the temperature profile");
    samples_ = std::size_t(r.u64());
}

void SolidVelocityField::save_state(StateWriter& w) const {
    w.tag("SVEL");
    w.vec(sum_vx_);
    w.vec(sum_vy_);
    w.vec(count_);
    w.u64(samples_);
    w.vec(sum_voidage_);
    w.u64(voidage_samples_);
}

void SolidVelocityField::load_state(StateReader& r) {
    r.expect_tag("SVEL");
    r.vec_exact(sum_vx_, sum_vx_.size(), "the solid velocity field");
    r.vec_exact(sum_vy_, sum_vy_.size(), "the solid velocity field");
    r.vec_exact(count_, count_.size(), "the solid velocity field");
    samples_ = std::size_t(r.u64());
    r.vec_exact(sum_voidage_, sum_voidage_.size(), "the solid velocity field's voidage");
    voidage_samples_ = std::size_t(r.u64());
}

}  // namespace hotbed
