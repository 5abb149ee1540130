#pragma once
// A blocking WebSocket client on Boost.Beast, for driving PolicyServer in tests and
// bench_serve: connect (optionally with an API key), read the metadata frame, send binary
// requests, and read replies or the error text + close code.
#include <optional>
#include <string>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace vtla::test {

namespace beast = boost::beast;
namespace net = boost::asio;

class WsClient {
 public:
  // Connects and completes the handshake; throws beast::system_error when refused.
  WsClient(int port, const std::string& api_key = "") : ws_(ioc_) {
    net::ip::tcp::resolver resolver(ioc_);
    net::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws_.next_layer().set_option(net::ip::tcp::no_delay(true));
    ws_.set_option(beast::websocket::stream_base::decorator([api_key](beast::websocket::request_type& req) {
      if (!api_key.empty()) req.set(beast::http::field::authorization, "Api-Key " + api_key);
    }));
    ws_.read_message_max(0);
    // One frame per message, masked and written in one piece (as Python's websockets does), not
    // Beast's default 4 KiB fragments, each of which wakes the server.
    ws_.auto_fragment(false);
    ws_.write_buffer_bytes(1 << 20);
    beast::websocket::response_type res;
    ws_.handshake(res, "127.0.0.1:" + std::to_string(port), "/");
    metadata_ = read_frame().value_or("");
  }

  const std::string& metadata() const { return metadata_; }

  // One request; the reply (binary), or nullopt with text() / close_code() telling why.
  std::optional<std::string> request(const std::string& payload) {
    ws_.binary(true);
    ws_.write(net::buffer(payload));
    return read_frame();
  }
  void send(const std::string& payload) {
    ws_.binary(true);
    ws_.write(net::buffer(payload));
  }
  // Reads the next frame; a text frame is kept in text() (and nullopt returned), a close in close_code().
  std::optional<std::string> read_frame() {
    beast::flat_buffer buffer;
    beast::error_code ec;
    ws_.read(buffer, ec);
    if (ec) {
      close_code_ = ws_.reason().code;
      error_ = ec;
      return std::nullopt;
    }
    std::string data = beast::buffers_to_string(buffer.data());
    if (ws_.got_text()) {
      text_ = data;
      return std::nullopt;
    }
    return data;
  }
  const std::string& text() const { return text_; }
  int close_code() const { return static_cast<int>(close_code_); }
  beast::error_code error() const { return error_; }
  void close() {
    beast::error_code ec;
    ws_.close(beast::websocket::close_code::normal, ec);
  }
  net::ip::tcp::socket& socket() { return ws_.next_layer(); }

 private:
  net::io_context ioc_;
  beast::websocket::stream<net::ip::tcp::socket> ws_;
  std::string metadata_, text_;
  uint16_t close_code_ = 0;
  beast::error_code error_;
};

// One plain HTTP request; returns "STATUS BODY".
inline std::string http_get(int port, const std::string& target) {
  net::io_context ioc;
  net::ip::tcp::socket socket(ioc);
  net::ip::tcp::resolver resolver(ioc);
  net::connect(socket, resolver.resolve("127.0.0.1", std::to_string(port)));
  beast::http::request<beast::http::empty_body> req(beast::http::verb::get, target, 11);
  req.set(beast::http::field::host, "127.0.0.1");
  beast::http::write(socket, req);
  beast::flat_buffer buffer;
  beast::http::response<beast::http::string_body> res;
  beast::http::read(socket, buffer, res);
  return std::to_string(res.result_int()) + " " + res.body();
}

}  // namespace vtla::test
