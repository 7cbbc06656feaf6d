file(GLOB KINEMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kinema ${KINEMA_CLI_SOURCES})
target_link_libraries(kinema PRIVATE kinema_engine kinema_document kinema_gpu kinema_playblast nlohmann_json::nlohmann_json)
if(TARGET kinema_editor_lib)
  target_link_libraries(kinema PRIVATE kinema_editor_lib)
  target_compile_definitions(kinema PRIVATE KINEMA_HAVE_EDITOR)
endif()

# Data the binary finds relative to its own folder (the default scene, see
# cmd_edit.cpp): ../share/kinema under an install prefix. The build tree
# mirrors that layout, so build/cli/kinema and P/bin/kinema both work from any
# working folder.
include(GNUInstallDirs)
file(RELATIVE_PATH KINEMA_DATA_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/kinema")
target_compile_definitions(kinema PRIVATE KINEMA_DATA_FROM_BIN="${KINEMA_DATA_FROM_BIN}")
file(GLOB KINEMA_DEFAULT_SCENE CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/default/*)
set(scene_copies)
foreach(file ${KINEMA_DEFAULT_SCENE})
  get_filename_component(name ${file} NAME)
  set(copy ${CMAKE_CURRENT_BINARY_DIR}/${KINEMA_DATA_FROM_BIN}/default/${name})
  add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E copy ${file} ${copy} DEPENDS ${file} VERBATIM)
  list(APPEND scene_copies ${copy})
endforeach()
add_custom_target(kinema_default_scene DEPENDS ${scene_copies})
add_dependencies(kinema kinema_default_scene kinema_assimp)
install(TARGETS kinema RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${KINEMA_DEFAULT_SCENE} DESTINATION ${CMAKE_INSTALL_DATADIR}/kinema/default)
