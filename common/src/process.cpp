#include "common/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/error.hpp"

extern char** environ;

namespace common {
namespace {

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

pid_t spawn_program(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty()) throw RunError("spawn_program: empty argument vector");
  if (options.log_path.empty()) throw RunError(argv[0] + ": spawn_program: no log path given");
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string key = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(options.env.begin(), options.env.end(),
                                      [&](const auto& kv) { return kv.first == key; });
    if (!replaced) env_strings.push_back(entry);
  }
  for (const auto& [key, value] : options.env) env_strings.push_back(key + "=" + value);
  std::vector<char*> envp, args;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& s : argv_copy) args.push_back(s.data());
  args.push_back(nullptr);

  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (options.append ? O_APPEND : O_TRUNC);
  const int fd = ::open(options.log_path.c_str(), flags, 0644);
  if (fd < 0)
    throw RunError("cannot create log file " + options.log_path + ": " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, 1);
  posix_spawn_file_actions_adddup2(&actions, fd, 2);
  if (!options.workdir.empty())
    posix_spawn_file_actions_addchdir_np(&actions, options.workdir.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  short attr_flags = 0;
  if (options.new_process_group) {
    attr_flags |= POSIX_SPAWN_SETPGROUP;
    posix_spawnattr_setpgroup(&attr, 0);
  }
  // The parent may block or catch signals (a queue waiting on its children); the child
  // starts with the default dispositions and an empty mask.
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  attr_flags |= POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK;
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, attr_flags);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fd);
  if (rc != 0) {
    std::string where;
    if (!options.workdir.empty()) where = " in " + options.workdir;
    throw RunError(argv[0] + ": cannot start" + where + " (" + std::strerror(rc) +
                   "); is it installed and on PATH? (log: " + options.log_path + ")");
  }
  return pid;
}

std::optional<int> try_wait(pid_t pid) {
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return decode_status(status);
    if (r == 0) return std::nullopt;
    if (errno != EINTR)
      throw RunError("waitpid(" + std::to_string(pid) + ") failed: " + std::strerror(errno));
  }
}

bool has_exited(pid_t pid) {
  siginfo_t info{};
  for (;;) {
    info.si_pid = 0;
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0)
      return info.si_pid == pid;
    if (errno != EINTR)
      throw RunError("waitid(" + std::to_string(pid) + ") failed: " + std::strerror(errno));
  }
}

int wait_program(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw RunError("waitpid(" + std::to_string(pid) + ") failed: " + std::strerror(errno));
  }
  return decode_status(status);
}

bool kill_group(pid_t pgid, int sig) {
  return pgid > 0 && ::kill(-pgid, sig) == 0;
}

int run_program(const std::vector<std::string>& argv, const std::string& log_path, const Env& env) {
  if (argv.empty()) throw RunError("run_program: empty argument vector");
  SpawnOptions options;
  options.log_path = log_path;
  options.env = env;
  const pid_t pid = spawn_program(argv, options);
  try {
    return wait_program(pid);
  } catch (const RunError& e) {
    throw RunError(argv[0] + ": " + e.what());
  }
}

}  // namespace common
