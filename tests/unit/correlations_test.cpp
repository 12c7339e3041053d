// Gas-particle correlations against the derived numbers of docs/paper-numbers.md section 2 (Kaneko et al.
// 1999, Tables 1-2).
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <utility>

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
constexpr double kRhoGasAmbient = 1.495;  // propylene at 0.1013 MPa, 343 K (docs/paper-numbers.md, choice 4)
constexpr double kKp0 = 8.948e-6, kActivation = 10585.0;

// Relative closeness: |actual - expected| <= rel * |expected|.
void expect_rel(double actual, double expected, double rel) {
    EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "relative tolerance " << rel;
}

TEST(WenYuDrag, DragCoefficientBranches) {
    expect_rel(wen_yu_drag_coefficient(476.66), 0.5728, 2e-4);  // ambient u_t, docs/paper-numbers.md 2.6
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
    // Slip = superficial velocity 3 u_mf (docs/paper-numbers.md 2.5).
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
    // Adiabatic heating rate of a PE particle with the Eq. (6) w_c: 9.99 K/s (docs/paper-numbers.md 2.12).
    const double mass_pe = kRhoPe * kPi * kD * kD * kD / 6.0;
    const double heating =
        polymerization_heat_rate(
            polymerization_rate(arrhenius_rate_factor(kKp0, kActivation, 363.0, 2.1e6), wc_pe), 3.77e6) /
        (mass_pe * 2.30e3);
    expect_rel(heating, 9.99, 2e-3);
}

// The run's factored forms against the numbered functions, over sweeps of the inputs (item 5 of issue 12):
// each correlation is written once; where the run takes a cell's or the case's part out of its loop, the
// result equals the numbered function within 1e-14 relative.
constexpr double kFusedTolerance = 1e-14;

TEST(WenYuDrag, CellFactorsEqualTheNumberedFunctionForEverySize) {
    // Reference particle of the cell factors: the case's 1 mm; particles of 0.3-2 mm scaled to their own d.
    const double v_ref = kPi * kD * kD * kD / 6.0;
    int compared = 0;
    for (const DragLaw law : {DragLaw::gidaspow, DragLaw::paper})
        for (double eps : {0.8, 0.83, 0.9, 0.97, 0.999, 1.0})
            for (double d : {0.3e-3, 0.6e-3, 1.0e-3, 1.4e-3, 2.0e-3})
                for (double slip : {0.0, 1e-4, 0.01, 0.1, 0.37, 1.0, 3.0, 10.0}) {
                    const double re = kRhoGasPp * eps * d * slip / kMu;
                    if (std::abs(re - kWenYuReynoldsLimit) < 1e-9 * kWenYuReynoldsLimit) continue;
                    const WenYuCellFactors f = wen_yu_cell_factors(eps, kRhoGasPp, kMu, kD, 1.0 / v_ref, law);
                    const double v = 4.0 / 3.0 * kPi * (0.5 * d) * (0.5 * d) * (0.5 * d);
                    const double fused =
                        wen_yu_coefficient_per_volume(f, slip, wen_yu_size_scale(d, v, kD, v_ref)) * v;
                    expect_rel(fused, wen_yu_particle_coefficient(eps, slip, kRhoGasPp, kMu, d, law),
                               kFusedTolerance);
                    ++compared;
                }
    EXPECT_EQ(compared, 2 * 6 * 5 * 8);
    // The reference particle itself: the scale is exactly 1.
    const WenYuSizeScale one = wen_yu_size_scale(kD, v_ref, kD, v_ref);
    EXPECT_EQ(one.reynolds, 1.0);
    EXPECT_EQ(one.viscous, 1.0);
    EXPECT_EQ(one.inertial, 1.0);
}

TEST(RanzMarshall, RunFormEqualsTheNumberedFunction) {
    int compared = 0;
    for (const auto& [rho, cp, lambda] : {std::tuple{kRhoGasPp, kCpGasPp, kLambdaPp},
                                          std::tuple{kRhoGasPe, kCpGasPe, kLambdaPe},
                                          std::tuple{kRhoGasAmbient, kCpGasPp, kLambdaPp}}) {
        const RanzMarshallGas gas = ranz_marshall_gas(rho, kMu, cp, lambda);
        for (double d : {0.2e-3, 0.5e-3, 1.0e-3, 1.7e-3, 3.0e-3})
            for (double slip : {0.0, 1e-6, 0.01, 0.156, 0.5, 2.0, 20.0}) {
                const double surface = kPi * d * d;
                expect_rel(ranz_marshall_conductance(gas, ranz_marshall_particle(gas, d), slip),
                           ranz_marshall_coefficient(rho, d, slip, kMu, cp, lambda) * surface, kFusedTolerance);
                ++compared;
            }
    }
    EXPECT_EQ(compared, 3 * 5 * 7);
    // Still gas: Nu = 2, h S = 2 lambda pi d.
    const RanzMarshallGas gas = ranz_marshall_gas(kRhoGasPp, kMu, kCpGasPp, kLambdaPp);
    expect_rel(ranz_marshall_conductance(gas, ranz_marshall_particle(gas, 0.6e-3), 0.0),
               2.0 * kLambdaPp * kPi * 0.6e-3, 1e-15);
}

TEST(Kinetics, RunFormOfArrheniusEqualsTheNumberedFunctions) {
    int compared = 0;
    for (const auto& [pressure, heat] : {std::pair{3.1e6, 2.51e6}, std::pair{2.1e6, 3.77e6}, std::pair{1.0e5, 1.0e6}})
        for (double t = 250.0; t <= 450.0; t += 12.5)
            for (double w : {1e-12, 2.52e-10, 4.06e-9, 1e-6}) {
                const ArrheniusHeat q = arrhenius_heat(kKp0, kActivation, pressure, heat);
                const double numbered = polymerization_heat_rate(
                    polymerization_rate(arrhenius_rate_factor(kKp0, kActivation, t, pressure), w), heat);
                expect_rel(q(t, w), numbered, kFusedTolerance);
                ++compared;
            }
    EXPECT_EQ(compared, 3 * 17 * 4);
}

TEST(Kinetics, CatalystOfMixedSizesIsTheSameTotalPerUnitVolume) {
    // Eq. (6)'s w_c for 10 equal particles, shared by volume among 4 large (1 mm) and 6 small (0.5 mm) ones.
    const double wc = 2.52e-10, n = 10.0;
    const double v_large = kPi * 1e-9 / 6.0, v_small = v_large / 8.0, total = 4 * v_large + 6 * v_small;
    const double w_large = catalyst_mass_by_volume(wc, n, v_large, total);
    const double w_small = catalyst_mass_by_volume(wc, n, v_small, total);
    expect_rel(4 * w_large + 6 * w_small, n * wc, 1e-15);
    expect_rel(w_large / w_small, 8.0, 1e-15);
    expect_rel(w_large / v_large, n * wc / total, 1e-15);  // per unit particle volume
    expect_rel(catalyst_mass_by_volume(wc, n, v_large, n * v_large), wc, 1e-15);  // equal sizes: w_c
}

TEST(BeetstraDrag, MonodisperseFitAgainstHandValues) {
    // F(phi, Re) of Beetstra et al. (2007) evaluated by hand (the published form, term by term).
    expect_rel(beetstra_normalised_drag(0.0, 0.0), 1.0, 1e-15);  // Stokes
    expect_rel(beetstra_normalised_drag(0.4, 0.0), 11.812637098409295, 1e-14);
    expect_rel(beetstra_normalised_drag(0.3, 1e-3), 7.0150252628925704, 1e-13);
    expect_rel(beetstra_normalised_drag(0.4, 50.0), 21.786522184424264, 1e-13);
    expect_rel(beetstra_normalised_drag(0.1, 300.0), 18.21831724209965, 1e-13);
    expect_rel(beetstra_normalised_drag(0.0, 100.0), 5.272248975422834, 1e-13);
    expect_rel(beetstra_normalised_drag(0.55, 1000.0), 346.0749735332684, 1e-13);
    // Dense, low Re: F -> 10 phi / eps^2 + ..., so n gamma = 18 mu phi eps F / d^2 -> 180 phi^2 mu / (eps d^2)
    // plus the (1 + 1.5 sqrt(phi)) eps^2 term (Carman-Kozeny against Ergun's 150).
    const double eps = 0.45, phi = 1.0 - eps;
    const double n_per_volume = phi / (kPi * kD * kD * kD / 6.0);
    const double gamma = beetstra_particle_coefficient(eps, 0.0, kRhoGasPp, kMu, kD, kD);
    expect_rel(n_per_volume * gamma,
               (1.0 + 0.064 * eps) * 18.0 * kMu * phi * eps / (kD * kD) *
                   (10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi))),
               1e-13);
}

TEST(BeetstraDrag, PolydisperseFactorAndItsMonodisperseLimit) {
    // eps y + phi y^2 + 0.064 eps y^3 (as published: 1 + 0.064 eps at y = 1).
    for (double eps : {0.4, 0.6, 0.9, 1.0}) {
        expect_rel(beetstra_polydisperse_factor(eps, 1.0), 1.0 + 0.064 * eps, 1e-15);
        for (double y : {0.5, 0.8, 1.25, 2.0})
            expect_rel(beetstra_polydisperse_factor(eps, y),
                       eps * y + (1 - eps) * y * y + 0.064 * eps * y * y * y, 1e-15);
    }
    // Monodisperse limit of the per-particle law: d = <d> gives 3 pi mu d eps F (1 + 0.064 eps), at the
    // mixture's Re = rho eps |u - v| d / mu.
    const double eps = 0.7, slip = 0.2;
    const double re = kRhoGasPp * eps * slip * kD / kMu;
    expect_rel(beetstra_particle_coefficient(eps, slip, kRhoGasPp, kMu, kD, kD),
               3.0 * kPi * kMu * kD * eps * beetstra_normalised_drag(1.0 - eps, re) * (1.0 + 0.064 * eps), 1e-14);
}

TEST(BeetstraDrag, PerParticleCorrectionSumsOverABidisperseCell) {
    // A cell of voidage 0.6 holding 30 particles of 0.6 mm and 10 of 1.2 mm: <d> is the Sauter mean
    // sum V / sum (V / d) = sum d^3 / sum d^2; each particle's gamma uses its own y = d / <d> and the
    // mixture's Re; their sum is 3 pi mu eps F(phi, <Re>) sum_i d_i f(y_i).
    const double eps = 0.6, slip = 0.25, d1 = 0.6e-3, d2 = 1.2e-3;
    const double n1 = 30, n2 = 10;
    const double mean = (n1 * d1 * d1 * d1 + n2 * d2 * d2 * d2) / (n1 * d1 * d1 + n2 * d2 * d2);
    const double re = kRhoGasPp * eps * slip * mean / kMu;
    const double big_f = beetstra_normalised_drag(1.0 - eps, re);
    auto f = [&](double y) { return eps * y + (1 - eps) * y * y + 0.064 * eps * y * y * y; };
    const double expected = 3.0 * kPi * kMu * eps * big_f * (n1 * d1 * f(d1 / mean) + n2 * d2 * f(d2 / mean));
    const BeetstraCellFactors cell = beetstra_cell_factors(eps, kRhoGasPp, kMu, mean);
    double sum = 0.0;
    for (int k = 0; k < n1; ++k) sum += beetstra_particle_coefficient(cell, slip, kMu, d1);
    for (int k = 0; k < n2; ++k) sum += beetstra_particle_coefficient(cell, slip, kMu, d2);
    expect_rel(sum, expected, 1e-13);
    // The large ones carry more than their share by diameter: f(y) grows faster than y.
    EXPECT_GT(beetstra_particle_coefficient(cell, slip, kMu, d2) / d2,
              beetstra_particle_coefficient(cell, slip, kMu, d1) / d1);
}

}  // namespace
}  // namespace hotbed
