# import kinema: the engine, the GPU skinner and documents from Python
# (pybind11 and numpy, both Debian packages of /usr/bin/python3).
#
# The package is laid out in the build tree as it is installed, so
# PYTHONPATH=build/python imports it without installing:
#   build/python/kinema/__init__.py, __init__.pyi, py.typed, _kinema.*.so
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's numpy and pybind11 belong to its own interpreter, not to one found first on PATH (pyenv).
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)
set(KINEMA_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for (tests run it)")

set(KINEMA_PYTHON_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/kinema)
file(GLOB KINEMA_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the engine libraries are not built for it) and no strip.
pybind11_add_module(kinema_python NO_EXTRAS ${KINEMA_PYTHON_SOURCES})
set_target_properties(kinema_python PROPERTIES OUTPUT_NAME _kinema LIBRARY_OUTPUT_DIRECTORY ${KINEMA_PYTHON_PACKAGE})
target_link_libraries(kinema_python PRIVATE kinema_engine kinema_document kinema_gpu kinema_playblast)

file(GLOB KINEMA_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinema/*)
set(package_copies)
foreach(file ${KINEMA_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${KINEMA_PYTHON_PACKAGE}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${KINEMA_PYTHON_PACKAGE}/${name} DEPENDS ${file} VERBATIM)
  list(APPEND package_copies ${KINEMA_PYTHON_PACKAGE}/${name})
endforeach()
add_custom_target(kinema_python_package ALL DEPENDS ${package_copies})
add_dependencies(kinema_python kinema_python_package kinema_assimp)

# Installed where the prefix's Python looks: Debian's python3 searches
# PREFIX/lib/python3.X/dist-packages for /usr/local, other Pythons site-packages.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
  OUTPUT_VARIABLE kinema_python_packages_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(KINEMA_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${kinema_python_packages_dir}"
  CACHE STRING "Where under the prefix cmake --install puts the kinema package")
install(TARGETS kinema_python LIBRARY DESTINATION ${KINEMA_PYTHON_INSTALL_DIR}/kinema)
# The modules (engine/kinema/offline/module.h), beside the extension that loads them.
install(TARGETS kinema_video_ffmpeg kinema_assimp LIBRARY DESTINATION ${KINEMA_PYTHON_INSTALL_DIR}/kinema)
install(FILES ${KINEMA_PYTHON_FILES} DESTINATION ${KINEMA_PYTHON_INSTALL_DIR}/kinema)
