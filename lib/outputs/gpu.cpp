// The GPU and engine outputs (half-float EXR and KTX2 textures, GLSL and HLSL includes, MaterialX presets):
// lib/gpu's, one entry of the table.
#include "gpu_outputs.h"
#include "outputs.h"

namespace nk {

void write_gpu(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  gpu::write_gpu_outputs(files, dir, r);
}

}  // namespace nk
