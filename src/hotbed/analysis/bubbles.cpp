#include "hotbed/analysis/bubbles.hpp"

#include <algorithm>
#include <cmath>

#include "hotbed/core/constants.hpp"

namespace hotbed {

BubbleFinder::BubbleFinder(const StaggeredGrid& grid, double threshold, int min_cells)
    : grid_(grid), threshold_(threshold), min_cells_(min_cells) {
    label_.assign(grid.cell_count(), 0);
    stack_.reserve(grid.cell_count());
}

BubbleStatistics BubbleFinder::find(std::span<const double> voidage, double bed_height) {
    const int nx = grid_.nx;
    const int rows = std::clamp(int(std::floor(bed_height / grid_.dy - 0.5)) + 1, 0, grid_.ny);  // centres below
    std::fill(label_.begin(), label_.end(), 0);
    BubbleStatistics s;
    const double cell_area = grid_.dx * grid_.dy;
    double total_area = 0, sum_diameter = 0;
    int next = 0;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < nx; ++i) {
            const int start = grid_.cell(i, j);
            if (label_[start] != 0 || voidage[start] <= threshold_) continue;
            ++next;
            int cells = 0;
            stack_.clear();
            stack_.push_back(start);
            label_[start] = next;
            while (!stack_.empty()) {
                const int c = stack_.back();
                stack_.pop_back();
                ++cells;
                const int ci = c % nx, cj = c / nx;
                const int neighbours[4][2] = {{ci - 1, cj}, {ci + 1, cj}, {ci, cj - 1}, {ci, cj + 1}};
                for (const auto& q : neighbours) {
                    if (q[0] < 0 || q[0] >= nx || q[1] < 0 || q[1] >= rows) continue;
                    const int k = grid_.cell(q[0], q[1]);
                    if (label_[k] == 0 && voidage[k] > threshold_) {
                        label_[k] = next;
                        stack_.push_back(k);
                    }
                }
            }
            if (cells < min_cells_) continue;
            const double area = cells * cell_area;
            const double diameter = std::sqrt(4.0 * area / kPi);
            ++s.count;
            total_area += area;
            sum_diameter += diameter;
            s.largest_diameter = std::max(s.largest_diameter, diameter);
        }
    s.mean_diameter = s.count ? sum_diameter / s.count : 0.0;
    s.gas_fraction = rows > 0 ? total_area / (rows * nx * cell_area) : 0.0;
    return s;
}

PhaseGasTemperatures phase_gas_temperatures(const StaggeredGrid& grid, std::span<const double> voidage,
                                            std::span<const double> gas_temperature, double bed_height, double low_band,
                                            double bubble_voidage, double emulsion_voidage) {
    auto rows_below = [&](double height) {  // rows whose centres lie below height
        return std::clamp(int(std::floor(height / grid.dy - 0.5)) + 1, 0, grid.ny);
    };
    const int rows = rows_below(bed_height), low_rows = std::min(rows, rows_below(low_band));
    double sum[4] = {0, 0, 0, 0};  // bubble, emulsion, bubble low, emulsion low
    int count[4] = {0, 0, 0, 0};
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            const int c = grid.cell(i, j);
            const int kind = voidage[c] > bubble_voidage ? 0 : voidage[c] < emulsion_voidage ? 1 : -1;
            if (kind < 0) continue;
            sum[kind] += gas_temperature[c], ++count[kind];
            if (j < low_rows) sum[kind + 2] += gas_temperature[c], ++count[kind + 2];
        }
    auto mean = [&](int k) { return count[k] > 0 ? sum[k] / count[k] : NAN; };
    return {mean(0), mean(1), mean(2), mean(3)};
}

}  // namespace hotbed
