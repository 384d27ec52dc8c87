#include "widgets/image_view.h"

#include <algorithm>

namespace mt::widgets {

ImageView DrawImageView(const char* id, ImTextureID texture, int width, int height, ImageViewState* st, ImVec2 size) {
  ImageView v;
  ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = avail.x;
  if (size.y <= 0) size.y = avail.y;
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(id, size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                       ImGuiButtonFlags_MouseButtonMiddle);
  v.hovered = ImGui::IsItemHovered();
  v.view_min = p0;
  v.view_max = ImVec2(p0.x + size.x, p0.y + size.y);
  if (width <= 0 || height <= 0) return v;
  const float fit = std::min(size.x / width, size.y / height);
  ImGuiIO& io = ImGui::GetIO();
  // zoom about the mouse position
  if (v.hovered && io.MouseWheel != 0) {
    const float old_scale = fit * st->zoom;
    const ImVec2 c(p0.x + size.x / 2, p0.y + size.y / 2);
    const ImVec2 mouse_img((st->center.x * width) + (io.MousePos.x - c.x) / old_scale,
                           (st->center.y * height) + (io.MousePos.y - c.y) / old_scale);
    st->zoom = std::clamp(st->zoom * (io.MouseWheel > 0 ? 1.25f : 0.8f), 1.0f, 64.0f);
    const float new_scale = fit * st->zoom;
    st->center.x = (mouse_img.x - (io.MousePos.x - c.x) / new_scale) / width;
    st->center.y = (mouse_img.y - (io.MousePos.y - c.y) / new_scale) / height;
  }
  v.scale = fit * st->zoom;
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    st->center.x -= io.MouseDelta.x / (v.scale * width);
    st->center.y -= io.MouseDelta.y / (v.scale * height);
  }
  // keep the image on screen
  const float hx = size.x / (2 * v.scale * width), hy = size.y / (2 * v.scale * height);
  st->center.x = hx >= 0.5f ? 0.5f : std::clamp(st->center.x, hx, 1 - hx);
  st->center.y = hy >= 0.5f ? 0.5f : std::clamp(st->center.y, hy, 1 - hy);
  v.origin = ImVec2(p0.x + size.x / 2 - st->center.x * width * v.scale, p0.y + size.y / 2 - st->center.y * height * v.scale);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(v.view_min, v.view_max, true);
  dl->AddRectFilled(v.view_min, v.view_max, IM_COL32(20, 20, 24, 255));
  dl->AddImage(texture, v.origin, ImVec2(v.origin.x + width * v.scale, v.origin.y + height * v.scale));
  dl->PopClipRect();
  if (v.hovered) v.mouse_px = v.ToImage(io.MousePos);
  return v;
}

}  // namespace mt::widgets
