#include "editor/app/editor_app.h"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <filesystem>
#include <memory>
#include <optional>

#include "editor/viewport/camera.h"
#include "kinema/document/document_file.h"
#include "editor/panels/panels.h"
#include "editor/session/playblast.h"
#include "editor/recovery/recovery.h"
#include "editor/recovery/recovery_store.h"
#include "editor/script/script.h"
#include "editor/session/session.h"
#include "editor/script/state_dump.h"
#include "editor/app/swapchain.h"
#include "editor/app/texture_decoding.h"
#include "kinema/gpu/buffer.h"
#include "kinema/gpu/context.h"
#include "kinema/gpu/gpu_skinner.h"
#include "kinema/gpu/image_barrier.h"
#include "kinema/gpu/offscreen_target.h"
#include "kinema/gpu/scene_renderer.h"
#include "editor/viewport/onion_skin_pass.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A software driver (lavapipe) mallocs each swapchain image and depth buffer,
// megabytes each. glibc raises its mmap threshold to the size of every large
// block freed, so after the first resize those blocks come from the heap, and
// windows of changing sizes leave it fragmented: RSS grew about 1 MB a resize,
// without end (scripts/soak.sh; tests/editor/editor_resize_memory_test.cpp). A
// fixed threshold keeps blocks over 1 MiB mapped, given back when freed.
void keep_large_blocks_mapped() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

// GLFW's library lifetime and the window.
struct GlfwLibrary {
  GlfwLibrary() {
    glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "kinema: glfw error %d: %s\n", code, text); });
    if (!glfwInit()) throw Error("window", "", "GLFW could not start (is there a display? set DISPLAY or run under Xvfb)");
    if (!glfwVulkanSupported()) {
      glfwTerminate();
      throw Error("window", "", "GLFW finds no Vulkan loader");
    }
  }
  ~GlfwLibrary() { glfwTerminate(); }
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;
};

struct Window {
  GLFWwindow* window = nullptr;
  Window(int width, int height, const std::string& title) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window) throw Error("window", "", "the window could not be created");
  }
  ~Window() { glfwDestroyWindow(window); }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
};

// Dear ImGui's context and its GLFW and Vulkan backends, shut down in reverse.
struct ImGuiLayer {
  gpu::DescriptorPool pool;
  bool glfw = false, vulkan = false;
  ImGuiLayer(GLFWwindow* window, const gpu::Context& context, const Swapchain& swapchain) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsDark();
    glfw = ImGui_ImplGlfw_InitForVulkan(window, true);
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    info.maxSets = 16;
    info.poolSizeCount = 1;
    info.pPoolSizes = sizes;
    VkDescriptorPool raw;
    gpu::check(vkCreateDescriptorPool(context.device(), &info, nullptr, &raw), "vkCreateDescriptorPool");
    pool = gpu::DescriptorPool(raw, {context.device()});
    ImGui_ImplVulkan_InitInfo init{};
    init.Instance = context.instance();
    init.PhysicalDevice = context.physical_device();
    init.Device = context.device();
    init.QueueFamily = context.queue_family();
    init.Queue = context.queue();
    init.DescriptorPool = pool.get();
    init.Subpass = 0;
    init.MinImageCount = swapchain.min_image_count();
    init.ImageCount = std::max(swapchain.image_count(), swapchain.min_image_count());
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    init.CheckVkResultFn = [](VkResult r) {
      if (r != VK_SUCCESS) std::fprintf(stderr, "kinema: imgui vulkan call failed (%d)\n", static_cast<int>(r));
    };
    vulkan = ImGui_ImplVulkan_Init(&init, swapchain.render_pass());
    context.submit_and_wait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
  ~ImGuiLayer() {
    if (vulkan) ImGui_ImplVulkan_Shutdown();
    if (glfw) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;
};

std::string window_title(const Session& s) {
  const std::string name = std::filesystem::path(s.doc.path.empty() ? s.doc.rig->path : s.doc.path).filename().string();
  return "Kinema - " + name + (s.history.dirty() ? " *" : "");
}

void write_dump(const std::string& path, const Session& s, const UiState& ui, const DumpExtras& extras) {
  try {
    write_file_atomically(path, state_dump(s, ui, extras));
  } catch (const Error& e) {
    std::fprintf(stderr, "kinema: error: %s\n", e.what());
  }
}

// Copies a presented-layout swapchain image into a host buffer (recorded
// after the render pass), then back to presentable.
void record_image_copy(VkCommandBuffer cmd, VkImage image, VkExtent2D extent, VkBuffer buffer) {
  gpu::record_image_barrier(cmd, image, 1, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                            VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
  gpu::record_image_barrier(cmd, image, 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                            VK_ACCESS_TRANSFER_READ_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
}

void save_screenshot(const std::string& path, const gpu::Buffer& buffer, VkExtent2D extent, VkFormat format) {
  gpu::Image image;
  image.width = extent.width;
  image.height = extent.height;
  image.rgba.resize(std::size_t(extent.width) * extent.height * 4);
  buffer.download(image.rgba.data(), image.rgba.size());
  if (format == VK_FORMAT_B8G8R8A8_UNORM || format == VK_FORMAT_B8G8R8A8_SRGB)
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) std::swap(image.rgba[i], image.rgba[i + 2]);
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  gpu::write_png(path, image);
}

struct FrameSync {
  gpu::CommandBuffer cmd;
  gpu::Fence in_flight;
  Semaphore image_available;
};

gpu::Fence make_fence(VkDevice device) {
  VkFenceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence fence;
  gpu::check(vkCreateFence(device, &info, nullptr, &fence), "vkCreateFence");
  return gpu::Fence(fence, {device});
}

// The editor proper: everything that lives as long as the window.
class EditorApp {
 public:
  EditorApp(Session& session, UiState& ui, const EditorOptions& options, ScriptRunner script, Recovery* recovery)
      : session_(session), ui_(ui), options_(options), recovery_(recovery),
        window_(options.width, options.height, window_title(session)),
        context_(context_options(window_.window)),
        swapchain_(context_, window_.window, options.low_latency),
        sync_{context_.allocate_command_buffer(), make_fence(context_.device()), make_semaphore(context_.device())},
        skinner_(context_),
        renderer_(context_, swapchain_.render_pass(), 0),
        onion_(context_),
        imgui_(window_.window, context_, swapchain_) {
    glfwSetWindowUserPointer(window_.window, &ui_);
    glfwSetDropCallback(window_.window, [](GLFWwindow* w, int count, const char** paths) {
      auto* ui = static_cast<UiState*>(glfwGetWindowUserPointer(w));
      for (int i = 0; i < count; ++i) ui->dropped.emplace_back(paths[i]);
    });
    ui_.device_name = context_.device_name();
    upload_mesh();
    script_ = std::move(script);
  }

  int validation_messages() const { return context_.validation_messages(); }
  std::shared_ptr<const std::atomic<int>> validation_counter() const { return context_.validation_counter(); }
  long frames() const { return frames_; }
  bool script_done() const { return script_.done(); }
  const ViewRect& rect() const { return rect_; }
  float width() const { return static_cast<float>(swapchain_.extent().width); }
  float height() const { return static_cast<float>(swapchain_.extent().height); }

  void run() {
    auto last = Clock::now();
    double smoothed_ms = 16.0;
    while (!quit_) {
      glfwPollEvents();
      if (glfwWindowShouldClose(window_.window)) {
        glfwSetWindowShouldClose(window_.window, GLFW_FALSE);
        ui_.quit_prompt = true;
      }
      if (!swapchain_.valid() || resized_) {
        resized_ = false;
        if (!swapchain_.recreate()) {  // minimised: wait for the window to come back
          glfwWaitEventsTimeout(0.1);
          continue;
        }
        ImGui_ImplVulkan_SetMinImageCount(swapchain_.min_image_count());
      }
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      smoothed_ms = 0.9 * smoothed_ms + 0.1 * dt * 1000.0;
      session_.timings.frame_ms = smoothed_ms;
      session_.timings.fps = 1000.0 / std::max(smoothed_ms, 1e-3);
      frame(dt);
      ++frames_;
      if (options_.dump_every > 0 && frames_ % options_.dump_every == 0 && !options_.dump_state.empty())
        write_dump(options_.dump_state, session_, ui_, {frames_, context_.validation_messages(), width(), height(), rect_, script_.done()});
      if (options_.quit_after_frames >= 0 && frames_ >= options_.quit_after_frames && !textures_) quit_ = true;
      if (ui_.quit_confirmed) quit_ = true;
    }
    vkDeviceWaitIdle(context_.device());
    if (!captured_for_.empty()) save_screenshot(captured_for_, *screenshot_buffer_, screenshot_extent_, swapchain_.colour_format());
    if (!options_.screenshot.empty()) {
      if (!captured_any_) throw Error(options_.screenshot, "", "the swapchain images cannot be read back on this device");
      save_screenshot(options_.screenshot, *screenshot_buffer_, screenshot_extent_, swapchain_.colour_format());
    }
  }

 private:
  static gpu::ContextOptions context_options(GLFWwindow* window) {
    gpu::ContextOptions o;
    std::uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    for (std::uint32_t i = 0; i < count; ++i) o.instance_extensions.emplace_back(names[i]);
    o.create_surface = [window](VkInstance instance) {
      VkSurfaceKHR surface = VK_NULL_HANDLE;
      if (glfwCreateWindowSurface(instance, window, nullptr, &surface) != VK_SUCCESS) return VkSurfaceKHR(VK_NULL_HANDLE);
      return surface;
    };
    return o;
  }

  void upload_mesh() {
    const Model& rig = *session_.doc.rig;
    mesh_rig_ = session_.doc.rig;
    uploaded_weights_ = nullptr;  // the rig's own skin
    textures_.reset();  // a previous document's
    ui_.textures_from_frame = frames_ + 1;  // none to wait for, unless they decode below
    ui_.vertices = static_cast<std::size_t>(rig.V.rows());
    has_mesh_ = rig.V.rows() > 0 && rig.skin.vertex_count() == static_cast<std::size_t>(rig.V.rows());
    vkDeviceWaitIdle(context_.device());
    onion_.set_mesh(has_mesh_ ? session_.doc.rig : nullptr);
    if (!has_mesh_) return;
    skinner_.upload(rig.skin, rig.V, rig.N, rig.skeleton.size());
    if (!rig.morphs.empty()) skinner_.upload_morphs(rig.morphs);
    renderer_.set_mesh(skinner_, rig.F, rig.skin);
    // Drawn with the materials' colours until the textures have decoded.
    std::vector<Material> untextured = rig.materials;
    for (Material& m : untextured) m.base_colour_texture = -1;
    renderer_.set_materials(rig.UV, rig.face_material, untextured, {});
    if (!rig.textures.empty()) {
      textures_ = std::make_unique<TextureDecoding>(mesh_rig_);
      ui_.textures_from_frame = -1;
    }
    if (!rig.V.rows()) return;
    box_min_ = rig.V.colwise().minCoeff().transpose().cast<float>();
    box_max_ = rig.V.colwise().maxCoeff().transpose().cast<float>();
  }

  // A document whose weights are painted skins with them (Session::skin):
  // uploaded whenever they change, a stroke's every frame included.
  void upload_skin() {
    uploaded_weights_ = session_.doc.state.weights;
    const Model& rig = *mesh_rig_;
    const CompactSkin& skin = session_.skin();
    vkDeviceWaitIdle(context_.device());
    skinner_.upload(skin, rig.V, rig.N, session_.skin_bones());
    if (!rig.morphs.empty()) skinner_.upload_morphs(rig.morphs);
    renderer_.set_mesh(skinner_, rig.F, skin);
    onion_.set_skin(skin, session_.skin_bones());  // the ghosts pose with the painted weights too
    std::vector<Material> materials = rig.materials;
    if (textures_)  // still decoding: drawn in their colours until upload_textures
      for (Material& m : materials) m.base_colour_texture = -1;
    renderer_.set_materials(rig.UV, rig.face_material, materials, textures_ ? std::vector<Texture>{} : rig.textures);
  }

  // The decoded textures replace the colours they were drawn with; an image
  // that did not decode is a message, and its faces keep their colour.
  void upload_textures() {
    for (const std::string& e : textures_->take_errors()) session_.report(e);
    vkDeviceWaitIdle(context_.device());
    renderer_.set_materials(mesh_rig_->UV, mesh_rig_->face_material, mesh_rig_->materials, textures_->textures());
    ui_.textures_from_frame = frames_ + 1;
    textures_.reset();
  }

  // The recovery file and any offer, for the prompt and the state dump.
  void show_recovery() {
    if (!recovery_) return;
    const std::string offer = recovery_->offering() ? recovery_->offered_file() : "";
    if (offer != ui_.recovery_offer) ui_.recovery_summary = recovery_->offer_summary();
    ui_.recovery_offer = offer;
    ui_.recovery_file = recovery_->file();
  }

  // The prompt's answer, then this frame's recovery write or removal (a
  // snapshot handed to the writer thread at most once a second).
  void keep_recovery() {
    if (!recovery_) return;
    if (ui_.recovery_answer == RecoveryAnswer::Recover) recovery_->recover(session_);
    if (ui_.recovery_answer == RecoveryAnswer::Discard) recovery_->discard();
    ui_.recovery_answer = RecoveryAnswer::None;
    recovery_->frame(session_, std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
  }

  void frame(double dt) {
    // Events and panels: gestures become commands.
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const float w = width(), h = height();
    script_.frame(session_, {[this](const std::string& path) { screenshot_path_ = path; }, [this] { quit_ = true; },
                             [this, w, h](const std::string& path) { playblast(session_, context_, view_rect(w, h), path); },
                             [this] { return textures_ != nullptr; }});
    show_recovery();
    draw_panels(session_, ui_, w, h);
    keep_recovery();
    rect_ = view_rect(w, h);
    if (!ui_.playblast_path.empty()) {
      playblast(session_, context_, rect_, ui_.playblast_path);
      ui_.playblast_path.clear();
    }
    ImGui::Render();
    if (session_.doc.rig != mesh_rig_) upload_mesh();  // a document was opened
    if (textures_ && textures_->finished()) upload_textures();
    if (has_mesh_ && session_.doc.state.weights != uploaded_weights_) upload_skin();
    glfwSetWindowTitle(window_.window, window_title(session_).c_str());

    FrameTimings& t = session_.timings;
    auto start = Clock::now();
    session_.animate(dt);
    t.animation_ms = ms_since(start);
    start = Clock::now();
    session_.solve_ik();
    t.ik_ms = ms_since(start);
    start = Clock::now();
    session_.forward();
    t.fk_ms = ms_since(start);

    // The previous frame must be done before its palette and overlays are rewritten.
    VkDevice device = context_.device();
    VkFence fence = sync_.in_flight.get();
    vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX);
    if (!captured_for_.empty()) {  // a scripted screenshot recorded last frame
      save_screenshot(captured_for_, *screenshot_buffer_, screenshot_extent_, swapchain_.colour_format());
      captured_for_.clear();
    }
    if (has_mesh_) t.gpu_skinning_ms = skinner_.last_dispatch_ms();
    t.ghost_skinning_ms = onion_.last_dispatch_ms();
    constexpr std::size_t kLogCap = 100000;
    if (session_.frame_log.size() < kLogCap) session_.frame_log.push_back(t);
    if (session_.dragged_target >= 0 && session_.drag_log.size() < kLogCap) session_.drag_log.push_back(t);

    start = Clock::now();
    if (has_mesh_) {
      skinner_.set_method(session_.doc.display.skinning);
      if (!mesh_rig_->morphs.empty()) skinner_.update_morph_weights(shown_morph_weights(session_.doc));
      pose_for_skin(session_.T, skinner_.bone_count(), skinned_pose_);
      skinner_.update_palette(skinned_pose_);
    }
    gpu::SceneView view;
    const Eigen::Matrix4f v = view_matrix(session_.doc.camera).cast<float>();
    const Eigen::Matrix4f p = projection_matrix(session_.doc.camera, rect_).cast<float>();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        view.camera.view[c][r] = v(r, c);
        view.camera.projection[c][r] = p(r, c);
      }
    const Eigen::Vector3f eye = camera_eye(session_.doc.camera).cast<float>();
    view.camera.eye = glm::vec3(eye.x(), eye.y(), eye.z());
    const Eigen::Vector3f target = session_.doc.camera.target.cast<float>();
    view.camera.target = glm::vec3(target.x(), target.y(), target.z());
    view.box_min = glm::vec3(box_min_.x(), box_min_.y(), box_min_.z());
    view.box_max = glm::vec3(box_max_.x(), box_max_.y(), box_max_.z());
    scene_overlays(session_, view);
    view.show_mesh = view.show_mesh && has_mesh_;
    onion_.prepare(session_, view);
    renderer_.prepare(0, view);
    t.upload_ms = ms_since(start);

    std::uint32_t image = 0;
    VkSemaphore acquired = sync_.image_available.get();
    VkResult result = vkAcquireNextImageKHR(device, swapchain_.get(), UINT64_MAX, acquired, VK_NULL_HANDLE, &image);
    if (result == VK_ERROR_OUT_OF_DATE_KHR) {
      resized_ = true;
      return;
    }
    if (result != VK_SUCCESS && result != VK_SUBOPTIMAL_KHR) gpu::check(result, "vkAcquireNextImageKHR");
    vkResetFences(device, 1, &fence);

    VkCommandBuffer cmd = sync_.cmd.get();
    vkResetCommandBuffer(cmd, 0);
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    gpu::check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    if (has_mesh_) skinner_.record_dispatch(cmd);  // ends with the compute -> vertex barrier
    onion_.record(cmd);
    VkClearValue clears[2]{};
    clears[0].color = {{0.13f, 0.14f, 0.16f, 1.0f}};
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo pass{};
    pass.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    pass.renderPass = swapchain_.render_pass();
    pass.framebuffer = swapchain_.framebuffer(image);
    pass.renderArea.extent = swapchain_.extent();
    pass.clearValueCount = 2;
    pass.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &pass, VK_SUBPASS_CONTENTS_INLINE);
    renderer_.record(cmd, 0, swapchain_.extent());
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
    // Scripted screenshots, and every frame when one is wanted at exit (the last one is kept).
    if ((!screenshot_path_.empty() || !options_.screenshot.empty()) && swapchain_.readable()) {
      const VkDeviceSize bytes = VkDeviceSize(swapchain_.extent().width) * swapchain_.extent().height * 4;
      if (!screenshot_buffer_ || screenshot_buffer_->size() != bytes)
        screenshot_buffer_.emplace(context_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::Placement::HostVisible);
      record_image_copy(cmd, swapchain_.image(image), swapchain_.extent(), screenshot_buffer_->get());
      screenshot_extent_ = swapchain_.extent();
      captured_for_ = screenshot_path_;
      screenshot_path_.clear();
      captured_any_ = true;
    }
    gpu::check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSemaphore finished = swapchain_.render_finished(image);
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &acquired;
    submit.pWaitDstStageMask = &wait_stage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &finished;
    gpu::check(vkQueueSubmit(context_.queue(), 1, &submit, fence), "vkQueueSubmit");

    VkPresentInfoKHR present{};
    present.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &finished;
    present.swapchainCount = 1;
    VkSwapchainKHR swapchain = swapchain_.get();
    present.pSwapchains = &swapchain;
    present.pImageIndices = &image;
    result = vkQueuePresentKHR(context_.queue(), &present);
    if (result == VK_ERROR_OUT_OF_DATE_KHR || result == VK_SUBOPTIMAL_KHR) {
      resized_ = true;
    } else if (result != VK_SUCCESS) {
      gpu::check(result, "vkQueuePresentKHR");
    }
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_.window, &fw, &fh);
    if (static_cast<std::uint32_t>(fw) != swapchain_.extent().width || static_cast<std::uint32_t>(fh) != swapchain_.extent().height)
      resized_ = true;
  }

  Session& session_;
  UiState& ui_;
  const EditorOptions& options_;
  Recovery* recovery_;  // null when there is no folder for recovery files
  Window window_;
  gpu::Context context_;
  Swapchain swapchain_;
  FrameSync sync_;
  gpu::GpuSkinner skinner_;
  gpu::SceneRenderer renderer_;
  OnionSkinPass onion_;
  ImGuiLayer imgui_;
  std::optional<gpu::Buffer> screenshot_buffer_;
  VkExtent2D screenshot_extent_{0, 0};
  std::string screenshot_path_;  // asked for by the script, captured this frame
  std::string captured_for_;     // the scripted path the last capture belongs to
  bool captured_any_ = false;
  ScriptRunner script_;
  std::shared_ptr<const Model> mesh_rig_;
  Transforms skinned_pose_;  // the shown pose as the skin reads it (pose_for_skin)
  std::shared_ptr<const PaintedWeights> uploaded_weights_;  // the weights the GPU skins with; null: the rig's
  std::unique_ptr<TextureDecoding> textures_;  // while mesh_rig_'s textures decode
  bool has_mesh_ = false;
  Eigen::Vector3f box_min_ = Eigen::Vector3f::Constant(-1), box_max_ = Eigen::Vector3f::Constant(1);
  ViewRect rect_;
  bool resized_ = false, quit_ = false;
  long frames_ = 0;
};

}  // namespace

int run_editor(const EditorOptions& options) {
  keep_large_blocks_mapped();
  Session session(open_document(options.file));
  ScriptRunner script;  // checked whole before any window opens
  if (!options.script.empty())
    script = ScriptRunner(parse_script(read_file(options.script, 16 << 20), options.script), options.script);
  std::optional<Recovery> recovery;
  try {
    recovery.emplace(recovery_folder());
  } catch (const Error& e) {
    if (options.recovery != RecoveryChoice::Ask) throw;
    session.report(std::string(e.what()) + " (crash recovery is off)");
  }
  if (recovery) {
    const bool found = recovery->look_for_offer(session, options.any_recovery);
    if (options.recovery == RecoveryChoice::Recover) {
      if (!found)
        throw Error(options.any_recovery ? recovery_folder() : recovery->file(), "",
                    "no recovery file to recover (--recover), so the editor has nothing to restore");
      recovery->recover(session);
    }
    if (options.recovery == RecoveryChoice::Discard) recovery->discard();
  }
  UiState ui;
  GlfwLibrary glfw;
  std::shared_ptr<const std::atomic<int>> counter;
  DumpExtras extras;
  {
    EditorApp app(session, ui, options, std::move(script), recovery ? &*recovery : nullptr);
    counter = app.validation_counter();
    app.run();
    if (recovery) recovery->close();  // a clean quit: nothing to recover
    extras = {app.frames(), 0, app.width(), app.height(), app.rect(), app.script_done()};
  }
  // Counted after every Vulkan object is gone, so teardown messages count too.
  extras.validation_messages = *counter;
  if (!options.dump_state.empty()) write_dump(options.dump_state, session, ui, extras);
  for (const std::string& m : session.messages) std::fprintf(stderr, "kinema: %s\n", m.c_str());
  return extras.validation_messages == 0 ? 0 : 3;
}

}  // namespace kinema::editor
