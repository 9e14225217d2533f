#pragma once
// Teach mode: with the hand placed at the grasp pose, a TEACH records
// oMh* = cMo^-1 cMh, cMdBox = cMo, the head and arm joints, from one image in
// which both trackers track, and writes them to the teach file.
#include <cstdint>
#include <optional>
#include <string>

#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_state.hpp"

namespace vsgrasp::servo {

// One cycle of a pending teach: nothing while it waits for such an image
// (at most teach_timeout), else it ends: t.pending false, t.result the status
// text, and on success *offset replaced by the taught grasp (and saved).
void run_teach(TeachState& t, const ServoInputs& in, const ServoConfig& config, std::optional<GraspOffset>* offset,
               int64_t now);

}  // namespace vsgrasp::servo
