#pragma once
// The Kinema document file (.kinema, JSON): a reference to the rig, relative
// to the document's folder, and everything the user edited on it: pose angles,
// joint limits, morph weights with their overrides, the named clips (length,
// the rig's clip each edits, keys and morph keys with their interpolation,
// joint offset keys (root motion), where a retargeted clip came from, its
// preview range and named markers), the clip being
// edited, IK targets, painted skin weights (the rows that differ from the
// rig's), camera, display and playback settings (autokey among them). Version 2; members added to it later are optional on read (absent:
// the default: no preview range, no markers, no morph keys, no joint offsets, the rig's morph
// weights, autokey off). Version 1 files
// (one clip of keys) still open. Doubles are written in their shortest
// round-trip form, so saving and reopening gives back the same bits; an
// infinite limit is written as null.
//
// save_document   writes the file whole or not at all (write_file_atomically);
//                 on failure the document and the old file are untouched
// open_document   reads a .kinema file and loads the rig it names; a rig file
//                 (.json course rig, .gltf, .glb) opens as a fresh document
// Both throw kinema::Error naming the file and the problem.
#include <string>

#include "kinema/document/document.h"

namespace kinema {

// The file's text for a document saved at `path`.
std::string document_to_json(const Document& doc, const std::string& path);

// Fills doc (whose rig is already loaded) from a document's text. Every field
// is checked against the rig before anything is changed.
void document_from_json(const std::string& text, const std::string& path, Document& doc);

void save_document(Document& doc, const std::string& path);

// True for a .kinema path (any case).
bool is_document_path(const std::string& path);

Document open_document(const std::string& path);

}  // namespace kinema
