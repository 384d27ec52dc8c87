#pragma once
// Every threshold of the per-camera 2D finger pipeline (engine/mirror), with
// its physical meaning, default and range. The GUI's sliders and the settings
// file are generated from DetectorOptionTable(); nothing lists the fields a
// second time.
//
// Pixel thresholds are in full-resolution pixels of a 640x480 camera; the
// low-resolution stages divide them by the downscale factor.

#include <span>

#include "engine/core/option_table.h"

namespace mt::mirror {

struct DetectorOptions {
  // --- low resolution: interest areas (frame differencing) ---
  double background_rate = 0.03;       // per frame: how fast the background adapts where nothing moves
  double background_diff_grey = 18;    // grey levels a pixel must differ from the background
  double frame_diff_grey = 10;         // grey levels of frame-to-frame change that mark motion
  double chroma_background = 1;        // 1: a colour camera's R - G has a background of its own: where it changed the area is of interest and its gradient makes edges
  double background_diff_chroma = 12;  // ... R - G levels a pixel must differ from that background to be of interest
  double chroma_change_min = 8;        // ... and its horizontal gradient stands in for the grey one where stronger and R - G changed this much (at the pixel or a horizontal neighbour)
  double skin_background_slow = 1;     // 1: where a pixel is of a finger's colour the background learns as slowly as where something is of interest
  double keep_radius_px = 48;          // around last frame's tips the area stays of interest (still fingers)
  // --- low resolution: vertical edges, regions, lines ---
  double edge_min_grey_per_px = 4;     // minimum horizontal gradient |dI/dx| of a vertical edge
  double min_edge_length_px = 12;      // shortest edge kept (vertical extent)
  double split_residual_px = 2.0;      // a region whose line fit is off by more is split at its kink
  double split_strength_ratio = 1.5;   // or where the edge strength steps by this factor (finger vs reflection)
  double join_angle_deg = 8;           // broken edges join when their directions agree this well
  double join_distance_px = 4;         // ... their point-line distance is at most this
  double join_gap_px = 24;             // ... and their end points are at most this far apart
  // --- low resolution: reflection pairing ---
  double pair_angle_deg = 12;          // |angle(finger) + angle(reflection)| from the mirror direction
  double pair_dx_px = 10;              // nearest end points at most this far apart across the mirror line
  double max_hover_mm = 40;            // highest fingertip above the glass that is tracked
  double display_margin_mm = 15;       // a pair's foot may lie this far outside the display
  double single_edge_windows = 1;      // 1: one paired edge without a partner is tried as a finger on either side
  double unreflected_windows = 1;      // 1: also a window for two edges a finger's width apart without reflections
  double lone_edge_windows = 1;        // 1: an unpaired edge over the display with no partner is tried as a finger of typical width on either side
  double lone_edge_width_tolerance = 0.2;  // ... also one the unreflected pairing took, when that pair's width is further than this fraction from a typical finger's
  double hover_volume_windows = 1;     // 1: ... also one whose ray meets no glass over the display but passes through the volume a tip hovers in
  double hover_min_lean_deg = 9;       // ... if it leans at least this far from the vertical there (the scene's uprights do not)
  double curve_end_windows = 1;        // 1: also a window at each rounded lower end of a low-resolution curve
  double track_frames = 1;             // a finger is looked for again where it was, for this many frames without other evidence
  double track_move_fraction = 0.5;    // ... and its tip may have moved this fraction of the finger's width
  // --- high resolution, inside the interest regions ---
  double roi_pad_px = 16;              // high-resolution window around each low-resolution pair (its rise above the edges' end is at most 3x)
  double max_noise_grey = 2.5;         // sensor noise (sigma) above which a window is smoothed before Canny and the fill
  double canny_low_grey = 5;           // Canny hysteresis thresholds (Sobel 3x3 magnitude / 4)
  double canny_high_grey = 20;
  double max_slope_deg = 50;           // lines further than this from the mirror direction are dropped
  double fill_step_grey = 6;           // the finger's own area grows from inside it to neighbours this close in colour
  double max_cap_fraction = 0.85;      // a tenth of its width above its lowest point a rounded end spans at most this of the finger
  double min_cap_fraction = 0.3;       // ... and at least this (a slanted cut across a finger ends in a point)
  double max_cap_of_widest = 0.85;     // a tenth of its own widest row above its lowest point, at most this of that row (flat upright ends; 1: off)
  double flat_cup_rise = 0.6;          // ... unless the area fills its corridor and the window's edges show a rounded end under it, rising this much of the width a width along (0: off)
  double min_tip_inset_fraction = 0.1; // the tip lies at least this fraction of the finger's width inside its edges
  double slant_inset_share = 0.3;      // ... or, for a slanted finger, this share of the inset its slant leaves a rounded end's lowest point, (1 - sin tilt) / 2 (0: off)
  double min_edge_support = 0.4;       // a single edge's finger: of its area's rows beside the edge, this fraction run along it
  double min_change_grey = 2.5;        // the finger's area differs on average this much from the background
  double change_warmup_frames = 10;    // ... once the background has been learned over this many frames (before, it is the first frame, hands and all)
  double max_end_width_fraction = 2;  // a quarter width above its end a finger's skin spans at most this many widths (0: off)
  double end_run_edge_grey = 6;        // ... that run stops at an edge only where the brightness changes along it this much a pixel (0: every edge)
  // Skin: the finger's area's mean normalised chromaticity r = R/(R+G+B),
  // g = G/(R+G+B) lies in these ranges (colour cameras only). Defaults: r is
  // the box plot (stretch 1.5) of the UCI skin set's 50,859 skin pixels; g's
  // box there is narrow (IQR 0.014), so its whiskers at stretch 3.
  double min_skin_r = 0.36, max_skin_r = 0.60;
  double min_skin_g = 0.26, max_skin_g = 0.37;
  double skin_area = 1;                // 1: the finger's area grows only over pixels of skin's chromaticity
  double merge_chroma = 0.01;          // parts split off the area by shading edges join at most this far in chromaticity
  double axis_widths = 3;              // the finger's image direction: the midline of its area's rows up to this many widths above the tip (0: its edges')
  double end_chroma = 0.02;            // the area ends where its rows below the seed turn this far from the body's chromaticity (0: off)
  double min_finger_width_mm = 8;      // a finger's width between its two edges
  double max_finger_width_mm = 26;
  double border_cut_widths = 0.5;      // an end the image's left or right border cuts (the area there in its lowest rows, this many widths up) keeps its tip where the area ends (0: off)
  double end_chord_widths = 0.1;       // the tip's column: the median middle of the area's rows from its lowest up this many widths (0: the lowest row's mean)
  double min_score = 0.35;             // detections below this confidence are dropped
  double tip_in_area_drops = 1;        // 1: a tip inside a lower tip's area is that finger's, stopped higher: dropped
  double tip_merge_px = 2;             // one finger's tips whose lowest points lie this close in height are one tip, at their mean column (0: the lowest alone)
  double reflection_end_min_widths = 2.5; // a tip this many of another's widths down that one's reflection is the reflection's far end (0: off)
  double reflection_end_max_widths = 8;   // ... and at most this many
  double reflection_end_across_widths = 0.4;  // ... within this many widths of the reflection's axis

  // Throws std::invalid_argument naming the first field out of its range.
  void Check() const;
};

using DetectorOptionInfo = OptionInfo<DetectorOptions>;
std::span<const DetectorOptionInfo> DetectorOptionTable();

}  // namespace mt::mirror
