# GLSL 450 shaders compiled to SPIR-V at build time and embedded in the binary
# as uint32 arrays (glslangValidator --vn). A shader that fails to compile
# fails the build. Consumers include "kinema/shaders/<file>_<stage>.h".
set(KINEMA_SHADER_SOURCES skin.comp scene_lit.vert scene_lit.frag scene_textured.vert scene_textured.frag
  scene_line.vert scene_line.frag)
set(KINEMA_SHADER_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
set(KINEMA_SHADER_HEADERS)
foreach(shader ${KINEMA_SHADER_SOURCES})
  string(REPLACE "." "_" symbol ${shader})
  set(header ${KINEMA_SHADER_INCLUDE_DIR}/kinema/shaders/${symbol}.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${KINEMA_SHADER_INCLUDE_DIR}/kinema/shaders
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.1 --vn kinema_shader_${symbol}
            -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    COMMENT "Compiling shader ${shader}"
    VERBATIM)
  list(APPEND KINEMA_SHADER_HEADERS ${header})
endforeach()
add_custom_target(kinema_shaders_spirv DEPENDS ${KINEMA_SHADER_HEADERS})
add_library(kinema_shaders INTERFACE)
target_include_directories(kinema_shaders INTERFACE ${KINEMA_SHADER_INCLUDE_DIR})
add_dependencies(kinema_shaders kinema_shaders_spirv)
