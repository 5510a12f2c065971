#include "workflows/run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/process.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"
#include "workflows/hash.hpp"

namespace fs = std::filesystem;

namespace workflows {

namespace {

// The working folder of the stages' programs is the workflow file's folder while it runs.
class ChangeDir {
 public:
  explicit ChangeDir(const std::string& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~ChangeDir() {
    std::error_code ec;
    fs::current_path(old_, ec);
  }

 private:
  fs::path old_;
};

// One run at a time per output root.
class Lock {
 public:
  explicit Lock(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw common::RunError("cannot create " + path + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw common::RunError("another workflow run is using this output folder (lock " + path +
                             ")");
    }
  }
  ~Lock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }

 private:
  int fd_ = -1;
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string tail(const std::string& path, int n) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string l;
  while (std::getline(in, l)) {
    lines.push_back(l);
    if (static_cast<int>(lines.size()) > n) lines.pop_front();
  }
  std::string s;
  for (const auto& x : lines) s += "    " + x + "\n";
  return s;
}

void append_file(const std::string& to, const std::string& from) {
  std::ofstream out(to, std::ios::app | std::ios::binary);
  std::ifstream in(from, std::ios::binary);
  out << in.rdbuf();
}

void append_text(const std::string& to, const std::string& text) {
  std::ofstream(to, std::ios::app) << text;
}

// The runner's own failures of a stage (missing program, input, output).
struct StageFailure {
  std::string message;
};

}  // namespace

nlohmann::json to_json(const Fingerprint& f) {
  return {{"config_sha256", f.config_sha256}, {"inputs", f.inputs}, {"executables", f.executables}};
}

std::string stale_reason(const nlohmann::json& record, const Fingerprint& now,
                         const std::string& outputs_sha256) {
  if (record.is_null() || !record.is_object()) return "no record of an earlier success";
  if (record.value("config_sha256", "") != now.config_sha256) return "its configuration changed";
  const auto rec_in = record.value("inputs", nlohmann::json::object());
  for (const auto& [path, sha] : now.inputs) {
    if (!rec_in.contains(path)) return "new input " + path;
    if (rec_in[path] != sha) return "input " + path + " changed";
  }
  if (rec_in.size() != now.inputs.size()) return "an input was removed";
  const auto rec_exe = record.value("executables", nlohmann::json::object());
  for (const auto& [path, sha] : now.executables) {
    if (!rec_exe.contains(path)) return "new executable " + path;
    if (rec_exe[path] != sha) return "executable " + path + " changed";
  }
  if (rec_exe.size() != now.executables.size()) return "an executable was removed";
  if (outputs_sha256.empty()) return "its output folder is missing";
  if (record.value("outputs_sha256", "") != outputs_sha256)
    return "its outputs were changed since its last success";
  return "";
}

void apply_overrides(YAML::Node& doc, const std::vector<std::pair<std::string, YAML::Node>>& set) {
  for (const auto& [path, value] : set) {
    std::vector<std::string> parts;
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '.')) parts.push_back(part);
    if (!doc.IsMap() && !doc.IsNull())
      throw common::RunError("set." + path + ": the configuration is not a map");
    // A part that is a number indexes into a list ("hypotheses.0.mask").
    const auto index = [](const std::string& part) -> long {
      if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return -1;
      return std::stol(part);
    };
    YAML::Node cur = doc;
    std::string so_far;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      so_far += (so_far.empty() ? "" : ".") + parts[i];
      YAML::Node next;
      if (cur.IsSequence()) {
        const long k = index(parts[i]);
        if (k < 0 || k >= static_cast<long>(cur.size()))
          throw common::RunError("set." + path + ": '" + so_far + "': the list has " +
                                 std::to_string(cur.size()) + " items (0-based index expected)");
        next = cur[static_cast<std::size_t>(k)];
      } else {
        next = cur[parts[i]];
        if (!next.IsDefined() || next.IsNull()) {
          cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
          next = cur[parts[i]];
        }
      }
      if (!next.IsMap() && !next.IsSequence())
        throw common::RunError("set." + path + ": '" + so_far +
                               "' is not a map in the configuration");
      cur.reset(next);
    }
    if (cur.IsSequence()) {
      const long k = index(parts.back());
      if (k < 0 || k >= static_cast<long>(cur.size()))
        throw common::RunError("set." + path + ": the list has " + std::to_string(cur.size()) +
                               " items (0-based index expected)");
      cur[static_cast<std::size_t>(k)] = YAML::Clone(value);
      continue;
    }
    cur[parts.back()] = YAML::Clone(value);
  }
}

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kRan:
      return "ran";
    case Outcome::kSkipped:
      return "skipped (up to date)";
    case Outcome::kFailed:
      return "FAILED";
    case Outcome::kNotRun:
      return "not run";
  }
  return "?";
}

bool RunReport::ok() const {
  for (const auto& s : stages)
    if (s.outcome == Outcome::kFailed || s.outcome == Outcome::kNotRun) return false;
  return true;
}

RunReport run_workflow(const Workflow& wf, const RunOptions& options, std::ostream& out,
                       std::ostream& err) {
  const ProgramLookup lookup = options.lookup ? options.lookup : default_program_lookup();
  // Selection: --only stages and everything they depend on.
  std::set<std::string> selected;
  {
    std::vector<std::string> todo = options.only;
    for (const auto& n : todo)
      if (!wf.find(n)) {
        std::vector<std::string> names;
        for (const auto& s : wf.stages) names.push_back(s.name);
        const std::string s = common::suggest(n, names);
        throw common::InputError(
            {wf.file, 0}, "--only",
            "unknown stage '" + n + "'" + (s.empty() ? "" : " (did you mean '" + s + "'?)"));
      }
    if (todo.empty())
      for (const auto& s : wf.stages) selected.insert(s.name);
    while (!todo.empty()) {
      const std::string n = todo.back();
      todo.pop_back();
      if (!selected.insert(n).second) continue;
      for (const auto& d : wf.find(n)->depends) todo.push_back(d);
    }
  }

  const fs::path root(wf.out), meta = root / ".workflow", logs = root / "logs";
  fs::create_directories(meta / "tmp");
  fs::create_directories(meta / "config");
  fs::create_directories(logs);
  Lock lock((meta / "lock").string());
  ChangeDir cd(wf.dir);

  RunReport report;
  std::map<std::string, Outcome> outcome;
  std::map<std::string, std::string> exe_cache;  // path -> sha256 within this run
  const auto exe_hash = [&](const std::string& p) {
    auto it = exe_cache.find(p);
    if (it == exe_cache.end()) it = exe_cache.emplace(p, content_hash(p)).first;
    return it->second;
  };

  for (const std::size_t idx : wf.order) {
    const Stage& st = wf.stages[idx];
    if (!selected.count(st.name)) continue;
    StageResult r;
    r.name = st.name;
    r.log = (logs / (st.name + ".log")).string();
    const std::string record_path = (meta / (st.name + ".json")).string();

    for (const auto& d : st.depends)
      if (outcome[d] == Outcome::kFailed || outcome[d] == Outcome::kNotRun) {
        r.outcome = Outcome::kNotRun;
        r.reason = "it depends on stage '" + d + "', which " +
                   (outcome[d] == Outcome::kFailed ? "failed" : "did not run");
        break;
      }
    if (r.outcome == Outcome::kNotRun && !r.reason.empty()) {
      spdlog::warn("{}: not run: {}", st.name, r.reason);
      outcome[st.name] = r.outcome;
      report.stages.push_back(r);
      continue;
    }

    const auto t0 = std::chrono::steady_clock::now();
    bool log_started = false;  // the log describes this attempt (not an earlier one)
    try {
      // The programs the stage starts, resolved.
      std::vector<std::vector<std::string>> commands;
      std::string generated;  // config written with the overrides
      if (is_project_kind(st.kind)) {
        const auto exe = lookup(st.kind);
        if (!exe)
          throw StageFailure{"the " + st.kind +
                             " executable was not found (looked in $FRACPIPE_BIN_DIR, the build "
                             "tree of this workflow executable and PATH)"};
        std::string config = st.config;
        if (!st.set.empty()) {
          generated = (meta / "config" / (st.name + ".yaml")).string();
          config = generated;
        }
        std::vector<std::string> argv = {*exe, "run", config, "--out", st.work};
        argv.insert(argv.end(), st.args.begin(), st.args.end());
        commands.push_back(argv);
      } else {
        for (auto argv : st.run) {
          if (argv[0].find('/') == std::string::npos) {
            const auto p = lookup(argv[0]);
            if (!p)
              throw StageFailure{"program '" + argv[0] +
                                 "' was not found (looked in $FRACPIPE_BIN_DIR, the build tree "
                                 "of this workflow executable and PATH)"};
            argv[0] = *p;
          } else {
            argv[0] = fs::absolute(argv[0]).lexically_normal().string();
            if (!fs::is_regular_file(argv[0]))
              throw StageFailure{"program " + argv[0] + " not found"};
          }
          commands.push_back(argv);
        }
      }

      Fingerprint fp;
      fp.config_sha256 = common::sha256_hex(st.canonical);
      std::vector<std::string> inputs = st.inputs;
      if (!st.config.empty()) inputs.push_back(st.config);
      // A stage that refers to another one without naming an input in its folder depends on
      // the whole folder.
      // (`after` alone passes no files).
      for (const auto& ref : st.references) {
        if (ref.key.find(".after[") != std::string::npos) continue;
        const std::string up = wf.find(ref.stage)->out;
        bool named = false;
        for (const auto& in : inputs) named = named || in == up || in.rfind(up + "/", 0) == 0;
        if (!named) inputs.push_back(up);
      }
      for (const auto& in : inputs) {
        std::error_code ec;
        if (!fs::exists(in, ec)) throw StageFailure{"input " + in + " does not exist"};
        fp.inputs[in] = content_hash(in);
      }
      for (const auto& c : commands) fp.executables[c[0]] = exe_hash(c[0]);

      nlohmann::json record;
      if (fs::exists(record_path)) {
        try {
          record = nlohmann::json::parse(common::read_file(record_path));
        } catch (const std::exception&) {
          record = nullptr;  // unreadable: treated as no record
        }
      }
      std::string why;
      if (options.force) {
        why = "--force";
      } else {
        std::error_code ec;
        const std::string out_sha = fs::is_directory(st.out, ec) ? content_hash(st.out) : "";
        why = stale_reason(record, fp, out_sha);
      }
      if (why.empty()) {
        r.outcome = Outcome::kSkipped;
        r.reason = "inputs, configuration and executables unchanged";
        spdlog::info("{}: skipped (up to date)", st.name);
      } else {
        spdlog::info(
            "{}: running {} ({}); log {}", st.name,
            is_project_kind(st.kind) ? st.kind : fs::path(commands[0][0]).filename().string(), why,
            r.log);
        // From here on the earlier success no longer describes the folder's future.
        fs::remove(record_path);
        fs::remove_all(st.work);
        if (!generated.empty()) {
          YAML::Node doc = YAML::LoadFile(st.config);
          apply_overrides(doc, st.set);
          YAML::Emitter e;
          e << doc;
          common::write_file_atomic(generated, "# generated by workflow from " + st.config +
                                                   " and stages." + st.name + ".set\n" +
                                                   std::string(e.c_str()) + "\n");
        }
        if (!is_project_kind(st.kind)) fs::create_directories(st.work);
        log_started = true;
        std::ofstream(r.log, std::ios::trunc)
            << "# workflow stage " << st.name << " (" << st.kind << "), " << utc_now() << "\n";
        const std::string part_log = r.log + ".part";
        for (const auto& argv : commands) {
          append_text(r.log, "$ " + join(argv) + "\n");
          const int status = common::run_program(argv, part_log, st.env);
          append_file(r.log, part_log);
          fs::remove(part_log);
          if (status != 0) {
            fs::remove_all(st.work);
            throw StageFailure{fs::path(argv[0]).filename().string() + " exited with status " +
                               std::to_string(status)};
          }
        }
        for (const auto& o : st.outputs)
          if (!fs::exists(fs::path(st.work) / o)) {
            fs::remove_all(st.work);
            throw StageFailure{"declared output " + o + " was not written"};
          }
        if (!fs::is_directory(st.work)) fs::create_directories(st.work);
        // Swap the complete folder in.
        const fs::path old = meta / "tmp" / (st.name + ".old");
        fs::remove_all(old);
        if (fs::exists(st.out)) fs::rename(st.out, old);
        fs::rename(st.work, st.out);
        fs::remove_all(old);
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        nlohmann::json rec = to_json(fp);
        rec["stage"] = st.name;
        rec["kind"] = st.kind;
        rec["configuration"] = nlohmann::json::parse(st.canonical);
        rec["outputs_sha256"] = content_hash(st.out);
        rec["finished_utc"] = utc_now();
        rec["seconds"] = r.seconds;
        rec["workflow_version"] = common::version();
        common::write_json_atomic(record_path, rec);
        r.outcome = Outcome::kRan;
        r.reason = why;
        spdlog::info("{}: done in {:.1f} s", st.name, r.seconds);
      }
    } catch (const StageFailure& f) {
      r.outcome = Outcome::kFailed;
      r.reason = f.message;
    } catch (const std::exception& e) {
      r.outcome = Outcome::kFailed;
      r.reason = e.what();
    }
    if (r.outcome == Outcome::kFailed) {
      std::error_code ec;
      fs::remove_all(st.work, ec);
      err << "workflow: stage '" << st.name << "' failed: " << r.reason << "\n";
      if (log_started) {
        err << "  log: " << r.log << "\n";
        if (fs::exists(r.log))
          err << "  last lines of the log:\n" << tail(r.log, options.tail_lines);
      } else {
        err << "  (before any program of the stage started)\n";
      }
    }
    outcome[st.name] = r.outcome;
    report.stages.push_back(r);
  }

  // Summary: where everything is.
  int ran = 0, skipped = 0, failed = 0, not_run = 0;
  for (const auto& s : report.stages) {
    ran += s.outcome == Outcome::kRan;
    skipped += s.outcome == Outcome::kSkipped;
    failed += s.outcome == Outcome::kFailed;
    not_run += s.outcome == Outcome::kNotRun;
  }
  out << fmt::format(
      "workflow {}: {} stage(s): {} ran, {} skipped (up to date), {} failed, {} not run\n", wf.file,
      report.stages.size(), ran, skipped, failed, not_run);
  out << "outputs:\n";
  std::size_t width = 12;
  for (const auto& s : report.stages) width = std::max(width, s.name.size());
  for (const auto& s : report.stages) {
    const Stage* st = wf.find(s.name);
    const bool has = s.outcome == Outcome::kRan || s.outcome == Outcome::kSkipped;
    out << fmt::format("  {:<{}} {:<22} {}\n", s.name, width, outcome_name(s.outcome),
                       has ? st->out : s.reason);
    if (has) {  // the stage's figures, sorted (directory order is arbitrary)
      std::vector<std::string> figures;
      std::error_code ec;
      for (fs::recursive_directory_iterator it(st->out, ec), end; !ec && it != end;
           it.increment(ec))
        if (it->path().extension() == ".png") figures.push_back(it->path().string());
      std::sort(figures.begin(), figures.end());
      report.figures.insert(report.figures.end(), figures.begin(), figures.end());
    }
  }
  if (report.figures.empty()) {
    out << "figures: none (no stage of this run wrote a .png)\n";
  } else {
    out << "figures:\n";
    for (const auto& f : report.figures) out << "  " << f << "\n";
  }
  out << "logs: " << logs.string() << "\n";
  return report;
}

}  // namespace workflows
