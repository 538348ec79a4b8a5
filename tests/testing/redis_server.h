// File: redis_server.h
// RedisServer: a real redis-server (Debian's) started by a test on a free loopback port, in its
// own temporary directory, stopped (SIGKILL) when the object goes. Restart() stops it and starts
// it again on the same port and directory, so tests can show what survives a Redis restart. With a
// password it runs with --requirepass and url() carries the password.
#pragma once

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace vts::testing {

inline int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

// True once Redis on `port` answers PING with PONG (not LOADING while it reads its data back),
// after AUTH with `password` when it is not empty.
inline bool AnswersPing(int port, const std::string& password = "") {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(port);
  bool ok = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  if (ok) {
    timeval timeout{1, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
    std::string request = "*1\r\n$4\r\nPING\r\n";
    std::string expected = "+PONG\r\n";
    if (!password.empty()) {
      request = "*2\r\n$4\r\nAUTH\r\n$" + std::to_string(password.size()) + "\r\n" + password +
                "\r\n" + request;
      expected = "+OK\r\n" + expected;
    }
    ok = write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size());
    std::string reply;
    char buffer[64];
    while (ok && reply.size() < expected.size()) {
      const ssize_t n = read(fd, buffer, sizeof(buffer));
      if (n <= 0) break;
      reply.append(buffer, static_cast<size_t>(n));
    }
    ok = ok && reply.rfind(expected, 0) == 0;
  }
  close(fd);
  return ok;
}

class RedisServer {
 public:
  // `persistent`: append-only file with fsync on every write, so a restart keeps every session.
  explicit RedisServer(bool persistent = false, std::string password = "")
      : persistent_(persistent), password_(std::move(password)) {
    char tmpl[] = "/tmp/vts-redis-XXXXXX";
    dir_ = mkdtemp(tmpl);
    port_ = FreeLoopbackPort();
    Start();
  }
  ~RedisServer() {
    Stop();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  int port() const { return port_; }
  std::string url() const {
    return "redis://" + (password_.empty() ? "" : ":" + password_ + "@") + "127.0.0.1:" +
           std::to_string(port_);
  }

  void Stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  void Start() {
    std::vector<std::string> args = {"redis-server", "--port", std::to_string(port_), "--bind",
                                     "127.0.0.1", "--dir", dir_, "--save", ""};
    if (persistent_) {
      args.insert(args.end(), {"--appendonly", "yes", "--appendfsync", "always"});
    } else {
      args.insert(args.end(), {"--appendonly", "no"});
    }
    if (!password_.empty()) args.insert(args.end(), {"--requirepass", password_});
    pid_ = fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      freopen("/dev/null", "w", stdout);
      execvp("redis-server", argv.data());
      _exit(127);
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!AnswersPing(port_, password_)) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL() << "redis-server exited at start (is it installed? scripts/install_deps.sh)";
      }
      if (std::chrono::steady_clock::now() > give_up) FAIL() << "redis-server did not listen";
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void Restart() {
    Stop();
    Start();
  }

 private:
  const bool persistent_;
  const std::string password_;
  std::string dir_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace vts::testing
