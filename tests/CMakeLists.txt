# One GoogleTest executable per test file, so one area's breakage never hides
# another's results. Files are grouped by folder: engine/, gpu/, editor/, cli/.
include(GoogleTest)

# The Khronos glTF-Validator runs on Node.js from the npm package that
# scripts/test.sh installs here (never at build time).
find_program(KINEMA_NODE node)
set(KINEMA_GLTF_VALIDATOR "${CMAKE_SOURCE_DIR}/.tools/gltf-validator/node_modules" CACHE PATH
    "node_modules folder holding the gltf-validator npm package")
set(KINEMA_GLTF_TRANSFORM "${CMAKE_SOURCE_DIR}/.tools/gltf-transform/node_modules" CACHE PATH
    "node_modules folder holding the @gltf-transform/cli npm package (compressed glTF test files)")

add_library(kinema_test_support INTERFACE)
target_include_directories(kinema_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kinema_test_support INTERFACE
  KINEMA_SHARED_ASSETS="${KINEMA_SHARED_ASSETS}"
  KINEMA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  KINEMA_BINARY_DIR="${CMAKE_BINARY_DIR}"
  KINEMA_CLI_PATH="$<TARGET_FILE:kinema>"
  KINEMA_PROJECT_VERSION="${PROJECT_VERSION}"
  KINEMA_NODE="${KINEMA_NODE}"
  KINEMA_GLTF_VALIDATOR="${KINEMA_GLTF_VALIDATOR}"
  KINEMA_GLTF_TRANSFORM="${KINEMA_GLTF_TRANSFORM}")
target_link_libraries(kinema_test_support INTERFACE GTest::gtest GTest::gtest_main)

# Every test file includes GoogleTest and most include Eigen and nlohmann
# json, which were most of each file's compile time (CI builds the tests
# twice, in Release and under the sanitizers): the first test of a folder
# precompiles them and the folder's other tests reuse its header.
set(KINEMA_TEST_PRECOMPILED <gtest/gtest.h> <Eigen/Dense> <Eigen/Geometry> <nlohmann/json.hpp>
  <algorithm> <cmath> <filesystem> <fstream> <map> <memory> <sstream> <string> <vector>)

function(kinema_add_tests folder)
  cmake_parse_arguments(ARG "" "" "LIBRARIES;PROPERTIES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  set(precompiled "")
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(target ${folder}_${name})
    add_executable(${target} ${source})
    # The test code itself is built for compile speed: the libraries and
    # programs it tests keep the build type's optimisation (-O3 in Release).
    target_compile_options(${target} PRIVATE -O1)
    target_link_libraries(${target} PRIVATE kinema_test_support nlohmann_json::nlohmann_json ${ARG_LIBRARIES})
    if(precompiled)
      target_precompile_headers(${target} REUSE_FROM ${precompiled})
    else()
      target_precompile_headers(${target} PRIVATE ${KINEMA_TEST_PRECOMPILED})
      set(precompiled ${target})
    endif()
    gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60 PROPERTIES ${ARG_PROPERTIES})
  endforeach()
endfunction()

kinema_add_tests(engine LIBRARIES kinema_engine kinema_document nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
# The video encoder on made-up frames (no GPU); video_probe.h reads files back through FFmpeg.
kinema_add_tests(video LIBRARIES kinema_video PkgConfig::FFMPEG)
if(TARGET kinema_gpu)
  kinema_add_tests(gpu LIBRARIES kinema_engine kinema_document kinema_gpu PROPERTIES LABELS gpu)
endif()
if(TARGET kinema_editor_lib)
  # Editor tests share one X display and its input focus, so they run one at a time.
  kinema_add_tests(editor LIBRARIES kinema_engine kinema_gpu kinema_editor_lib PkgConfig::FFMPEG PROPERTIES LABELS editor)
endif()
kinema_add_tests(cli LIBRARIES kinema_engine kinema_document nlohmann_json::nlohmann_json PkgConfig::FFMPEG PROPERTIES LABELS cli)

# The Python module: each pytest file of python/tests and python/examples is
# one test, run with the interpreter the module was built for, on the build
# tree's package. Under the sanitizers the interpreter is not instrumented, so
# ASan's runtime is preloaded for the module, with libstdc++ beside it: ASan
# finds the real __cxa_throw only in a library loaded before it starts, and
# the interpreter does not link libstdc++ (without it, the first C++ throw
# fails an ASan CHECK).
if(TARGET kinema_python)
  set(python_environment
    PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
    KINEMA_CLI=$<TARGET_FILE:kinema> KINEMA_SOURCE_DIR=${CMAKE_SOURCE_DIR} KINEMA_SHARED_ASSETS=${KINEMA_SHARED_ASSETS})
  if(KINEMA_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE cxx_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(asan_runtime "${asan_runtime}:${cxx_runtime}")
    list(APPEND python_environment LD_PRELOAD=${asan_runtime})
  endif()
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/tests/test_*.py
       ${CMAKE_SOURCE_DIR}/python/examples/test_*.py)
  foreach(file ${python_tests})
    get_filename_component(name ${file} NAME_WE)
    get_filename_component(folder ${file} DIRECTORY)
    get_filename_component(folder ${folder} NAME)
    add_test(NAME Python.${folder}.${name}
      COMMAND ${KINEMA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_SOURCE_DIR}/python ${file})
    set_tests_properties(Python.${folder}.${name} PROPERTIES ENVIRONMENT "${python_environment}" LABELS "python;gpu")
  endforeach()
  # The asset check again, on the third-party rigs.
  add_test(NAME Python.examples.test_asset_check.shared
    COMMAND ${KINEMA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_SOURCE_DIR}/python
            ${CMAKE_SOURCE_DIR}/python/examples/test_asset_check.py)
  set_tests_properties(Python.examples.test_asset_check.shared PROPERTIES
    ENVIRONMENT "${python_environment};KINEMA_ASSET_FOLDER=${KINEMA_SHARED_ASSETS}" LABELS "python;gpu")
endif()

# Installing: the installed binary from another folder, and a consumer of the
# installed CMake package (tests/install/install_test.cmake).
set(KINEMA_CONSUMER_FLAGS "")
if(KINEMA_SANITIZE)
  set(KINEMA_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
set(KINEMA_INSTALLED_PYTHON "")
if(TARGET kinema_python)
  set(KINEMA_INSTALLED_PYTHON -DPYTHON=${KINEMA_PYTHON_EXECUTABLE} -DPYTHON_DIR=${KINEMA_PYTHON_INSTALL_DIR}
      "-DPRELOAD=${asan_runtime}")
endif()
add_test(NAME Install.InstalledKinemaRunsFromAnyFolderAndItsPackageBuildsAConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}
          "-DFLAGS=${KINEMA_CONSUMER_FLAGS}" ${KINEMA_INSTALLED_PYTHON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(Install.InstalledKinemaRunsFromAnyFolderAndItsPackageBuildsAConsumer PROPERTIES
  LABELS "install;editor" TIMEOUT 900)
