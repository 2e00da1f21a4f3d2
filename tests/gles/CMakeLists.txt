# The GPU textures and GLSL include run on Mesa's OpenGL ES 3.2 (EGL surfaceless, llvmpipe): no display needed.
# Not in the sanitized build: Mesa's driver is not instrumented, and LeakSanitizer reports its allocations.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NK_GLES IMPORTED_TARGET egl glesv2)
if(NK_GLES_FOUND AND NOT NK_SANITIZE AND NOT NK_FUZZ)
  add_executable(gles_tests gles_test.cpp)
  target_include_directories(gles_tests PRIVATE ${PROJECT_SOURCE_DIR}/generated ${PROJECT_SOURCE_DIR}/lib/templates
                                                ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(gles_tests PRIVATE nk_tool_support PkgConfig::NK_GLES GTest::gtest_main)
  add_dependencies(gles_tests luts)
  gtest_discover_tests(gles_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
elseif(NOT NK_GLES_FOUND)
  message(STATUS "gles_tests: EGL/GLES not found (scripts/setup.sh installs libegl-dev libgles-dev libgl1-mesa-dri)")
endif()
