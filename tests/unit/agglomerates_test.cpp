// Agglomerates by union-find over the bonded pairs (analysis/agglomerates.hpp).
#include "hotbed/analysis/agglomerates.hpp"

#include <gtest/gtest.h>

namespace hotbed {
namespace {

TEST(Agglomerates, ClustersOfBondedPairs) {
    // 6 particles; pairs (0,1) (0,2) (1,3) (2,3) (4,5); bonded: (0,2) (2,3) [via row 2] and (4,5)
    const std::vector<std::int32_t> rows{0, 2, 3, 4, 4, 5, 5};
    const std::vector<std::int32_t> partners{1, 2, 3, 3, 5};
    const std::vector<double> necks{0.0, 1e-10, 0.0, 1e-10, 2e-10};
    const std::vector<double> mass{1.0, 1.0, 2.0, 3.0, 1.0, 4.0};
    std::vector<std::int32_t> scratch;
    const AgglomerateStatistics a = find_agglomerates(rows, partners, necks, mass, scratch);
    EXPECT_EQ(a.bonds, 3u);
    EXPECT_EQ(a.agglomerates, 2u);
    EXPECT_EQ(a.largest_particles, 3u);  // 0, 2, 3: 6 kg against 4 and 5: 5 kg
    EXPECT_DOUBLE_EQ(a.largest_mass, 6.0);
}

TEST(Agglomerates, NoneWithoutNecks) {
    const std::vector<std::int32_t> rows{0, 1, 1};
    const std::vector<std::int32_t> partners{1};
    const std::vector<double> mass{1.0, 1.0};
    std::vector<std::int32_t> scratch;
    const AgglomerateStatistics a = find_agglomerates(rows, partners, {}, mass, scratch);
    EXPECT_EQ(a.bonds, 0u);
    EXPECT_EQ(a.agglomerates, 0u);
    EXPECT_EQ(a.largest_particles, 0u);
}

}  // namespace
}  // namespace hotbed
