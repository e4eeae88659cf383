// stereocast-relay: the fan-out of a live programme (spec/containers.md §5). Receives the
// sender's UDP datagrams (MPEG-TS) once and sends each to every receiver; for tests it drops
// datagrams per receiver, at random and in bursts, and logs which units' PES packets it hit
// (by PID and PTS), so that what each receiver lost can be checked against what was damaged.
//
// Exit codes: 0 ok (the sender went quiet, or SIGINT/SIGTERM); 1 usage; 2 a socket that
// cannot be opened (an address in use, a name that does not resolve); 3 the log not written.
#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "stereocast/container.h"

namespace {

using namespace stereocast;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: stereocast-relay --listen udp://HOST:PORT --to udp://HOST:PORT [--to ...]\n"
    "                        [--drop PERCENT] [--burst N] [--burst-every M] [--seed S]\n"
    "                        [--wait S] [--idle S] [--log FILE]\n"
    "Forwards every datagram of a live MPEG-TS programme to each receiver (UDP fan-out).\n"
    "  --drop P       drop each datagram with probability P% (per receiver, independently)\n"
    "  --burst N      also drop bursts of N datagrams in a row, one starting on average\n"
    "                 every --burst-every M datagrams (default 500)\n"
    "  --wait S       give up when no datagram comes in the first S seconds (default 60)\n"
    "  --idle S       stop when none comes for S seconds after the first (default 3)\n"
    "  --log FILE     JSON: per receiver the datagrams dropped and the PTS of every PES\n"
    "                 packet they damaged (90 kHz, by PID)\n"
    "Example: stereocast-relay --listen udp://127.0.0.1:5000 --to udp://127.0.0.1:5001 \\\n"
    "             --to udp://127.0.0.1:5002 --drop 1 --burst 20\n"
    "Exit status: 0 ok, 1 usage, 2 socket error, 3 log not written.\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

bool resolve(const std::string& url, sockaddr_storage& out, socklen_t& length) {
  if (url.rfind("udp://", 0) != 0) return false;
  const std::string rest =
      url.substr(6, url.find('?') == std::string::npos ? std::string::npos : url.find('?') - 6);
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) return false;
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  if (getaddrinfo(rest.substr(0, colon).c_str(), rest.substr(colon + 1).c_str(), &hints, &found) !=
          0 ||
      !found)
    return false;
  std::memcpy(&out, found->ai_addr, found->ai_addrlen);
  length = found->ai_addrlen;
  freeaddrinfo(found);
  return true;
}

struct Receiver {
  std::string url;
  sockaddr_storage address{};
  socklen_t length = 0;
  int burst_left = 0;
  std::uint64_t sent = 0, dropped = 0;
  std::map<int, std::set<std::int64_t>> damaged;  // PID -> PTS of the PES packets hit
};

struct Options {
  std::string listen, log;
  std::vector<std::string> to;
  double drop = 0, wait = 60, idle = 3;
  int burst = 0, burst_every = 500;
  unsigned seed = 1;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    try {
      if (a == "--listen")
        o.listen = v;
      else if (a == "--to")
        o.to.push_back(v);
      else if (a == "--log")
        o.log = v;
      else if (a == "--drop")
        o.drop = std::stod(v.back() == '%' ? v.substr(0, v.size() - 1) : v);
      else if (a == "--burst")
        o.burst = std::stoi(v);
      else if (a == "--burst-every")
        o.burst_every = std::stoi(v);
      else if (a == "--seed")
        o.seed = static_cast<unsigned>(std::stoul(v));
      else if (a == "--wait")
        o.wait = std::stod(v);
      else if (a == "--idle")
        o.idle = std::stod(v);
      else
        return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return !o.listen.empty() && !o.to.empty() && o.drop >= 0 && o.drop <= 100 && o.burst >= 0 &&
         o.burst_every >= 1 && o.wait > 0 && o.idle > 0;
}

// The PES packets a datagram's TS packets belong to: `current` follows each PID's PES start.
void note_damage(std::span<const std::uint8_t> datagram, std::map<int, std::int64_t>& current,
                 Receiver* hit) {
  for (std::size_t i = 0; i + 188 <= datagram.size(); i += 188) {
    const std::optional<TsPacketInfo> p = ts_packet_info(datagram.subspan(i, 188));
    if (!p) continue;
    if (p->unit_start) {
      if (p->pts)
        current[p->pid] = *p->pts;
      else
        current.erase(p->pid);
    }
    if (hit)
      if (const auto c = current.find(p->pid); c != current.end())
        hit->damaged[p->pid].insert(c->second);
  }
}

int run(const Options& o) {
  sockaddr_storage listen{};
  socklen_t listen_length = 0;
  if (!resolve(o.listen, listen, listen_length)) {
    std::cerr << "stereocast-relay: cannot resolve " << o.listen << " (udp://HOST:PORT)\n";
    return 2;
  }
  const int in = socket(listen.ss_family, SOCK_DGRAM, 0);
  const int big = 8 << 20;
  setsockopt(in, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  if (in < 0 || bind(in, reinterpret_cast<sockaddr*>(&listen), listen_length) != 0) {
    std::cerr << "stereocast-relay: cannot listen on " << o.listen << ": " << std::strerror(errno)
              << "\n";
    return 2;
  }
  std::vector<Receiver> receivers(o.to.size());
  for (std::size_t r = 0; r < o.to.size(); ++r) {
    receivers[r].url = o.to[r];
    if (!resolve(o.to[r], receivers[r].address, receivers[r].length)) {
      std::cerr << "stereocast-relay: cannot resolve " << o.to[r] << " (udp://HOST:PORT)\n";
      return 2;
    }
  }
  const int out = socket(listen.ss_family, SOCK_DGRAM, 0);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::mt19937_64 random(o.seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::map<int, std::int64_t> current;
  std::vector<std::uint8_t> datagram(65536);
  std::uint64_t datagrams = 0;
  auto last = Clock::now();
  std::cerr << "stereocast-relay: " << o.listen << " -> " << o.to.size() << " receivers\n";
  while (!g_stop) {
    pollfd p{in, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) {
      const double quiet = std::chrono::duration<double>(Clock::now() - last).count();
      if (quiet > (datagrams ? o.idle : o.wait)) break;
      continue;
    }
    const ssize_t got = recv(in, datagram.data(), datagram.size(), 0);
    if (got <= 0) continue;
    last = Clock::now();
    ++datagrams;
    const std::span<const std::uint8_t> d(datagram.data(), std::size_t(got));
    const std::map<int, std::int64_t> before = current;
    note_damage(d, current, nullptr);  // the PES starts, whoever receives
    for (Receiver& r : receivers) {
      bool drop = false;
      if (r.burst_left > 0) {
        --r.burst_left, drop = true;
      } else if (o.burst > 0 && uniform(random) < 1.0 / o.burst_every) {
        r.burst_left = o.burst - 1, drop = true;
      } else if (uniform(random) < o.drop / 100) {
        drop = true;
      }
      if (drop) {
        ++r.dropped;
        std::map<int, std::int64_t> state = before;
        note_damage(d, state, &r);
        continue;
      }
      ++r.sent;
      sendto(out, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&r.address), r.length);
    }
  }
  close(in);
  close(out);
  std::cerr << "stereocast-relay: " << datagrams << " datagrams relayed\n";
  if (o.log.empty()) return 0;
  nlohmann::json j;
  j["datagrams"] = datagrams;
  for (const Receiver& r : receivers) {
    nlohmann::json jr{{"to", r.url}, {"sent", r.sent}, {"dropped", r.dropped}};
    jr["damaged_pts"] = nlohmann::json::object();
    for (const auto& [pid, pts] : r.damaged) jr["damaged_pts"][std::to_string(pid)] = pts;
    j["receivers"].push_back(jr);
  }
  std::ofstream file(o.log);
  file << j.dump(1) << "\n";
  file.close();
  if (!file) {
    std::cerr << "stereocast-relay: cannot write " << o.log << "\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  Options o;
  if (!parse(argc, argv, o)) {
    std::cerr << "stereocast-relay: bad arguments\n" << kUsage;
    return 1;
  }
  return run(o);
}
