// Blocking TCP streams with deadlines (POSIX sockets), and a Simple Message channel over one: the
// transport of every link in core/backend/. Each socket has one owner; moving it moves the fd.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "core/backend/simple_message.h"
#include "core/common/expected.h"

namespace restock {

/// A connected stream socket with TCP_NODELAY (a 50 Hz set point must not wait for Nagle).
class TcpStream {
 public:
  TcpStream() = default;
  explicit TcpStream(int fd);
  TcpStream(TcpStream&& other) noexcept;
  TcpStream& operator=(TcpStream&& other) noexcept;
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;
  ~TcpStream();

  /// Connects within `timeout_s`; the error names the host, the port and the cause.
  static Expected<TcpStream> Connect(const std::string& host, int port, double timeout_s);

  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  /// Sends every byte (or fails: the peer closed, or the link broke).
  Status SendAll(const std::vector<uint8_t>& bytes);
  /// Waits up to `timeout_s` for bytes; returns how many arrived (0: none in time). A closed peer
  /// is kLinkLost.
  Expected<size_t> Receive(uint8_t* buffer, size_t capacity, double timeout_s);
  /// Ends both directions now (the peer sees the close); the fd stays owned until destruction.
  void Shutdown();
  void Close();

 private:
  int fd_ = -1;
};

/// A listening socket.
class TcpListener {
 public:
  TcpListener() = default;
  TcpListener(TcpListener&& other) noexcept;
  TcpListener& operator=(TcpListener&& other) noexcept;
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  ~TcpListener();

  /// Binds `host`:`port` (port 0: any free port) with SO_REUSEADDR.
  static Expected<TcpListener> Listen(const std::string& host, int port);
  /// A client that connected within `timeout_s`, or nothing.
  Expected<std::optional<TcpStream>> Accept(double timeout_s);
  int port() const { return port_; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

/// One Simple Message connection: a stream, a framer, and the byte order both ends agreed on.
class MessageChannel {
 public:
  MessageChannel() = default;
  MessageChannel(TcpStream stream, simple_message::ByteOrder order, int32_t max_length, std::string name);
  MessageChannel(MessageChannel&& other) noexcept { *this = std::move(other); }
  MessageChannel& operator=(MessageChannel&& other) noexcept;

  bool open() const { return stream_.open() && !broken_; }
  const std::string& name() const { return name_; }
  Status Send(const simple_message::Message& message);
  /// The next whole message within `timeout_s`, or nothing. A malformed length or a closed peer is
  /// an error, after which the channel is broken.
  Expected<std::optional<simple_message::Message>> Receive(double timeout_s);
  /// A message already buffered, without reading the socket.
  Expected<std::optional<simple_message::Message>> Buffered();
  TcpStream& stream() { return stream_; }

 private:
  TcpStream stream_;
  simple_message::ByteOrder order_ = simple_message::ByteOrder::kLittleEndian;
  simple_message::Framer framer_{simple_message::ByteOrder::kLittleEndian, 4096};
  std::string name_;
  std::atomic<bool> broken_{false};  // set by a failed send or receive, which two threads may do
};

}  // namespace restock
