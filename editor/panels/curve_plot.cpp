#include "editor/panels/curve_plot.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinema::editor {

namespace {

// Scales [a0, a1] about `at`, keeping the span where doubles stay meaningful.
void zoom_axis(double& a0, double& a1, double at, double factor) {
  const double span = (a1 - a0) * factor;
  if (span < 1e-4 || span > 1e6) return;
  a0 = at + (a0 - at) * factor;
  a1 = at + (a1 - at) * factor;
}

// A grid step of 1, 2 or 5 × 10^k that leaves at least min_px pixels between lines.
double grid_step(double span, float pixels, float min_px) {
  double step = std::pow(10.0, std::floor(std::log10(span * min_px / std::max(pixels, 1.0f))));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * step * pixels / span >= min_px) return m * step;
  return 10 * step;
}

}  // namespace

float CurvePlot::x_of(double t) const {
  return static_cast<float>(cv.plot.x0 + (t - cv.t0) / (cv.t1 - cv.t0) * (cv.plot.x1 - cv.plot.x0));
}
float CurvePlot::y_of(double v) const {
  return static_cast<float>(cv.plot.y1 - (v - cv.v0) / (cv.v1 - cv.v0) * (cv.plot.y1 - cv.plot.y0));
}
double CurvePlot::t_of(float x) const { return cv.t0 + (x - cv.plot.x0) / (cv.plot.x1 - cv.plot.x0) * (cv.t1 - cv.t0); }
double CurvePlot::v_of(float y) const { return cv.v0 + (cv.plot.y1 - y) / (cv.plot.y1 - cv.plot.y0) * (cv.v1 - cv.v0); }

void fit_curve_axes(CurveViewState& cv, double lo, double hi, double length) {
  if (hi - lo < 1e-6) {
    lo -= 1;
    hi += 1;
  }
  const double pad = 0.1 * (hi - lo);
  cv.v0 = lo - pad;
  cv.v1 = hi + pad;
  cv.t0 = -0.03 * length;
  cv.t1 = length * 1.03;
}

void navigate_curve_plot(CurveViewState& cv, bool plot_hovered, const std::function<void()>& frame) {
  const ImGuiIO& io = ImGui::GetIO();
  const CurvePlot plot{cv};
  if (cv.hovered && !typing() && ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) frame();
  if (plot_hovered && io.MouseWheel != 0) {
    const double factor = std::pow(0.8, io.MouseWheel);
    if (io.KeyCtrl)
      zoom_axis(cv.v0, cv.v1, plot.v_of(io.MousePos.y), factor);
    else
      zoom_axis(cv.t0, cv.t1, plot.t_of(io.MousePos.x), factor);
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
    const double dt = io.MouseDelta.x * (cv.t1 - cv.t0) / (cv.plot.x1 - cv.plot.x0);
    const double dv = io.MouseDelta.y * (cv.v1 - cv.v0) / (cv.plot.y1 - cv.plot.y0);
    cv.t0 -= dt;
    cv.t1 -= dt;
    cv.v0 += dv;
    cv.v1 += dv;
  }
}

void draw_curve_grid(ImDrawList* draw, const CurveViewState& cv, double length) {
  const CurvePlot plot{cv};
  const ImVec2 p0(cv.plot.x0, cv.plot.y0), p1(cv.plot.x1, cv.plot.y1);
  draw->AddRectFilled(p0, p1, IM_COL32(28, 28, 32, 255));
  draw->AddRectFilled(p0, ImVec2(plot.x_of(0), p1.y), IM_COL32(18, 18, 20, 255));       // before the clip
  draw->AddRectFilled(ImVec2(plot.x_of(length), p0.y), p1, IM_COL32(18, 18, 20, 255));  // after it
  char text[48];
  const double tstep = grid_step(cv.t1 - cv.t0, p1.x - p0.x, 60);
  for (double t = std::ceil(cv.t0 / tstep) * tstep; t <= cv.t1; t += tstep) {
    draw->AddLine(ImVec2(plot.x_of(t), p0.y), ImVec2(plot.x_of(t), p1.y), IM_COL32(50, 50, 56, 255));
    std::snprintf(text, sizeof text, "%.3g", std::abs(t) < 1e-9 ? 0.0 : t);
    draw->AddText(ImVec2(plot.x_of(t) + 2, p1.y - 14), IM_COL32(120, 120, 120, 255), text);
  }
  const double vstep = grid_step(cv.v1 - cv.v0, p1.y - p0.y, 30);
  for (double v = std::ceil(cv.v0 / vstep) * vstep; v <= cv.v1; v += vstep) {
    draw->AddLine(ImVec2(p0.x, plot.y_of(v)), ImVec2(p1.x, plot.y_of(v)), IM_COL32(50, 50, 56, 255));
    std::snprintf(text, sizeof text, "%.4g", std::abs(v) < 1e-9 ? 0.0 : v);
    draw->AddText(ImVec2(p0.x + 2, plot.y_of(v) - 13), IM_COL32(120, 120, 120, 255), text);
  }
}

void curve_drag_delta(const CurveViewState& cv, ImVec2 mouse, double first, double last, double clip_length,
                      double& dt, double& dv) {
  dt = (mouse.x - cv.press_x) * (cv.t1 - cv.t0) / (cv.plot.x1 - cv.plot.x0);
  // Moved sideways, the grabbed key lands on a frame; a click or an upright
  // drag leaves the time alone, also of a key between frames (a file's).
  if (mouse.x != cv.press_x && !ImGui::GetIO().KeyCtrl) dt = snap(cv.grab_time + dt) - cv.grab_time;
  dt = std::clamp(dt, -first, clip_length - last);
  dv = (cv.press_y - mouse.y) * (cv.v1 - cv.v0) / (cv.plot.y1 - cv.plot.y0);
}

void curve_box(const CurveViewState& cv, ImVec2 mouse, ImVec2& lo, ImVec2& hi) {
  lo = ImVec2(std::min(cv.press_x, mouse.x), std::min(cv.press_y, mouse.y));
  hi = ImVec2(std::max(cv.press_x, mouse.x), std::max(cv.press_y, mouse.y));
}

}  // namespace kinema::editor
