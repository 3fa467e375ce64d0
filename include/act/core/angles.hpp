// act/core/angles.hpp: the angle helpers of act. Angles are radians in every API
// (DEVELOPERS.md); degrees appear only in parameter names that say so (`_deg`) and in
// reports, converted with these.
#pragma once

#include <act/core/frames.hpp>

namespace act {

/// Degrees to radians: deg(90.0) == pi / 2.
template <typename Scalar>
constexpr Scalar deg(Scalar degrees) noexcept { return degrees * frames::pi<Scalar>() / Scalar(180); }

/// Radians to degrees (for reports and `_deg` parameters).
template <typename Scalar>
constexpr Scalar to_degrees(Scalar radians) noexcept { return radians * Scalar(180) / frames::pi<Scalar>(); }

}  // namespace act
