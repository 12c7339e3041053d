#include "hotbed/analysis/size_classes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hotbed/core/error.hpp"

namespace hotbed {

std::vector<double> size_class_edges(double d_low, double d_high, int classes) {
    if (!(d_low > 0.0) || !(d_high > d_low) || classes < 1)
        throw Error(fmt::format("size classes need 0 < d_low < d_high and at least one class (got {} m, {} m, {})",
                                d_low, d_high, classes));
    std::vector<double> edges(std::size_t(classes) + 1);
    const double step = std::log(d_high / d_low) / classes;
    for (int k = 0; k <= classes; ++k) edges[std::size_t(k)] = d_low * std::exp(step * k);
    edges.front() = d_low;
    edges.back() = d_high;
    return edges;
}

std::vector<double> size_class_edges_for_bed(double d_min, double d_max, double feed_diameter) {
    double low = d_min, high = d_max;
    if (feed_diameter > 0.0) {
        low = std::min(low, feed_diameter);
        high = std::max(high, feed_diameter);
    }
    return size_class_edges(low, 1.5 * high);
}

int size_class_of(std::span<const double> edges, double d) {
    const int last = int(edges.size()) - 2;
    // the first edge above d, less one: the class whose [lower, upper) holds d
    const auto k = int(std::upper_bound(edges.begin(), edges.end(), d) - edges.begin()) - 1;
    return std::clamp(k, 0, last);
}

void size_class_statistics(std::span<const double> edges, std::span<const double> radius,
                           std::span<const double> mass, std::span<const double> temperature,
                           std::span<const std::int32_t> id, std::vector<SizeClass>& out) {
    const std::size_t n = radius.size();
    if (mass.size() != n || temperature.size() != n || id.size() != n || edges.size() < 2)
        throw Error("size_class_statistics: spans of different lengths, or fewer than two edges");
    out.assign(edges.size() - 1, SizeClass{});
    for (std::size_t k = 0; k < out.size(); ++k) {
        out[k].lower = edges[k];
        out[k].upper = edges[k + 1];
        out[k].max_temperature = -INFINITY;
    }
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        SizeClass& s = out[std::size_t(size_class_of(edges, 2.0 * radius[i]))];
        ++s.count;
        s.mass += mass[i];
        s.mean_temperature += temperature[i];  // the sum until the end
        if (temperature[i] > s.max_temperature) s.max_temperature = temperature[i], s.hottest_id = id[i];
        total += mass[i];
    }
    for (SizeClass& s : out) {
        s.mass_fraction = total > 0.0 ? s.mass / total : 0.0;
        if (s.count > 0) {
            s.mean_temperature /= double(s.count);
        } else {
            s.mean_temperature = s.max_temperature = NAN;
        }
    }
}

}  // namespace hotbed
