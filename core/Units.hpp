#pragma once
// SI throughout (m, kg, s, N, Pa); periods are shown to users in hours.
namespace rubble::units
{
inline constexpr double G = 6.674e-11; // gravitational constant, m^3 kg^-1 s^-2 (SPEC)
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double hour_s = 3600.0;
inline constexpr double g0 = 9.80665; // standard gravity, m/s^2 (shaking at 1 g)
} // namespace rubble::units
