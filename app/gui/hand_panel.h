#pragma once
// The hand tracker's panel: the colour image with depth, skin, contour,
// polygon and tip overlays (drag a box over the hand to calibrate skin), and
// the 3D hand model over the water surface (drag to orbit).

#include <imgui.h>

#include "app/gui/hand_state.h"

namespace mt::gui {

void DrawHandPanel(HandState& state, ImVec2 pos, ImVec2 size);

}  // namespace mt::gui
