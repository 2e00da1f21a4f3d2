// A thin-lens perspective camera (a pinhole when the aperture is zero).
#pragma once
#include "sampler.h"
#include "vecmath.h"
#include "warp.h"

namespace nkr {

struct Camera {
  V3 position{0, 1, 3.8f}, look_at{0, 1, 0}, up{0, 1, 0};
  float vfov_deg = 40;
  float aperture = 0;        // lens radius
  float focus_distance = 0;  // 0: the distance to look_at

  // Ray through image point (sx, sy) in [0, 1]² (y down), lens sample u.
  Ray ray(float sx, float sy, float aspect, P2 u) const {
    const V3 w = normalize(position - look_at), r = normalize(cross(up, w)), v = cross(w, r);
    const float h = std::tan(vfov_deg * kPi / 360), focus = focus_distance > 0 ? focus_distance : length(position - look_at);
    const V3 target = position + focus * ((2 * sx - 1) * h * aspect * r + (1 - 2 * sy) * h * v - w);
    V3 origin = position;
    if (aperture > 0) {
      const P2 d = square_to_disk(u);
      origin = position + aperture * (d.x * r + d.y * v);
    }
    return {origin, normalize(target - origin)};
  }
};

}  // namespace nkr
