#include "vsgrasp/trials/loop_latency.hpp"

#include <algorithm>
#include <numeric>

#include "vsgrasp/report/figures.hpp"

namespace vsgrasp::trials {

namespace {
// Images older than this (source utime, us) behind the newest are dropped
// from the pending set: their command never came (a state without commands).
constexpr int64_t kForgetAfterUs = 5'000'000;
double ms(int64_t us) { return static_cast<double>(us) * 1e-3; }
}  // namespace

void LoopLatency::forget_old(int64_t source_utime) {
  while (!frames_.empty() && frames_.begin()->first < source_utime - kForgetAfterUs) frames_.erase(frames_.begin());
}

void LoopLatency::on_image(int64_t source_utime, int64_t capture_wall, int64_t arrival_wall, int64_t publish_wall) {
  forget_old(source_utime);
  Frame& f = frames_[source_utime];
  if (f.image != 0) return;  // a duplicate
  ++images_;
  f.capture = capture_wall > 0 ? capture_wall : 0;
  f.publish = publish_wall > 0 && f.capture > 0 && publish_wall >= f.capture ? publish_wall : 0;
  f.image = arrival_wall;
}

void LoopLatency::on_pose(const std::string& tracker, int64_t source_utime, int64_t arrival_wall, int64_t processing_us) {
  auto it = frames_.find(source_utime);
  if (it == frames_.end() || it->second.image == 0) return;  // its image was not heard
  int64_t& slot = tracker == "hand" ? it->second.hand : it->second.object;
  if (slot != 0) return;
  slot = arrival_wall;
  samples_[tracker + "_tracker"].push_back(ms(arrival_wall - it->second.image));
  if (processing_us > 0) processing_[tracker].push_back(ms(processing_us));
}

void LoopLatency::on_command(int64_t source_utime, int64_t arrival_wall) {
  auto it = frames_.find(source_utime);
  if (it == frames_.end() || it->second.image == 0 || it->second.done) return;
  Frame& f = it->second;
  f.done = true;
  ++commanded_;
  if (f.capture > 0) samples_["camera"].push_back(ms(f.image - f.capture));
  if (f.publish > 0) {
    samples_["camera_render"].push_back(ms(f.publish - f.capture));
    samples_["camera_transport"].push_back(ms(f.image - f.publish));
  }
  int64_t inputs = 0;
  for (int64_t t : {f.hand, f.object})
    if (t != 0 && t <= arrival_wall) inputs = std::max(inputs, t);
  if (inputs != 0) samples_["servo"].push_back(ms(arrival_wall - inputs));
  samples_["total"].push_back(ms(arrival_wall - (f.capture > 0 ? f.capture : f.image)));
}

const std::vector<double>& LoopLatency::samples(const std::string& stage) const {
  static const std::vector<double> none;
  auto it = samples_.find(stage);
  return it == samples_.end() ? none : it->second;
}

StageLatency LoopLatency::stage(const std::string& name) const {
  const std::vector<double>& v = samples(name);
  StageLatency s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.median_ms = report::percentile(v, 0.5);
  s.p99_ms = report::percentile(v, 0.99);
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.max_ms = *std::max_element(v.begin(), v.end());
  return s;
}

double LoopLatency::tracker_processing_ms(const std::string& tracker) const {
  auto it = processing_.find(tracker);
  return it == processing_.end() || it->second.empty() ? 0.0 : report::percentile(it->second, 0.5);
}

void LoopLatency::merge(const LoopLatency& other) {
  for (const auto& [k, v] : other.samples_) samples_[k].insert(samples_[k].end(), v.begin(), v.end());
  for (const auto& [k, v] : other.processing_) processing_[k].insert(processing_[k].end(), v.begin(), v.end());
  images_ += other.images_;
  commanded_ += other.commanded_;
}

}  // namespace vsgrasp::trials
