#pragma once
// A document seen as a model, so that every command and the glTF export work
// on what the user authored exactly as on a rig file.
//
// Inputs:
//   doc  a document
// Outputs:
//   returns  the rig with the document's bones (angles and limits), its
//            painted weights (the compact skin, and a course rig's W), its morph
//            weights as the sets' default weights, its clips
//            (engine_clip, in order), its IK targets, and as IK effectors the
//            bones of those targets (the rig's own when there are none); path
//            is the document's file, or the rig's while it is unsaved
#include "kinema/document/document.h"

namespace kinema {

Model document_model(const Document& doc);

}  // namespace kinema
