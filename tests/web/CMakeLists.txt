# The web viewer (examples/web) in a real browser: Debian's chromium headless (WebGL2 on SwiftShader) driven by
# npm's playwright-core, and every .ktx2 nkc writes read by npm's ktx-parse. The npm packages come from
# examples/web/package-lock.json through `npm ci` at set-up (scripts/setup.sh), never at test time.
# Registered only when node and chromium are both on the machine; a missing node_modules is a failure, not a skip.
# Not in the sanitized build (NK_SANITIZE): the test runs node and chromium, not our C++ under the sanitizers,
# and SwiftShader would spend the sanitized suite's time on software rendering.
if(NK_SANITIZE)
  return()
endif()
find_program(NODE_EXE node)
find_program(CHROMIUM_EXE chromium)
# generated/metals.gltf through the Khronos glTF validator (npm gltf-validator, from the same package-lock.json):
# needs node only, not chromium.
if(NODE_EXE)
  add_test(NAME gltf_validator COMMAND ${NODE_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.mjs
                                       ${PROJECT_SOURCE_DIR}/generated/metals.gltf)
  set_tests_properties(gltf_validator PROPERTIES TIMEOUT 120)
endif()
if(NOT NODE_EXE OR NOT CHROMIUM_EXE)
  message(STATUS "tests/web: node or chromium not found, the browser test is not registered")
  return()
endif()
add_test(NAME web_viewer
         COMMAND ${NODE_EXE} ${PROJECT_SOURCE_DIR}/examples/web/test/web_test.mjs --nkrender $<TARGET_FILE:nkrender>
                 --nkenv $<TARGET_FILE:nkenv> --out ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(web_viewer PROPERTIES ENVIRONMENT "NK_CHROMIUM=${CHROMIUM_EXE}" TIMEOUT 300 RUN_SERIAL TRUE)
