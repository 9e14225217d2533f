#include "vsgrasp/viewer/frame_pairing.hpp"

namespace vsgrasp::viewer {

namespace {
constexpr std::size_t kMaxPending = 64;   // messages waiting for their image
constexpr std::size_t kMaxRecent = 64;    // calibrations / servo states kept

template <class Map>
void trim_front(Map& m, std::size_t n) {
  while (m.size() > n) m.erase(m.begin());
}
}  // namespace

const char* source_name(Source s) {
  switch (s) {
    case Source::CameraInfo: return "camera info";
    case Source::Object: return "object pose";
    case Source::Hand: return "hand pose";
  }
  return "?";
}

bool FramePairing::source_active(Source s, int64_t now_us) const {
  const int i = static_cast<int>(s);
  if (!seen_[i]) return started_ && static_cast<double>(now_us - start_us_) * 1e-6 < opt_.startup_s;
  return static_cast<double>(now_us - last_seen_[i]) * 1e-6 < opt_.active_s;
}

bool FramePairing::complete(const Entry& e, int64_t now_us) const {
  for (int i = 0; i < kSources; ++i)
    if (!e.has[i] && source_active(static_cast<Source>(i), now_us)) return false;
  return true;
}

void FramePairing::attach(Entry& e, Source s, const tracked_pose_t* pose, const camera_info_t* info) {
  const int i = static_cast<int>(s);
  if (e.has[i]) {
    ++stats_.duplicates;
    return;
  }
  e.has[i] = true;
  if (info)
    e.camera = *info;
  else
    e.pose[i] = *pose;
  if (s != Source::CameraInfo) ++stats_.paired;
}

void FramePairing::add_image(int64_t utime, cv::Mat image, int64_t now_us) {
  ++stats_.images;
  note_start(now_us);
  if (images_.count(utime)) {
    ++stats_.duplicates;
    return;
  }
  Entry& e = images_[utime];
  e.image = std::move(image);
  e.arrived_us = now_us;
  // Messages that came before their image, and those for images that never came.
  for (int i = 0; i < kSources; ++i) {
    auto& p = pending_[i];
    for (auto it = p.begin(); it != p.end() && it->first <= utime;) {
      if (it->first == utime) attach(e, static_cast<Source>(i), &it->second, nullptr);
      else if (i != static_cast<int>(Source::CameraInfo)) ++stats_.dropped_no_image;
      it = p.erase(it);
    }
  }
  for (auto it = pending_info_.begin(); it != pending_info_.end() && it->first <= utime;) {
    if (it->first == utime) attach(e, Source::CameraInfo, nullptr, &it->second);
    it = pending_info_.erase(it);
  }
  while (images_.size() > opt_.history) {
    if (!images_.begin()->second.done) ++stats_.evicted;
    images_.erase(images_.begin());
  }
}

void FramePairing::add_camera_info(const camera_info_t& info, int64_t now_us) {
  const int i = static_cast<int>(Source::CameraInfo);
  note_start(now_us);
  seen_[i] = true;
  last_seen_[i] = now_us;
  infos_[info.utime] = info;
  trim_front(infos_, kMaxRecent);
  auto it = images_.find(info.utime);
  if (it != images_.end()) {
    if (!it->second.done) attach(it->second, Source::CameraInfo, nullptr, &info);
  } else if (images_.empty() || info.utime > images_.rbegin()->first) {
    pending_info_[info.utime] = info;
    trim_front(pending_info_, kMaxPending);
  }
}

bool FramePairing::add_pose(Source source, const tracked_pose_t& pose, int64_t now_us) {
  const int i = static_cast<int>(source);
  note_start(now_us);
  seen_[i] = true;
  last_seen_[i] = now_us;
  const int64_t u = pose.source_utime;
  if (images_.empty() || u > images_.rbegin()->first) {
    auto& p = pending_[i];
    if (p.count(u)) {
      ++stats_.duplicates;
      return false;
    }
    p[u] = pose;
    if (p.size() > kMaxPending) {
      p.erase(p.begin());
      ++stats_.dropped_no_image;
    }
    return true;
  }
  if (u < images_.begin()->first) {
    ++stats_.dropped_old;
    return false;
  }
  auto it = images_.find(u);
  if (it == images_.end()) {
    ++stats_.dropped_no_image;
    return false;
  }
  if (it->second.done) {
    ++stats_.dropped_late;
    return false;
  }
  if (it->second.has[i]) {
    ++stats_.duplicates;
    return false;
  }
  attach(it->second, source, &pose, nullptr);
  return true;
}

void FramePairing::add_servo_status(const servo_status_t& status, int64_t) {
  servo_[status.source_utime] = status;
  trim_front(servo_, kMaxRecent);
}

PairedFrame FramePairing::make_frame(int64_t utime, Entry& e, int64_t now_us) const {
  PairedFrame f;
  f.utime = utime;
  f.image = e.image;
  f.complete = complete(e, now_us);
  if (e.camera) {
    f.camera = e.camera;
    f.camera_exact = true;
  } else if (!infos_.empty()) {
    auto it = infos_.upper_bound(utime);
    f.camera = it == infos_.begin() ? infos_.rbegin()->second : std::prev(it)->second;
  }
  f.object = e.pose[static_cast<int>(Source::Object)];
  f.hand = e.pose[static_cast<int>(Source::Hand)];
  auto s = servo_.upper_bound(utime);
  if (s != servo_.begin()) {
    f.servo = std::prev(s)->second;
    f.servo_exact = f.servo->source_utime == utime;
  }
  return f;
}

std::optional<PairedFrame> FramePairing::next(int64_t now_us) {
  for (auto it = images_.rbegin(); it != images_.rend(); ++it) {
    Entry& e = it->second;
    if (e.done) break;  // everything older is done too
    const bool waited = static_cast<double>(now_us - e.arrived_us) * 1e-6 >= opt_.wait_s;
    if (!complete(e, now_us) && !waited) continue;
    PairedFrame f = make_frame(it->first, e, now_us);
    e.done = true;
    e.image.release();  // kept only to recognise late poses
    for (auto older = std::next(it); older != images_.rend() && !older->second.done; ++older) {
      older->second.done = true;
      older->second.image.release();
      ++stats_.superseded;
    }
    ++stats_.frames;
    if (f.complete) ++stats_.complete_frames;
    return f;
  }
  return std::nullopt;
}

}  // namespace vsgrasp::viewer
