#include "hotbed/analysis/agglomerates.hpp"

#include <numeric>

namespace hotbed {

namespace {
std::int32_t root(std::vector<std::int32_t>& parent, std::int32_t i) {
    while (parent[std::size_t(i)] != i) {
        parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];  // path halving
        i = parent[std::size_t(i)];
    }
    return i;
}
}  // namespace

AgglomerateStatistics find_agglomerates(std::span<const std::int32_t> row_start, std::span<const std::int32_t> partner,
                                        std::span<const double> neck, std::span<const double> mass,
                                        std::vector<std::int32_t>& parent) {
    AgglomerateStatistics out;
    const std::size_t n = mass.size();
    if (neck.empty() || row_start.size() != n + 1) return out;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::int32_t m = row_start[i]; m < row_start[i + 1]; ++m) {
            if (!(neck[std::size_t(m)] > 0.0)) continue;
            ++out.bonds;
            const std::int32_t a = root(parent, std::int32_t(i)), b = root(parent, partner[std::size_t(m)]);
            if (a != b) parent[std::size_t(a < b ? b : a)] = a < b ? a : b;  // the smaller index is the root
        }
    if (out.bonds == 0) return out;
    // per root: the count and the mass, summed in particle order (deterministic)
    std::vector<std::size_t> count(n, 0);
    std::vector<double> total(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t r = std::size_t(root(parent, std::int32_t(i)));
        ++count[r];
        total[r] += mass[i];
    }
    for (std::size_t r = 0; r < n; ++r) {
        if (count[r] < 2) continue;
        ++out.agglomerates;
        if (total[r] > out.largest_mass) out.largest_mass = total[r], out.largest_particles = count[r];
    }
    return out;
}

}  // namespace hotbed
