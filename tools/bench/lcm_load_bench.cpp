// vsgrasp-lcm-load-bench: camera images through LCM at the camera's rate
// (./vsgrasp bench lcm-load). One publisher process sends 640x480 frames at
// 30 fps for a bounded time to subscriber processes that receive them through
// LcmNode (the receive path every vsgrasp process uses) and convert them to a
// cv::Mat as the trackers do. Cases: BGR, GRAY and MJPEG (OpenCV imencode at
// --jpeg-quality), each with the kernel's default receive buffer and with the
// project's raised one (8 MiB, which needs net.core.rmem_max raised: ./vsgrasp
// setup does it), and BGR at 15 fps (the simulator's rate) across a veth
// between two network namespaces with both buffers (the two-hosts set-up;
// LCM needs ttl >= 1 there). The veth cases need root; without it they are
// reported as skipped, with the reason.
//
// Per case: frames lost (sequence gaps, counted per subscriber), latency from
// the publisher's stamp (taken before encoding, as a camera stamps at capture)
// to the subscriber's handler, median and p99, CPU of the publisher and of
// each subscriber, the SO_RCVBUF the kernel gave the receive socket, and the
// machine's load during the case (all CPU time on the host, and the part not
// spent by the bench), so that figures from a busy machine say so.
//
// Output: JSON on stdout (and --json FILE), a Markdown fragment with the
// command line (--report-md FILE).
#include <CLI/CLI.hpp>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/netns_pair/netns_pair.hpp"
#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/process/command_as_typed.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/vision/image_convert.hpp"

using namespace vsgrasp;
using clk = std::chrono::steady_clock;

namespace {

constexpr const char* kImageChannel = "LOAD_BENCH_IMAGE";
constexpr const char* kEndChannel = "LOAD_BENCH_END";
constexpr const char* kSeqKey = "seq";
constexpr int kWidth = 640, kHeight = 480;

double seconds_since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

double cpu_seconds_self() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

long read_long(const std::string& path, long fallback) {
  std::ifstream f(path);
  long v = fallback;
  if (!(f >> v)) return fallback;
  return v;
}

int url_port(const std::string& url) {
  // udpm://ADDR:PORT?...
  const auto colon = url.rfind(':');
  if (colon == std::string::npos) return -1;
  return std::atoi(url.c_str() + colon + 1);
}

// SO_RCVBUF of this process's UDP socket bound to `port` (LCM's receive
// socket), -1 if none is found. The kernel reports twice what was asked (the
// other half is its bookkeeping), capped at 2 x net.core.rmem_max.
int receive_buffer_of_port(int port) {
  DIR* d = opendir("/proc/self/fd");
  if (!d) return -1;
  int found = -1;
  while (dirent* e = readdir(d)) {
    const int fd = std::atoi(e->d_name);
    if (fd <= 2) continue;
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in addr{};
    socklen_t alen = sizeof addr;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) != 0 || addr.sin_family != AF_INET) continue;
    if (ntohs(addr.sin_port) != port) continue;
    int rcv = 0;
    len = sizeof rcv;
    if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcv, &len) == 0) found = rcv;
  }
  closedir(d);
  return found;
}

// The kernel's count of UDP datagrams dropped for a full receive buffer in
// this process's network namespace (/proc/net/snmp, Udp RcvbufErrors), -1 if
// unreadable. Namespace-wide: on loopback it includes other processes' drops.
long long udp_rcvbuf_errors() {
  std::ifstream f("/proc/self/net/snmp");
  std::string header, values;
  while (std::getline(f, header)) {
    if (header.rfind("Udp: ", 0) != 0) continue;
    if (!std::getline(f, values)) return -1;
    std::istringstream hs(header), vs(values);
    std::string name, value;
    while (hs >> name && vs >> value)
      if (name == "RcvbufErrors") return std::atoll(value.c_str());
    return -1;
  }
  return -1;
}

// ------------------------------------------------------------------ frames

// The frame every case sends: a photograph (ViSP's Klimt test image, from
// visp-images-data) scaled to fill 640x480, or --image; a synthetic scene if
// neither can be read. Each frame gets its own sensor noise (sigma 2), as the
// simulator's and a real camera's do, so MJPEG sizes are those of live images.
cv::Mat base_frame(const std::string& path, std::string* source) {
  cv::Mat img;
  if (!path.empty()) img = cv::imread(path, cv::IMREAD_COLOR);
  if (!img.empty()) {
    *source = path;
    const double s = std::max(double(kWidth) / img.cols, double(kHeight) / img.rows);
    cv::Mat scaled;
    cv::resize(img, scaled, cv::Size(), s, s, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const int x = (scaled.cols - kWidth) / 2, y = (scaled.rows - kHeight) / 2;
    return scaled(cv::Rect(x, y, kWidth, kHeight)).clone();
  }
  *source = "synthetic (gradients, boxes and text)";
  cv::Mat m(kHeight, kWidth, CV_8UC3);
  for (int r = 0; r < kHeight; ++r)
    for (int c = 0; c < kWidth; ++c)
      m.at<cv::Vec3b>(r, c) = cv::Vec3b(uchar(c * 255 / kWidth), uchar(r * 255 / kHeight), uchar((r + c) % 256));
  std::mt19937 rng(7);
  for (int i = 0; i < 60; ++i) {
    cv::Point p(int(rng() % kWidth), int(rng() % kHeight));
    cv::rectangle(m, p, p + cv::Point(int(rng() % 80), int(rng() % 80)),
                  cv::Scalar(double(rng() % 256), double(rng() % 256), double(rng() % 256)), cv::FILLED);
  }
  cv::putText(m, "vsgrasp lcm load", {40, 240}, cv::FONT_HERSHEY_SIMPLEX, 2.0, {255, 255, 255}, 3);
  return m;
}

std::vector<cv::Mat> noisy_frames(const cv::Mat& base, int n, double sigma) {
  std::vector<cv::Mat> out;
  cv::RNG rng(12345);
  for (int i = 0; i < n; ++i) {
    cv::Mat noise(base.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
    cv::Mat f;
    base.convertTo(f, CV_16SC3);
    f += noise;
    f.convertTo(f, CV_8UC3);
    out.push_back(f);
  }
  return out;
}

int64_t seq_of(const image_t& img) {
  for (const auto& m : img.metadata)
    if (m.key == kSeqKey && m.n == 8 && m.value.size() == 8) {
      int64_t v;
      std::memcpy(&v, m.value.data(), 8);
      return v;
    }
  return -1;
}

// ----------------------------------------------------------- the child roles

struct RoleOptions {
  std::string url, format = "bgr", image;
  double fps = 30, duration = 20;
  int jpeg_quality = 90;
};

// Publisher: frames at a fixed rate on an absolute schedule. A slot it is
// more than one period late for is skipped (a camera does not queue frames
// it could not capture); the sequence numbers of sent frames are contiguous.
int run_publisher(const RoleOptions& o) {
  std::unique_ptr<LcmNode> node = open_lcm_node(o.url);
  if (!node) return 2;
  const int32_t fmt = pixelformat_from_name(o.format);
  std::string source;
  const auto frames = noisy_frames(base_frame(o.image, &source), 16, 2.0);
  std::vector<cv::Mat> gray;
  if (fmt == image_t::PIXEL_FORMAT_GRAY)
    for (const auto& f : frames) {
      cv::Mat g;
      cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
      gray.push_back(g);
    }
  std::printf("STARTED source=%s\n", source.c_str());
  std::fflush(stdout);
  const double cpu0 = cpu_seconds_self();
  const auto period = std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(1.0 / o.fps));
  const auto t0 = clk::now();
  const auto t_end = t0 + std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(o.duration));
  int64_t published = 0, skipped = 0, failures = 0;
  std::vector<double> encode_ms;
  double bytes = 0;
  auto slot = t0;
  while (slot < t_end && !shutdown_requested()) {
    std::this_thread::sleep_until(slot);
    const int64_t stamp = wall_utime();
    const auto te = clk::now();
    const cv::Mat& f = fmt == image_t::PIXEL_FORMAT_GRAY ? gray[published % gray.size()] : frames[published % frames.size()];
    image_t img = from_mat(f, fmt, stamp, o.jpeg_quality);
    image_metadata_t m;
    m.key = kSeqKey;
    m.n = 8;
    m.value.resize(8);
    std::memcpy(m.value.data(), &published, 8);
    img.metadata.push_back(m);
    img.nmetadata = 1;
    encode_ms.push_back(seconds_since(te) * 1e3);
    if (!node->publish(kImageChannel, img)) ++failures;
    bytes += img.size;
    ++published;
    slot += period;
    const auto now = clk::now();
    while (now > slot + period) {  // more than a period late: that frame is not taken
      slot += period;
      ++skipped;
    }
  }
  const double wall = seconds_since(t0);
  const double cpu = cpu_seconds_self() - cpu0;
  std::printf("RESULT published=%lld skipped=%lld publish_failures=%lld duration_s=%.3f cpu_s=%.3f "
              "frame_bytes=%.0f encode_ms_median=%.3f\n",
              static_cast<long long>(published), static_cast<long long>(skipped), static_cast<long long>(failures), wall,
              cpu, published ? bytes / double(published) : 0.0, report::percentile(encode_ms, 0.5));
  std::printf("PUBLISHED %lld\n", static_cast<long long>(published));
  std::fflush(stdout);
  // END (with the count) until the parent has its subscribers' results.
  const std::string end = "END " + std::to_string(published);
  const auto give_up = clk::now() + std::chrono::seconds(120);
  while (!shutdown_requested() && clk::now() < give_up) {
    node->publish_raw(kEndChannel, end.data(), end.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

struct SubscriberState {
  std::vector<int64_t> latency_us;
  std::vector<double> decode_ms;
  std::vector<uint8_t> seen;
  int64_t received = 0, duplicates = 0, no_seq = 0, convert_errors = 0, end_published = -1;
  clk::time_point last_activity = clk::now();
};

void on_end(const lcm::ReceiveBuffer* rbuf, const std::string&, SubscriberState* s) {
  const std::string text(static_cast<const char*>(rbuf->data), rbuf->data_size);
  if (text.rfind("END ", 0) == 0) s->end_published = std::atoll(text.c_str() + 4);
}

// Subscriber: LcmNode's typed subscription, then to_mat (as the trackers
// convert every frame). Reports when its socket is open (READY) and, after
// END (or SIGTERM), what it received.
int run_subscriber(const RoleOptions& o) {
  std::unique_ptr<LcmNode> node = open_lcm_node(o.url);
  if (!node) return 2;
  SubscriberState s;
  node->subscribe<image_t>(kImageChannel, [&](const image_t& img, const MessageInfo&) {
    const int64_t now = wall_utime();
    s.last_activity = clk::now();
    const int64_t seq = seq_of(img);
    if (seq < 0 || seq > 10000000) {
      ++s.no_seq;
      return;
    }
    ++s.received;
    if (static_cast<std::size_t>(seq) >= s.seen.size()) s.seen.resize(static_cast<std::size_t>(seq) + 1, 0);
    if (s.seen[static_cast<std::size_t>(seq)]++) {
      ++s.duplicates;
      return;
    }
    s.latency_us.push_back(now - img.utime);
    const auto t = clk::now();
    try {
      const cv::Mat m = to_mat(img);
      if (m.cols != kWidth || m.rows != kHeight) ++s.convert_errors;
    } catch (const ImageError&) {
      ++s.convert_errors;
    }
    s.decode_ms.push_back(seconds_since(t) * 1e3);
  });
  node->raw().subscribeFunction(kEndChannel, &on_end, &s);
  const int rcvbuf = receive_buffer_of_port(url_port(o.url));
  const long long drops0 = udp_rcvbuf_errors();
  std::printf("READY rcvbuf=%d\n", rcvbuf);
  std::fflush(stdout);
  const double cpu0 = cpu_seconds_self();
  const auto give_up = clk::now() + std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(o.duration + 120));
  while (!shutdown_requested() && clk::now() < give_up) {
    node->handle(0.05);
    // After END, drain what is still queued (0.3 s without any image).
    if (s.end_published >= 0 && seconds_since(s.last_activity) > 0.3) break;
  }
  const double cpu = cpu_seconds_self() - cpu0;
  const long long drops1 = udp_rcvbuf_errors();
  const int64_t range = std::max<int64_t>(s.end_published, static_cast<int64_t>(s.seen.size()));
  int64_t missing = 0, runs = 0;
  bool in_gap = false;
  for (int64_t i = 0; i < range; ++i) {
    const bool got = static_cast<std::size_t>(i) < s.seen.size() && s.seen[static_cast<std::size_t>(i)];
    if (!got) {
      ++missing;
      if (!in_gap) ++runs;
    }
    in_gap = !got;
  }
  const ChannelStats st = node->stats(kImageChannel);
  std::printf("RESULT received=%lld unique=%lld duplicates=%lld missing=%lld gaps=%lld range=%lld end_seen=%d "
              "no_seq=%lld convert_errors=%lld rejected=%llu cpu_s=%.3f rcvbuf=%d decode_ms_median=%.3f "
              "kernel_drops=%lld\n",
              static_cast<long long>(s.received), static_cast<long long>(s.latency_us.size()),
              static_cast<long long>(s.duplicates), static_cast<long long>(missing), static_cast<long long>(runs),
              static_cast<long long>(range), s.end_published >= 0 ? 1 : 0, static_cast<long long>(s.no_seq),
              static_cast<long long>(s.convert_errors), static_cast<unsigned long long>(st.rejected()), cpu,
              receive_buffer_of_port(url_port(o.url)), report::percentile(s.decode_ms, 0.5),
              drops0 >= 0 && drops1 >= 0 ? drops1 - drops0 : -1);
  std::string lat = "LATENCIES_US";
  for (std::size_t i = 0; i < s.latency_us.size(); ++i) lat += (i ? "," : " ") + std::to_string(s.latency_us[i]);
  std::printf("%s\n", lat.c_str());
  std::fflush(stdout);
  return 0;
}

// ------------------------------------------------------------ the parent

// A role of this bench in a child process: its stdout on a pipe, read line by
// line (stderr is shared with ours).
std::unique_ptr<process::ChildProcess> start_role(const std::vector<std::string>& argv) {
  process::ChildOptions o;
  o.output = process::ChildOptions::Output::Pipe;
  o.merge_stderr = false;
  o.die_with_parent = true;
  auto child = std::make_unique<process::ChildProcess>(argv, o);
  std::string why;
  if (!child->start(&why)) throw std::runtime_error(why);
  return child;
}

std::chrono::milliseconds until(clk::time_point deadline) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clk::now());
}

std::map<std::string, std::string> parse_kv(const std::string& line) {
  std::map<std::string, std::string> kv;
  std::istringstream is(line);
  std::string w;
  while (is >> w) {
    const auto eq = w.find('=');
    if (eq != std::string::npos) kv[w.substr(0, eq)] = w.substr(eq + 1);
  }
  return kv;
}
double num(const std::map<std::string, std::string>& kv, const std::string& k, double fallback = std::nan("")) {
  auto it = kv.find(k);
  return it == kv.end() ? fallback : std::atof(it->second.c_str());
}

// CPU time of the whole host from /proc/stat: busy and total, in seconds.
struct HostCpu {
  double busy = 0, total = 0;
};
HostCpu host_cpu() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  double v[10] = {0};
  f >> cpu;
  for (double& x : v) f >> x;
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  double total = 0;
  for (int i = 0; i < 8; ++i) total += v[i];  // guest time is already in user
  const double idle = v[3] + v[4];
  return {(total - idle) / hz, total / hz};
}
double loadavg1() {
  std::ifstream f("/proc/loadavg");
  double l = std::nan("");
  f >> l;
  return l;
}

struct Case {
  std::string name, format;
  double fps = 30;
  bool raised = false, veth = false;
};

struct CaseResult {
  Case c;
  std::string url, error;
  long requested_buf = 0;
  std::vector<int> rcvbuf;
  double published = 0, skipped = 0, duration = 0, frame_bytes = 0, encode_ms = 0, pub_cpu_cores = 0;
  double lost = 0, gaps = 0, duplicates = 0, decode_ms = 0, sub_cpu_cores = 0, convert_errors = 0, rejected = 0;
  double lat_med_ms = std::nan(""), lat_p99_ms = std::nan(""), lat_max_ms = std::nan("");
  double host_busy_cores = 0, other_busy_cores = 0, load1 = 0;
  double kernel_drops = -1;  // RcvbufErrors in the subscribers' namespace during the case
  int subscribers = 0;
  bool end_seen_by_all = true;
};

struct Options {
  double duration = 20, fps = 30, veth_fps = 15;
  int subscribers = 2, jpeg_quality = 90;
  std::string cases = "bgr-default,bgr-raised,gray-default,gray-raised,mjpeg-default,mjpeg-raised,veth-bgr-default,veth-bgr-raised";
  std::string image = "/usr/share/visp-images-data/ViSP-images/Klimt/Klimt.ppm";
  std::string json_file, md_file;
};

std::string self_exe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  buf[n] = 0;
  return buf;
}

CaseResult run_case(const Case& c, const Options& o, int port, const std::string& exe) {
  CaseResult r;
  r.c = c;
  r.subscribers = o.subscribers;
  const long rmem_default = read_long("/proc/sys/net/core/rmem_default", 212992);
  // "Default": what a socket that never sets SO_RCVBUF has. LCM always sets
  // it when recv_buf_size is given and the kernel doubles what is asked, so
  // ask for half of net.core.rmem_default.
  r.requested_buf = c.raised ? static_cast<long>(kReceiveBufferBytes) : rmem_default / 2;
  r.url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=" + (c.veth ? "1" : "0") +
          "&recv_buf_size=" + std::to_string(r.requested_buf);
  std::unique_ptr<netns::NetnsPair> pair;
  std::vector<std::string> pub_prefix, sub_prefix;
  if (c.veth) {
    std::string why;
    pair = netns::NetnsPair::create("vsgload", &why);
    if (!pair) {
      r.error = "skipped: " + why;
      return r;
    }
    pub_prefix = pair->exec_prefix(pair->a());
    sub_prefix = pair->exec_prefix(pair->b());
  }
  const double fps = c.veth ? o.veth_fps : o.fps;
  auto argv_for = [&](const std::vector<std::string>& prefix, const std::string& role) {
    std::vector<std::string> a = prefix;
    a.insert(a.end(), {exe, "--role", role, "--url", r.url, "--format", c.format, "--fps", std::to_string(fps),
                       "--duration", std::to_string(o.duration), "--jpeg-quality", std::to_string(o.jpeg_quality),
                       "--image", o.image});
    return a;
  };
  const HostCpu cpu0 = host_cpu();
  std::vector<std::unique_ptr<process::ChildProcess>> subs;
  std::string line;
  for (int i = 0; i < o.subscribers; ++i) {
    subs.push_back(start_role(argv_for(sub_prefix, "subscribe")));
    if (!subs.back()->wait_for_output("READY", std::chrono::seconds(60), &line)) {
      r.error = "a subscriber did not start";
      return r;
    }
    r.rcvbuf.push_back(static_cast<int>(num(parse_kv(line), "rcvbuf", -1)));
  }
  const auto pub = start_role(argv_for(pub_prefix, "publish"));
  const auto pub_deadline = clk::now() + std::chrono::duration_cast<clk::duration>(std::chrono::duration<double>(o.duration + 120));
  if (!pub->wait_for_output("RESULT", until(pub_deadline), &line)) {
    r.error = "the publisher did not finish";
    return r;
  }
  auto kv = parse_kv(line);
  r.published = num(kv, "published");
  r.skipped = num(kv, "skipped");
  r.duration = num(kv, "duration_s");
  r.frame_bytes = num(kv, "frame_bytes");
  r.encode_ms = num(kv, "encode_ms_median");
  r.pub_cpu_cores = num(kv, "cpu_s") / std::max(1e-6, r.duration);
  std::vector<double> lat;
  double sub_cpu = 0;
  for (auto& s : subs) {
    if (!s->wait_for_output("RESULT", std::chrono::seconds(20), &line)) {
      s->signal(SIGTERM);  // END never came: report what it has
      if (!s->wait_for_output("RESULT", std::chrono::seconds(20), &line)) {
        r.error = "a subscriber gave no result";
        return r;
      }
    }
    kv = parse_kv(line);
    const double range = num(kv, "range");
    // Frames after the last one it saw and before the end count too.
    const double tail = std::max(0.0, r.published - range);
    r.lost += num(kv, "missing") + tail;
    r.gaps += num(kv, "gaps") + (tail > 0 ? 1 : 0);
    r.duplicates += num(kv, "duplicates");
    r.convert_errors += num(kv, "convert_errors");
    r.rejected += num(kv, "rejected");
    r.decode_ms = std::max(r.decode_ms, num(kv, "decode_ms_median", 0));
    if (num(kv, "end_seen") != 1) r.end_seen_by_all = false;
    r.kernel_drops = std::max(r.kernel_drops, num(kv, "kernel_drops", -1));
    sub_cpu += num(kv, "cpu_s");
    if (s->wait_for_output("LATENCIES_US", std::chrono::seconds(20), &line)) {
      std::istringstream is(line.substr(std::strlen("LATENCIES_US")));
      std::string tok;
      while (std::getline(is, tok, ','))
        if (!tok.empty() && tok != " ") lat.push_back(static_cast<double>(std::atoll(tok.c_str())));
    }
    s->wait(std::chrono::seconds(10));
  }
  pub->signal(SIGTERM);
  pub->wait(std::chrono::seconds(10));
  const HostCpu cpu1 = host_cpu();
  r.sub_cpu_cores = sub_cpu / std::max(1e-6, r.duration) / std::max(1, o.subscribers);
  if (!lat.empty()) {
    r.lat_med_ms = report::percentile(lat, 0.5) * 1e-3;
    r.lat_p99_ms = report::percentile(lat, 0.99) * 1e-3;
    r.lat_max_ms = report::percentile(lat, 1.0) * 1e-3;
  }
  const double wall = std::max(1e-6, cpu1.total - cpu0.total) / static_cast<double>(sysconf(_SC_NPROCESSORS_ONLN));
  r.host_busy_cores = (cpu1.busy - cpu0.busy) / wall;
  r.other_busy_cores = std::max(0.0, r.host_busy_cores - (r.pub_cpu_cores * r.duration + sub_cpu) / wall);
  r.load1 = loadavg1();
  return r;
}

std::string to_json(const std::vector<CaseResult>& rs, const Options& o, const std::string& command, double run_s,
                    const std::string& source) {
  using report::rounded;
  using report::whole_number;
  report::Json j;
  j["benchmark"] = "lcm-load";
  j["command"] = command;
  j["run_time_s"] = rounded(run_s, 1);
  j["width"] = kWidth;
  j["height"] = kHeight;
  j["duration_s"] = rounded(o.duration, 1);
  j["subscribers"] = o.subscribers;
  j["jpeg_quality"] = o.jpeg_quality;
  j["image"] = source;
  j["cores"] = sysconf(_SC_NPROCESSORS_ONLN);
  j["rmem_default"] = read_long("/proc/sys/net/core/rmem_default", -1);
  j["rmem_max"] = read_long("/proc/sys/net/core/rmem_max", -1);
  j["cases"] = report::Json::array();
  for (const auto& r : rs) {
    report::Json c;
    c["name"] = r.c.name;
    c["format"] = r.c.format;
    c["link"] = r.c.veth ? "veth between two network namespaces" : "loopback";
    c["fps"] = rounded(r.c.veth ? o.veth_fps : o.fps, 1);
    c["url"] = r.url;
    if (!r.error.empty()) {
      c["error"] = r.error;
      j["cases"].push_back(c);
      continue;
    }
    c["recv_buf_size_requested"] = r.requested_buf;
    c["so_rcvbuf"] = r.rcvbuf;
    c["subscribers"] = r.subscribers;
    c["published"] = whole_number(r.published);
    c["skipped_late"] = whole_number(r.skipped);
    c["duration_s"] = rounded(r.duration, 2);
    c["frame_bytes"] = whole_number(r.frame_bytes);
    c["encode_ms_median"] = rounded(r.encode_ms, 3);
    c["lost_frames"] = whole_number(r.lost);
    c["sequence_gaps"] = whole_number(r.gaps);
    c["loss_percent"] = rounded(100.0 * r.lost / std::max(1.0, r.published * r.subscribers), 2);
    c["duplicates"] = whole_number(r.duplicates);
    c["convert_errors"] = whole_number(r.convert_errors);
    c["rejected"] = whole_number(r.rejected);
    c["kernel_rcvbuf_drops"] = whole_number(r.kernel_drops >= 0 ? r.kernel_drops : std::nan(""));
    c["end_seen_by_all"] = r.end_seen_by_all;
    c["latency_ms"] = {{"median", rounded(r.lat_med_ms, 3)}, {"p99", rounded(r.lat_p99_ms, 3)},
                       {"max", rounded(r.lat_max_ms, 3)}};
    c["decode_ms_median"] = rounded(r.decode_ms, 3);
    c["publisher_cpu_cores"] = rounded(r.pub_cpu_cores, 3);
    c["subscriber_cpu_cores_each"] = rounded(r.sub_cpu_cores, 3);
    c["host_busy_cores"] = rounded(r.host_busy_cores, 2);
    c["other_processes_busy_cores"] = rounded(r.other_busy_cores, 2);
    c["loadavg_1min"] = rounded(r.load1, 2);
    j["cases"].push_back(c);
  }
  std::ostringstream os;
  report::write_json(os, j);
  return os.str();
}

std::string to_markdown(const std::vector<CaseResult>& rs, const Options& o, const std::string& command, double run_s,
                        const std::string& source) {
  using report::figure_text;
  std::ostringstream m;
  bool loopback = false, veth = false, mjpeg = false;
  for (const auto& r : rs) {
    (r.c.veth ? veth : loopback) = true;
    mjpeg = mjpeg || r.c.format == "mjpeg";
  }
  std::string rates;
  if (loopback) rates += figure_text(o.fps, 0) + " fps on loopback";
  if (veth)
    rates += std::string(loopback ? ", " : "") + figure_text(o.veth_fps, 0) +
             " fps across a veth between two network namespaces (publisher in one, subscribers in the other)";
  m << "Command (" << figure_text(run_s, 0, "s") << "): `" << command << "`\n\n";
  m << "One publisher process, " << o.subscribers << " subscriber processes receiving 640x480 frames through `LcmNode` "
    << "and converting every frame to a `cv::Mat`; " << figure_text(o.duration, 0, "s") << " per case, " << rates << ".";
  if (mjpeg) m << " MJPEG is OpenCV `imencode` at quality " << o.jpeg_quality << ".";
  m << " Image: " << source << ", with per-frame noise (sigma 2). Latency: the publisher's stamp "
    << "(before encoding) to the subscriber's handler. Lost: frames missing from each subscriber's sequence, summed "
    << "over subscribers (loss % of frames x subscribers). CPU in cores (1.0 = one core busy). Host: "
    << sysconf(_SC_NPROCESSORS_ONLN) << " cores, net.core.rmem_default " << read_long("/proc/sys/net/core/rmem_default", -1)
    << ", rmem_max " << read_long("/proc/sys/net/core/rmem_max", -1) << ".\n\n";
  m << "| case | link | fps | recv_buf_size asked | SO_RCVBUF given | frame bytes | frames sent | lost (gaps) | loss | "
       "kernel drops | latency median | p99 | publisher CPU | subscriber CPU (each) | host busy (others) | load 1 min |\n";
  m << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    if (!r.error.empty()) {
      m << "| " << r.c.name << " | " << (r.c.veth ? "veth" : "loopback") << " | | | | | | | | | | | | | | " << r.error
        << " |\n";
      continue;
    }
    const int given = r.rcvbuf.empty() ? -1 : *std::min_element(r.rcvbuf.begin(), r.rcvbuf.end());
    m << "| " << r.c.name << " | " << (r.c.veth ? "veth (2 netns)" : "loopback") << " | "
      << figure_text(r.c.veth ? o.veth_fps : o.fps, 0) << " | " << r.requested_buf << " | "
      << (given > 0 ? std::to_string(given) : "?") << " | " << figure_text(r.frame_bytes, 0) << " | "
      << figure_text(r.published, 0) << " | " << figure_text(r.lost, 0) << " (" << figure_text(r.gaps, 0) << ") | "
      << figure_text(100.0 * r.lost / std::max(1.0, r.published * r.subscribers), 2, "%") << " | "
      << (r.kernel_drops >= 0 ? figure_text(r.kernel_drops, 0) : "?") << " | " << figure_text(r.lat_med_ms, 1, "ms")
      << " | " << figure_text(r.lat_p99_ms, 1, "ms") << " | " << figure_text(r.pub_cpu_cores, 2) << " | "
      << figure_text(r.sub_cpu_cores, 2) << " | " << figure_text(r.host_busy_cores, 2) << " ("
      << figure_text(r.other_busy_cores, 2) << ") | " << figure_text(r.load1, 2) << " |\n";
  }
  m << "\n*default*: `recv_buf_size` is half of net.core.rmem_default, so the socket has what one that never sets "
       "SO_RCVBUF gets (the kernel doubles the value asked and reports the double); *raised*: the project's 8 MiB "
       "(`LcmNode`'s default), granted only up to net.core.rmem_max, which `./vsgrasp setup` raises to 8 MiB. "
       "Across the veth the URL needs `ttl=1` (or more): with the project's default `ttl=0` no datagram leaves "
       "its network namespace. *host busy*: all CPU time on the host during the case, in cores; *others*: the part not spent by "
       "the bench's processes. *kernel drops*: UDP datagrams (LCM fragments) the kernel dropped for a full receive "
       "buffer in the subscribers' network namespace during the case (`/proc/net/snmp` RcvbufErrors; on loopback "
       "this counts every process on the host).\n";
  return m.str();
}

bool parse_case(const std::string& name, Case* c) {
  c->name = name;
  std::string rest = name;
  if (rest.rfind("veth-", 0) == 0) {
    c->veth = true;
    rest = rest.substr(5);
  }
  const auto dash = rest.find('-');
  if (dash == std::string::npos) return false;
  c->format = rest.substr(0, dash);
  const std::string buf = rest.substr(dash + 1);
  if (c->format != "bgr" && c->format != "gray" && c->format != "mjpeg") return false;
  if (buf != "default" && buf != "raised") return false;
  c->raised = buf == "raised";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-lcm-load-bench: 640x480 images through LCM at the camera rate: loss, latency, CPU"};
  Options o;
  RoleOptions role_opt;
  std::string role;
  app.add_option("--duration", o.duration, "seconds of publishing per case")->check(CLI::Range(1.0, 600.0))->capture_default_str();
  app.add_option("--fps", o.fps, "frame rate on loopback")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  app.add_option("--veth-fps", o.veth_fps, "frame rate across the veth")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  app.add_option("--subscribers", o.subscribers, "subscriber processes")->check(CLI::Range(1, 8))->capture_default_str();
  app.add_option("--jpeg-quality", o.jpeg_quality, "MJPEG quality (OpenCV imencode)")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--cases", o.cases,
                 "comma-separated: {bgr,gray,mjpeg}-{default,raised}, veth-{bgr,gray,mjpeg}-{default,raised}")
      ->capture_default_str();
  app.add_option("--image", o.image, "picture to send (scaled and cropped to 640x480)")->capture_default_str();
  app.add_option("--json", o.json_file, "also write the JSON here");
  app.add_option("--report-md", o.md_file, "write a Markdown fragment (table and command line) here");
  // The child processes' roles (the bench starts itself).
  auto* g = app.add_option_group("");
  g->add_option("--role", role);
  g->add_option("--url", role_opt.url);
  g->add_option("--format", role_opt.format);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  set_log_name("vsgrasp-lcm-load-bench");
  set_log_level(LogLevel::Warn);
  install_shutdown_handlers();
  if (!role.empty()) {
    role_opt.fps = o.fps;
    role_opt.duration = o.duration;
    role_opt.jpeg_quality = o.jpeg_quality;
    role_opt.image = o.image;
    if (role == "publish") return run_publisher(role_opt);
    if (role == "subscribe") return run_subscriber(role_opt);
    std::fprintf(stderr, "vsgrasp-lcm-load-bench: unknown role '%s'\n", role.c_str());
    return 2;
  }
  std::vector<Case> cases;
  {
    std::istringstream is(o.cases);
    std::string name;
    while (std::getline(is, name, ',')) {
      if (name.empty()) continue;
      Case c;
      if (!parse_case(name, &c)) {
        std::fprintf(stderr, "vsgrasp-lcm-load-bench: unknown case '%s' (see --help)\n", name.c_str());
        return 2;
      }
      cases.push_back(c);
    }
  }
  if (cases.empty()) {
    std::fprintf(stderr, "vsgrasp-lcm-load-bench: no cases\n");
    return 2;
  }
  std::vector<std::string> words = {"build/bin/vsgrasp-lcm-load-bench"};
  words.insert(words.end(), argv + 1, argv + argc);
  const std::string command = process::command_as_typed(words);
  const std::string exe = self_exe();
  std::string source;
  base_frame(o.image, &source);
  // Ports of this run only (60000-63999), one per case.
  const int port0 = 60000 + static_cast<int>(getpid() % 500) * 8;
  const auto t0 = clk::now();
  std::vector<CaseResult> results;
  for (std::size_t i = 0; i < cases.size() && !shutdown_requested(); ++i) {
    std::fprintf(stderr, "[lcm-load] %s: %.0f s ...\n", cases[i].name.c_str(), o.duration);
    results.push_back(run_case(cases[i], o, port0 + static_cast<int>(i), exe));
    const auto& r = results.back();
    if (!r.error.empty())
      std::fprintf(stderr, "[lcm-load] %s: %s\n", r.c.name.c_str(), r.error.c_str());
    else
      std::fprintf(stderr, "[lcm-load] %s: %.0f sent, %.0f lost, latency %.1f / %.1f ms, host busy %.2f cores\n",
                   r.c.name.c_str(), r.published, r.lost, r.lat_med_ms, r.lat_p99_ms, r.host_busy_cores);
  }
  const double run_s = seconds_since(t0);
  const std::string json = to_json(results, o, command, run_s, source);
  std::fputs(json.c_str(), stdout);
  bool ok = true;
  auto write = [&](const std::string& path, const std::string& text) {
    if (path.empty()) return;
    std::ofstream f(path);
    f << text;
    f.close();
    if (!f) {
      std::fprintf(stderr, "vsgrasp-lcm-load-bench: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
      ok = false;
    }
  };
  write(o.json_file, json);
  write(o.md_file, to_markdown(results, o, command, run_s, source));
  for (const auto& r : results)
    if (!r.error.empty() && r.error.rfind("skipped", 0) != 0) ok = false;
  return ok ? 0 : 1;
}
