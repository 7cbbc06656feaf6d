#pragma once
// The Kinema document file (.kinema, JSON): a reference to the rig, relative
// to the document's folder, and everything the user edited on it: pose angles,
// joint limits, keys with their interpolation, clip length, IK targets, camera,
// display and playback settings. Doubles are written in their shortest
// round-trip form, so saving and reopening gives back the same bits; an
// infinite limit is written as null.
//
// save_document   writes the file whole or not at all (write_file_atomically);
//                 on failure the document and the old file are untouched
// open_document   reads a .kinema file and loads the rig it names; a rig file
//                 (.json course rig, .gltf, .glb) opens as a fresh document
// Both throw kinema::Error naming the file and the problem.
#include <string>

#include "editor/document.h"

namespace kinema::editor {

// The file's text for a document saved at `path`.
std::string document_to_json(const Document& doc, const std::string& path);

// Fills doc (whose rig is already loaded) from a document's text. Every field
// is checked against the rig before anything is changed.
void document_from_json(const std::string& text, const std::string& path, Document& doc);

void save_document(Document& doc, const std::string& path);

Document open_document(const std::string& path);

}  // namespace kinema::editor
