#include "engine/mirror/detector_options.h"

#include <stdexcept>

namespace mt::mirror {

namespace {
using O = DetectorOptions;
const DetectorOptionInfo kTable[] = {
    {"background_rate", "1/frame", "How fast the background adapts where nothing moves", &O::background_rate, 0.0, 0.5},
    {"background_diff_grey", "grey", "A pixel this far from the background is of interest", &O::background_diff_grey, 1, 128},
    {"frame_diff_grey", "grey", "Frame-to-frame change that marks motion", &O::frame_diff_grey, 1, 128},
    {"chroma_background", "0/1", "1: the red-green difference of a colour camera has a background of its own, learned like the grey one: a finger as bright as the wall behind it still differs in colour, a skin-coloured bezel that does not change does not", &O::chroma_background, 0, 1},
    {"background_diff_chroma", "levels", "... a pixel whose R - G is this far from that background is of interest", &O::background_diff_chroma, 1, 255},
    {"chroma_change_min", "levels", "... where R - G changed this much (at the pixel or a horizontal neighbour), its horizontal gradient makes the edge when stronger than the grey one", &O::chroma_change_min, 0, 255},
    {"skin_background_slow", "0/1", "1: where a pixel is of a finger's colour the background learns as slowly as where something is of interest, so a finger missed for a while is not learned into it", &O::skin_background_slow, 0, 1},
    {"keep_radius_px", "px", "Around last frame's tips the area stays of interest, so a still finger is not lost", &O::keep_radius_px, 0, 200},
    {"edge_min_grey_per_px", "grey/px", "Weakest horizontal gradient that makes a vertical edge", &O::edge_min_grey_per_px, 1, 255},
    {"min_edge_length_px", "px", "Shortest vertical edge kept", &O::min_edge_length_px, 4, 200},
    {"split_residual_px", "px", "A region whose line fit is off by more is split at its kink", &O::split_residual_px, 0.25, 20},
    {"split_strength_ratio", "ratio", "A region is split where its edge strength steps by this factor (finger above its dimmer reflection)", &O::split_strength_ratio, 1.05, 10},
    {"join_angle_deg", "deg", "Broken edges join when their directions differ by at most this", &O::join_angle_deg, 0, 45},
    {"join_distance_px", "px", "... and each end lies this close to the other's line", &O::join_distance_px, 0, 40},
    {"join_gap_px", "px", "... and their end points are at most this far apart", &O::join_gap_px, 0, 200},
    {"pair_angle_deg", "deg", "An edge and its reflection lean by opposite angles, equal within this", &O::pair_angle_deg, 0, 45},
    {"pair_dx_px", "px", "Nearest end points of an edge and its reflection lie this close across the mirror line", &O::pair_dx_px, 0, 80},
    {"max_hover_mm", "mm", "Highest fingertip above the glass that is tracked", &O::max_hover_mm, 1, 200},
    {"display_margin_mm", "mm", "A finger's foot on the glass may lie this far outside the display", &O::display_margin_mm, 0, 200},
    {"single_edge_windows", "0/1", "1: a paired edge without a partner a finger's width away is tried as a finger of typical width on either side of it", &O::single_edge_windows, 0, 1},
    {"unreflected_windows", "0/1", "1: two edges a finger's width apart, over the display, get a window even when their reflections were not found (dim glass)", &O::unreflected_windows, 0, 1},
    {"lone_edge_windows", "0/1", "1: an edge without reflection or partner whose lower end is over the display (a finger at the image's border, or whose other side matches the background) is tried as a finger of typical width on either side of it (with unreflected_windows, whose edge search it extends)", &O::lone_edge_windows, 0, 1},
    {"lone_edge_width_tolerance", "ratio", "An edge already paired with another unreflected edge is still tried as a lone edge when that pair's width differs from a typical finger's (the middle of min/max_finger_width_mm) by more than this fraction: the pair is then often the finger's edge and some other edge a hand's width away (0: always; 1: never)", &O::lone_edge_width_tolerance, 0, 1},
    {"hover_volume_windows", "0/1", "1: a lone edge whose ray meets the glass beyond the display, or not at all (a finger hovering over the display's far part, seen above the horizon by a low camera), is tried too when the ray passes through the volume a tip can hover in (max_hover_mm over the display and display_margin_mm)", &O::hover_volume_windows, 0, 1},
    {"hover_min_lean_deg", "deg", "... when it leans at least this far from the vertical there: the scene behind the display stands upright (pillars, cupboards), a hovering finger rarely points straight down", &O::hover_min_lean_deg, 0, 45},
    {"curve_end_windows", "0/1", "1: fingers whose sides were not paired get a window at each rounded lower end of a low-resolution Canny curve that is a fingertip's width", &O::curve_end_windows, 0, 1},
    {"track_frames", "frames", "Last frame's fingers get their window again: for at most this many frames in a row in which no other window found them (0: off)", &O::track_frames, 0, 30},
    {"track_move_fraction", "ratio", "... and such a window's tip must lie within this fraction of the finger's width of last frame's", &O::track_move_fraction, 0, 3},
    {"roi_pad_px", "px", "High-resolution window margin around each low-resolution pair", &O::roi_pad_px, 0, 200},
    {"max_noise_grey", "grey", "Sensor noise (sigma, estimated per window) above which the window gets a 3x3 median filter before Canny and the finger's area", &O::max_noise_grey, 0.5, 30},
    {"canny_low_grey", "grey", "Canny lower hysteresis threshold", &O::canny_low_grey, 1, 255},
    {"canny_high_grey", "grey", "Canny upper hysteresis threshold", &O::canny_high_grey, 1, 255},
    {"max_slope_deg", "deg", "High-resolution lines leaning further from the mirror direction are dropped (horizontal edges)", &O::max_slope_deg, 5, 85},
    {"fill_step_grey", "grey", "The finger's area grows from a point between its edges to neighbours at most this different (per colour channel); its lowest point is the tip", &O::fill_step_grey, 0, 64},
    {"max_cap_fraction", "ratio", "A finger ends in a rounded end: a tenth of its width above its lowest point its area spans at most this fraction of its width (a flat end is a background band the corridor cuts)", &O::max_cap_fraction, 0.1, 2},
    {"min_cap_fraction", "ratio", "... and at least this fraction (a rounded end is half a circle, 0.6 of the width there; a slanted cut across a finger, where a band behind or the window's corridor crosses it, ends in a point)", &O::min_cap_fraction, 0, 1},
    {"max_cap_of_widest", "ratio", "A tenth of the area's own widest row above its lowest point, the area spans at most this fraction of that row (a rounded end about 0.6). An upright narrower than the window's corridor, whose end a band behind cuts flat (a post's at the bezel's top, in two cameras at once), passes the corridor test above; here its end is as wide as the area itself (1: off)", &O::max_cap_of_widest, 0.1, 1},
    {"flat_cup_rise", "fraction", "An area the two tests above call flat still ends round when it fills its corridor and the window's Canny curves end round under its lowest point: a width's steps along the curve either side, it has risen this fraction of the width (a half circle: about 0.75; a flat end's corners, a hand's broad round: 0.5 or less). A corridor narrower than the finger (a guessed other edge, a slanted one) clips the area flat, not the finger (0: off)", &O::flat_cup_rise, 0, 1},
    {"min_tip_inset_fraction", "ratio", "The tip lies at least this fraction of the finger's width inside its edges (a corner where one edge meets a background band is not a rounded end)", &O::min_tip_inset_fraction, 0, 0.5},
    {"slant_inset_share", "share", "A finger that slants in the image (tilt t from the vertical) has its rounded end's lowest point near its lower edge: (1 - sin t) / 2 of its width inside, 0.12 at 50 deg. Such a tip passes the test above when it lies at least this share of that inset inside, its slant taken from its edges and its area's midline, whichever is nearer upright. Tips that pass only so count only where no other tip of the same finger does (0: off)", &O::slant_inset_share, 0, 1},
    {"min_edge_support", "ratio", "A finger found by one edge (the other a guess): at least this fraction of its area's rows beside that edge end on it (the scene behind, a pillar or the heel of the hand, does not; 0: off)", &O::min_edge_support, 0, 1},
    {"min_change_grey", "grey", "The finger's area differs on average at least this much from the background (it is not the scene behind)", &O::min_change_grey, 0, 128},
    {"change_warmup_frames", "frames", "... tested only once the background has been learned over this many frames: until then it is the first frame, with the hands that were over the glass then", &O::change_warmup_frames, 0, 1000},
    {"max_end_width_fraction", "ratio", "A quarter of its width above its rounded end, the skin across a finger (up to an edge or a pixel that is not skin) spans at most this many of its widths: the round end of a fist, a palm or a knuckle, also skin, is much wider (colour cameras; 0: off)", &O::max_end_width_fraction, 0, 10},
    {"end_run_edge_grey", "grey/px", "... that run stops at a Canny edge only where the brightness changes along the run by at least this much a pixel (|dI/dx|): a shading line across a fist's rounded side, along which its skin stays, does not stop it, the dark gap between two fingers does (0: every edge)", &O::end_run_edge_grey, 0, 64},
    {"min_skin_r", "r", "The finger's area is skin: its mean normalised red R/(R+G+B) is at least this (colour cameras; 0 and 1: off)", &O::min_skin_r, 0, 1},
    {"max_skin_r", "r", "... and at most this", &O::max_skin_r, 0, 1},
    {"min_skin_g", "g", "... and its mean normalised green G/(R+G+B) at least this", &O::min_skin_g, 0, 1},
    {"max_skin_g", "g", "... and at most this", &O::max_skin_g, 0, 1},
    {"skin_area", "0/1", "1: the finger's area grows only over pixels of skin's chromaticity (by the ranges above; shading does not stop it, the glass and the reflection's tint do)", &O::skin_area, 0, 1},
    {"merge_chroma", "r,g", "Parts next to the finger's area across a thin edge (shading, a highlight) join it when their mean chromaticity differs by at most this (0: never)", &O::merge_chroma, 0, 0.2},
    {"axis_widths", "widths", "The finger's pointing direction in the image is the line through the middles of its area's rows, from half a width above the tip up to this many widths (the edges a window was built on are often one side's, or another finger's; 0: those edges' mean slope)", &O::axis_widths, 0, 20},
    {"end_chroma", "r,g", "The finger's area ends where its rows below the seed, for a fifth of its width or more, are this far from the body's mean chromaticity: it has run on into the scene behind, not the fingertip (0: off)", &O::end_chroma, 0, 0.2},
    {"min_finger_width_mm", "mm", "Narrowest finger between its two edges", &O::min_finger_width_mm, 1, 100},
    {"max_finger_width_mm", "mm", "Widest finger between its two edges", &O::max_finger_width_mm, 1, 100},
    {"min_score", "0..1", "Detections below this confidence are dropped", &O::min_score, 0, 1},
    {"border_cut_widths", "widths", "A fingertip at the image's left or right border has part of its rounded end outside the image: when the area reaches the border in its lowest rows, up this many finger widths, the tip stays at the area's lowest point (the end's chords and circle, which would move it, are a whole end's; 0: off)", &O::border_cut_widths, 0, 2},
    {"end_chord_widths", "widths", "The tip's column is the median middle (between the leftmost and the rightmost pixel) of the area's rows from its lowest up this many finger widths: a rounded end's rows are chords of a circle, centred on its column, where the lowest row alone is a few pixels that a bump or a gap in the outline pulls aside (0: the lowest row's mean column)", &O::end_chord_widths, 0, 2},
    {"tip_in_area_drops", "0/1", "1: a tip that lies inside the area of a lower tip is dropped: it is that finger's own area stopped higher up, at an edge across it that the lower one's area grew past", &O::tip_in_area_drops, 0, 1},
    {"tip_merge_px", "px", "Tips of one finger (within half its width of each other) whose lowest points lie at most this far apart in height are one tip, at their mean column: each window's corridor clips the finger's area differently, shifting its end's column, and the lowest of them is the best only by chance (0: the lowest alone)", &O::tip_merge_px, 0, 20},
    {"reflection_end_min_widths", "widths", "A fingertip's reflection runs down from it, mirrored about the glass, and its far end is round too: a tip at least this many of a higher tip's widths down that tip's reflection (its finger's direction mirrored about the mirror direction), and scored lower than it, is dropped (0: off)", &O::reflection_end_min_widths, 0, 20},
    {"reflection_end_max_widths", "widths", "... and at most this many", &O::reflection_end_max_widths, 0, 50},
    {"reflection_end_across_widths", "widths", "... and at most this many widths off the reflection's axis", &O::reflection_end_across_widths, 0, 5},
};
}  // namespace

std::span<const DetectorOptionInfo> DetectorOptionTable() { return kTable; }

void DetectorOptions::Check() const {
  CheckOptionRanges(*this, DetectorOptionTable());
  if (canny_low_grey > canny_high_grey)
    throw std::invalid_argument("canny_low_grey: must not exceed canny_high_grey");
  if (min_skin_r > max_skin_r) throw std::invalid_argument("min_skin_r: must not exceed max_skin_r");
  if (min_skin_g > max_skin_g) throw std::invalid_argument("min_skin_g: must not exceed max_skin_g");
  if (min_finger_width_mm > max_finger_width_mm)
    throw std::invalid_argument("min_finger_width_mm: must not exceed max_finger_width_mm");
}

}  // namespace mt::mirror
