// Wavefront OBJ triangle meshes: `v` positions, `vn` normals and `f` faces (polygons fanned into triangles;
// v, v/vt, v//vn, v/vt/vn and negative indices). A face with a normal at every corner is shaded with the
// interpolated normals; others are flat. Everything else in the file is ignored.
#pragma once
#include <string>
#include <vector>

#include "shapes.h"

namespace nkr {

// Throws nk::InputError with file:line for a malformed line or an index out of range.
std::vector<Triangle> load_obj(const std::string& path, int material, float scale, V3 translate);

}  // namespace nkr
