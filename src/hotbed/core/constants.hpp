#pragma once
// Physical constants, SI units.
namespace hotbed {
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGasConstant = 8.314462618;  // J/mol/K (R of Eq. 5)
inline constexpr double kGravity = 9.81;            // m/s^2, acts in -y
}  // namespace hotbed
