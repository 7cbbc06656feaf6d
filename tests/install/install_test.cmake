# ctest: installs the build tree into a fresh prefix, runs the installed
# kinema from another folder (info on the installed default scene; with a
# display, edit with no file, which must find that scene), then configures,
# builds and runs a consumer project against the installed Kinema package.
# Inputs: BUILD (the build tree), SOURCE (the source tree), FLAGS (compile and
# link flags the consumer needs to link the engine, e.g. sanitizers); with the
# Python module, PYTHON (its interpreter), PYTHON_DIR (where under the prefix
# it installs) and PRELOAD (ASan's runtime in a sanitizer build, or empty):
# `import kinema` from the prefix then poses the installed default scene.
set(work ${BUILD}/test-scratch/install)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work}/elsewhere)
set(prefix ${work}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${work}/elsewhere RESULT_VARIABLE status
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(file bin/kinema share/kinema/default/figure.json include/kinema/runtime/skin_job.h
        lib/cmake/Kinema/KinemaConfig.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()

set(scene ${prefix}/share/kinema/default/figure.json)
run("installed kinema info" ${prefix}/bin/kinema info --json ${scene})
string(JSON bones LENGTH "${out}" bones)

if(DEFINED ENV{DISPLAY} AND NOT "$ENV{DISPLAY}" STREQUAL "")
  # A state folder of its own: with no file the editor looks for recovery files there, never in the real home.
  run("installed kinema edit" ${CMAKE_COMMAND} -E env XDG_STATE_HOME=${work}/xdg-state
      ${prefix}/bin/kinema edit --quit-after-frames 3 --dump-state ${work}/state.json)
  file(READ ${work}/state.json state)
  string(JSON angles LENGTH "${state}" angles)
  if(NOT angles EQUAL bones)
    message(FATAL_ERROR "kinema edit with no file showed ${angles} bones, the default scene has ${bones}")
  endif()
else()
  message(STATUS "no DISPLAY: the installed editor was not started")
endif()

if(PYTHON)
  set(preload "")
  if(PRELOAD)
    set(preload LD_PRELOAD=${PRELOAD})
  endif()
  run("import kinema from the prefix" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${preload}
      ${PYTHON} -c "import kinema\nprint(kinema.__file__, kinema.load('${scene}').pose(time=1.0).shape)")
  if(NOT out MATCHES "^${prefix}/${PYTHON_DIR}/kinema/__init__.py \\([0-9]+, 3\\)")
    message(FATAL_ERROR "the installed Python module printed \"${out}\"")
  endif()
  message(STATUS "installed module: ${out}")
endif()

run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE}/tests/install/consumer -B ${work}/consumer
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}")
run("building the consumer" ${CMAKE_COMMAND} --build ${work}/consumer)
run("the consumer" ${work}/consumer/consumer ${scene})
if(NOT out MATCHES "^bones ${bones} tip ")
  message(FATAL_ERROR "the consumer printed \"${out}\"; the default scene has ${bones} bones")
endif()
message(STATUS "consumer: ${out}")
