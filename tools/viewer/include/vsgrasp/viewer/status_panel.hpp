#pragma once
// The text panel at the top of the viewer's image: frame time, the trackers'
// states, and the servo's state, stage, error norms, gain and iteration.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vsgrasp/viewer/frame_pairing.hpp"

namespace vsgrasp::viewer {

struct PanelLine {
  std::string text;
  cv::Scalar colour;  // BGR
};

// "TRACKING", "INITIALISING", "LOST" or the number.
std::string tracked_status_name(int8_t status);
// "BASE", "ARM", "NONE" or the number.
std::string servo_stage_name(int8_t stage);

// The lines for one frame (without drawing them).
std::vector<PanelLine> panel_lines(const PairedFrame& f);

// Darkens a band at the top of the image and writes the lines in it.
// Returns the band's height in pixels.
int draw_panel(cv::Mat& bgr, const std::vector<PanelLine>& lines);

}  // namespace vsgrasp::viewer
