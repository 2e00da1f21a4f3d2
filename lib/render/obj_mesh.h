// Wavefront OBJ triangle meshes: `v` positions, `vn` normals and `f` faces (polygons fanned into triangles;
// v, v/vt, v//vn, v/vt/vn and negative indices). A face with a normal at every corner is shaded with the
// interpolated normals; others are flat. Everything else in the file is ignored.
#pragma once
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "shapes.h"

namespace nkr {

// Resource caps: a mesh is at most this many triangles (about 1.2 GB with its BVH) from at most this many bytes.
constexpr size_t kMaxTriangles = 10'000'000;
constexpr uintmax_t kMaxObjBytes = uintmax_t{1} << 30;

// Throws nk::InputError with file:line for a malformed line, a non-finite coordinate or an index out of range.
// Degenerate (zero-area) triangles are dropped, with one warning giving their count written to `warnings`.
std::vector<Triangle> load_obj(const std::string& path, int material, float scale, V3 translate,
                               std::ostream* warnings = &std::cerr);

}  // namespace nkr
