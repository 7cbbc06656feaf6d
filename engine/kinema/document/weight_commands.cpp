// Weight painting commands (commands.h).
#include <string>

#include "kinema/document/commands.h"
#include "kinema/rigging/mirror_names.h"
#include "kinema/runtime/error.h"

namespace kinema {
namespace {

void reject(const std::string& problem) { throw Error("edit", "paint weights", problem); }

}  // namespace

std::shared_ptr<const PaintSurface> paint_surface(std::shared_ptr<const Model> rig) {
  auto surface = std::make_shared<PaintSurface>();
  surface->rig_weights = PaintedWeights::from_rig(rig);
  surface->neighbours = vertex_neighbours(rig->F, static_cast<int>(rig->V.rows()));
  surface->grid = std::make_shared<VertexGrid>(rig->V);
  surface->rig = std::move(rig);
  return surface;
}

Command paint_weights(std::shared_ptr<const PaintSurface> surface, const WeightStroke& stroke,
                      const std::string& merge_key) {
  Command command;
  command.label = "Paint weights";
  command.merge_key = merge_key;
  command.apply = [surface, stroke](DocumentState& state) {
    const Model& rig = *surface->rig;
    const int bones = static_cast<int>(state.skeleton.size());
    if (stroke.bone < 0 || stroke.bone >= bones) reject("no bone " + std::to_string(stroke.bone));
    // In a course rig, only a bone with a weight column skins anything.
    const bool dense = rig.W.rows() == rig.V.rows() && rig.W.cols() > 0;
    if (dense && state.skeleton[stroke.bone].weight_index < 0)
      reject("bone " + state.skeleton[stroke.bone].name + " has no weight column in " + rig.path + ", so it skins nothing");
    for (int bone : stroke.locked)
      if (bone < 0 || bone >= bones) reject("locked bone " + std::to_string(bone) + " is not a bone");
    std::shared_ptr<const PaintedWeights> table = state.weights ? state.weights : surface->rig_weights;
    bool changed = false;
    WeightBrushJob job;
    job.V = &rig.V;
    job.neighbours = &surface->neighbours;
    job.grid = surface->grid.get();
    job.bones = bones;
    job.radius = stroke.radius;
    job.strength = stroke.strength;
    job.value = stroke.value;
    job.mode = stroke.mode;
    job.falloff = stroke.falloff;
    std::vector<int> mirrored_locked;
    for (int bone : stroke.locked) mirrored_locked.push_back(mirrored_bone(state.skeleton, bone));
    const int other_side = mirrored_bone(state.skeleton, stroke.bone);
    if (stroke.mirror && dense && state.skeleton[other_side].weight_index < 0)
      reject("bone " + state.skeleton[other_side].name + ", the mirror of " + state.skeleton[stroke.bone].name +
             ", has no weight column in " + rig.path);
    auto dab = [&](const Eigen::Vector3d& centre, int bone, const std::vector<int>& locked) {
      job.centre = centre;
      job.bone = bone;
      job.locked = locked;
      job.row = [&table](int vertex) { return table->row(vertex); };
      try {
        job.Run();
      } catch (const Error& e) {
        reject(e.problem());
      }
      if (job.changed.empty()) return;
      table = table->with_rows(job.changed);
      changed = true;
    };
    for (const Eigen::Vector3d& centre : stroke.dabs) {
      dab(centre, stroke.bone, stroke.locked);
      const Eigen::Vector3d mirrored(-centre.x(), centre.y(), centre.z());
      if (stroke.mirror && (other_side != stroke.bone || mirrored != centre)) dab(mirrored, other_side, mirrored_locked);
    }
    if (changed) state.weights = std::move(table);
  };
  return command;
}

}  // namespace kinema
