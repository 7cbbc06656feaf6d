# The engine: kinematics, animation, skinning and loaders. No window, no GPU.
# Installed as the CMake package Kinema: find_package(Kinema) gives Kinema::engine.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
file(GLOB KINEMA_ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/runtime/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/offline/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/rigging/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/retargeting/*.cpp)
add_library(kinema_engine STATIC ${KINEMA_ENGINE_SOURCES})
set_target_properties(kinema_engine PROPERTIES EXPORT_NAME engine)
# kinema/version.h: the project's version, for `kinema --version` and kinema.__version__.
configure_file(kinema/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/kinema/version.h @ONLY)
target_include_directories(kinema_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kinema_engine
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::STB draco::draco meshoptimizer::meshoptimizer ${CMAKE_DL_LIBS})
# Modules (offline/module.h): the parts that pull in large libraries, loaded
# on first use from lib/kinema (the build tree's, or the installed prefix's).
set(KINEMA_MODULE_BUILD_DIR ${CMAKE_BINARY_DIR}/lib/kinema)
target_compile_definitions(kinema_engine PRIVATE "KINEMA_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\""
  "KINEMA_MODULE_INSTALL_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/kinema\"" "KINEMA_MODULE_BUILD_DIR=\"${KINEMA_MODULE_BUILD_DIR}\"")
# Assimp, in load_assimp's child process only.
add_library(kinema_assimp MODULE kinema/modules/assimp_import.cpp)
target_link_libraries(kinema_assimp PRIVATE kinema_engine nlohmann_json::nlohmann_json assimp::assimp)
set_target_properties(kinema_assimp PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${KINEMA_MODULE_BUILD_DIR})
install(TARGETS kinema_assimp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/kinema)

install(TARGETS kinema_engine EXPORT KinemaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY kinema/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kinema FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kinema/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kinema)
set(KINEMA_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Kinema)
install(EXPORT KinemaTargets NAMESPACE Kinema:: DESTINATION ${KINEMA_PACKAGE_DIR})
configure_package_config_file(KinemaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/KinemaConfig.cmake
  INSTALL_DESTINATION ${KINEMA_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/KinemaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/KinemaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/KinemaConfigVersion.cmake
  DESTINATION ${KINEMA_PACKAGE_DIR})

# Documents: what the user authors on a rig, its .kinema file and its posing.
# Below both the editor and the command line, so neither needs the other.
file(GLOB KINEMA_DOCUMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinema/document/*.cpp)
add_library(kinema_document STATIC ${KINEMA_DOCUMENT_SOURCES})
target_link_libraries(kinema_document PUBLIC kinema_engine PRIVATE nlohmann_json::nlohmann_json)

# The SIMD kernels pick their instruction sets with #pragma GCC target, which
# clang ignores (the fuzz build uses clang): there the same sets are given on
# the command line. Both files hold only kernels called after a CPU check.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kinema/runtime/skin_kernels_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kinema/runtime/skin_kernels_avx512.cpp
    PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw")
endif()
