# The engine: kinematics, animation, skinning and loaders. No window, no GPU.
file(GLOB KINEMA_ENGINE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/runtime/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kinema/offline/*.cpp)
add_library(kinema_engine STATIC ${KINEMA_ENGINE_SOURCES})
target_include_directories(kinema_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinema_engine
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF PkgConfig::STB)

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
