# The interactive editor (`kinema edit`): document model, commands and undo,
# the GLFW window with its Vulkan swapchain, and the Dear ImGui panels. The
# library holds all of it so that tests drive the same code the command runs.
file(GLOB_RECURSE KINEMA_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(kinema_editor_lib STATIC ${KINEMA_EDITOR_SOURCES})
target_include_directories(kinema_editor_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(kinema_editor_lib
  PUBLIC kinema_engine kinema_document kinema_gpu glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json
  PRIVATE kinema_playblast)
# The backends' headers sit in a subfolder that imgui.pc does not name.
foreach(dir ${IMGUI_INCLUDE_DIRS})
  if(EXISTS ${dir}/backends)
    target_include_directories(kinema_editor_lib PRIVATE ${dir}/backends)
  endif()
endforeach()
