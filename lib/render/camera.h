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
    const float h = std::tan(vfov_deg * kPi / 360),
                focus = focus_distance > 0 ? focus_distance : length(position - look_at);
    const V3 target = position + focus * ((2 * sx - 1) * h * aspect * r + (1 - 2 * sy) * h * v - w);
    V3 origin = position;
    if (aperture > 0) {
      const P2 d = square_to_disk(u);
      origin = position + aperture * (d.x * r + d.y * v);
    }
    return {origin, normalize(target - origin)};
  }

  // What light tracing (bidirectional t = 1) needs, pbrt-v3 §16.1.1's PerspectiveCamera::We, Pdf_We and
  // Sample_Wi for this camera. The image plane at unit distance has area A = (2 h aspect)(2 h), h = tan(fov/2);
  // a pinhole counts as a lens of area 1.
  float image_area(float aspect) const {
    const float h = std::tan(vfov_deg * kPi / 360);
    return 4 * h * h * aspect;
  }
  float lens_area() const { return aperture > 0 ? kPi * aperture * aperture : 1; }
  // A point on the lens, uniform (the position itself for a pinhole).
  V3 lens_point(P2 u) const {
    if (!(aperture > 0)) return position;
    const V3 w = normalize(position - look_at), r = normalize(cross(up, w)), v = cross(w, r);
    const P2 d = square_to_disk(u);
    return position + aperture * (d.x * r + d.y * v);
  }
  // Density per unit solid angle of ray()'s directions for a uniform image point: 1 / (A cos³θ), θ from the axis.
  float pdf_dir(V3 d, float aspect) const {
    const float c = -dot(d, normalize(position - look_at));
    return c > 0 ? 1 / (image_area(aspect) * c * c * c) : 0;
  }
  // Importance of the ray leaving the lens along d (unit): We = 1 / (A · lens area · cos⁴θ).
  float importance(V3 d, float aspect) const {
    const float c = -dot(d, normalize(position - look_at));
    return c > 0 ? 1 / (image_area(aspect) * lens_area() * c * c * c * c) : 0;
  }
  // The image point (sx, sy) ∈ [0, 1)² (y down) whose ray from lens point `lens` passes through world point p;
  // false when p is behind the camera or outside the image. The inverse of ray().
  bool raster(V3 lens, V3 p, float aspect, P2& s) const {
    const V3 w = normalize(position - look_at), r = normalize(cross(up, w)), v = cross(w, r);
    const V3 d = p - lens;
    const float dz = -dot(d, w);
    if (!(dz > 0)) return false;
    const float h = std::tan(vfov_deg * kPi / 360),
                focus = focus_distance > 0 ? focus_distance : length(position - look_at);
    const V3 on_plane = (lens - position) + d * (focus / dz);  // where the ray meets the plane of focus
    const float x = dot(on_plane, r) / (focus * h * aspect), y = dot(on_plane, v) / (focus * h);
    s = {(x + 1) / 2, (1 - y) / 2};
    return s.x >= 0 && s.x < 1 && s.y >= 0 && s.y < 1;
  }
};

}  // namespace nkr
