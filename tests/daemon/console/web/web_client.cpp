#include "web_client.hpp"

#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace pb::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

void set_timeout(int fd, double seconds) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(seconds);
  tv.tv_usec = static_cast<suseconds_t>((seconds - static_cast<double>(tv.tv_sec)) * 1e6);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

HttpResult read_response(tcp::socket& socket) {
  HttpResult r;
  beast::flat_buffer buffer;
  bhttp::response_parser<bhttp::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  beast::error_code ec;
  bhttp::read(socket, buffer, parser, ec);
  if (ec) {
    r.error = ec.message();
    return r;
  }
  auto res = parser.release();
  r.status = static_cast<int>(res.result_int());
  for (const auto& f : res) {
    std::string name(f.name_string());
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    r.headers[name] = std::string(f.value());
  }
  r.body = res.body();
  return r;
}

// Connects to the daemon on 127.0.0.1:`port`, reads and writes then giving up after 10 s.
bool connect_local(tcp::socket& socket, std::uint16_t port, beast::error_code& ec) {
  socket.connect({asio::ip::make_address("127.0.0.1"), port}, ec);
  if (ec) return false;
  set_timeout(socket.native_handle(), 10);
  return true;
}

}  // namespace

HttpResult http(std::uint16_t port, const std::string& method, const std::string& target, const Headers& headers,
                const std::string& body) {
  asio::io_context io;
  tcp::socket socket(io);
  beast::error_code ec;
  if (!connect_local(socket, port, ec)) return {0, {}, {}, ec.message()};
  bhttp::request<bhttp::string_body> req{bhttp::string_to_verb(method), target, 11};
  bool host = false;
  for (const auto& [k, v] : headers) {
    req.set(k, v);
    host = host || k == "Host";
  }
  if (!host) req.set(bhttp::field::host, "127.0.0.1:" + std::to_string(port));
  req.body() = body;
  req.prepare_payload();
  req.keep_alive(false);
  bhttp::write(socket, req, ec);
  if (ec) return {0, {}, {}, ec.message()};
  return read_response(socket);
}

HttpResult raw_http(std::uint16_t port, const std::string& bytes) {
  asio::io_context io;
  tcp::socket socket(io);
  beast::error_code ec;
  if (!connect_local(socket, port, ec)) return {0, {}, {}, ec.message()};
  asio::write(socket, asio::buffer(bytes), ec);  // the server may answer and close before all is sent
  return read_response(socket);
}

struct WsClient::Impl {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  beast::flat_buffer buffer;
  bool closed = true;
};

WsClient::WsClient() : impl_(std::make_unique<Impl>()) {}
WsClient::~WsClient() { close(); }

bool WsClient::connect(std::uint16_t port, const std::string& target, const Headers& headers, std::string* error,
                       int receive_buffer, const std::string& host) {
  auto& sock = impl_->ws.next_layer();
  beast::error_code ec;
  sock.open(tcp::v4(), ec);
  if (receive_buffer > 0) sock.set_option(asio::socket_base::receive_buffer_size(receive_buffer), ec);
  sock.connect({asio::ip::make_address("127.0.0.1"), port}, ec);
  if (ec) {
    if (error) *error = ec.message();
    return false;
  }
  set_timeout(sock.native_handle(), 10);
  impl_->ws.set_option(websocket::stream_base::decorator([headers](websocket::request_type& req) {
    for (const auto& [k, v] : headers) req.set(k, v);
  }));
  impl_->ws.read_message_max(64 * 1024 * 1024);
  websocket::response_type res;
  impl_->ws.handshake(res, host + ":" + std::to_string(port), target, ec);
  if (ec) {
    if (error) *error = ec.message() + " (HTTP " + std::to_string(res.result_int()) + ")";
    return false;
  }
  impl_->closed = false;
  return true;
}

bool WsClient::send(const std::string& text) {
  if (impl_->closed) return false;
  beast::error_code ec;
  impl_->ws.text(true);
  impl_->ws.write(asio::buffer(text), ec);
  if (ec) impl_->closed = true;
  return !ec;
}

std::optional<std::string> WsClient::read(double timeout_seconds) {
  if (impl_->closed) return std::nullopt;
  set_timeout(impl_->ws.next_layer().native_handle(), timeout_seconds);
  beast::error_code ec;
  impl_->buffer.clear();
  impl_->ws.read(impl_->buffer, ec);
  if (ec) {
    // A timeout leaves the stream unusable for Beast: treat every error as the end.
    impl_->closed = true;
    return std::nullopt;
  }
  return beast::buffers_to_string(impl_->buffer.data());
}

bool WsClient::closed() const { return impl_->closed; }

void WsClient::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  beast::error_code ec;
  impl_->ws.next_layer().shutdown(tcp::socket::shutdown_both, ec);
  impl_->ws.next_layer().close(ec);
}

}  // namespace pb::test
