# Video files through Debian's FFmpeg libraries: the encoder (kinema_video, no
# GPU) and the playblast that renders a clip's frames into it (kinema_playblast,
# shared by `kinema render` and the editor). Apart from the engine, which stays
# free of FFmpeg.
#
# FFmpeg itself is linked only into the module libkinema_video_ffmpeg.so,
# which kinema_video loads on the first video (engine/kinema/offline/module.h): FFmpeg and its
# hundred-odd libraries took most of every command's start (issue 20, item 4).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale libavutil)
include(GNUInstallDirs)
add_library(kinema_video_common STATIC kinema/video/video_format.cpp kinema/video/gif_palette.cpp)
target_include_directories(kinema_video_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinema_video_common PUBLIC kinema_engine)
add_library(kinema_video_ffmpeg MODULE kinema/video/ffmpeg_video_encoder.cpp)
target_link_libraries(kinema_video_ffmpeg PRIVATE kinema_video_common PkgConfig::FFMPEG)
set_target_properties(kinema_video_ffmpeg PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/kinema)
add_library(kinema_video STATIC kinema/video/video_writer.cpp)
target_link_libraries(kinema_video PUBLIC kinema_video_common)
add_dependencies(kinema_video kinema_video_ffmpeg)
install(TARGETS kinema_video_ffmpeg LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/kinema)
add_library(kinema_playblast STATIC kinema/video/playblast.cpp kinema/video/progress_bar.cpp)
target_link_libraries(kinema_playblast PUBLIC kinema_video kinema_gpu)
