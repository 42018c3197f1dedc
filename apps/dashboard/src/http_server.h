#pragma once
// Private to apps/dashboard: the dashboard's HTTP front, hardened against the page
// of another site and against hostile clients on the machine.
//
// cpp-httplib (Debian's 0.11.4, a compiled library: its CPPHTTPLIB_* limits are
// fixed in the .so) parses requests, routes them and writes the responses; the
// sockets are ours. Why: its own listen loop hands each connection to one worker
// thread for its whole life, and reads with a timeout per read() but no deadline
// for the request, so eight event streams, or a few clients sending a byte a
// second, hold every worker; its accept loop also stops for good on an accept()
// error, and its chunked reader ignores the payload cap. So:
//
//  - one accept thread (poll on the listening socket and a wake pipe) takes every
//    connection at once and gives it a thread of its own, up to max_connections;
//    beyond that the connection gets a canned 503 with a JSON message and is closed;
//  - a connection thread feeds httplib's request parser (Server::process_request)
//    through ConnectionStream, which enforces, per request, a deadline for reading
//    it whole (head and body: a slow client is dropped with 408 when it passes),
//    a byte budget, and a deadline for writing the response; between requests it
//    waits at most the keep-alive idle time;
//  - an event stream is handed off, once its request passed every check, to one
//    streaming thread that writes every client without blocking (a client that
//    stops reading is dropped), up to max_streams; beyond that, 503 with a message.
//    Streams therefore never hold a request thread, and slow clients only hold
//    their own thread, for at most the request deadline.
//
// Every request passes the same checks before its body is read: the Host must be
// one of the names the server was started for (DNS rebinding), an Origin or a
// Sec-Fetch-Site must say the request comes from the page itself (cross-site
// requests), the framing must be unambiguous (one Content-Length of digits, or
// exactly "Transfer-Encoding: chunked", never both), and a command must be
// Content-Type: application/json and carry the server's token (X-Rtlplan-Token),
// which the page receives in itself. A body is never read past max_body, however
// it is sent. Refusals are JSON {"ok": false, "message": ...} and close the
// connection. Only fixed files are served, each with its MIME type; every
// response carries X-Frame-Options, a strict Content-Security-Policy,
// X-Content-Type-Options and Referrer-Policy.
//
// Allocates: yes.  Throws: only std::bad_alloc and std::system_error from threads.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rtlplan::dashboard::detail {

/// What the front accepts; see ServeOptions for the meaning of each field.
struct HttpConfig {
  std::string host = "127.0.0.1";
  int port = 0;
  std::vector<std::string> allowed_hosts;
  int max_connections = 64;
  int max_streams = 32;
  int request_timeout_ms = 5000;
  int idle_timeout_ms = 5000;
  int write_timeout_ms = 10000;
  std::size_t max_body = 16384;  ///< bytes of a request body
};

/// An answer to a command: HTTP status and a JSON text.
struct HttpReply {
  int status = 200;
  std::string json;
};

/// The next state for the event streams: waits briefly for one newer than `seq`;
/// true (and seq, text updated) if there is one.
using FrameSource = std::function<bool(std::uint64_t& seq, std::string& text)>;

class HttpServer {
 public:
  explicit HttpServer(HttpConfig config);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// The per-server random token the page must send with each command (32 hex digits).
  const std::string& token() const noexcept;

  /// Routes; call before Start.  GET path serves `body` as `mime`.
  void AddFile(const std::string& path, std::string body, const std::string& mime);
  /// GET path answers fn() as application/json.
  void AddJson(const std::string& path, std::function<std::string()> fn);
  /// GET path?since=N answers fn(N) as application/json (N: a whole number, 0 when
  /// missing; anything else is 400).
  void AddJsonSince(const std::string& path, std::function<std::string(std::uint64_t)> fn);
  /// POST path: a checked command body (at most max_body bytes) to fn.
  void AddCommand(const std::string& path, std::function<HttpReply(const std::string&)> fn);
  /// GET path?token=TOKEN: server-sent events, one `data:` message per frame.
  void AddEventStream(const std::string& path, FrameSource frames);

  /// Binds and starts the threads; false (and why) if it cannot listen.
  bool Start(std::string* error);
  /// The port actually bound, -1 before Start.
  int port() const noexcept;
  /// Closes every connection and joins every thread. Idempotent.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rtlplan::dashboard::detail
