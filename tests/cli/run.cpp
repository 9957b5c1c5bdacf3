#include "run.hpp"

#include <cstdlib>
#include <fcntl.h>
#include <pty.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <regex>
#include <cstring>
#include <stdexcept>

void split_done_line(RunResult& r) {
  // "tec-cover: c.h5: 1000 steps, ε/ε₀ 0.42, 1 agent, 0.3 s": the tool's name, then what it
  // did, then the seconds (the only part that varies between identical runs).
  static const std::regex done(R"((^|\n)(tec-[a-z]+: [^\n]*, ([0-9.e+-]+ s|[0-9]+ min [0-9]+ s|[0-9]+ h [0-9]+ min))\n$)");
  std::smatch m;
  if (r.status != 0 || !std::regex_search(r.err, m, done)) return;
  const std::string line = m[2].str();
  if (line.find(": warning: ") != std::string::npos || line.find(": error: ") != std::string::npos ||
      line.find(": note: ") != std::string::npos)
    return;
  r.done = line;
  r.err.erase(std::size_t(m.position(0)) + m[1].length());
}

// TEC_TEST_BIN_DIR runs the suite against other builds of the tools (an installed tec, or an
// older commit's, to see a new test fail on the code it was written against).
std::string tool_path(const std::string& tool) {
  if (tool[0] == '/') return tool;
  const char* other = std::getenv("TEC_TEST_BIN_DIR");
  return std::string(other && *other ? other : TEC_BIN_DIR) + "/" + tool;
}

RunResult run_tool(const std::string& tool, const std::vector<std::string>& args, const std::string& stdin_data,
                   const std::string& cwd, const std::vector<std::string>& env) {
  std::signal(SIGPIPE, SIG_IGN);  // a tool may exit before reading all of its stdin
  int in[2], out[2], err[2];
  if (pipe(in) || pipe(out) || pipe(err)) throw std::runtime_error("pipe failed");
  const std::string path = tool_path(tool);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(in[0], 0);
    dup2(out[1], 1);
    dup2(err[1], 2);
    for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]}) close(fd);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    // "NAME=" unsets NAME: an empty OMP_NUM_THREADS is an error to some OpenMP runtimes
    // (clang's libomp aborts on it), and what the tests mean is "not set".
    for (const auto& e : env) {
      if (!e.empty() && e.back() == '=') unsetenv(e.substr(0, e.size() - 1).c_str());
      else putenv(const_cast<char*>(e.c_str()));
    }
    std::vector<char*> argv{const_cast<char*>(path.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  close(in[0]);
  close(out[1]);
  close(err[1]);
  RunResult r;
  std::size_t written = 0;
  if (stdin_data.empty()) close(in[1]);
  fcntl(in[1], F_SETFL, O_NONBLOCK);
  bool in_open = !stdin_data.empty(), out_open = true, err_open = true;
  char buf[65536];
  while (out_open || err_open) {
    pollfd fds[3];
    int n = 0;
    if (out_open) fds[n++] = {out[0], POLLIN, 0};
    if (err_open) fds[n++] = {err[0], POLLIN, 0};
    if (in_open) fds[n++] = {in[1], POLLOUT, 0};
    if (poll(fds, nfds_t(n), -1) < 0) break;
    for (int i = 0; i < n; ++i) {
      if (!fds[i].revents) continue;
      if (fds[i].fd == in[1]) {
        const ssize_t w = write(in[1], stdin_data.data() + written, stdin_data.size() - written);
        if (w > 0) written += std::size_t(w);
        if (w < 0 || written == stdin_data.size()) {
          close(in[1]);
          in_open = false;
        }
        continue;
      }
      const ssize_t k = read(fds[i].fd, buf, sizeof buf);
      if (k <= 0) {
        close(fds[i].fd);
        (fds[i].fd == out[0] ? out_open : err_open) = false;
      } else {
        (fds[i].fd == out[0] ? r.out : r.err).append(buf, std::size_t(k));
      }
    }
  }
  if (in_open) close(in[1]);
  int st = 0;
  waitpid(pid, &st, 0);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  split_done_line(r);
  return r;
}

RunResult run_tool_on_terminal(const std::string& tool, const std::vector<std::string>& args) {
  const std::string path = tool_path(tool);
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) throw std::runtime_error("forkpty failed");
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    std::vector<char*> argv{const_cast<char*>(path.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  RunResult r;
  char buf[4096];
  for (;;) {
    const ssize_t k = read(master, buf, sizeof buf);
    if (k <= 0) break;  // EIO once the child has closed the terminal
    r.err.append(buf, std::size_t(k));
  }
  close(master);
  int st = 0;
  waitpid(pid, &st, 0);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

std::string cylinder_run(const std::string& dir, int steps) {
  const std::string s = dir + "/s.ply", l = dir + "/l.h5", t = dir + "/t.h5", c = dir + "/c.h5";
  if (run_tool("tec-synth", {"-o", s, "-n", "5000", "--shape", "cylinder", "--radius", "0.05", "--height", "0.12", "--target", "x"}).status != 0 ||
      run_tool("tec-laplace", {s, "-o", l, "--eigs", "40"}).status != 0 || run_tool("tec-target", {l, "-o", t, "--red-full"}).status != 0 ||
      run_tool("tec-cover", {t, "--start", "0.05,0,0.06", "--radius", "0.0075", "--v-max", "0.003", "--a-max", "0.003", "--steps",
                             std::to_string(steps), "-o", c}).status != 0)
    return "";
  return c;
}
