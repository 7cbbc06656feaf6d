# Video files through Debian's FFmpeg libraries: the encoder (kinema_video, no
# GPU) and the playblast that renders a clip's frames into it (kinema_playblast,
# shared by `kinema render` and the editor). Apart from the engine, which stays
# free of FFmpeg.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libswscale libavutil)
add_library(kinema_video STATIC kinema/video/video_writer.cpp kinema/video/gif_palette.cpp)
target_include_directories(kinema_video PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinema_video PUBLIC kinema_engine PRIVATE PkgConfig::FFMPEG)
add_library(kinema_playblast STATIC kinema/video/playblast.cpp kinema/video/progress_bar.cpp)
target_link_libraries(kinema_playblast PUBLIC kinema_video kinema_gpu)
