# Tools that make the project's own data.

# The default scene in assets/default comes from this generator; the test
# below fails when the committed files are not what it makes now.
add_executable(make_default_scene make_default_scene.cpp)
target_link_libraries(make_default_scene PRIVATE kinema_engine nlohmann_json::nlohmann_json)

# This folder is added before the top level's include(CTest), so it enables
# testing for itself; without a top-level enable_testing() the test is inert.
enable_testing()
add_test(NAME default_scene_regenerates
  COMMAND make_default_scene --check ${CMAKE_SOURCE_DIR}/assets/default)
