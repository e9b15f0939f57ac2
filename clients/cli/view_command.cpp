/// @file `uvd view`: a live view of uvdd's streams in the browser. A bus client like `uvd
/// monitor` (it reads frames, goals, subgoal lists, heartbeats and errors, and asks uvdd for the
/// subgoal lists of followed tasks with GET_TASK) that serves one page and its data over HTTP
/// (cpp-httplib) on 127.0.0.1. The bus is read on the main thread into a ViewState; the HTTP
/// threads only read copies of it, so a slow or gone browser never slows the bus reading, and
/// uvdd never waits for any subscriber.

#include <arpa/inet.h>
#include <fmt/format.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/cli/view_page.h"
#include "clients/cli/view_state.h"
#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/options/stop_signal.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/wire_check.h"

namespace uvd::cli {
namespace {

struct ViewOptions {
  std::string bind = "127.0.0.1";
  int port = 8470;
  int refresh_ms = 250;
  int history = 300;
  int http_threads = 4;
  BusOptions bus;
};

// How often the viewer asks again for the subgoal list of a followed task it has not got.
constexpr auto kAskTaskEvery = std::chrono::seconds(1);
// A browser that stops reading (or sending) is dropped after this long.
constexpr int kSocketTimeoutS = 2;

bool is_loopback(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return address == "localhost";
}

// The host part of a Host header: "127.0.0.1:8470" -> "127.0.0.1", "[::1]:80" -> "::1".
std::string host_of(const std::string& header) {
  if (!header.empty() && header.front() == '[') {
    const auto end = header.find(']');
    return end == std::string::npos ? header : header.substr(1, end - 1);
  }
  return header.substr(0, header.find(':'));
}

// --bind must be an address or a name this machine resolves (httplib would only say "no").
void check_bind(const std::string& bind) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* result = nullptr;
  const int rc = ::getaddrinfo(bind.c_str(), "0", &hints, &result);
  if (rc != 0)
    throw InputError("--bind: '" + bind +
                     "' is not an address of this machine or a name it resolves (" +
                     ::gai_strerror(rc) + ")");
  ::freeaddrinfo(result);
}

// httplib's default sets SO_REUSEPORT, which lets a second viewer listen on the same port and
// get half the browsers' connections; SO_REUSEADDR alone makes it fail to start instead.
void socket_options(int sock) {
  int yes = 1;
  ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
}

const char* content_type_of(std::int8_t encoding) {
  return encoding == uvd::image_data_t::ENCODING_PNG ? "image/png" : "image/jpeg";
}

// An image as the browser can show it: JPEG and PNG as they came, raw pixels as JPEG (on the
// HTTP thread that asked, never on the bus thread).
void send_image(const SharedImage& image, httplib::Response& res) {
  if (!image) {
    res.status = 404;
    res.set_content("no such image (yet)", "text/plain");
    return;
  }
  if (image->encoding == uvd::image_data_t::ENCODING_JPEG ||
      image->encoding == uvd::image_data_t::ENCODING_PNG) {
    res.set_content(reinterpret_cast<const char*>(image->data.data()), image->data.size(),
                    content_type_of(image->encoding));
    return;
  }
  try {
    const uvd::image_data_t jpeg =
        proto::encode(proto::decode(*image), uvd::image_data_t::ENCODING_JPEG, 85);
    res.set_content(reinterpret_cast<const char*>(jpeg.data.data()), jpeg.data.size(),
                    "image/jpeg");
  } catch (const proto::DecodeError& e) {
    res.status = 422;
    res.set_content(std::string("the frame does not decode: ") + e.what(), "text/plain");
  }
}

void add_routes(httplib::Server& server, const ViewState& state, const ViewOptions& o) {
  // No external assets, and nothing but this server for scripts, data and images.
  server.set_default_headers(
      {{"Content-Security-Policy",
        "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
        "img-src 'self'; connect-src 'self'"},
       {"X-Content-Type-Options", "nosniff"},
       {"Cache-Control", "no-store"}});
  // Bound to loopback, answer only requests for a loopback name: another site's page in the
  // same browser cannot read the streams through a DNS name that it points at 127.0.0.1.
  if (is_loopback(o.bind)) {
    server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
      if (is_loopback(host_of(req.get_header_value("Host"))))
        return httplib::Server::HandlerResponse::Unhandled;
      res.status = 403;
      res.set_content("uvd view answers only requests for 127.0.0.1 or localhost", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
  }
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(kViewPage, "text/html; charset=utf-8");
  });
  server.Get("/state", [&state, &o](const httplib::Request&, httplib::Response& res) {
    nlohmann::json json = state.snapshot();
    json["viewer"]["refresh_ms"] = o.refresh_ms;
    // Strings from the bus that are not UTF-8 become U+FFFD, never an exception.
    res.set_content(json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                    "application/json");
  });
  server.Get("/frame", [&state](const httplib::Request& req, httplib::Response& res) {
    send_image(state.frame(req.get_param_value("stream")), res);
  });
  server.Get("/thumb", [&state](const httplib::Request& req, httplib::Response& res) {
    int index = -1;
    try {
      index = std::stoi(req.get_param_value("i"));
    } catch (const std::exception&) {
      res.status = 400;
      res.set_content("i: not a subgoal index", "text/plain");
      return;
    }
    send_image(state.thumbnail(req.get_param_value("task"), index), res);
  });
}

void run(const ViewOptions& o) {
  options::install_stop_handlers();
  ViewLimits limits;
  limits.history = o.history;
  ViewState state(limits);

  // The port first: a port in use or a bad --bind fails before anything else starts.
  check_bind(o.bind);
  httplib::Server server;
  server.set_socket_options(socket_options);
  const int threads = o.http_threads;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.set_read_timeout(kSocketTimeoutS, 0);
  server.set_write_timeout(kSocketTimeoutS, 0);
  // One request per connection: an idle keep-alive connection of a browser (which opens
  // several) would hold one of the few threads while other requests wait.
  server.set_keep_alive_max_count(1);
  server.set_payload_max_length(1 << 16);
  add_routes(server, state, o);
  int port = o.port;
  if (port == 0) {
    port = server.bind_to_any_port(o.bind);
    if (port < 0)
      throw InputError(
          fmt::format("--bind: cannot listen on {}: {}", o.bind, std::strerror(errno)));
  } else if (!server.bind_to_port(o.bind, port)) {
    throw InputError(fmt::format("--bind/--port: cannot listen on {} port {}: {}", o.bind, port,
                                 std::strerror(errno)));  // EADDRINUSE: another program has it
  }

  std::unique_ptr<bus::Bus> bus;
  try {
    bus = bus::make_lcm_bus(o.bus.client.lcm_url);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--lcm-url: ") + e.what());
  }
  bus->set_fault_handler([&state](const bus::Received& where, const std::string& what) {
    state.add_fault(where.channel, what);
  });
  client::Client client(*bus, o.bus.client.prefix);
  client.on_goal([&state](const uvd::goal_t& g) { state.add_goal(g); });
  client.on_status([&state](const uvd::status_t& s) { state.add_status(s); });
  client.on_error([&state](const uvd::error_t& e) { state.add_error(e); });
  client.on_subgoals([&state](const uvd::subgoals_t& s) { state.add_subgoals(s); });
  // The camera frames, as uvdd gets them; only the newest matters, so the queue is short.
  const bus::Subscription frames = bus->subscribe<uvd::frame_t>(
      client.channels().frame,
      [&state](const uvd::frame_t& f, const bus::Received&) { state.add_frame(f); }, 8);

  std::thread http([&server] { server.listen_after_bind(); });
  const std::string host = o.bind.find(':') != std::string::npos ? "[" + o.bind + "]" : o.bind;
  std::cout << fmt::format("uvd view: http://{}:{}/ (prefix {}, Ctrl-C to stop)\n", host, port,
                           o.bus.client.prefix)
            << std::flush;
  if (!is_loopback(o.bind))
    std::cerr << "uvd view: warning: listening on " << o.bind
              << ": anyone who can reach this host sees the streams\n";

  auto asked = std::chrono::steady_clock::now() - kAskTaskEvery;
  try {
    while (!options::stop_requested()) {
      client.handle(100);
      if (std::chrono::steady_clock::now() - asked >= kAskTaskEvery) {
        for (const std::string& task : state.missing_tasks()) client.request_task_subgoals(task);
        asked = std::chrono::steady_clock::now();
      }
    }
  } catch (...) {
    server.stop();
    http.join();
    throw;
  }
  server.stop();
  http.join();
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* command = app.add_subcommand(
      "view", "Live view in the browser: frames, subgoals, distance and reward curves, status");
  command->add_option("--bind", o->bind, "Address to listen on (not loopback: anyone can look)")
      ->capture_default_str();
  command->add_option("--port", o->port, "TCP port of the page (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  command->add_option("--refresh-ms", o->refresh_ms, "How often the page asks for new data")
      ->capture_default_str()
      ->check(CLI::Range(20, 60000));
  command->add_option("--history", o->history, "Points of each stream's curves kept and drawn")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  command->add_option("--http-threads", o->http_threads, "Browser requests served at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_option("--lcm-url", o->bus.client.lcm_url, "LCM URL of uvdd's bus")
      ->capture_default_str();
  command->add_option("--prefix", o->bus.client.prefix, "uvdd's channel prefix")
      ->capture_default_str();
  command->callback([o] { run(*o); });
}

}  // namespace uvd::cli
