#pragma once
// Crash-recovery files on disk: where they live, what they are called, and
// writing, reading and setting them aside. No threads and no policy here
// (recovery.h decides when; recovery_writer.h writes off the frame).
//
// A recovery file is a `.kinema` document (document_file.h, the same writer
// and reader) whose rig path is relative to the recovery folder, plus one
// member, "recovers": the absolute path of the document it recovers, or null
// for an untitled one (a rig opened and edited, never saved).
//
// recovery_folder   $XDG_STATE_HOME/kinema when XDG_STATE_HOME is an
//                   absolute path, else $HOME/.local/state/kinema (the XDG
//                   base directory rules; a relative XDG_STATE_HOME is
//                   ignored). Throws kinema::Error when neither is set.
// recovery_file     the file for a document in `folder`: named from the
//                   document's absolute path (untitled: its rig's), so two
//                   documents never share one and reopening finds it
// write_recovery    the whole document, atomically and durably: a temporary
//                   file in the folder, fsync, rename over the old one, fsync
//                   of the folder; on failure the old file is untouched
// read_recovery     the recovered document (path = what it recovers, empty
//                   for an untitled one); throws kinema::Error naming the
//                   file and the problem, with nothing loaded half-way
// newest_recovery   the most recently written recovery file in the folder,
//                   or "" when there is none
// move_aside        renames a damaged file to <file>.corrupt-<UTC time> and
//                   returns the new name
#include <string>

#include "kinema/document/document.h"

namespace kinema::editor {

std::string recovery_folder();

std::string recovery_file(const std::string& folder, const Document& doc);

// The file's text: the document and what it recovers.
std::string recovery_text(const Document& doc, const std::string& file);

void write_recovery(const std::string& file, const Document& doc);

Document read_recovery(const std::string& file);

std::string newest_recovery(const std::string& folder);

std::string move_aside(const std::string& file);

}  // namespace kinema::editor
