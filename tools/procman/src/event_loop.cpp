#include "vsgrasp/procman/event_loop.hpp"

#include <poll.h>

#include <algorithm>
#include <vector>

namespace vsgrasp::procman {

bool run_loop_once(LcmNode& node, ProcessTable* table, int max_wait_ms, int extra_fd) {
  std::vector<pollfd> pfds;
  const int lcm_fd = node.raw().getFileno();
  pfds.push_back(pollfd{lcm_fd, POLLIN, 0});
  if (extra_fd >= 0) pfds.push_back(pollfd{extra_fd, POLLIN, 0});
  const std::size_t first_table = pfds.size();
  if (table)
    for (int fd : table->fds()) pfds.push_back(pollfd{fd, POLLIN, 0});
  ::poll(pfds.data(), pfds.size(), std::max(0, max_wait_ms));
  bool extra = false;
  std::vector<int> readable;
  for (std::size_t i = 0; i < pfds.size(); ++i) {
    if (!(pfds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    if (i == 0) {
      // everything already queued, without waiting again
      for (int n = 0; n < 1000 && node.handle(0) > 0; ++n) {
      }
    } else if (pfds[i].fd == extra_fd && i < first_table) {
      extra = true;
    } else {
      readable.push_back(pfds[i].fd);
    }
  }
  if (table) table->service(readable);
  return extra;
}

}  // namespace vsgrasp::procman
