// A loopback proxy for a cell's three links (motion, state, sensors) that makes them worse on
// purpose: latency, jitter, TCP-style loss and disconnects, for the tests and `restock bench link`.
//
// It forwards whole Simple Message messages (the three links share that framing) in order, each
// delayed by latency + jitter; a message never overtakes the one before it, as on a TCP stream.
// Loss on TCP is not a missing message but a retransmission: a "lost" message arrives one
// retransmission timeout late (Linux's minimum RTO, 200 ms), holding back those behind it.
// A disconnect closes both sides of every link at once, or of one link.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/backend/simple_message.h"
#include "core/backend/tcp_link.h"
#include "core/common/expected.h"

namespace restock {

struct LinkFaults {
  double latency_s = 0;          // one way, each direction
  double jitter_s = 0;           // uniform in [0, jitter] on top, drawn per message
  double loss = 0;               // probability that a message needs a retransmission
  double retransmit_s = 0.2;     // what a lost message waits (Linux's minimum RTO)
  uint64_t seed = 1;             // for jitter and loss
};

class LinkProxy {
 public:
  /// Listens on three consecutive free loopback ports and forwards them to `cell_host`:`cell_port`
  /// (motion), +1 (state), +2 (sensors). `order` is the Simple Message links' byte order.
  static Expected<std::unique_ptr<LinkProxy>> Start(const std::string& cell_host, int cell_port, const LinkFaults& faults,
                                                    simple_message::ByteOrder order = simple_message::ByteOrder::kLittleEndian);
  ~LinkProxy();
  LinkProxy(const LinkProxy&) = delete;
  LinkProxy& operator=(const LinkProxy&) = delete;

  /// The motion port a client connects to (state +1, sensors +2).
  int port() const { return port_; }
  /// Closes both sides of link `link` (0 motion, 1 state, 2 sensors), or of all of them (-1), now.
  void Disconnect(int link = -1);
  /// Messages forwarded, and those that waited a retransmission.
  long forwarded() const { return forwarded_; }
  long retransmitted() const { return retransmitted_; }

 private:
  LinkProxy() = default;
  void Loop();

  std::string cell_host_;
  int cell_port_ = 0, port_ = 0;
  LinkFaults faults_;
  simple_message::ByteOrder order_ = simple_message::ByteOrder::kLittleEndian;
  TcpListener listeners_[3];
  std::mutex mutex_;           // guards cut_
  std::vector<int> cut_;       // links to close, asked from another thread
  std::atomic<bool> stop_{false};
  std::atomic<long> forwarded_{0}, retransmitted_{0};
  std::thread thread_;
};

}  // namespace restock
