# nkc_add_luts(<target> CATALOG <file> [OUTPUT_DIR <dir>] [DATA_DIR <dir>] [ANGLES <n>] [PARAM cos|theta]
#              [SPACE srgb|rec2020|acescg] [ILLUMINANT D65|E|A] [AMBIENT_IOR <x>] [STEP <nm>] [ROUGH_SIZE <mu>,<r>]
#              [CIE <colorimetry catalog>] [THREADS <n>])
#
# Runs `nkc compile` at build time over CATALOG (a material catalog: see docs/catalog.md) into OUTPUT_DIR (default
# <binary dir>/<target>_luts), adds OUTPUT_DIR to <target>'s include path (#include "metals.h") and makes <target>
# depend on it. The compile reruns exactly when one of its inputs changes: the catalog, a dataset it names, the
# colorimetry catalog or one of its tables (nkc writes a Make/Ninja depfile naming every file it read), or nkc
# itself; only the materials whose inputs changed are recomputed (nkc's cache, <target>_luts.nkc-cache in the binary
# dir). DATA_DIR is the data root the catalog's datasets and the colorimetry tables are found in (nkc --data-dir;
# without it, $NKC_DATA_DIR at build time). CIE defaults to the colorimetry catalog installed with nkc.
# Works with the Makefile and Ninja generators (DEPFILE needs CMake >= 3.20).
function(nkc_add_luts target)
  cmake_parse_arguments(PARSE_ARGV 1 NKC "" "CATALOG;OUTPUT_DIR;DATA_DIR;ANGLES;PARAM;SPACE;ILLUMINANT;AMBIENT_IOR;STEP;ROUGH_SIZE;CIE;THREADS" "")
  if(NKC_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "nkc_add_luts(${target}): unknown arguments ${NKC_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET ${target})
    message(FATAL_ERROR "nkc_add_luts: ${target} is not a target (call it after add_executable/add_library)")
  endif()
  if(NOT NKC_CATALOG)
    message(FATAL_ERROR "nkc_add_luts(${target}): CATALOG <file> is required")
  endif()
  if(NOT TARGET nkc::nkc)
    message(FATAL_ERROR "nkc_add_luts(${target}): no nkc::nkc target (find_package(nkc) or add_subdirectory(<nkc source>) first)")
  endif()
  cmake_path(ABSOLUTE_PATH NKC_CATALOG BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE OUTPUT_VARIABLE catalog)
  if(NOT NKC_OUTPUT_DIR)
    set(NKC_OUTPUT_DIR "${target}_luts")
  endif()
  cmake_path(ABSOLUTE_PATH NKC_OUTPUT_DIR BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" NORMALIZE OUTPUT_VARIABLE out)
  if(NOT NKC_CIE)
    get_property(NKC_CIE GLOBAL PROPERTY NKC_CIE_CATALOG)
  endif()
  cmake_path(ABSOLUTE_PATH NKC_CIE BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE OUTPUT_VARIABLE cie)
  set(depfile "${CMAKE_CURRENT_BINARY_DIR}/${target}_luts.d")
  # nkc's per-material cache, in the build tree: touching one dataset recompiles one material.
  set(cache "${CMAKE_CURRENT_BINARY_DIR}/${target}_luts.nkc-cache")

  set(args compile --catalog "${catalog}" --cie "${cie}" --out "${out}" --depfile "${depfile}" --cache "${cache}")
  if(NKC_DATA_DIR)
    cmake_path(ABSOLUTE_PATH NKC_DATA_DIR BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE OUTPUT_VARIABLE data_dir)
    list(APPEND args --data-dir "${data_dir}")
  endif()
  foreach(option ANGLES PARAM SPACE ILLUMINANT AMBIENT_IOR STEP ROUGH_SIZE THREADS)
    if(DEFINED NKC_${option} AND NOT NKC_${option} STREQUAL "")
      string(TOLOWER "${option}" flag)
      string(REPLACE "_" "-" flag "${flag}")
      list(APPEND args "--${flag}" "${NKC_${option}}")
    endif()
  endforeach()

  add_custom_command(
    OUTPUT "${out}/manifest.json" "${out}/metals.h" "${out}/nk_lut.h"
    COMMAND nkc::nkc ${args}
    DEPFILE "${depfile}"
    DEPENDS nkc::nkc "$<TARGET_FILE:nkc::nkc>" "${catalog}" "${cie}"
    COMMENT "nkc: compiling ${NKC_CATALOG} into ${out}"
    VERBATIM)
  add_custom_target(${target}_luts DEPENDS "${out}/manifest.json")
  add_dependencies(${target} ${target}_luts)
  target_include_directories(${target} PRIVATE "${out}")
  set_property(TARGET ${target} APPEND PROPERTY NKC_LUT_DIRS "${out}")
endfunction()
