#include "core/backend/tcp_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace restock {
namespace {

std::string Where(const std::string& host, int port) { return host + ":" + std::to_string(port); }
std::string Cause() { return std::strerror(errno); }

int TimeoutMs(double timeout_s) {
  if (!(timeout_s > 0)) return 0;
  return static_cast<int>(std::min(std::ceil(timeout_s * 1000), 2e9));
}

// Waits for `events` on `fd`; true when they came within the timeout. EINTR restarts the wait.
Expected<bool> Wait(int fd, short events, double timeout_s) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int rc = ::poll(&p, 1, TimeoutMs(timeout_s));
    if (rc >= 0) return rc > 0;
    if (errno != EINTR) return MakeError(ErrorCode::kLinkLost, "poll: " + Cause());
  }
}

}  // namespace

// ---- TcpStream ----

TcpStream::TcpStream(int fd) : fd_(fd) {
  const int one = 1;
  (void)::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}
TcpStream::TcpStream(TcpStream&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
TcpStream& TcpStream::operator=(TcpStream&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}
TcpStream::~TcpStream() { Close(); }

void TcpStream::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void TcpStream::Shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

Expected<TcpStream> TcpStream::Connect(const std::string& host, int port, double timeout_s) {
  if (port <= 0 || port > 65535) return MakeError(ErrorCode::kInvalidArgument, "port " + std::to_string(port) + " is outside 1..65535");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); rc != 0)
    return MakeError(ErrorCode::kNotFound, "cannot resolve " + Where(host, port) + ": " + gai_strerror(rc));
  const sockaddr_in address = *reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  ::freeaddrinfo(found);
  TcpStream s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!s.open()) return MakeError(ErrorCode::kUnavailable, "socket: " + Cause());
  // Non-blocking connect, so the timeout holds even when the host drops our SYN.
  const int flags = ::fcntl(s.fd_, F_GETFL);
  ::fcntl(s.fd_, F_SETFL, flags | O_NONBLOCK);
  if (::connect(s.fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 && errno != EINPROGRESS)
    return MakeError(ErrorCode::kLinkLost, "cannot connect to " + Where(host, port) + ": " + Cause());
  auto ready = Wait(s.fd_, POLLOUT, timeout_s);
  if (!ready.ok()) return ready.error();
  if (!ready.value()) return MakeError(ErrorCode::kTimeout, "no answer from " + Where(host, port) + " within " + std::to_string(timeout_s) + " s");
  int err = 0;
  socklen_t len = sizeof(err);
  ::getsockopt(s.fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) return MakeError(ErrorCode::kLinkLost, "cannot connect to " + Where(host, port) + ": " + std::strerror(err));
  ::fcntl(s.fd_, F_SETFL, flags);
  return s;
}

Status TcpStream::SendAll(const std::vector<uint8_t>& bytes) {
  size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return MakeError(ErrorCode::kLinkLost, "send: " + Cause());
    sent += static_cast<size_t>(n);
  }
  return Status::Ok();
}

Expected<size_t> TcpStream::Receive(uint8_t* buffer, size_t capacity, double timeout_s) {
  auto ready = Wait(fd_, POLLIN, timeout_s);
  if (!ready.ok()) return ready.error();
  if (!ready.value()) return size_t{0};
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer, capacity, 0);
    if (n > 0) return static_cast<size_t>(n);
    if (n == 0) return MakeError(ErrorCode::kLinkLost, "the peer closed the connection");
    if (errno != EINTR) return MakeError(ErrorCode::kLinkLost, "recv: " + Cause());
  }
}

// ---- TcpListener ----

TcpListener::TcpListener(TcpListener&& other) noexcept : fd_(other.fd_), port_(other.port_) { other.fd_ = -1; }
TcpListener& TcpListener::operator=(TcpListener&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    port_ = other.port_;
    other.fd_ = -1;
  }
  return *this;
}
TcpListener::~TcpListener() {
  if (fd_ >= 0) ::close(fd_);
}

Expected<TcpListener> TcpListener::Listen(const std::string& host, int port) {
  if (port < 0 || port > 65535) return MakeError(ErrorCode::kInvalidArgument, "port " + std::to_string(port) + " is outside 0..65535");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1)
    return MakeError(ErrorCode::kInvalidArgument, "host '" + host + "' is not an IPv4 address");
  TcpListener l;
  l.fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (l.fd_ < 0) return MakeError(ErrorCode::kUnavailable, "socket: " + Cause());
  const int one = 1;
  ::setsockopt(l.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (::bind(l.fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0)
    return MakeError(ErrorCode::kUnavailable, "cannot listen on " + Where(host, port) + ": " + Cause());
  if (::listen(l.fd_, 4) != 0) return MakeError(ErrorCode::kUnavailable, "listen on " + Where(host, port) + ": " + Cause());
  socklen_t len = sizeof(address);
  ::getsockname(l.fd_, reinterpret_cast<sockaddr*>(&address), &len);
  l.port_ = ntohs(address.sin_port);
  return l;
}

Expected<std::optional<TcpStream>> TcpListener::Accept(double timeout_s) {
  auto ready = Wait(fd_, POLLIN, timeout_s);
  if (!ready.ok()) return ready.error();
  if (!ready.value()) return std::optional<TcpStream>();
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) {
    if (errno == EINTR || errno == ECONNABORTED) return std::optional<TcpStream>();
    return MakeError(ErrorCode::kUnavailable, "accept: " + Cause());
  }
  return std::optional<TcpStream>(TcpStream(fd));
}

// ---- MessageChannel ----

MessageChannel::MessageChannel(TcpStream stream, simple_message::ByteOrder order, int32_t max_length, std::string name)
    : stream_(std::move(stream)), order_(order), framer_(order, max_length), name_(std::move(name)) {}

MessageChannel& MessageChannel::operator=(MessageChannel&& other) noexcept {
  stream_ = std::move(other.stream_);
  order_ = other.order_;
  framer_ = std::move(other.framer_);
  name_ = std::move(other.name_);
  broken_ = other.broken_.load();
  return *this;
}

Status MessageChannel::Send(const simple_message::Message& message) {
  if (!open()) return MakeError(ErrorCode::kLinkLost, name_ + ": not connected");
  Status s = stream_.SendAll(simple_message::Encode(message, order_));
  if (!s.ok()) {
    broken_ = true;
    return MakeError(ErrorCode::kLinkLost, name_ + ": " + s.error().message);
  }
  return s;
}

Expected<std::optional<simple_message::Message>> MessageChannel::Buffered() {
  auto next = framer_.Next();
  if (!next.ok()) {
    broken_ = true;
    return MakeError(next.error().code, name_ + ": " + next.error().message);
  }
  return next;
}

Expected<std::optional<simple_message::Message>> MessageChannel::Receive(double timeout_s) {
  if (!open()) return MakeError(ErrorCode::kLinkLost, name_ + ": not connected");
  auto buffered = Buffered();
  if (!buffered.ok() || buffered.value()) return buffered;
  uint8_t chunk[1 << 16];
  auto n = stream_.Receive(chunk, sizeof(chunk), timeout_s);
  if (!n.ok()) {
    broken_ = true;
    return MakeError(n.error().code, name_ + ": " + n.error().message);
  }
  framer_.Append(chunk, n.value());
  return Buffered();
}

}  // namespace restock
