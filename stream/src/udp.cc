// SPDX-License-Identifier: MIT
#include "motif/stream/udp.h"

#include <atomic>
#include <charconv>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/ip/v6_only.hpp>
#include <boost/asio/post.hpp>

#include "motif/util/check.h"

namespace motif::stream {
namespace asio = boost::asio;
using asio::ip::udp;

std::string Endpoint::ToString() const {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Result<Endpoint> ParseEndpoint(std::string_view text, std::string_view default_host,
                               bool allow_port_zero) {
  const std::string shown(text);
  auto fail = [&](const std::string& why) {
    return InvalidArgument("bad address '" + shown + "': " + why +
                           " (expected PORT, HOST:PORT or [IPV6]:PORT)");
  };
  Endpoint ep;
  std::string_view port_text;
  if (text.empty()) return fail("empty");
  if (text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos) return fail("missing ']'");
    ep.host = std::string(text.substr(1, close - 1));
    if (ep.host.empty()) return fail("empty host in brackets");
    if (close + 1 >= text.size() || text[close + 1] != ':') return fail("expected ':PORT' after ']'");
    port_text = text.substr(close + 2);
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) {
      ep.host = std::string(default_host);
      port_text = text;
    } else {
      if (text.find(':') != colon) return fail("an IPv6 address needs brackets, e.g. [::1]:9000");
      ep.host = std::string(text.substr(0, colon));
      if (ep.host.empty()) return fail("empty host before ':'");
      port_text = text.substr(colon + 1);
    }
  }
  if (port_text.empty()) return fail("missing port");
  unsigned long port = 0;
  const auto r = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (r.ec != std::errc() || r.ptr != port_text.data() + port_text.size()) {
    return fail("port '" + std::string(port_text) + "' is not a number");
  }
  if (port > 65535) return fail("port " + std::string(port_text) + " is out of range 0..65535");
  if (port == 0 && !allow_port_zero) return fail("port 0 is not a destination");
  ep.port = static_cast<std::uint16_t>(port);
  return ep;
}

namespace {

std::string Show(const udp::endpoint& e) {
  const std::string a = e.address().to_string();
  return (e.address().is_v6() ? "[" + a + "]" : a) + ":" + std::to_string(e.port());
}

// Literal addresses parse directly; names go through the resolver (first result).
Result<udp::endpoint> Resolve(asio::io_context& io, const Endpoint& ep) {
  boost::system::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(ep.host, ec);
  if (!ec) return udp::endpoint(addr, ep.port);
  udp::resolver resolver(io);
  const auto results = resolver.resolve(ep.host, std::to_string(ep.port), ec);
  if (ec || results.empty()) {
    return Error{ErrorCode::kInvalidArgument,
                 "cannot resolve host '" + ep.host + "': " + (ec ? ec.message() : "no address"), {}, 0};
  }
  return results.begin()->endpoint();
}

}  // namespace

// ---------------------------------------------------------------------------------------------

struct UdpReceiver::Impl {
  asio::io_context io;
  udp::socket socket{io};
  udp::endpoint sender;
  std::vector<std::uint8_t> buffer;
  std::size_t max_datagram = 0;
  Handler handler;
  std::thread thread;
  bool started = false;
  std::atomic<std::int64_t> datagrams{0}, bytes{0}, truncated{0}, read_errors{0};

  void Arm() {
    socket.async_receive_from(asio::buffer(buffer), sender,
                              [this](const boost::system::error_code& ec, std::size_t n) {
                                OnReceive(ec, n);
                              });
  }

  void OnReceive(const boost::system::error_code& ec, std::size_t n) {
    if (ec == asio::error::operation_aborted || !socket.is_open()) return;  // Stop()
    const auto arrival = std::chrono::steady_clock::now();
    if (ec) {
      // Transient (e.g. ICMP errors surfacing on Linux); keep reading.
      read_errors.fetch_add(1, std::memory_order_relaxed);
    } else if (n > max_datagram) {
      truncated.fetch_add(1, std::memory_order_relaxed);
    } else {
      datagrams.fetch_add(1, std::memory_order_relaxed);
      bytes.fetch_add(static_cast<std::int64_t>(n), std::memory_order_relaxed);
      handler(std::span<const std::uint8_t>(buffer.data(), n), arrival);
    }
    Arm();
  }
};

UdpReceiver::UdpReceiver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

UdpReceiver::~UdpReceiver() { Stop(); }

Result<std::unique_ptr<UdpReceiver>> UdpReceiver::Bind(const Endpoint& endpoint) {
  return Bind(endpoint, Options{});
}

Result<std::unique_ptr<UdpReceiver>> UdpReceiver::Bind(const Endpoint& endpoint, const Options& options) {
  auto impl = std::make_unique<Impl>();
  auto ep = Resolve(impl->io, endpoint);
  if (!ep.ok()) return ep.error();
  boost::system::error_code ec;
  impl->socket.open(ep->protocol(), ec);
  if (ec) return Error{ErrorCode::kIo, "cannot open a UDP socket: " + ec.message(), {}, 0};
  if (ep->address().is_v6()) impl->socket.set_option(asio::ip::v6_only(true), ec);  // [::]:P is v6 only
  impl->socket.bind(*ep, ec);
  if (ec) {
    return Error{ErrorCode::kIo, "cannot listen on " + Show(*ep) + ": " + ec.message(), {}, 0};
  }
  // Best effort: a larger kernel buffer absorbs bursts (a 50x replay, a packet storm).
  impl->socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer_bytes), ec);
  impl->max_datagram = options.max_datagram;
  impl->buffer.resize(options.max_datagram + 1);  // one spare byte detects oversize datagrams
  return std::unique_ptr<UdpReceiver>(new UdpReceiver(std::move(impl)));
}

void UdpReceiver::Start(Handler handler) {
  MOTIF_CHECK(!impl_->started, "UdpReceiver::Start called twice");
  impl_->started = true;
  impl_->handler = std::move(handler);
  impl_->Arm();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

void UdpReceiver::Stop() {
  if (!impl_) return;
  if (impl_->thread.joinable()) {
    // Closing on the io thread cancels the pending read; run() then returns.
    asio::post(impl_->io, [this] {
      boost::system::error_code ec;
      impl_->socket.close(ec);
    });
    impl_->thread.join();
  }
  boost::system::error_code ec;
  impl_->socket.close(ec);
}

std::uint16_t UdpReceiver::local_port() const {
  boost::system::error_code ec;
  const auto e = impl_->socket.local_endpoint(ec);
  return ec ? 0 : e.port();
}

std::string UdpReceiver::local_address() const {
  boost::system::error_code ec;
  const auto e = impl_->socket.local_endpoint(ec);
  return ec ? std::string("?") : Show(e);
}

bool UdpReceiver::backlog() const {
  boost::system::error_code ec;
  const std::size_t n = impl_->socket.available(ec);
  return !ec && n > 0;
}

UdpReceiverStats UdpReceiver::stats() const {
  UdpReceiverStats s;
  s.datagrams = impl_->datagrams.load(std::memory_order_relaxed);
  s.bytes = impl_->bytes.load(std::memory_order_relaxed);
  s.truncated = impl_->truncated.load(std::memory_order_relaxed);
  s.read_errors = impl_->read_errors.load(std::memory_order_relaxed);
  return s;
}

// ---------------------------------------------------------------------------------------------

struct UdpSender::Impl {
  asio::io_context io;
  udp::socket socket{io};
  udp::endpoint remote;
};

UdpSender::UdpSender(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UdpSender::~UdpSender() = default;

Result<std::unique_ptr<UdpSender>> UdpSender::Open(const Endpoint& endpoint) {
  if (endpoint.port == 0) return InvalidArgument("bad address '" + endpoint.ToString() + "': port 0 is not a destination");
  auto impl = std::make_unique<Impl>();
  auto ep = Resolve(impl->io, endpoint);
  if (!ep.ok()) return ep.error();
  impl->remote = *ep;
  boost::system::error_code ec;
  impl->socket.open(ep->protocol(), ec);
  if (ec) return Error{ErrorCode::kIo, "cannot open a UDP socket: " + ec.message(), {}, 0};
  impl->socket.set_option(asio::socket_base::send_buffer_size(1 << 20), ec);
  return std::unique_ptr<UdpSender>(new UdpSender(std::move(impl)));
}

bool UdpSender::Send(std::span<const std::uint8_t> datagram) {
  boost::system::error_code ec;
  impl_->socket.send_to(asio::buffer(datagram.data(), datagram.size()), impl_->remote, 0, ec);
  if (ec) {
    ++errors_;
    return false;
  }
  ++sent_;
  return true;
}

std::string UdpSender::remote_address() const { return Show(impl_->remote); }

}  // namespace motif::stream
