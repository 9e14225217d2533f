#include "vsgrasp/trials/latency_json.hpp"

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"

namespace vsgrasp::trials {

void write_latency_json(std::ostream& os, const LoopLatency& latency, const std::string& simulator) {
  using report::Json;
  using report::rounded;
  Json j;
  j["simulator"] = simulator;
  j["images"] = latency.images();
  j["commanded_images"] = latency.commanded();
  j["definition"] =
      "wall time per image: camera = capture (the simulator's stamp, image metadata capture_wall_utime) to the image "
      "on the bus; each tracker = image on the bus to its pose on the bus; servo = the later pose to the first "
      "ARM/BASE/HEAD command of that image on the bus; total = capture to that command; camera_split: "
      "camera_render = capture to the simulator's hand-over to LCM (image metadata publish_wall_utime: render, "
      "lens, sensor, the scenario's image latency), camera_transport = the hand-over to the image on the bus";
  j["stages"] = Json::object();
  // One stage's figures (the camera split has no mean).
  auto figures = [&](const char* name, bool with_mean) {
    const StageLatency s = latency.stage(name);
    Json f = {{"n", s.n}, {"median_ms", rounded(s.median_ms, 3)}, {"p99_ms", rounded(s.p99_ms, 3)}};
    if (with_mean) f["mean_ms"] = rounded(s.mean_ms, 3);
    f["max_ms"] = rounded(s.max_ms, 3);
    return f;
  };
  for (const char* name : kLatencyStages) j["stages"][name] = figures(name, true);
  // The camera stage's split, where the images carried the simulator's publish stamp.
  j["camera_split"] = Json::object();
  for (const char* name : kCameraSplit) j["camera_split"][name] = figures(name, false);
  j["tracker_processing_ms_median"] = {{"hand", rounded(latency.tracker_processing_ms("hand"), 3)},
                                       {"object", rounded(latency.tracker_processing_ms("object"), 3)}};
  j["target_total_median_ms_below"] = 15.0;
  report::write_json(os, j);
}

}  // namespace vsgrasp::trials
