#include "core/backend/link_proxy.h"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <random>

#include "core/backend/sensor_link.h"

namespace restock {
namespace {

using Clock = std::chrono::steady_clock;

struct Pending {
  Clock::time_point at;
  simple_message::Message message;
};

// One direction of one link: what arrived, waiting for its delivery time.
struct Direction {
  std::deque<Pending> queue;
  Clock::time_point last_at{};
};

struct Pair {
  MessageChannel client, cell;
  Direction up, down;  // client to cell, cell to client
  bool open() const { return client.open() && cell.open(); }
  void Close() {
    client.stream().Close();
    cell.stream().Close();
    up.queue.clear();
    down.queue.clear();
  }
};

}  // namespace

Expected<std::unique_ptr<LinkProxy>> LinkProxy::Start(const std::string& cell_host, int cell_port, const LinkFaults& faults,
                                                      simple_message::ByteOrder order) {
  if (!(faults.latency_s >= 0) || !(faults.jitter_s >= 0) || !(faults.loss >= 0 && faults.loss <= 1) || !(faults.retransmit_s >= 0))
    return MakeError(ErrorCode::kInvalidArgument, "link proxy: latency, jitter and retransmission must be >= 0 and loss in [0, 1]");
  std::unique_ptr<LinkProxy> p(new LinkProxy());
  p->cell_host_ = cell_host;
  p->cell_port_ = cell_port;
  p->faults_ = faults;
  p->order_ = order;
  // Three consecutive free ports: try bases upwards from the cell's own.
  for (int base = cell_port + 3; base < 65533; base += 3) {
    bool all = true;
    for (int k = 0; k < 3 && all; ++k) {
      auto l = TcpListener::Listen("127.0.0.1", base + k);
      if (l.ok()) p->listeners_[k] = std::move(l).value();
      else all = false;
    }
    if (all) {
      p->port_ = base;
      p->thread_ = std::thread([raw = p.get()] { raw->Loop(); });
      return p;
    }
  }
  return MakeError(ErrorCode::kUnavailable, "link proxy: no three consecutive free ports above " + std::to_string(cell_port));
}

LinkProxy::~LinkProxy() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LinkProxy::Disconnect(int link) {
  std::lock_guard<std::mutex> lock(mutex_);
  cut_.push_back(link);
}

void LinkProxy::Loop() {
  Pair pairs[3];
  std::mt19937_64 rng(faults_.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  auto delay = [&] {
    double d = faults_.latency_s + faults_.jitter_s * unit(rng);
    if (faults_.loss > 0 && unit(rng) < faults_.loss) {
      d += faults_.retransmit_s;
      ++retransmitted_;
    }
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d));
  };
  auto enqueue = [&](Direction& dir, simple_message::Message m) {
    // In order, as TCP delivers: never before the message ahead of it.
    const Clock::time_point at = std::max(Clock::now() + delay(), dir.last_at);
    dir.last_at = at;
    dir.queue.push_back({at, std::move(m)});
  };
  while (!stop_) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int link : cut_)
        for (int k = 0; k < 3; ++k)
          if (link < 0 || link == k) pairs[k].Close();
      cut_.clear();
    }
    // New clients: each gets its own connection to the cell.
    for (int k = 0; k < 3; ++k) {
      auto c = listeners_[k].Accept(0);
      if (!c.ok() || !c.value()) continue;
      auto cell = TcpStream::Connect(cell_host_, cell_port_ + k, 2.0);
      if (!cell.ok()) continue;  // the client sees its connection close
      const bool sensor = k == 2;
      const auto order = sensor ? sensor_link::kOrder : order_;
      const int32_t max = sensor ? sensor_link::kMaxLength : 4096;
      pairs[k].Close();
      pairs[k].client = MessageChannel(std::move(*c.value()), order, max, "proxy client");
      pairs[k].cell = MessageChannel(std::move(cell).value(), order, max, "proxy cell");
    }
    // Read what arrived; deliver what is due.
    pollfd fds[6];
    MessageChannel* channels[6];
    Direction* into[6];
    int n = 0;
    for (Pair& p : pairs) {
      if (!p.open()) continue;
      fds[n] = {p.client.stream().fd(), POLLIN, 0}, channels[n] = &p.client, into[n++] = &p.up;
      fds[n] = {p.cell.stream().fd(), POLLIN, 0}, channels[n] = &p.cell, into[n++] = &p.down;
    }
    ::poll(fds, static_cast<nfds_t>(n), 1);
    for (int i = 0; i < n; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto m = channels[i]->Receive(0);
      while (m.ok() && m.value()) {
        enqueue(*into[i], std::move(*m.value()));
        m = channels[i]->Buffered();
      }
    }
    const Clock::time_point now = Clock::now();
    for (Pair& p : pairs) {
      if (!p.client.stream().open()) continue;
      if (!p.open()) {  // one side went away: so does the other
        p.Close();
        continue;
      }
      for (auto [dir, to] : {std::pair<Direction*, MessageChannel*>{&p.up, &p.cell}, {&p.down, &p.client}})
        while (!dir->queue.empty() && dir->queue.front().at <= now) {
          if (!to->Send(dir->queue.front().message).ok()) break;
          dir->queue.pop_front();
          ++forwarded_;
        }
    }
  }
}

}  // namespace restock
