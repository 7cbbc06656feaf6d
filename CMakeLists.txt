cmake_minimum_required(VERSION 3.25)
project(Kinema LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module (python/) is a shared object that links the static engine libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KINEMA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KINEMA_NATIVE "Compile for this machine's CPU (-march=native); off keeps the binary portable to any x86-64" OFF)
option(KINEMA_BUILD_EDITOR "Build the interactive editor (GLFW + Dear ImGui)" ON)
option(KINEMA_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(KINEMA_BUILD_PYTHON "Build the Python module (pybind11, numpy): import kinema" ON)
option(KINEMA_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
if(KINEMA_NATIVE)
  add_compile_options(-march=native)
endif()
if(KINEMA_SANITIZE)
  # -O1, not -O3: under the sanitizers it halves the compile time of the
  # heaviest files (export_gltf.cpp 59 s -> 30 s of CPU), which CI pays for
  # every file, and the checks are the same.
  string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(KINEMA_FUZZ)
  # Everything is instrumented for coverage; only the fuzz programs link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
# Compressed glTF: KHR_draco_mesh_compression and EXT_meshopt_compression decode with them.
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
# FBX, Collada, BVH, OBJ and PLY: Assimp reads them (load_assimp.h).
find_package(assimp 5.2 REQUIRED)
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(KINEMA_BUILD_EDITOR)
  find_package(glfw3 3.3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

# Where the third-party test data lives (never copied into this repository).
set(KINEMA_SHARED_ASSETS "${CMAKE_SOURCE_DIR}/../shared/assets" CACHE PATH "Third-party rigs for tests")

add_subdirectory(engine)
add_subdirectory(shaders)
add_subdirectory(gpu)
add_subdirectory(video)
if(KINEMA_BUILD_EDITOR)
  add_subdirectory(editor)
endif()
add_subdirectory(cli)
add_subdirectory(tools)
if(KINEMA_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(KINEMA_FUZZ OR BUILD_TESTING)
  add_subdirectory(fuzz)
endif()
if(KINEMA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # Orocos KDL, the peer IK solvers of bench/ik_kdl_bench.cpp; without it that one program is left out.
  find_package(orocos_kdl QUIET)
  # An ozz-animation source tree, for bench/ozz_skinning_bench.cpp (not a Debian package).
  set(KINEMA_OZZ_DIR "" CACHE PATH "ozz-animation source tree for the side-by-side skinning benchmark")
  add_subdirectory(bench)
endif()
