#pragma once
// Kinema's parts that pull in large libraries are modules, loaded on first
// use: Assimp (libkinema_assimp.so) and FFmpeg (libkinema_video_ffmpeg.so)
// took most of every command's start, and most commands use neither.
//
// Inputs:
//   module    the module's file name
//   function  the name of the function it exports (extern "C")
//   file      what is being read or written, for the error
// Output: the function's address. The module is looked for beside the
// binary that holds this code (an installed Python package), then beside
// the executable, in the lib/kinema folder of each one's prefix (an
// installed kinema), in the configured install prefix's, and in the build
// tree; loaded once, never unloaded.
// Throws kinema::Error(file, "", "cannot load ...") when none loads.
#include <string>

namespace kinema {

void* module_function(const std::string& module, const std::string& function, const std::string& file);

}  // namespace kinema
