#pragma once
// A throwaway Slurm cluster on this machine for tests: munged with its own key, socket,
// pid, seed and log in a temp folder, slurmctld and slurmd (node "localhost", CPUs from
// `slurmd -C`) with a generated slurm.conf, all three in the foreground as children of
// the test process so that stop() (also run by the destructor) can always kill them.
// Clients (sbatch, scontrol, scancel) find the cluster through SLURM_CONF, which start()
// sets in this process's environment.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include <vector>
#include "support/process.hpp"

#include "common/error.hpp"
#include "common/process.hpp"

namespace fracpipe::test {

class LoopbackSlurm {
 public:
  // True when the Slurm and munge programs this needs are installed.
  static bool installed() {
    for (const char* p :
         {"/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/sbin/munged", "/usr/sbin/mungekey",
          "/usr/bin/sbatch", "/usr/bin/scontrol", "/usr/bin/scancel"})
      if (!std::filesystem::exists(p)) return false;
    return true;
  }

  explicit LoopbackSlurm(std::filesystem::path dir) : dir_(std::move(dir)) {}
  ~LoopbackSlurm() { stop(); }
  LoopbackSlurm(const LoopbackSlurm&) = delete;
  LoopbackSlurm& operator=(const LoopbackSlurm&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

  // Starts munged, slurmctld and slurmd and waits (up to `wait_s`) until the node is
  // idle. Throws common::RunError with every daemon log when the cluster does not come up.
  void start(double wait_s = 40) {
    namespace fs = std::filesystem;
    fs::remove_all(dir_);
    for (const char* d : {"munge", "munge-run", "state", "spool", "log"})
      fs::create_directories(dir_ / d);
    fs::permissions(dir_ / "munge", fs::perms::owner_all);
    fs::permissions(dir_ / "munge-run", fs::perms::owner_all | fs::perms::group_read |
                                            fs::perms::group_exec | fs::perms::others_read |
                                            fs::perms::others_exec);
    const auto key = dir_ / "munge" / "munge.key";
    check(common::run_program({"mungekey", "--create", "--keyfile=" + key.string()},
                              (dir_ / "log" / "mungekey.log").string()),
          "mungekey --create");
    socket_ = dir_ / "munge-run" / "munge.socket";
    munged_ = spawn({"munged", "--foreground", "--force", "--key-file=" + key.string(),
                     "--socket=" + socket_.string(),
                     "--pid-file=" + (dir_ / "munge-run" / "munged.pid").string(),
                     "--seed-file=" + (dir_ / "munge" / "munged.seed").string(),
                     "--log-file=" + (dir_ / "log" / "munged.log").string()},
                    "munged.out");
    wait_for([&] { return fs::exists(socket_); }, 10, "munged socket " + socket_.string());

    const auto cpus_log = dir_ / "log" / "slurmd-C.log";
    check(common::run_program({"slurmd", "-C"}, cpus_log.string()), "slurmd -C");
    const std::string hw = slurp(cpus_log);
    std::string cpus = "1";
    if (const auto p = hw.find("CPUs="); p != std::string::npos)
      cpus = hw.substr(p + 5, hw.find(' ', p) - p - 5);
    // Ports away from the defaults (6817/6818) and from other test runs.
    const int base = 20000 + static_cast<int>(::getpid() % 10000) * 2;
    const std::string user = ::getuid() == 0 ? "root" : login();
    std::ofstream conf(dir_ / "slurm.conf");
    conf << "ClusterName=fracpipetest\n"
         << "SlurmctldHost=localhost\n"
         << "SlurmctldPort=" << base << "\nSlurmdPort=" << base + 1 << "\n"
         << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
         << "AuthType=auth/munge\nCredType=cred/munge\n"
         << "AuthInfo=socket=" << socket_.string() << "\n"
         << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
         << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
         << "SlurmctldPidFile=" << (dir_ / "slurmctld.pid").string() << "\n"
         << "SlurmdPidFile=" << (dir_ / "slurmd.pid").string() << "\n"
         << "SlurmctldLogFile=" << (dir_ / "log" / "slurmctld.log").string() << "\n"
         << "SlurmdLogFile=" << (dir_ / "log" / "slurmd.log").string() << "\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
         << "SchedulerType=sched/builtin\nSelectType=select/cons_tres\n"
         << "SelectTypeParameters=CR_Core\nReturnToService=2\nMpiDefault=none\n"
         << "JobAcctGatherType=jobacct_gather/none\n"
         << "AccountingStorageType=accounting_storage/none\n"
         << "KillWait=2\nMinJobAge=300\nMailProg=/bin/true\n"
         << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=" << cpus << " State=UNKNOWN\n"
         << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    conf.close();
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    slurmctld_ = spawn({"slurmctld", "-D", "-c", "-i"}, "slurmctld.out");
    slurmd_ = spawn({"slurmd", "-D", "-N", "localhost"}, "slurmd.out");
    wait_for(
        [&] {
          const auto log = dir_ / "log" / "scontrol-node.log";
          common::run_program({"scontrol", "show", "node", "-o", "localhost"}, log.string());
          const std::string s = slurp(log);
          return s.find("State=IDLE") != std::string::npos;
        },
        wait_s, "node localhost idle");
  }

  // Kills the daemons (SIGTERM, SIGKILL after 5 s) and reaps them; safe to call twice.
  void stop() {
    for (pid_t* p : {&slurmd_, &slurmctld_, &munged_}) {
      if (*p <= 0) continue;
      common::kill_group(*p, SIGTERM);  // the daemon leads its own group
      bool gone = false;
      for (int i = 0; i < 500 && !gone; ++i) {
        gone = common::try_wait(*p).has_value();
        if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!gone) {
        common::kill_group(*p, SIGKILL);
        common::wait_program(*p);
      }
      *p = 0;
    }
  }

  // Every daemon log, for a failure message.
  std::string logs() const {
    std::string all;
    namespace fs = std::filesystem;
    if (!fs::exists(dir_ / "log")) return all;
    for (const auto& e : fs::directory_iterator(dir_ / "log"))
      all += "==== " + e.path().string() + "\n" + tail(slurp(e.path()), 6000) + "\n";
    return all;
  }

 private:
  static std::string slurp(const std::filesystem::path& p) { return fracpipe::test::slurp(p); }
  static std::string tail(const std::string& s, std::size_t n) {
    return s.size() > n ? "..." + s.substr(s.size() - n) : s;
  }
  static std::string login() {
    const char* u = std::getenv("USER");
    return u ? u : std::to_string(::getuid());
  }
  void check(int status, const std::string& what) const {
    if (status != 0)
      throw common::RunError(what + " failed with exit code " + std::to_string(status) + "\n" +
                             logs());
  }
  pid_t spawn(const std::vector<std::string>& argv, const std::string& out) {
    common::SpawnOptions so;
    so.log_path = (dir_ / "log" / out).string();
    so.new_process_group = true;
    return common::spawn_program(argv, so);
  }
  template <class F>
  void wait_for(F ready, double seconds, const std::string& what) {
    const auto t0 = std::chrono::steady_clock::now();
    while (!ready()) {
      for (pid_t p : {munged_, slurmctld_, slurmd_})
        if (p > 0 && common::has_exited(p))
          throw common::RunError("loopback Slurm: a daemon (pid " + std::to_string(p) +
                                 ") exited while waiting for " + what + "\n" + logs());
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds)
        throw common::RunError("loopback Slurm: no " + what + " after " + std::to_string(seconds) +
                               " s\n" + logs());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  std::filesystem::path dir_;
  std::filesystem::path socket_;
  pid_t munged_ = 0, slurmctld_ = 0, slurmd_ = 0;
};

}  // namespace fracpipe::test
