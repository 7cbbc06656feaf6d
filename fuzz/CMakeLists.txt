# One fuzz target per reader (docs/fuzzing.md). With KINEMA_FUZZ (clang) each
# becomes a libFuzzer program fuzz_<name>; in every other build, when tests are
# on, each becomes fuzz_<name>_replay, which CTest runs on the inputs kept in
# tests/data/fuzz/<name>/ (so that a fixed finding stays fixed) and on the
# hand-made seeds in fuzz/seeds/<name>/.
set(KINEMA_FUZZ_TARGETS ply dmat course_json gltf assimp kinema_document script arguments bind)

add_library(kinema_fuzz_support STATIC fuzz_support.cpp)
target_compile_definitions(kinema_fuzz_support PUBLIC KINEMA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The script grammar and the argument parser are built from their own sources,
# without the engine, as they need nothing else (the editor and CLI libraries
# would pull in the GPU and the window).
function(kinema_fuzz_target_inputs name sources libraries)
  if(name STREQUAL "script")
    set(${sources} ${CMAKE_SOURCE_DIR}/editor/script/script_parse.cpp ${CMAKE_SOURCE_DIR}/engine/kinema/runtime/error.cpp PARENT_SCOPE)
    set(${libraries} "" PARENT_SCOPE)
  elseif(name STREQUAL "arguments")
    set(${sources} ${CMAKE_SOURCE_DIR}/cli/arguments.cpp PARENT_SCOPE)
    set(${libraries} "" PARENT_SCOPE)
  else()
    set(${sources} "" PARENT_SCOPE)
    set(${libraries} kinema_fuzz_support kinema_engine kinema_document PARENT_SCOPE)
  endif()
endfunction()

foreach(name ${KINEMA_FUZZ_TARGETS})
  kinema_fuzz_target_inputs(${name} extra libraries)
  if(KINEMA_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${name}.cpp ${extra})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} ${name}.cpp replay_main.cpp ${extra})
    add_test(NAME fuzz_replay_${name}
      COMMAND ${target} ${CMAKE_SOURCE_DIR}/fuzz/seeds/${name} ${CMAKE_SOURCE_DIR}/tests/data/fuzz/${name})
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/engine ${CMAKE_SOURCE_DIR}/cli)
  target_link_libraries(${target} PRIVATE ${libraries})
  if(name STREQUAL "assimp")
    add_dependencies(${target} kinema_assimp)  # the module its importer child loads
  endif()
endforeach()
