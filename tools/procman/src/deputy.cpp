#include "vsgrasp/procman/deputy.hpp"

#include <unistd.h>

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/procman/proc_stats.hpp"
#include "vsgrasp/procman/protocol.hpp"

namespace vsgrasp::procman {

Deputy::Deputy(std::string name, DeputyOutputs out) : name_(std::move(name)), out_(std::move(out)) {
  start_utime_ = now_utime();
  table_.on_output([this](const ManagedCommand& c, const std::string& text) {
    say(c.sheriff_id, text);
    std::string& buf = partial_lines_[c.sheriff_id];
    buf += text;
    flush_line(c, false);
  });
  table_.on_notice([this](const ManagedCommand& c, const std::string& text) {
    say(c.sheriff_id, text);
    if (out_.terminal_line) {
      std::string t = text;
      while (!t.empty() && t.back() == '\n') t.pop_back();
      out_.terminal_line(c.name, "procman: " + t);
    }
  });
  table_.on_change([this](const ManagedCommand& c) {
    if (c.pid == 0) flush_line(c, true);
    changed_ = true;
  });
}

void Deputy::flush_line(const ManagedCommand& c, bool partial_too) {
  auto it = partial_lines_.find(c.sheriff_id);
  if (it == partial_lines_.end()) return;
  std::string& buf = it->second;
  std::size_t nl;
  while ((nl = buf.find('\n')) != std::string::npos) {
    std::string line = buf.substr(0, nl);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (out_.terminal_line) out_.terminal_line(c.name, line);
    buf.erase(0, nl + 1);
  }
  if (partial_too && !buf.empty()) {
    if (out_.terminal_line) out_.terminal_line(c.name, buf);
    buf.clear();
  }
}

DeputyOutputs Deputy::lcm_outputs(LcmNode& node) {
  DeputyOutputs o;
  o.info = [&node](const bot_procman::info2_t& m) { node.publish(kInfoChannel, m); };
  o.printf = [&node](const bot_procman::printf_t& m) { node.publish(kPrintfChannel, m); };
  o.discovery = [&node](const bot_procman::discovery_t& m) { node.publish(kDiscoverChannel, m); };
  return o;
}

void Deputy::subscribe(LcmNode& node) {
  node.subscribe<bot_procman::orders2_t>(kOrdersChannel, [this](const bot_procman::orders2_t& m, const MessageInfo&) {
    handle_orders(m);
  });
  node.subscribe<bot_procman::discovery_t>(kDiscoverChannel,
                                           [this](const bot_procman::discovery_t& m, const MessageInfo&) { handle_discovery(m); });
  node.subscribe<bot_procman::info2_t>(kInfoChannel, [this](const bot_procman::info2_t& m, const MessageInfo&) { handle_info(m); });
}

bool Deputy::discovering() const { return now_utime() < start_utime_ + kDiscoveryTimeUs; }

void Deputy::say(int32_t sheriff_id, const std::string& text) {
  if (!out_.printf) return;
  bot_procman::printf_t m;
  m.utime = now_utime();
  m.deputy_name = name_;
  m.sheriff_id = sheriff_id;
  m.text = text;
  out_.printf(m);
}

void Deputy::handle_discovery(const bot_procman::discovery_t& msg) {
  if (discovering()) {
    if (msg.host == name_ && msg.nonce != static_cast<int64_t>(getpid())) {
      log_error("another deputy named ", name_, " is running: giving up to avoid conflicts");
      conflict_ = true;
    }
  } else {
    send_info();  // a sheriff asks who is there
  }
}

void Deputy::handle_info(const bot_procman::info2_t& msg) {
  if (discovering() && msg.host == name_) {
    log_error("another deputy named ", name_, " reports on ", kInfoChannel, ": giving up to avoid conflicts");
    conflict_ = true;
  }
}

void Deputy::handle_orders(const bot_procman::orders2_t& orders) {
  if (shutting_down_ || discovering() || conflict_) return;
  if (orders.host != name_) return;
  const int64_t now = now_utime();
  if (now - orders.utime > kMaxOrdersAgeUs) {
    for (const auto& c : orders.cmds)
      say(c.sheriff_id, "ignoring stale orders (utime " + std::to_string((now - orders.utime) / 1000000) +
                            " s ago): check the clocks\n");
    return;
  }
  bool action = false;
  for (const auto& order : orders.cmds) {
    ManagedCommand* cmd = table_.find(order.sheriff_id);
    if (!cmd) {
      ManagedCommand spec;
      spec.sheriff_id = order.sheriff_id;
      spec.name = order.cmd.command_name;
      spec.exec = order.cmd.exec_str;
      spec.group = order.cmd.group;
      spec.auto_respawn = order.cmd.auto_respawn != 0;
      spec.stop_signal = order.cmd.stop_signal > 0 ? order.cmd.stop_signal : 2;
      spec.stop_time_allowed = order.cmd.stop_time_allowed > 0 ? order.cmd.stop_time_allowed : 7.0;
      cmd = &table_.add(std::move(spec));
      action = true;
    }
    // attribute changes apply from the next start (as in libbot2)
    if (cmd->exec != order.cmd.exec_str) { cmd->exec = order.cmd.exec_str; action = true; }
    if (cmd->name != order.cmd.command_name) { cmd->name = order.cmd.command_name; action = true; }
    if (cmd->group != order.cmd.group) { cmd->group = order.cmd.group; action = true; }
    cmd->auto_respawn = order.cmd.auto_respawn != 0;
    if (order.cmd.stop_signal > 0) cmd->stop_signal = order.cmd.stop_signal;
    if (order.cmd.stop_time_allowed > 0) cmd->stop_time_allowed = order.cmd.stop_time_allowed;
    cmd->remove_requested = false;

    const bool force_quit = order.force_quit != 0;
    cmd->should_be_stopped = force_quit;
    if (!cmd->running() && cmd->actual_runid != order.desired_runid && !force_quit) {
      table_.start(*cmd, order.desired_runid);
      action = true;
    } else if (cmd->running() && (force_quit || order.desired_runid != cmd->actual_runid)) {
      table_.stop(*cmd);
      action = true;
    } else if (!cmd->running()) {
      // nothing to run: adopt the run id (libbot2 does), and a stop cancels
      // a pending respawn
      cmd->actual_runid = order.desired_runid;
      if (force_quit) cmd->respawn_at_s = -1;
    }
  }
  // commands the sheriff no longer lists: stop, then remove
  std::vector<int32_t> orphans;
  for (auto& c : table_.commands()) {
    bool listed = false;
    for (const auto& order : orders.cmds) listed = listed || order.sheriff_id == c.sheriff_id;
    if (!listed) orphans.push_back(c.sheriff_id);
  }
  for (int32_t id : orphans) {
    ManagedCommand* c = table_.find(id);
    if (c->running()) {
      c->remove_requested = true;
      table_.stop(*c);
    } else {
      partial_lines_.erase(id);
      table_.remove(id);
    }
    action = true;
  }
  if (action) send_info();
}

bot_procman::info2_t Deputy::make_info() const {
  bot_procman::info2_t m;
  m.utime = now_utime();
  m.host = name_;
  m.cpu_load = 0;
  m.phys_mem_total_bytes = m.phys_mem_free_bytes = m.swap_total_bytes = m.swap_free_bytes = 0;
  if (const auto h = read_host_stats()) {
    m.phys_mem_total_bytes = h->mem_total;
    m.phys_mem_free_bytes = h->mem_free;
    m.swap_total_bytes = h->swap_total;
    m.swap_free_bytes = h->swap_free;
  }
  if (const auto h = read_host_stats()) {
    if (prev_total_ && h->total_jiffies > prev_total_)
      load_ = cpu_share(h->busy_jiffies - prev_busy_, h->total_jiffies - prev_total_);
    prev_busy_ = h->busy_jiffies;
    prev_total_ = h->total_jiffies;
  }
  m.cpu_load = load_;
  for (const auto& c : const_cast<ProcessTable&>(table_).commands()) {
    bot_procman::deputy_cmd2_t d;
    d.cmd = make_command2(c.exec, c.name, c.group, c.auto_respawn, c.stop_signal, c.stop_time_allowed);
    d.pid = c.pid;
    d.actual_runid = c.actual_runid;
    d.exit_code = c.exit_status;
    d.cpu_usage = c.cpu_usage;
    d.mem_vsize_bytes = c.mem_vsize;
    d.mem_rss_bytes = c.mem_rss;
    d.sheriff_id = c.sheriff_id;
    m.cmds.push_back(std::move(d));
  }
  m.ncmds = static_cast<int32_t>(m.cmds.size());
  m.num_options = 0;
  return m;
}

void Deputy::send_info() {
  if (discovering()) return;
  if (out_.info) out_.info(make_info());
  last_info_utime_ = now_utime();
  changed_ = false;
}

void Deputy::tick() {
  const int64_t now = now_utime();
  if (discovering()) {
    if (now - last_discovery_utime_ >= kDiscoveryPeriodUs && out_.discovery) {
      bot_procman::discovery_t d;
      d.utime = now;
      d.host = name_;
      d.nonce = getpid();
      out_.discovery(d);
      last_discovery_utime_ = now;
    }
  } else if (!discovery_done_) {
    discovery_done_ = true;
    table_.update_usage();
    send_info();
  }
  table_.service({});
  // commands removed by the sheriff once they have stopped
  std::vector<int32_t> gone;
  for (auto& c : table_.commands())
    if (c.remove_requested && !c.running()) gone.push_back(c.sheriff_id);
  for (int32_t id : gone) {
    partial_lines_.erase(id);
    table_.remove(id);
    changed_ = true;
  }
  if (!discovering()) {
    if (now - last_info_utime_ >= 1000000) {
      table_.update_usage();
      send_info();
    } else if (changed_) {
      send_info();
    }
  }
}

void Deputy::begin_shutdown() {
  shutting_down_ = true;
  table_.stop_all();
}

}  // namespace vsgrasp::procman
