// A linear RGB image as the renderer makes it and the tools compare, crop and write it.
#pragma once
#include <cstddef>
#include <vector>

#include "vecmath.h"  // V3: the renderer's vector type (lib/render)

namespace nkr {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row-major, y down, linear
  V3 at(int x, int y) const {
    const float* p = &rgb[(static_cast<size_t>(y) * width + x) * 3];
    return {p[0], p[1], p[2]};
  }
};

}  // namespace nkr
