# nkc as a package: `cmake --install` lays out bin/nkc, include/nkc/nk_lut.h, share/nkc/cie/catalog.json (the
# colorimetry catalog; the CIE tables it names stay in the data root: nkc --data-dir / $NKC_DATA_DIR), the shipped
# material catalog share/nkc/catalog.json, and lib/cmake/nkc/ (nkcConfig.cmake: nkc::nkc, nkc::lut, nkc_add_luts).
# The same targets exist under the same names when this tree is used by add_subdirectory or FetchContent.
# `cpack -G DEB` packages the same layout under /usr. Included from the top-level CMakeLists.txt.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(PROJECT_VERSION)
  set(NKC_VERSION ${PROJECT_VERSION})
else()
  set(NKC_VERSION 0.12.0)  # until project(nkc VERSION ...) names one
endif()
set(NKC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/nkc)
set(NKC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/nkc)

# nkc::lut: the lookup contract nkc's generated headers include.
add_library(nkc_lut INTERFACE)
target_include_directories(nkc_lut INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/templates>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/nkc>)
target_compile_features(nkc_lut INTERFACE cxx_std_17)
set_target_properties(nkc_lut PROPERTIES EXPORT_NAME lut)
add_library(nkc::lut ALIAS nkc_lut)
add_executable(nkc::nkc ALIAS nkc)
set_property(GLOBAL PROPERTY NKC_CIE_CATALOG ${PROJECT_SOURCE_DIR}/cie/catalog.json)
include(${CMAKE_CURRENT_LIST_DIR}/nkc_add_luts.cmake)

install(TARGETS nkc EXPORT nkcTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS nkreport RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # what nkc report runs
install(TARGETS nkc_lut EXPORT nkcTargets)
install(FILES ${PROJECT_SOURCE_DIR}/lib/templates/nk_lut.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/nkc)
install(FILES ${PROJECT_SOURCE_DIR}/cie/catalog.json DESTINATION ${NKC_INSTALL_DATADIR}/cie)
install(FILES ${PROJECT_SOURCE_DIR}/nk_data/catalog.json DESTINATION ${NKC_INSTALL_DATADIR})
install(EXPORT nkcTargets NAMESPACE nkc:: DESTINATION ${NKC_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/nkcConfig.cmake.in ${PROJECT_BINARY_DIR}/nkcConfig.cmake
                              INSTALL_DESTINATION ${NKC_INSTALL_CMAKEDIR} PATH_VARS NKC_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/nkcConfigVersion.cmake VERSION ${NKC_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/nkcConfig.cmake ${PROJECT_BINARY_DIR}/nkcConfigVersion.cmake ${CMAKE_CURRENT_LIST_DIR}/nkc_add_luts.cmake
        DESTINATION ${NKC_INSTALL_CMAKEDIR})

# The Debian package: runtime libraries found by dpkg-shlibdeps from the installed binary. Only for nkc's own
# build: inside another project (add_subdirectory) the packaging is that project's.
if(PROJECT_IS_TOP_LEVEL)
  set(CPACK_PACKAGE_NAME nkc)
  set(CPACK_PACKAGE_VERSION ${NKC_VERSION})
  set(CPACK_PACKAGE_VENDOR "nkc")
  set(CPACK_PACKAGE_CONTACT "nkc maintainers <nkc@localhost>")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "compiles measured metal n+ik data into RGB Fresnel LUTs, GPU textures and shader includes")
  string(CONCAT CPACK_PACKAGE_DESCRIPTION
         "nkc integrates measured complex refractive indices against the CIE observer into linear-RGB "
         "reflectance-versus-angle tables: C++ headers, OpenEXR and KTX2 textures, GLSL and HLSL includes, MaterialX "
         "presets, and a CMake package with nkc_add_luts(). The datasets and CIE tables are not included: pass --data-dir.")
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # nkc_<version>_<arch>.deb
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "cmake (>= 3.20), ninja-build")
  set(CPACK_GENERATOR DEB)
  include(CPack)
endif()

# The consumer test: examples/consumer built against a fresh install of this build with both generators
# (cmake/consumer_test.sh). Not under the sanitizers: it rebuilds a separate project and reruns nkc several times,
# which under ASan + UBSan costs minutes and tests nothing the sanitizers add.
if(NOT NK_SANITIZE AND NOT NK_FUZZ AND PROJECT_IS_TOP_LEVEL)
  set(NKC_TEST_DATA_DIR "$ENV{NKC_DATA_DIR}")
  if(NOT NKC_TEST_DATA_DIR)
    set(NKC_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
  add_test(NAME consumer_package
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${NKC_TEST_DATA_DIR})
  set_tests_properties(consumer_package PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
endif()
