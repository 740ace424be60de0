// The real spherical particle a parcel stands for: its volume is that of a sphere also in a 2-D
// run (the parcel moves like one real particle).
#pragma once

namespace cfddem::models {

inline constexpr double kPi = 3.14159265358979323846;

// V = 4/3 pi r^3 [m^3].
constexpr double sphere_volume(double radius) { return 4.0 / 3.0 * kPi * radius * radius * radius; }

}  // namespace cfddem::models
