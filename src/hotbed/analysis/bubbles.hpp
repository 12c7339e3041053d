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

}  // namespace hotbed
