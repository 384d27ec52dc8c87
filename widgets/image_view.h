#pragma once
// An image with zoom (mouse wheel, about the cursor) and pan (right or middle
// drag), reporting the image pixel under the mouse and the mapping between
// image pixels and the screen so callers can draw overlays.
// Image pixel coordinates follow OpenCV: (0,0) is the centre of the top-left pixel.

#include <imgui.h>

namespace mt::widgets {

struct ImageViewState {
  float zoom = 1.0f;          // 1 = fit to the available size
  ImVec2 center{0.5f, 0.5f};  // image point (0..1 of width/height) at the view centre
};

struct ImageView {
  ImVec2 origin;      // screen position of the image's top-left corner (pixel edge)
  float scale = 1;    // screen pixels per image pixel
  ImVec2 view_min, view_max;  // the visible screen rectangle
  bool hovered = false;
  ImVec2 mouse_px{-1, -1};    // image pixel under the mouse (sub-pixel), when hovered

  ImVec2 ToScreen(ImVec2 px) const { return {origin.x + (px.x + 0.5f) * scale, origin.y + (px.y + 0.5f) * scale}; }
  ImVec2 ToImage(ImVec2 s) const { return {(s.x - origin.x) / scale - 0.5f, (s.y - origin.y) / scale - 0.5f}; }
};

// Draws the image into a child region of `size` (0 = all available).
ImageView DrawImageView(const char* id, ImTextureID texture, int width, int height, ImageViewState* state,
                        ImVec2 size = ImVec2(0, 0));

}  // namespace mt::widgets
