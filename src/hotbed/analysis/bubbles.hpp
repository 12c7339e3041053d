#pragma once
// Bubbles in the gas grid (Fig. 3 of the paper: "the bubble diameter decreases at elevated pressure"):
// connected regions (4-neighbour) of cells with voidage above a threshold (0.8 by default: the Ergun/Wen-Yu
// switch of Appendix A) whose cells all lie below the bed surface. Each bubble's size is the diameter of the
// circle of its area.
#include <span>
#include <vector>

#include "hotbed/gas/staggered_grid.hpp"

namespace hotbed {

struct BubbleStatistics {
    int count = 0;                // bubbles found
    double mean_diameter = 0;     // m, mean equivalent diameter sqrt(4 A / pi) (0 when none)
    double largest_diameter = 0;  // m
    double gas_fraction = 0;      // area of the bubbles over the bed area below the surface
};

class BubbleFinder {
public:
    explicit BubbleFinder(const StaggeredGrid& grid, double threshold = 0.8, int min_cells = 2);
    // bed_height: the surface (m); cells whose centre is above it are freeboard, not bubbles.
    BubbleStatistics find(std::span<const double> voidage, double bed_height);

private:
    StaggeredGrid grid_;
    double threshold_;
    int min_cells_;
    std::vector<int> label_, stack_;
};

// The gas temperature of the bubble and of the emulsion phase (Figs. 5-6: "the gas temperature in the bubble
// phase was 2-3 K less than that in the emulsion phase"): the mean over the cells below the bed surface (centre
// below bed_height) with voidage above bubble_voidage (0.8, the bubbles above) and over those with voidage below
// emulsion_voidage (0.6), over the whole bed and over the rows whose centres lie below low_band (m: the lowest
// band, where the gas warms and the difference is largest). The cells are equal, so the means are plain ones;
// NaN where no cell is of that kind.
struct PhaseGasTemperatures {
    double bubble = 0, emulsion = 0;          // K, below the surface
    double bubble_low = 0, emulsion_low = 0;  // K, below low_band
};
PhaseGasTemperatures phase_gas_temperatures(const StaggeredGrid& grid, std::span<const double> voidage,
                                            std::span<const double> gas_temperature, double bed_height, double low_band,
                                            double bubble_voidage = 0.8, double emulsion_voidage = 0.6);

}  // namespace hotbed
