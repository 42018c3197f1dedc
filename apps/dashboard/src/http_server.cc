#include "http_server.h"

#include <fcntl.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <list>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>
#include <utility>

namespace rtlplan::dashboard::detail {

namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;
using Ms = std::chrono::milliseconds;

constexpr int kMaxRequestsPerConnection = 100;
constexpr std::size_t kMaxHead = 32 * 1024;    // request line and headers, bytes
constexpr std::size_t kMaxStreamInput = 4096;  // what a stream client may send after its request
constexpr int kStreamStallMs = 10000;          // a stream client that takes nothing this long goes
constexpr int kLingerMs = 500;                 // a closing connection is drained this long at most
constexpr int kMaxClosing = 256;               // connections being drained at once

constexpr const char* kCsp =
    "default-src 'none'; script-src 'self'; worker-src 'self'; style-src 'self'; connect-src "
    "'self'; "
    "img-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

// The headers every response carries, canned ones included.
const std::vector<std::pair<std::string, std::string>>& SecurityHeaders() {
  static const std::vector<std::pair<std::string, std::string>> headers = {
      {"Content-Security-Policy", kCsp},
      {"X-Frame-Options", "DENY"},
      {"X-Content-Type-Options", "nosniff"},
      {"Referrer-Policy", "no-referrer"},
      {"Cross-Origin-Resource-Policy", "same-origin"},
      {"Cache-Control", "no-store"},
  };
  return headers;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// A value from a client, safe to quote in a message: short, printable.
std::string Quote(const std::string& s) {
  std::string out;
  for (const char c : s.substr(0, 80)) out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return s.size() > 80 ? out + "..." : out;
}

std::string JsonMessage(int status, const std::string& message) {
  Json j;
  j["ok"] = status < 400;
  j["message"] = message;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void SetJson(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(JsonMessage(status, message), "application/json");
}

const char* Reason(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 413:
      return "Payload Too Large";
    case 414:
      return "URI Too Long";
    case 416:
      return "Range Not Satisfiable";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

// A whole response written without httplib: for refusals before any request was parsed.
std::string CannedResponse(int status, const std::string& message) {
  const std::string body = JsonMessage(status, message);
  std::string r = "HTTP/1.1 " + std::to_string(status) + " " + Reason(status) + "\r\n";
  for (const auto& [k, v] : SecurityHeaders()) r += k + ": " + v + "\r\n";
  r += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
       "\r\nConnection: close\r\n\r\n" + body;
  return r;
}

// The head of an event stream: no length, the stream ends when the connection does.
std::string StreamHead() {
  std::string r = "HTTP/1.1 200 OK\r\n";
  for (const auto& [k, v] : SecurityHeaders()) r += k + ": " + v + "\r\n";
  return r + "Content-Type: text/event-stream\r\nConnection: close\r\n\r\n";
}

// The media type of a Content-Type value, without parameters, in lower case.
std::string MediaType(const std::string& content_type) {
  return Lower(Trim(content_type.substr(0, content_type.find(';'))));
}

// Compares in time independent of where the strings differ.
bool SameToken(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < token.size(); ++i)
    diff |= static_cast<unsigned char>(given[i] ^ token[i]);
  return diff == 0;
}

std::string RandomToken() {
  std::array<unsigned char, 16> bytes{};
  if (getrandom(bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size())) {
    std::random_device rd;  // the kernel's generator too, through another door
    for (auto& b : bytes) b = static_cast<unsigned char>(rd());
  }
  static const char* const kHex = "0123456789abcdef";
  std::string s;
  for (const unsigned char b : bytes) {
    s += kHex[b >> 4];
    s += kHex[b & 15];
  }
  return s;
}

// A path as an httplib route pattern (a regular expression matching only it).
std::string Literal(const std::string& path) {
  std::string out;
  for (const char c : path) {
    if (std::strchr("\\^$.|?*+()[]{}", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

// Waits until fd is ready for `events` (or hung up) before the deadline.
bool WaitUntil(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::duration_cast<Ms>(deadline - Clock::now()).count();
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::clamp<long long>(left, 0, INT_MAX)));
    if (r > 0) return true;
    if (r == 0 || errno != EINTR) return false;
  }
}

void Address(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  auto* sa = reinterpret_cast<sockaddr*>(&a);
  if ((peer ? ::getpeername(fd, sa, &n) : ::getsockname(fd, sa, &n)) != 0) return;
  char host[NI_MAXHOST];
  char serv[NI_MAXSERV];
  if (::getnameinfo(sa, n, host, sizeof host, serv, sizeof serv, NI_NUMERICHOST | NI_NUMERICSERV) ==
      0) {
    ip = host;
    port = std::atoi(serv);
  }
}

// One client connection, as the thread serving it sees it.
struct Connection {
  int fd = -1;  // -1 once closed or handed to the streaming thread (under workers_mutex)
  std::array<char, 4096> in{};
  std::size_t in_begin = 0, in_end = 0;  // unread bytes in `in`
  // Per request:
  Clock::time_point read_deadline, write_deadline;
  std::size_t budget = 0;  // bytes the request may still take
  bool timed_out = false, over_budget = false, wrote = false, close_after = false;
  bool handed_off = false;
};

// The connection a handler runs for (each connection has its own thread).
thread_local Connection* t_connection = nullptr;

// Ends the connection after this response: its body may be unread.
void CloseAfter() {
  if (t_connection != nullptr) t_connection->close_after = true;
}

// The connection as httplib reads and writes it: every read of a request by its
// deadline and within its budget, every write by the response's deadline.
class ConnectionStream final : public httplib::Stream {
 public:
  explicit ConnectionStream(Connection& c) : c_(c) {}

  bool is_readable() const override {
    return c_.in_begin < c_.in_end || WaitUntil(c_.fd, POLLIN, c_.read_deadline);
  }
  bool is_writable() const override {
    return !c_.handed_off && WaitUntil(c_.fd, POLLOUT, c_.write_deadline);
  }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.handed_off) return -1;
    if (c_.budget == 0) {
      c_.over_budget = true;
      return -1;
    }
    if (c_.in_begin == c_.in_end) {
      if (!WaitUntil(c_.fd, POLLIN, c_.read_deadline)) {
        c_.timed_out = true;
        return -1;
      }
      ssize_t got = 0;
      do {
        got = ::recv(c_.fd, c_.in.data(), c_.in.size(), 0);
      } while (got < 0 && errno == EINTR);
      if (got <= 0) return got;
      c_.in_begin = 0;
      c_.in_end = static_cast<std::size_t>(got);
    }
    const std::size_t n = std::min({size, c_.in_end - c_.in_begin, c_.budget});
    std::memcpy(ptr, c_.in.data() + c_.in_begin, n);
    c_.in_begin += n;
    c_.budget -= n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (c_.handed_off) return -1;
    c_.wrote = true;
    std::size_t done = 0;
    while (done < size) {
      if (!WaitUntil(c_.fd, POLLOUT, c_.write_deadline)) return -1;
      const ssize_t n = ::send(c_.fd, ptr + done, size - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
        return -1;
      }
      done += static_cast<std::size_t>(n);
    }
    return static_cast<ssize_t>(size);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    Address(c_.fd, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    Address(c_.fd, false, ip, port);
  }
  socket_t socket() const override { return c_.fd; }

 private:
  Connection& c_;
};

// httplib's parser, router and writer, for one request at a time on our stream.
class Router final : public httplib::Server {
 public:
  bool ProcessOne(httplib::Stream& stream, bool last, bool& closed) {
    // No partial content: a long Range list would multiply a file in memory. gzip,
    // never brotli: httplib compresses at brotli's quality 11, 3.5 s for the page's
    // 2 MB bundle and 11 s for a 60 s recording, where gzip takes tens of ms.
    return process_request(stream, last, closed, [](httplib::Request& req) {
      req.ranges.clear();
      const auto it = req.headers.find("Accept-Encoding");
      if (it == req.headers.end()) return;
      const bool gzip = it->second.find("gzip") != std::string::npos;
      req.headers.erase("Accept-Encoding");
      if (gzip) req.headers.emplace("Accept-Encoding", "gzip");
    });
  }
};

// A connection the streaming thread writes or drains without blocking.
struct Peer {
  int fd = -1;
  bool stream = false;  // an event stream; else a connection being closed
  std::string out;      // what it has still to take from `sent` on
  std::size_t sent = 0;
  std::size_t input = 0;       // bytes it sent since it was handed over
  Clock::time_point progress;  // the last time it took bytes
  Clock::time_point close_by;  // closing: the latest moment to close it
};

}  // namespace

struct HttpServer::Impl {
  HttpConfig config;
  std::string token = RandomToken();
  Router router;
  std::set<std::string> hosts;  // accepted Host values, lower case
  std::string home;             // the address to quote in refusals
  std::set<std::string> pages;  // paths a cross-site navigation may open
  std::set<std::string> command_paths;
  FrameSource frames;
  int listen_fd = -1, wake_read = -1, wake_write = -1;
  int bound_port = -1;
  bool started = false;
  std::atomic<bool> stopping{false};
  std::thread acceptor, streamer;

  // Request connections, each with its thread.
  struct Worker {
    Connection conn;
    std::thread thread;
    std::atomic<bool> done{false};
  };
  std::mutex workers_mutex;
  std::list<std::unique_ptr<Worker>> workers;  // running, or done and not yet joined
  int active = 0;                              // running workers (under workers_mutex)

  // Connections for the streaming thread.
  std::mutex peers_mutex;
  std::vector<Peer> new_peers;
  std::atomic<int> stream_slots{0}, closing{0};

  explicit Impl(HttpConfig c) : config(std::move(c)) {}

  bool Listen(std::string* error);
  void Configure();
  int Check(const httplib::Request& req, httplib::Response& res);
  void Accept();
  void Admit(int fd);
  void Serve(Worker& w);
  void Close(int fd, const std::string& last_words, bool linger);
  void HandOff(Connection& c);
  void StreamLoop();
};

// --- Listening ----------------------------------------------------------------------

bool HttpServer::Impl::Listen(std::string* error) {
  const std::string where = config.host + ":" + std::to_string(config.port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* list = nullptr;
  const std::string service = std::to_string(config.port);
  if (const int e = ::getaddrinfo(config.host.c_str(), service.c_str(), &hints, &list); e != 0) {
    if (error) *error = "cannot listen on " + where + ": " + ::gai_strerror(e);
    return false;
  }
  int why = 0;
  for (addrinfo* a = list; a != nullptr && listen_fd < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      why = errno;
      continue;
    }
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    // A backlog of SOMAXCONN, not httplib's 5: a burst of connections must not be dropped.
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, SOMAXCONN) == 0) {
      listen_fd = fd;
    } else {
      why = errno;
      ::close(fd);
    }
  }
  ::freeaddrinfo(list);
  if (listen_fd < 0) {
    if (error) *error = "cannot listen on " + where + ": " + std::strerror(why);
    return false;
  }
  std::string ip;
  Address(listen_fd, false, ip, bound_port);
  int wake[2];
  if (::pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) {
    if (error) *error = std::string("cannot make a pipe: ") + std::strerror(errno);
    return false;
  }
  wake_read = wake[0];
  wake_write = wake[1];
  return true;
}

// --- Checks every request passes before its body is read -------------------------

// 0 if the request may go on; else its refusal is in `res` and the status returned.
int HttpServer::Impl::Check(const httplib::Request& req, httplib::Response& res) {
  const auto refuse = [&](int status, const std::string& why) {
    SetJson(res, status, why);
    CloseAfter();
    return status;
  };
  // DNS rebinding: a page of another name that resolves to us names itself in Host.
  if (req.get_header_value_count("Host") != 1)
    return refuse(400, "a request names its host in exactly one Host header");
  const std::string host = Lower(req.get_header_value("Host"));
  if (hosts.count(host) == 0)
    return refuse(421, "this server does not answer to the host '" + Quote(host) +
                           "': open the dashboard at " + home);
  // Cross-site requests: a browser says where a request comes from.
  if (req.has_header("Origin")) {
    const std::string origin = req.get_header_value("Origin");
    if (req.get_header_value_count("Origin") != 1 || Lower(origin) != "http://" + host)
      return refuse(403, "cross-origin request refused (Origin: " + Quote(origin) + ")");
  }
  const std::string site = Lower(req.get_header_value("Sec-Fetch-Site"));
  if (!site.empty() && site != "same-origin" && site != "none") {
    // A link from elsewhere may open the page (it cannot be framed), nothing more.
    const bool opens_page = (req.method == "GET" || req.method == "HEAD") &&
                            Lower(req.get_header_value("Sec-Fetch-Mode")) == "navigate" &&
                            pages.count(req.path) != 0;
    if (!opens_page)
      return refuse(403, "cross-site request refused (Sec-Fetch-Site: " + Quote(site) + ")");
  }
  if (req.method != "GET" && req.method != "HEAD" && req.method != "POST") {
    res.set_header("Allow", "GET, HEAD, POST");
    return refuse(405, "method " + Quote(req.method) + " is not served here");
  }
  // The framing of the body must be unambiguous before any of it is read.
  const std::size_t te = req.get_header_value_count("Transfer-Encoding");
  const std::size_t cl = req.get_header_value_count("Content-Length");
  if (te > 0 && cl > 0)
    return refuse(400, "a request has a Content-Length or a Transfer-Encoding, not both");
  if (te > 1 || (te == 1 && Lower(Trim(req.get_header_value("Transfer-Encoding"))) != "chunked"))
    return refuse(400, "the only Transfer-Encoding accepted is 'chunked', got '" +
                           Quote(req.get_header_value("Transfer-Encoding")) + "'");
  if (cl > 1) return refuse(400, "a request has at most one Content-Length");
  std::uint64_t length = 0;
  if (cl == 1) {
    const std::string v = Trim(req.get_header_value("Content-Length"));
    if (v.empty() || v.size() > 18 ||
        !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return refuse(400, "Content-Length must be a number of bytes, got '" + Quote(v) + "'");
    length = std::stoull(v);
  }
  if (req.has_header("Content-Encoding"))
    return refuse(415, "compressed request bodies are not accepted");
  if (req.method != "POST") {
    if (te == 1 || length > 0) return refuse(400, "a " + req.method + " request has no body");
    return 0;
  }
  // A command: bounded, JSON, and from the page (which alone knows the token).
  if (command_paths.count(req.path) == 0) return refuse(404, "nothing to POST to here");
  if (te == 0 && cl == 0)
    return refuse(411, "a command needs a Content-Length (or chunked Transfer-Encoding)");
  if (length > config.max_body)
    return refuse(413, "a command is at most " + std::to_string(config.max_body) +
                           " bytes; this one declares " + std::to_string(length));
  if (MediaType(req.get_header_value("Content-Type")) != "application/json")
    return refuse(415, "a command is sent as Content-Type: application/json, not '" +
                           Quote(req.get_header_value("Content-Type")) + "'");
  if (!SameToken(req.get_header_value("X-Rtlplan-Token"), token))
    return refuse(403, "missing or wrong X-Rtlplan-Token: reload the page for the current one");
  return 0;
}

void HttpServer::Impl::Configure() {
  // The names the server answers to: the loopback names, the host it was told to
  // listen on (unless a wildcard), and those explicitly allowed; each with the port.
  std::vector<std::string> names = {"127.0.0.1", "localhost", "[::1]"};
  auto add = [&](const std::string& n) {
    const bool v6 = n.find(':') != std::string::npos && n.front() != '[';
    names.push_back(v6 ? "[" + n + "]" : n);
  };
  if (config.host != "0.0.0.0" && config.host != "::") add(config.host);
  for (const std::string& n : config.allowed_hosts) add(n);
  const std::string port = std::to_string(bound_port);
  for (const std::string& n : names) {
    hosts.insert(Lower(n) + ":" + port);
    if (bound_port == 80) hosts.insert(Lower(n));
  }
  const bool wildcard = config.host == "0.0.0.0" || config.host == "::";
  home = "http://" + names[wildcard ? 0 : 3] + ":" + port + "/";

  httplib::Headers defaults;
  for (const auto& [k, v] : SecurityHeaders()) defaults.emplace(k, v);
  router.set_default_headers(defaults);
  router.set_keep_alive_max_count(kMaxRequestsPerConnection);
  router.set_keep_alive_timeout(std::max(1, config.idle_timeout_ms / 1000));
  router.set_payload_max_length(config.max_body);
  router.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return Check(req, res) != 0 ? httplib::Server::HandlerResponse::Handled
                                : httplib::Server::HandlerResponse::Unhandled;
  });
  // "Expect: 100-continue" is answered only for a request that passes the checks.
  router.set_expect_100_continue_handler(
      [this](const httplib::Request& req, httplib::Response& res) {
        const int status = Check(req, res);
        return status != 0 ? status : 100;
      });
  // Every error carries a JSON message (handlers write their own), and ends the connection.
  router.set_error_handler(
      httplib::Server::HandlerWithResponse([this](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        const Connection* c = t_connection;
        if (c != nullptr && c->timed_out) {
          SetJson(res, 408,
                  "the request did not arrive within " + std::to_string(config.request_timeout_ms) +
                      " ms");
        } else if (c != nullptr && c->over_budget) {
          SetJson(res, 431, "the request is too large");
        } else {
          SetJson(res, res.status,
                  res.status == 404 ? std::string("not found") : Lower(Reason(res.status)));
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
  router.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    Connection* c = t_connection;
    if (c == nullptr) return;
    if (res.status >= 400) c->close_after = true;
    if (c->close_after) {
      res.headers.erase("Keep-Alive");
      if (!res.has_header("Connection")) res.set_header("Connection", "close");
    }
  });
  router.set_exception_handler([](const httplib::Request&, httplib::Response& res,
                                  std::exception_ptr) { SetJson(res, 500, "internal error"); });
}

// --- Connections ------------------------------------------------------------------

void HttpServer::Impl::Accept() {
  while (!stopping) {
    pollfd p[2] = {{listen_fd, POLLIN, 0}, {wake_read, POLLIN, 0}};
    const int r = ::poll(p, 2, 1000);
    if (r < 0 && errno != EINTR) std::this_thread::sleep_for(Ms(10));
    // Join the threads of connections that ended.
    {
      std::lock_guard<std::mutex> lock(workers_mutex);
      for (auto it = workers.begin(); it != workers.end();) {
        if ((*it)->done) {
          (*it)->thread.join();
          it = workers.erase(it);
        } else {
          ++it;
        }
      }
    }
    if (stopping || (r > 0 && p[1].revents != 0)) break;
    if (r <= 0 || (p[0].revents & POLLIN) == 0) continue;
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      // Out of descriptors or memory, or a client gone before we took it: go on
      // (httplib's loop would stop listening for good here).
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM)
        std::this_thread::sleep_for(Ms(10));
      continue;
    }
    Admit(fd);
  }
}

void HttpServer::Impl::Admit(int fd) {
  const int yes = 1;  // small writes (head, then body) must not wait for the peer's ACK
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  std::unique_lock<std::mutex> lock(workers_mutex);
  if (active < config.max_connections) {
    auto w = std::make_unique<Worker>();
    w->conn.fd = fd;
    Worker& worker = *w;
    try {
      worker.thread = std::thread([this, &worker] { Serve(worker); });
      ++active;
      workers.push_back(std::move(w));
      return;
    } catch (const std::system_error&) {  // no thread to be had: refuse, as when full
    }
  }
  lock.unlock();
  Close(fd,
        CannedResponse(503, "too many connections at once (at most " +
                                std::to_string(config.max_connections) + "): try again"),
        true);
}

void HttpServer::Impl::Serve(Worker& w) {
  Connection& c = w.conn;
  ConnectionStream stream(c);
  t_connection = &c;
  bool linger = false;
  for (int n = 0; n < kMaxRequestsPerConnection && !stopping; ++n) {
    // Between requests, the next one must start within the idle time.
    if (c.in_begin == c.in_end &&
        !WaitUntil(c.fd, POLLIN, Clock::now() + Ms(config.idle_timeout_ms)))
      break;
    if (stopping) break;
    // A request must arrive whole by its deadline and within its budget (the body
    // cap plus room for a head and a chunked body's framing).
    const auto now = Clock::now();
    c.read_deadline = now + Ms(config.request_timeout_ms);
    c.write_deadline = now + Ms(config.write_timeout_ms);
    c.budget = kMaxHead + 4 * config.max_body + 1024;
    c.timed_out = c.over_budget = c.wrote = c.close_after = false;
    bool closed = false;
    const bool ok = router.ProcessOne(stream, n + 1 == kMaxRequestsPerConnection, closed);
    if (c.handed_off) break;
    // A request line that never came whole: say why, since httplib says nothing.
    if (!c.wrote && (c.timed_out || c.over_budget)) {
      const std::string r =
          c.timed_out ? CannedResponse(408, "the request did not arrive within " +
                                                std::to_string(config.request_timeout_ms) + " ms")
                      : CannedResponse(414, "the request line is too long");
      stream.write(r.data(), r.size());
    }
    if (!ok || closed || c.close_after || c.timed_out || c.over_budget) {
      linger = c.close_after || c.timed_out || c.over_budget;
      break;
    }
  }
  t_connection = nullptr;
  int fd = -1;
  {
    std::lock_guard<std::mutex> lock(workers_mutex);
    fd = c.fd;
    c.fd = -1;
    --active;
  }
  if (fd >= 0) Close(fd, "", linger);
  w.done = true;
}

// Closes a connection after `last_words`; when unread bytes may follow (a refused
// body), the streaming thread drains it a little first, so that the client reads
// the answer rather than a reset.
void HttpServer::Impl::Close(int fd, const std::string& last_words, bool linger) {
  if (!last_words.empty())
    ::send(fd, last_words.data(), last_words.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::shutdown(fd, SHUT_WR);
  bool drain = linger && !stopping;
  if (drain && closing.fetch_add(1) >= kMaxClosing) {  // too many already: just close
    --closing;
    drain = false;
  }
  if (!drain) {
    ::close(fd);
    return;
  }
  Peer p;
  p.fd = fd;
  p.close_by = Clock::now() + Ms(kLingerMs);
  std::lock_guard<std::mutex> lock(peers_mutex);
  new_peers.push_back(std::move(p));
}

void HttpServer::Impl::HandOff(Connection& c) {
  // The head goes out from this thread (by the response's deadline); from then on
  // the streaming thread writes, starting with the latest frame.
  ConnectionStream stream(c);
  const std::string head = StreamHead();
  if (stream.write(head.data(), head.size()) < 0) {
    --stream_slots;
    c.close_after = true;
    return;
  }
  Peer p;
  p.stream = true;
  p.progress = Clock::now();
  {
    std::lock_guard<std::mutex> lock(workers_mutex);
    p.fd = c.fd;
    c.fd = -1;
    c.handed_off = true;
  }
  std::lock_guard<std::mutex> lock(peers_mutex);
  new_peers.push_back(std::move(p));
}

// --- The streaming thread: event streams, and connections being closed ------------

void HttpServer::Impl::StreamLoop() {
  std::vector<Peer> peers;
  std::vector<pollfd> ready;
  std::uint64_t seq = 0;
  std::string text, frame;
  std::array<char, 4096> scratch{};
  while (!stopping) {
    {
      std::lock_guard<std::mutex> lock(peers_mutex);
      for (Peer& p : new_peers) {
        if (p.stream) p.out = frame;  // a new stream starts with the latest state
        peers.push_back(std::move(p));
      }
      new_peers.clear();
    }
    // The next frame (the source waits for it, briefly).
    bool fresh = false;
    if (frames) {
      fresh = frames(seq, text);
    } else {
      std::this_thread::sleep_for(Ms(50));
    }
    if (fresh) frame = "data: " + text + "\n\n";
    ready.clear();
    for (const Peer& p : peers)
      ready.push_back(
          {p.fd, static_cast<short>(POLLIN | (p.sent < p.out.size() ? POLLOUT : 0)), 0});
    if (!ready.empty()) ::poll(ready.data(), ready.size(), 0);
    const auto now = Clock::now();
    for (std::size_t i = 0; i < peers.size(); ++i) {
      Peer& p = peers[i];
      bool drop = false;
      // What a peer sends is read and dropped; its end closes it.
      if ((ready[i].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
        const ssize_t n = ::recv(p.fd, scratch.data(), scratch.size(), MSG_DONTWAIT);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
          drop = true;
        } else if (n > 0) {
          p.input += static_cast<std::size_t>(n);
          drop = p.stream && p.input > kMaxStreamInput;
        }
      }
      // A stream takes the new frame once it took the last one; a slow reader skips frames.
      if (!drop && p.stream && fresh && p.sent == p.out.size()) {
        p.out = frame;
        p.sent = 0;
      }
      if (!drop && p.sent < p.out.size()) {
        const ssize_t n =
            ::send(p.fd, p.out.data() + p.sent, p.out.size() - p.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
          p.sent += static_cast<std::size_t>(n);
          p.progress = now;
        } else if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
          drop = true;
        }
      }
      if (p.stream && p.sent < p.out.size() && now - p.progress > Ms(kStreamStallMs)) drop = true;
      if (!p.stream && now >= p.close_by) drop = true;
      if (drop) {
        ::close(p.fd);
        p.fd = -1;
        --(p.stream ? stream_slots : closing);
      }
    }
    peers.erase(std::remove_if(peers.begin(), peers.end(), [](const Peer& p) { return p.fd < 0; }),
                peers.end());
  }
  for (const Peer& p : peers) ::close(p.fd);
}

// --- The public face --------------------------------------------------------------

HttpServer::HttpServer(HttpConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

HttpServer::~HttpServer() { Stop(); }

const std::string& HttpServer::token() const noexcept { return impl_->token; }

void HttpServer::AddFile(const std::string& path, std::string body, const std::string& mime) {
  auto content = std::make_shared<const std::string>(std::move(body));
  if (path == "/" || path == "/index.html") impl_->pages.insert(path);
  impl_->router.Get(Literal(path),
                    [content, mime](const httplib::Request&, httplib::Response& res) {
                      res.set_content(*content, mime);
                    });
}

void HttpServer::AddJson(const std::string& path, std::function<std::string()> fn) {
  impl_->router.Get(Literal(path),
                    [fn = std::move(fn)](const httplib::Request&, httplib::Response& res) {
                      res.set_content(fn(), "application/json");
                    });
}

void HttpServer::AddJsonSince(const std::string& path,
                              std::function<std::string(std::uint64_t)> fn) {
  impl_->router.Get(
      Literal(path), [fn = std::move(fn)](const httplib::Request& req, httplib::Response& res) {
        const std::string since = req.get_param_value("since");
        std::uint64_t n = 0;
        const bool ok = since.size() <= 19 && std::all_of(since.begin(), since.end(), [](char c) {
                          return c >= '0' && c <= '9';
                        });
        if (!ok) {
          res.status = 400;
          res.set_content("{\"ok\":false,\"message\":\"'since' must be a whole number\"}",
                          "application/json");
          return;
        }
        for (char c : since) n = n * 10 + static_cast<std::uint64_t>(c - '0');
        res.set_content(fn(n), "application/json");
      });
}

void HttpServer::AddCommand(const std::string& path,
                            std::function<HttpReply(const std::string&)> fn) {
  impl_->command_paths.insert(path);
  Impl& m = *impl_;
  m.router.Post(Literal(path), [&m, fn = std::move(fn)](const httplib::Request&,
                                                        httplib::Response& res,
                                                        const httplib::ContentReader& read) {
    // The body, never read past the cap: a chunked body is cut off there too.
    std::string body;
    bool too_big = false;
    const bool whole = read([&](const char* data, std::size_t n) {
      if (body.size() + n > m.config.max_body) {
        too_big = true;
        return false;
      }
      body.append(data, n);
      return true;
    });
    const Connection* c = t_connection;
    if (!whole) {
      CloseAfter();
      if (too_big || (c != nullptr && c->over_budget)) {
        SetJson(res, 413, "a command is at most " + std::to_string(m.config.max_body) + " bytes");
      } else if (c != nullptr && c->timed_out) {
        SetJson(res, 408,
                "the command did not arrive within " + std::to_string(m.config.request_timeout_ms) +
                    " ms");
      } else {
        SetJson(res, 400, "the body could not be read (malformed chunked encoding?)");
      }
      return;
    }
    const HttpReply r = fn(body);
    res.status = r.status;
    res.set_content(r.json, "application/json");
  });
}

void HttpServer::AddEventStream(const std::string& path, FrameSource frames) {
  Impl& m = *impl_;
  m.frames = std::move(frames);
  m.router.Get(Literal(path), [&m](const httplib::Request& req, httplib::Response& res) {
    // The stream shows what the loop does: it is the page's, like the commands.
    if (!SameToken(req.get_param_value("token"), m.token)) {
      SetJson(res, 403, "missing or wrong token: reload the page for the current one");
      return;
    }
    if (req.method == "HEAD") {
      res.set_content("", "text/event-stream");
      return;
    }
    int n = m.stream_slots.load();
    do {
      if (n >= m.config.max_streams) {
        SetJson(res, 503,
                "at most " + std::to_string(m.config.max_streams) +
                    " event streams at once: close another dashboard tab");
        return;
      }
    } while (!m.stream_slots.compare_exchange_weak(n, n + 1));
    // From here the streaming thread owns the connection; httplib's own answer
    // goes nowhere (the stream refuses writes once handed off).
    if (t_connection != nullptr) {
      m.HandOff(*t_connection);
    } else {
      --m.stream_slots;
    }
  });
}

bool HttpServer::Start(std::string* error) {
  Impl& m = *impl_;
  if (m.started) {
    if (error) *error = "the server was started already";
    return false;
  }
  if (!m.Listen(error)) return false;
  m.Configure();
  m.started = true;
  m.streamer = std::thread([&m] { m.StreamLoop(); });
  m.acceptor = std::thread([&m] { m.Accept(); });
  return true;
}

int HttpServer::port() const noexcept { return impl_->bound_port; }

void HttpServer::Stop() {
  Impl& m = *impl_;
  if (m.stopping.exchange(true)) return;
  if (m.wake_write >= 0) {
    const char x = 'x';
    [[maybe_unused]] const ssize_t n = ::write(m.wake_write, &x, 1);
  }
  if (m.acceptor.joinable()) m.acceptor.join();
  // Wake every connection (their reads and writes return at once), then join them;
  // no new ones come, the acceptor is gone.
  {
    std::lock_guard<std::mutex> lock(m.workers_mutex);
    for (const auto& w : m.workers)
      if (w->conn.fd >= 0) ::shutdown(w->conn.fd, SHUT_RDWR);
  }
  for (const auto& w : m.workers)
    if (w->thread.joinable()) w->thread.join();
  m.workers.clear();
  if (m.streamer.joinable()) m.streamer.join();
  for (const Peer& p : m.new_peers) ::close(p.fd);
  m.new_peers.clear();
  for (int* fd : {&m.listen_fd, &m.wake_read, &m.wake_write}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

}  // namespace rtlplan::dashboard::detail
