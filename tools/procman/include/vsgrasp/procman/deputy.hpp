#pragma once
// The deputy: carries out a sheriff's orders2_t with a ProcessTable and
// reports on PMD_INFO2 / PMD_PRINTF, following libbot2's procman_deputy:
//  - start a stopped command whenever desired_runid differs from the run id it
//    last started and force_quit is 0; stop a running one when force_quit is
//    set or the run ids differ (it is then started again for the new run id);
//  - commands missing from the orders are stopped and removed;
//  - info2_t every second and after every change;
//  - for its first 1.5 s it only listens for another deputy of the same name
//    (discovery_t / info2_t) and gives up if there is one.
#include <functional>
#include <map>
#include <string>

#include "bot_procman/discovery_t.hpp"
#include "bot_procman/info2_t.hpp"
#include "bot_procman/orders2_t.hpp"
#include "bot_procman/printf_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/procman/process_table.hpp"

namespace vsgrasp::procman {

struct DeputyOutputs {
  std::function<void(const bot_procman::info2_t&)> info;
  std::function<void(const bot_procman::printf_t&)> printf;
  std::function<void(const bot_procman::discovery_t&)> discovery;
  // A complete line of a command's output, for the deputy's own terminal.
  std::function<void(const std::string& command_name, const std::string& line)> terminal_line;
};

class Deputy {
 public:
  Deputy(std::string name, DeputyOutputs out);
  // Subscribes to the procman channels and publishes through `node`.
  static DeputyOutputs lcm_outputs(LcmNode& node);
  void subscribe(LcmNode& node);

  const std::string& name() const { return name_; }
  ProcessTable& table() { return table_; }

  void handle_orders(const bot_procman::orders2_t& orders);
  void handle_discovery(const bot_procman::discovery_t& msg);
  void handle_info(const bot_procman::info2_t& msg);

  // Timers: discovery, the 1 Hz report, and the process table (no waiting).
  void tick();
  bot_procman::info2_t make_info() const;
  void send_info();

  bool discovering() const;
  // Another deputy of this name was found: the caller should exit (code 2).
  bool conflict() const { return conflict_; }

  // Stops every command (stop signal, then SIGKILL); done() once none runs.
  void begin_shutdown();
  bool shutdown_done() const { return shutting_down_ && !const_cast<ProcessTable&>(table_).any_running(); }

 private:
  void say(int32_t sheriff_id, const std::string& text);
  void flush_line(const ManagedCommand& cmd, bool partial_too);

  std::string name_;
  DeputyOutputs out_;
  ProcessTable table_;
  int64_t start_utime_;
  int64_t last_discovery_utime_ = 0;
  int64_t last_info_utime_ = 0;
  bool discovery_done_ = false;
  bool conflict_ = false;
  bool shutting_down_ = false;
  bool changed_ = false;
  std::map<int32_t, std::string> partial_lines_;
  mutable uint64_t prev_busy_ = 0, prev_total_ = 0;
  mutable float load_ = 0;
};

}  // namespace vsgrasp::procman
