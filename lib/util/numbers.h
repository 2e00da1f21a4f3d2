// The one π: every double-precision formula reads nk::kPi, the renderer's float maths nkr::kPi (vecmath.h),
// which is this value rounded to float.
#pragma once

namespace nk {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace nk
