file(GLOB KINEMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kinema ${KINEMA_CLI_SOURCES})
target_link_libraries(kinema PRIVATE kinema_engine kinema_gpu nlohmann_json::nlohmann_json)
