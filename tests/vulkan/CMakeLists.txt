# The HLSL include runs on Mesa's Vulkan (lavapipe, a CPU device): lookups.hlsl compiled to SPIR-V by glslang at build
# time, run as a compute shader by vulkan_tests. Not in the sanitized build: Mesa's driver is not instrumented, and
# LeakSanitizer reports its allocations (as tests/gles); NK_FUZZ builds sanitized too.
find_package(Vulkan)
find_program(NK_GLSLANG glslangValidator)
if(Vulkan_FOUND AND NK_GLSLANG AND NOT NK_SANITIZE AND NOT NK_FUZZ)
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/lookups.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${NK_GLSLANG} -D -V -S comp -e main --target-env vulkan1.0 -I${PROJECT_SOURCE_DIR}/generated -o ${spv}
            ${CMAKE_CURRENT_SOURCE_DIR}/lookups.hlsl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lookups.hlsl ${PROJECT_SOURCE_DIR}/generated/nk_lut.hlsl
    COMMENT "HLSL to SPIR-V: tests/vulkan/lookups.hlsl")
  add_custom_target(vulkan_shader DEPENDS ${spv})
  add_dependencies(vulkan_shader luts)
  add_executable(vulkan_tests vulkan_test.cpp)
  target_include_directories(vulkan_tests PRIVATE ${PROJECT_SOURCE_DIR}/generated ${PROJECT_SOURCE_DIR}/lib/templates
                                                  ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(vulkan_tests PRIVATE NK_LOOKUPS_SPV="${spv}")
  # Vulkan's create-info structs are brace-initialised by their leading members, the rest zero, as the API intends.
  target_compile_options(vulkan_tests PRIVATE -Wno-missing-field-initializers)
  target_link_libraries(vulkan_tests PRIVATE nk_tool_support Vulkan::Vulkan GTest::gtest_main)
  add_dependencies(vulkan_tests luts vulkan_shader)
  gtest_discover_tests(vulkan_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
elseif(NOT Vulkan_FOUND OR NOT NK_GLSLANG)
  message(STATUS "vulkan_tests: Vulkan or glslangValidator not found (scripts/setup.sh installs libvulkan-dev "
                 "mesa-vulkan-drivers glslang-tools)")
endif()
