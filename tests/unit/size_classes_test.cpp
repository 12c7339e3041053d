// Size classes (analysis/size_classes.hpp): a bed of known sizes falls into its classes exactly, count,
// mass fraction, mean temperature and the hottest particle of each class.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "hotbed/analysis/size_classes.hpp"
#include "hotbed/core/error.hpp"

namespace hotbed {
namespace {

TEST(SizeClasses, EdgesAreLogSpacedFromTheSmallestToOneAndAHalfTimesTheLargest) {
    const std::vector<double> e = size_class_edges_for_bed(0.8e-3, 1.2e-3, 0.0);
    ASSERT_EQ(e.size(), std::size_t(kSizeClasses) + 1);
    EXPECT_EQ(e.front(), 0.8e-3);
    EXPECT_EQ(e.back(), 1.8e-3);
    const double ratio = std::pow(1.8 / 0.8, 1.0 / kSizeClasses);
    for (std::size_t k = 1; k < e.size(); ++k) EXPECT_NEAR(e[k] / e[k - 1], ratio, 1e-12);
    // a fed diameter below the bed's widens the span down to it
    EXPECT_EQ(size_class_edges_for_bed(0.4e-3, 0.81e-3, 0.2e-3).front(), 0.2e-3);
    // a monodisperse bed (growth on) still has a span: d to 1.5 d
    EXPECT_EQ(size_class_edges_for_bed(1e-3, 1e-3, 0.0).back(), 1.5e-3);
    EXPECT_THROW(size_class_edges(1e-3, 1e-3), Error);
    EXPECT_THROW(size_class_edges(0.0, 1e-3), Error);
}

TEST(SizeClasses, ClassOfClampsOutsideTheSpan) {
    const std::vector<double> e = size_class_edges(1.0, 2.0, 4);
    EXPECT_EQ(size_class_of(e, 0.5), 0);
    EXPECT_EQ(size_class_of(e, 1.0), 0);
    EXPECT_EQ(size_class_of(e, e[1]), 1);  // a class is [lower, upper)
    EXPECT_EQ(size_class_of(e, 1.99), 3);
    EXPECT_EQ(size_class_of(e, 2.0), 3);
    EXPECT_EQ(size_class_of(e, 5.0), 3);
}

TEST(SizeClasses, ABidisperseBedFallsIntoItsTwoClassesExactly) {
    // 30 particles of 0.8 mm and 10 of 1.2 mm (pp_bidisperse's sizes), masses rho pi d^3 / 6.
    const double rho = 910.0, pi = 3.14159265358979323846;
    std::vector<double> radius, mass, T;
    std::vector<std::int32_t> id;
    double m_small = 0, m_large = 0, sum_T_small = 0, sum_T_large = 0;
    for (int i = 0; i < 40; ++i) {
        const bool large = i % 4 == 3;
        const double d = large ? 1.2e-3 : 0.8e-3;
        radius.push_back(0.5 * d);
        mass.push_back(rho * pi * d * d * d / 6.0);
        T.push_back(350.0 + 0.37 * ((i * 17) % 40));  // a scrambled spread, all distinct
        id.push_back(1000 + i);
        (large ? m_large : m_small) += mass.back();
        (large ? sum_T_large : sum_T_small) += T.back();
    }
    // the hottest small particle and the hottest large one, by hand
    T[10] = 401.0;  // small
    T[7] = 399.0;   // large
    sum_T_small += 401.0 - (350.0 + 0.37 * ((10 * 17) % 40));
    sum_T_large += 399.0 - (350.0 + 0.37 * ((7 * 17) % 40));
    const std::vector<double> edges = size_class_edges_for_bed(0.8e-3, 1.2e-3, 0.0);
    std::vector<SizeClass> c;
    size_class_statistics(edges, radius, mass, T, id, c);
    ASSERT_EQ(c.size(), std::size_t(kSizeClasses));
    const int ks = size_class_of(edges, 0.8e-3), kl = size_class_of(edges, 1.2e-3);
    EXPECT_EQ(ks, 0);
    EXPECT_GT(kl, ks);
    long long total = 0;
    for (int k = 0; k < kSizeClasses; ++k) {
        total += c[k].count;
        EXPECT_EQ(c[k].lower, edges[k]);
        EXPECT_EQ(c[k].upper, edges[k + 1]);
        if (k != ks && k != kl) {
            EXPECT_EQ(c[k].count, 0);
            EXPECT_EQ(c[k].mass_fraction, 0.0);
            EXPECT_TRUE(std::isnan(c[k].mean_temperature));
            EXPECT_TRUE(std::isnan(c[k].max_temperature));
        }
    }
    EXPECT_EQ(total, 40);
    EXPECT_EQ(c[ks].count, 30);
    EXPECT_EQ(c[kl].count, 10);
    // mass fractions: 30 (0.8)^3 : 10 (1.2)^3 = 15.36 : 17.28
    EXPECT_NEAR(c[ks].mass_fraction, 15.36 / (15.36 + 17.28), 1e-14);
    EXPECT_NEAR(c[kl].mass_fraction, 17.28 / (15.36 + 17.28), 1e-14);
    EXPECT_NEAR(c[ks].mass, m_small, 1e-20);
    EXPECT_NEAR(c[kl].mass, m_large, 1e-20);
    EXPECT_NEAR(c[ks].mean_temperature, sum_T_small / 30, 1e-11);
    EXPECT_NEAR(c[kl].mean_temperature, sum_T_large / 10, 1e-11);
    EXPECT_EQ(c[ks].max_temperature, 401.0);
    EXPECT_EQ(c[ks].hottest_id, 1010);
    EXPECT_EQ(c[kl].max_temperature, 399.0);
    EXPECT_EQ(c[kl].hottest_id, 1007);
}

TEST(SizeClasses, RefusesSpansOfDifferentLengths) {
    const std::vector<double> edges = size_class_edges(1.0, 2.0, 2), r{0.6}, m{1.0, 2.0}, T{300.0};
    const std::vector<std::int32_t> id{1};
    std::vector<SizeClass> c;
    EXPECT_THROW(size_class_statistics(edges, r, m, T, id, c), Error);
}

}  // namespace
}  // namespace hotbed
