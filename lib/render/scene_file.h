// Scene files (JSON): camera, materials, objects (spheres, quads, OBJ meshes), emitters and environment.
// The format is described in docs/nkrender.md, section "Scene files". Errors name the JSON path.
#pragma once
#include <string>

#include "scene.h"

namespace nkr {

// Throws nk::InputError "file: objects[3].material: what was expected". Dielectrics' "ior_dataset" files are
// found in the data search path of data_dir (data_path.h: --data-dir, $NKC_DATA_DIR, ../shared/data).
Scene load_scene_file(const std::string& path, MetalLibrary metals, const std::string& data_dir = "");
// The same from the file's text; `path` names it in messages and anchors relative mesh paths.
Scene load_scene_text(const std::string& path, const std::string& text, MetalLibrary metals,
                      const std::string& data_dir = "");

}  // namespace nkr
