#include "kinema/gpu/model_renderer.h"

#include <limits>

#include "kinema/runtime/transformed_tips.h"

namespace kinema::gpu {

ModelRenderer::ModelRenderer(const Context& context, const Model& model, std::uint32_t width, std::uint32_t height)
    : context_(context), model_(model), skinner_(context), target_(context, width, height),
      scene_(context, target_.render_pass(), 0) {
  skinner_.upload_model(model);
  scene_.set_mesh(skinner_, model.F, model.skin);
  scene_.set_materials(model.UV, model.face_material, model.materials, model.textures);
}

Box ModelRenderer::skinned_box(const Skeleton& posed, const Transforms& T, SkinningMethod method) {
  skinner_.set_method(method);
  skinner_.skin(T);
  std::vector<float> positions, normals;
  skinner_.read_back(positions, normals);
  Box box{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(std::numeric_limits<float>::lowest())};
  for (std::size_t j = 0; j < positions.size(); j += 3) {
    const glm::vec3 p(positions[j], positions[j + 1], positions[j + 2]);
    box.extend({p, p});
  }
  Eigen::VectorXi all(posed.size());
  for (Eigen::Index i = 0; i < all.size(); ++i) all(i) = int(i);
  const Eigen::VectorXd tips = transformed_tips(posed, T, all);
  for (Eigen::Index i = 0; i < all.size(); ++i) {
    const Eigen::Vector3d tail = (T[i] * posed[i].rest_T).translation();
    const glm::vec3 p(float(tips(3 * i)), float(tips(3 * i + 1)), float(tips(3 * i + 2)));
    const glm::vec3 q(float(tail.x()), float(tail.y()), float(tail.z()));
    box.extend({p, p});
    box.extend({q, q});
  }
  return box;
}

Camera ModelRenderer::camera(const RenderOptions& options) const {
  const VkExtent2D extent = target_.extent();
  return frame_bounding_box(options.framed.min, options.framed.max, options.orbit,
                            float(extent.width) / float(extent.height));
}

Image ModelRenderer::render(const Skeleton& posed, const Transforms& T, const RenderOptions& options) {
  SceneView view;
  view.camera = camera(options);
  view.show_mesh = options.show_mesh;
  view.show_bones = options.show_bones;
  view.show_grid = options.show_grid;
  view.weight_colours = options.weight_colours;
  view.materials = options.materials;
  view.wireframe = options.wireframe;
  view.selected_bone = options.selected_bone;
  view.skeleton = &posed;
  view.T = &T;
  view.box_min = options.framed.min;
  view.box_max = options.framed.max;
  skinner_.set_method(options.method);
  skinner_.update_palette(T);
  scene_.prepare(0, view);
  context_.submit_and_wait([&](VkCommandBuffer cmd) {
    skinner_.record_dispatch(cmd);
    target_.begin(cmd, options.background);
    scene_.record(cmd, 0, target_.extent());
    target_.end(cmd);
  });
  return target_.read_back();
}

}  // namespace kinema::gpu
