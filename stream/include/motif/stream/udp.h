// SPDX-License-Identifier: MIT
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "motif/util/result.h"

namespace motif::stream {

// A parsed "HOST:PORT", "[V6ADDR]:PORT" or "PORT". Host is kept as text (a name or a literal)
// and resolved when a socket is made.
struct Endpoint {
  std::string host;  // without brackets; empty = not given
  std::uint16_t port = 0;
  std::string ToString() const;  // "127.0.0.1:9000", "[::1]:9000"
};

// Parses an endpoint. `default_host` fills a bare "PORT". Port 0 is allowed only with
// allow_port_zero (listening on an ephemeral port). Errors name the text and what was expected,
// e.g. an unbracketed IPv6 literal or a port out of 0..65535.
Result<Endpoint> ParseEndpoint(std::string_view text, std::string_view default_host,
                               bool allow_port_zero);

struct UdpReceiverStats {
  std::int64_t datagrams = 0;
  std::int64_t bytes = 0;
  std::int64_t truncated = 0;    // datagrams larger than the buffer (dropped, not handed on)
  std::int64_t read_errors = 0;  // socket errors other than shutdown
};

// Receives datagrams on its own thread (Boost.Asio, one io_context) and hands each one to a
// handler on that thread, with its arrival time. The handler must not block for long: it runs
// between socket reads. IPv4 and IPv6; port 0 binds an ephemeral port (see local_port()).
class UdpReceiver {
 public:
  using Handler = std::function<void(std::span<const std::uint8_t> datagram,
                                     std::chrono::steady_clock::time_point arrival)>;
  struct Options {
    std::size_t max_datagram = 65536;    // larger datagrams are counted as truncated
    int receive_buffer_bytes = 4 << 20;  // SO_RCVBUF request (the kernel may cap it)
  };
  // Binds now (errors: cannot resolve, address in use, ...); reading starts with Start().
  static Result<std::unique_ptr<UdpReceiver>> Bind(const Endpoint& endpoint, const Options& options);
  static Result<std::unique_ptr<UdpReceiver>> Bind(const Endpoint& endpoint);
  ~UdpReceiver();  // Stop()s

  // Starts the receive thread; call once.
  void Start(Handler handler);
  // Stops reading and joins the thread (after the handler call in progress, if any). Idempotent.
  void Stop();

  std::uint16_t local_port() const;
  std::string local_address() const;  // "127.0.0.1:40123", "[::1]:40123"
  UdpReceiverStats stats() const;     // thread-safe snapshot
  // True when more datagrams wait in the socket. Call from the handler (the receive thread).
  bool backlog() const;

 private:
  struct Impl;
  explicit UdpReceiver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Sends datagrams to one destination (unconnected socket; errors such as "nobody listening"
// are counted, never fatal). Not thread-safe: one thread sends.
class UdpSender {
 public:
  // Resolves now (first address of the host's family order). Errors: cannot resolve/open.
  static Result<std::unique_ptr<UdpSender>> Open(const Endpoint& endpoint);
  ~UdpSender();
  // False (and counted) if the datagram could not be sent.
  bool Send(std::span<const std::uint8_t> datagram);
  std::int64_t sent() const { return sent_; }
  std::int64_t errors() const { return errors_; }
  std::string remote_address() const;

 private:
  struct Impl;
  explicit UdpSender(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::int64_t sent_ = 0;
  std::int64_t errors_ = 0;
};

}  // namespace motif::stream
