// A user's renderer looking up gold at 60 degrees: the whole cost of a measured metal at a hit point.
#include <cmath>
#include <cstdio>

#include "gold.h"

int main() {
  const float cos_theta = std::cos(60.0f * 3.14159265f / 180.0f);
  const nklut::Rgb f = nklut::lookup(nklut::gold, cos_theta);
  std::printf("%s at 60 deg: R=%.4f G=%.4f B=%.4f (linear %s)\n", nklut::gold.meta.display_name, f.r, f.g, f.b,
              nklut::gold.meta.color_space);
}
