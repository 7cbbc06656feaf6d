#pragma once
// What the curve view's two kinds of curves share (curve_view.cpp draws a
// bone's angles, morph_curves.cpp a morph set's weights): the plot's mapping
// between pixels and (time, value), its navigation (the wheel zooms time,
// Ctrl+wheel the values, about the mouse; middle-drag pans; Home frames), its
// grid, and the axes fitted to what is shown.
#include <functional>

#include "editor/panels/panel_parts.h"

namespace kinema::editor {

constexpr int kCurveSamples = 200;  // line segments per curve across the plot
constexpr float kPickRadius = 6.0f; // pixels from a key's point that grab it

// Pixels and (time, value) of the plot as cv.plot and the axes give them.
struct CurvePlot {
  const CurveViewState& cv;
  float x_of(double t) const;
  float y_of(double v) const;
  double t_of(float x) const;
  double v_of(float y) const;
};

// Fits the axes to the clip's span and values in [lo, hi], with a margin.
void fit_curve_axes(CurveViewState& cv, double lo, double hi, double length);

// The navigation gestures over the plot's button (the last item drawn):
// `frame` refits the axes on Home.
void navigate_curve_plot(CurveViewState& cv, bool plot_hovered, const std::function<void()>& frame);

// Background (darker outside [0, length]) and grid lines with their labels.
void draw_curve_grid(ImDrawList* draw, const CurveViewState& cv, double length);

// How far a key drag has moved its keys: dt in seconds (0 until the mouse
// moves sideways, then the grabbed key snapped to a frame unless Ctrl is
// held, and kept so that the keys, which
// span [first, last] at the press, stay in [0, clip_length]) and dv in the
// values' units.
void curve_drag_delta(const CurveViewState& cv, ImVec2 mouse, double first, double last, double clip_length,
                      double& dt, double& dv);

// A box selection's corners, from where the press was to the mouse.
void curve_box(const CurveViewState& cv, ImVec2 mouse, ImVec2& lo, ImVec2& hi);

}  // namespace kinema::editor
