# GPU and engine outputs of nkc (half-float EXR and KTX2 textures, GLSL and HLSL includes, MaterialX presets),
# the emit stage's "gpu" output (lib/outputs); and their tests against nk_lut.h over generated/.
add_library(nk_gpu STATIC gpu_outputs.cpp gpu_textures.cpp ktx2.cpp shader_includes.cpp mtlx_presets.cpp)
target_include_directories(nk_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nk_gpu PUBLIC nkcore nk_tool_support)  # CompileResult, StagedWrites; exr_header

add_executable(gpu_tests gpu_test.cpp)
target_include_directories(gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(gpu_tests PRIVATE nk_gpu GTest::gtest_main)
add_dependencies(gpu_tests luts)  # the textures and headers under test are in generated/
find_program(GLSLANG_VALIDATOR glslangValidator)
if(GLSLANG_VALIDATOR)
  target_compile_definitions(gpu_tests PRIVATE GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")
else()
  message(STATUS "glslangValidator not found (Debian: glslang-tools): the shader includes are not compiled by the tests")
endif()
gtest_discover_tests(gpu_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The MaterialX presets: parsed as XML (Debian 12 packages no MaterialX), checked against OpenPBR's node
# definition (input names and types) and against the manifest's F0 and F82 tint.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME gpu_mtlx_presets COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_mtlx.py ${PROJECT_SOURCE_DIR}/generated)
  set_tests_properties(gpu_mtlx_presets PROPERTIES TIMEOUT 60)
endif()
