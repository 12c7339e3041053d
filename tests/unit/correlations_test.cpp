// Gas-particle correlations against the derived numbers of shared/REFERENCE.md (Kaneko et al. 1999, Tables
// 1-2).
#include <gtest/gtest.h>

#include <cmath>

#include "hotbed/chem/kinetics.hpp"
#include "hotbed/core/constants.hpp"
#include "hotbed/coupling/drag.hpp"
#include "hotbed/coupling/heat_transfer.hpp"

namespace hotbed {
namespace {

// Table 2 (PP at 343 K / 3.1 MPa, PE at 363 K / 2.1 MPa); mu_g = 1e-5 Pa s; d_p = 1 mm.
constexpr double kD = 1.0e-3, kMu = 1.0e-5;
constexpr double kRhoGasPp = 74.84, kRhoPp = 667.0, kCpGasPp = 1.67e3, kLambdaPp = 2.09e-2;
constexpr double kRhoGasPe = 20.44, kRhoPe = 717.0, kCpGasPe = 1.80e3, kLambdaPe = 2.91e-2;
constexpr double kRhoGasAmbient = 1.495;  // propylene at 0.1013 MPa, 343 K (REFERENCE.md)
constexpr double kKp0 = 8.948e-6, kActivation = 10585.0;

// Relative closeness: |actual - expected| <= rel * |expected|.
void expect_rel(double actual, double expected, double rel) {
    EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "relative tolerance " << rel;
}

TEST(WenYuDrag, DragCoefficientBranches) {
    expect_rel(wen_yu_drag_coefficient(476.66), 0.5728, 2e-4);  // ambient terminal velocity (REFERENCE.md)
    expect_rel(wen_yu_drag_coefficient(1.0), 24.0 * 1.15, 1e-14);
    EXPECT_DOUBLE_EQ(wen_yu_drag_coefficient(1000.0), 0.44);
    EXPECT_DOUBLE_EQ(wen_yu_drag_coefficient(3630.0), 0.44);
    // Stokes limit
    expect_rel(wen_yu_drag_coefficient(1e-6), 24.0e6, 1e-4);
    EXPECT_TRUE(uses_ergun(0.79));
    EXPECT_FALSE(uses_ergun(0.8));
}

TEST(WenYuDrag, MinimumFluidizationVelocity) {
    expect_rel(wen_yu_minimum_fluidization_velocity(kRhoGasPp, kRhoPp, kMu, kD, kGravity), 0.0520, 1e-3);
    expect_rel(wen_yu_minimum_fluidization_velocity(kRhoGasPe, kRhoPe, kMu, kD, kGravity), 0.1015, 1e-3);
    // Re_mf = u_mf rho d / mu: 388.8 (PP), 207.4 (PE)
    expect_rel(wen_yu_minimum_fluidization_velocity(kRhoGasPp, kRhoPp, kMu, kD) * kRhoGasPp * kD / kMu, 388.8,
               5e-4);
    expect_rel(wen_yu_minimum_fluidization_velocity(kRhoGasPe, kRhoPe, kMu, kD) * kRhoGasPe * kD / kMu, 207.4,
               5e-4);
}

TEST(WenYuDrag, TerminalVelocity) {
    const double v_pp = terminal_velocity(kRhoGasPp, kRhoPp, kMu, kD, kGravity);
    const double v_pe = terminal_velocity(kRhoGasPe, kRhoPe, kMu, kD, kGravity);
    const double v_amb = terminal_velocity(kRhoGasAmbient, kRhoPp, kMu, kD, kGravity);
    expect_rel(v_pp, 0.4850, 5e-4);
    expect_rel(v_pe, 1.0065, 5e-4);
    expect_rel(v_amb, 3.188, 5e-4);
    expect_rel(kRhoGasPp * kD * v_pp / kMu, 3630.0, 1e-3);
    expect_rel(kRhoGasPe * kD * v_pe / kMu, 2057.0, 1e-3);
    expect_rel(kRhoGasAmbient * kD * v_amb / kMu, 477.0, 1e-3);
    // The root balances drag and buoyant weight to round-off.
    const double weight = (kRhoPp - kRhoGasAmbient) * kGravity * kPi * kD * kD * kD / 6.0;
    expect_rel(wen_yu_particle_coefficient(1.0, v_amb, kRhoGasAmbient, kMu, kD) * v_amb, weight, 1e-12);
    EXPECT_EQ(terminal_velocity(2.0, 1.0, kMu, kD), 0.0);  // lighter than the gas
}

TEST(WenYuDrag, ParticleCoefficientMatchesPaperFormula) {
    // gamma = (pi/8) d^2 rho C_D(Re_l) eps^-1.65 |w|, Re_l = rho eps d |w| / mu, on both C_D branches.
    for (double eps : {0.8, 0.9, 0.99, 1.0}) {
        for (double slip : {0.01, 0.1, 0.5, 3.0}) {
            const double re = kRhoGasPp * eps * kD * slip / kMu;
            const double expected =
                kPi / 8.0 * kD * kD * kRhoGasPp * wen_yu_drag_coefficient(re) * std::pow(eps, -1.65) * slip;
            expect_rel(wen_yu_particle_coefficient(eps, slip, kRhoGasPp, kMu, kD, DragLaw::gidaspow),
                       expected, 1e-13);
            // The paper's printed Eq. (A.10) is 1/eps larger: (pi/8) C'_D rho eps^2 |w| d^2, C'_D = eps^-4.65
            // C_D.
            const double printed = kPi / 8.0 * std::pow(eps, -4.65) * wen_yu_drag_coefficient(re) *
                                   kRhoGasPp * eps * eps * slip * kD * kD;
            expect_rel(wen_yu_particle_coefficient(eps, slip, kRhoGasPp, kMu, kD, DragLaw::paper), printed,
                       1e-13);
        }
    }
    // Zero slip: finite, Stokes drag with the voidage factor, 3 pi mu d eps^-2.65.
    expect_rel(wen_yu_particle_coefficient(0.9, 0.0, kRhoGasPp, kMu, kD),
               3.0 * kPi * kMu * kD * std::pow(0.9, -2.65), 1e-14);
}

TEST(WenYuDrag, ParticleSumIsGidaspowBeta) {
    // n = (1 - eps) V / V_p particles per volume V: sum gamma = 3/4 C_D eps (1 - eps) rho |w| / d eps^-2.65
    // V.
    const double eps = 0.85, slip = 0.3;
    const double re = kRhoGasPe * eps * kD * slip / kMu;
    const double beta =
        0.75 * wen_yu_drag_coefficient(re) * eps * (1.0 - eps) * kRhoGasPe * slip / kD * std::pow(eps, -2.65);
    const double particle_volume = kPi * kD * kD * kD / 6.0;
    expect_rel(wen_yu_particle_coefficient(eps, slip, kRhoGasPe, kMu, kD) * (1.0 - eps) / particle_volume,
               beta, 1e-13);
}

TEST(ErgunDrag, GidaspowAndPaperForms) {
    for (double eps : {0.4, 0.55, 0.7, 0.799}) {
        for (double slip : {0.0, 0.05, 0.3}) {
            const double gidaspow = 150.0 * (1 - eps) * (1 - eps) * kMu / (eps * kD * kD) +
                                    1.75 * (1 - eps) * kRhoGasPp * slip / kD;
            expect_rel(ergun_beta(eps, slip, kRhoGasPp, kMu, kD, DragLaw::gidaspow), gidaspow, 1e-13);
            // Eq. (A.9) as printed: 150 (1-eps)^2/eps^2 mu/d^2 + 1.75 (1-eps)/eps rho |w| / d
            const double printed = 150.0 * (1 - eps) * (1 - eps) / (eps * eps) * kMu / (kD * kD) +
                                   1.75 * (1 - eps) / eps * kRhoGasPp * slip / kD;
            expect_rel(ergun_beta(eps, slip, kRhoGasPp, kMu, kD, DragLaw::paper), printed, 1e-13);
        }
    }
    EXPECT_EQ(ergun_beta(1.0, 1.0, kRhoGasPp, kMu, kD), 0.0);
}

TEST(RanzMarshall, PaperCasesAtThreeUmf) {
    // Slip = superficial velocity 3 u_mf (REFERENCE.md).
    const double slip_pp = 3.0 * wen_yu_minimum_fluidization_velocity(kRhoGasPp, kRhoPp, kMu, kD);
    const double slip_pe = 3.0 * wen_yu_minimum_fluidization_velocity(kRhoGasPe, kRhoPe, kMu, kD);
    expect_rel(prandtl(kCpGasPp, kMu, kLambdaPp), 0.799, 1e-3);
    expect_rel(prandtl(kCpGasPe, kMu, kLambdaPe), 0.619, 1e-3);
    expect_rel(particle_reynolds(kRhoGasPp, kD, slip_pp, kMu), 1166.0, 1e-3);
    expect_rel(particle_reynolds(kRhoGasPe, kD, slip_pe, kMu), 622.0, 1e-3);
    expect_rel(particle_reynolds(kRhoGasPe, kD, -slip_pe, kMu), 622.0, 1e-3);  // uses |u - v|
    expect_rel(ranz_marshall_coefficient(kRhoGasPp, kD, slip_pp, kMu, kCpGasPp, kLambdaPp), 439.0, 2e-3);
    expect_rel(ranz_marshall_coefficient(kRhoGasPe, kD, slip_pe, kMu, kCpGasPe, kLambdaPe), 429.0, 2e-3);
    // Nu -> 2 in still gas (conduction limit)
    EXPECT_DOUBLE_EQ(ranz_marshall_nusselt(0.0, 0.8), 2.0);
    expect_rel(ranz_marshall_nusselt(100.0, 1.0), 8.0, 1e-15);
    expect_rel(heat_transfer_coefficient_from_nusselt(2.0, kLambdaPp, kD), 41.8, 1e-14);
}

TEST(Kinetics, ArrheniusRateFactor) {
    expect_rel(arrhenius_rate_factor(kKp0, kActivation, 343.0, 3.1e6), 0.6778, 5e-4);
    expect_rel(arrhenius_rate_factor(kKp0, kActivation, 363.0, 2.1e6), 0.5634, 5e-4);
    expect_rel(polymerization_rate(0.5, 4.0e-9), 2.0e-9, 1e-15);
    expect_rel(polymerization_heat_rate(2.0e-9, 3.77e6), 7.54e-3, 1e-14);
}

TEST(Kinetics, DesignCatalystMassEq6) {
    // V_g = 3 u_mf * 0.154 m * d_p; n_t = 14,000; -dH_r = 2.51e6 (PP), 3.77e6 (PE) J/kg.
    const double width = 0.154;
    const double vg_pp = 3.0 * wen_yu_minimum_fluidization_velocity(kRhoGasPp, kRhoPp, kMu, kD) * width * kD;
    const double vg_pe = 3.0 * wen_yu_minimum_fluidization_velocity(kRhoGasPe, kRhoPe, kMu, kD) * width * kD;
    const double wc_pp = design_catalyst_mass(14000, vg_pp, kRhoGasPp, kCpGasPp, 345.0, 343.0, kKp0,
                                              kActivation, 343.0, 3.1e6, 2.51e6);
    const double wc_pe = design_catalyst_mass(14000, vg_pe, kRhoGasPe, kCpGasPe, 363.0, 293.0, kKp0,
                                              kActivation, 363.0, 2.1e6, 3.77e6);
    expect_rel(wc_pp, 2.52e-10, 2e-3);
    expect_rel(wc_pe, 4.06e-9, 2e-3);
    // Adiabatic heating rate of a PE particle with the Eq. (6) w_c: 9.99 K/s (REFERENCE.md).
    const double mass_pe = kRhoPe * kPi * kD * kD * kD / 6.0;
    const double heating =
        polymerization_heat_rate(
            polymerization_rate(arrhenius_rate_factor(kKp0, kActivation, 363.0, 2.1e6), wc_pe), 3.77e6) /
        (mass_pe * 2.30e3);
    expect_rel(heating, 9.99, 2e-3);
}

}  // namespace
}  // namespace hotbed
