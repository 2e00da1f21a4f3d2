// Scene files (JSON): camera, materials, objects (spheres, quads, OBJ meshes), emitters and environment.
// The format is described in docs/nkrender.md, section "Scene files". Errors name the JSON path.
#pragma once
#include <string>

#include "scene.h"

namespace nkr {

// Throws nk::InputError "file: objects[3].material: what was expected".
Scene load_scene_file(const std::string& path, MetalLibrary metals);
// The same from the file's text; `path` names it in messages and anchors relative mesh paths.
Scene load_scene_text(const std::string& path, const std::string& text, MetalLibrary metals);

}  // namespace nkr
