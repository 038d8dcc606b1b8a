// Unit conversions. Inside the program everything is SI (m, kg, s, N, rad); scenario files
// and reports use mm, g, degrees and N, converted once at the boundary with these.
#pragma once
#include <numbers>

namespace ff::units {
inline constexpr double kMmToM = 1e-3;
inline constexpr double kMToMm = 1e3;
inline constexpr double kGToKg = 1e-3;
inline constexpr double kKgToG = 1e3;
inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
inline constexpr double kGravity_m_s2 = 9.81;
}  // namespace ff::units
