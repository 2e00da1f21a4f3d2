cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(nkc LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# -DNK_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer for everything (scripts/test.sh runs the
# suite this way too). The build-time LUT compile then runs sanitized as well.
option(NK_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NK_FUZZ "build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(NK_SANITIZE OR NK_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenEXR CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(fmt REQUIRED)

# The lookup header nkc writes into generated/, embedded from its one source file.
file(READ ${PROJECT_SOURCE_DIR}/lib/templates/nk_lut.h NK_LUT_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/templates/nk_lut.h)
file(WRITE ${PROJECT_BINARY_DIR}/lookup_header_text.cpp.in
     "namespace nk { extern const char* const kLookupHeader; const char* const kLookupHeader = R\"nklut(@NK_LUT_TEXT@)nklut\"; }\n")
configure_file(${PROJECT_BINARY_DIR}/lookup_header_text.cpp.in ${PROJECT_BINARY_DIR}/lookup_header_text.cpp @ONLY)

# Concept libraries, each with its own CMakeLists.txt (library and its tests beside the code).
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()
# Layout and allowed dependencies: README.md, "Code map".
foreach(concept util datasets color optics tool_support nkc microfacet film multiscatter compensation gpu outputs)
  add_subdirectory(lib/${concept})
endforeach()

# nkc rgb-cost's computation (what RGB transport costs, the primaries search), also linked by its tests.
add_library(nk_rgb_cost STATIC tools/reports/rgb_cost.cpp tools/reports/rgb_cost_report.cpp)
target_include_directories(nk_rgb_cost PUBLIC tools/reports PRIVATE tools)
target_link_libraries(nk_rgb_cost PUBLIC nkcore nk_tool_support CLI11::CLI11)

add_executable(nkc tools/nkc.cpp tools/reports/compensation_report.cpp)
target_include_directories(nkc PRIVATE tools)
target_link_libraries(nkc PRIVATE nk_outputs CLI11::CLI11 nk_compensation nk_rgb_cost)

# Compile the catalog at build time when the datasets are present; otherwise build against the
# committed generated/. Outputs regenerate only when the catalog, a dataset or nkc changes.
set(NKC_DATA_DIR "$ENV{NKC_DATA_DIR}")
if(NOT NKC_DATA_DIR)
  set(NKC_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
option(NKC_REGENERATE "run nkc over the catalog at build time" ON)
if(NKC_REGENERATE AND EXISTS "${NKC_DATA_DIR}/cie")
  add_custom_command(
    OUTPUT ${PROJECT_SOURCE_DIR}/generated/manifest.json ${PROJECT_SOURCE_DIR}/generated/example_lookup.cpp
           ${PROJECT_SOURCE_DIR}/generated/metals.h ${PROJECT_SOURCE_DIR}/generated/nk_lut.h ${PROJECT_SOURCE_DIR}/generated/metals.exr
           ${PROJECT_SOURCE_DIR}/generated/nk_ggx_albedo.h ${PROJECT_SOURCE_DIR}/generated/metals_rough.exr
    COMMAND nkc compile --catalog ${PROJECT_SOURCE_DIR}/nk_data/catalog.json --cie ${PROJECT_SOURCE_DIR}/cie/catalog.json
            --data-dir ${NKC_DATA_DIR} --out ${PROJECT_SOURCE_DIR}/generated --depfile ${PROJECT_BINARY_DIR}/generated.d
            --cache ${PROJECT_BINARY_DIR}/generated.nkc-cache  # per material: a touched dataset recompiles one metal
    # nkc names every file it read (catalogs, colorimetry tables, datasets) in the depfile.
    DEPFILE ${PROJECT_BINARY_DIR}/generated.d
    DEPENDS nkc ${PROJECT_SOURCE_DIR}/nk_data/catalog.json ${PROJECT_SOURCE_DIR}/cie/catalog.json
    COMMENT "nkc: compiling the material catalog into generated/"
    VERBATIM)
  add_custom_target(luts ALL DEPENDS ${PROJECT_SOURCE_DIR}/generated/manifest.json)
else()
  add_custom_target(luts)
  message(STATUS "nkc: datasets not found at ${NKC_DATA_DIR}; building against the committed generated/")
endif()

# The renderer: its core needs only nk_lut.h (the template); nkrender_lib adds the LUTs compiled in
# from generated/. nkc links the core for its report's swatches.
add_library(nkrender_core STATIC
  lib/render/shapes.cpp lib/render/bvh.cpp lib/render/obj_mesh.cpp lib/render/scene.cpp lib/render/scene_file.cpp
  lib/render/metal_library.cpp lib/render/bsdf.cpp lib/render/integrator.cpp lib/render/renderer.cpp lib/render/sampler.cpp
  lib/render/environment.cpp lib/render/environment_generators.cpp lib/render/cheap_fresnel.cpp
  lib/render/spectral.cpp)
target_include_directories(nkrender_core PUBLIC lib/render lib/templates)
target_link_libraries(nkrender_core PUBLIC nkcore nk_multiscatter nk_tool_support nk_util)
target_sources(nkrender_core PRIVATE lib/render/mesh_generators.cpp)
target_sources(nkrender_core PRIVATE lib/render/dispersion.cpp)
target_sources(nkrender_core PRIVATE lib/render/bdpt.cpp)
target_sources(nkrender_core PRIVATE lib/render/vcm.cpp lib/render/hash_grid.cpp)
target_sources(nkrender_core PRIVATE lib/render/pixel_integrator.cpp lib/render/path_tracer.cpp lib/render/path_vertex.cpp)

# nkc report and nkc film-report: the program nkc runs for them (they need the renderer; nkc does not link it).
add_executable(nkreport tools/nkreport.cpp tools/reports/material_report.cpp tools/reports/film_report.cpp)
target_include_directories(nkreport PRIVATE tools)
target_link_libraries(nkreport PRIVATE nkrender_core CLI11::CLI11)
add_dependencies(nkc nkreport)

add_library(nkrender_lib STATIC lib/render/compiled_metals.cpp)
target_include_directories(nkrender_lib PUBLIC ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(nkrender_lib PUBLIC nkrender_core)
add_dependencies(nkrender_lib luts)

# nkrender's commands, each registered by its own add_*_command, and what they write renders with.
add_library(nkrender_tools STATIC tools/render_output.cpp tools/sampler_comparison.cpp tools/fresnel_maps.cpp tools/delta_e_maps.cpp tools/transport_maps.cpp)
target_include_directories(nkrender_tools PUBLIC tools)
target_link_libraries(nkrender_tools PUBLIC nkrender_lib CLI11::CLI11)
add_executable(nkrender tools/nkrender.cpp)
target_link_libraries(nkrender PRIVATE nkrender_tools)

add_executable(nksampling tools/nksampling.cpp)
target_include_directories(nksampling PRIVATE tools)
target_link_libraries(nksampling PRIVATE nkrender_lib CLI11::CLI11)

add_executable(nkenv tools/nkenv.cpp)
target_include_directories(nkenv PRIVATE tools)
target_link_libraries(nkenv PRIVATE nkrender_core CLI11::CLI11)

add_executable(example_lookup ${PROJECT_SOURCE_DIR}/generated/example_lookup.cpp)
target_include_directories(example_lookup PRIVATE ${PROJECT_SOURCE_DIR}/generated)
add_dependencies(example_lookup luts)

# The project's own suites and benchmarks; not when this tree is another project's add_subdirectory/FetchContent.
if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/gles)
  add_subdirectory(tests/vulkan)  # the HLSL include on Mesa's lavapipe (needs libvulkan-dev, mesa-vulkan-drivers)
  add_subdirectory(tests/web)  # the three.js viewer in headless chromium (needs node and chromium)
  add_subdirectory(tests/fuzz)  # fuzzers with -DNK_FUZZ=ON, otherwise seed replays in the suite

  # Benchmarks: `cmake --build build --target bench` builds them; scripts/bench.sh runs them.
  find_package(benchmark REQUIRED)
  add_executable(nk_bench EXCLUDE_FROM_ALL bench/nk_bench.cpp)
  target_sources(nk_bench PRIVATE bench/vcm_bench.cpp)
  target_link_libraries(nk_bench PRIVATE nkrender_lib nk_outputs benchmark::benchmark)
  target_compile_definitions(nk_bench PRIVATE NKC_EXE="$<TARGET_FILE:nkc>" NKRENDER_EXE="$<TARGET_FILE:nkrender>")
  add_dependencies(nk_bench nkc nkrender)
  add_custom_target(bench DEPENDS nk_bench)
  # The integrators' equal-time efficiency (docs/studies/integrators.md): minutes per run, so a program of its own
  # (built with everything, so that it cannot rot; run by hand).
  add_executable(integrator_efficiency bench/integrator_efficiency.cpp)
  target_link_libraries(integrator_efficiency PRIVATE nkrender_lib)
  # Which BDPT strategies carry its variance (docs/studies/integrators.md).
  add_executable(bdpt_strategies bench/bdpt_strategies.cpp)
  target_link_libraries(bdpt_strategies PRIVATE nkrender_lib)
endif()

# The package: install layout, CMake config (nkc::nkc, nkc::lut, nkc_add_luts), the .deb, the consumer test.
include(cmake/install.cmake)
