# The Vulkan layer: context, buffers, compute skinning and the scene renderer.
# Headless by default; the editor passes its window's surface in.
file(GLOB KINEMA_GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinema/gpu/*.cpp)
add_library(kinema_gpu STATIC ${KINEMA_GPU_SOURCES})
target_include_directories(kinema_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinema_gpu
  PUBLIC kinema_engine Vulkan::Vulkan glm::glm
  PRIVATE kinema_shaders)
