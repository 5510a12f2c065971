#include "workflows/workflow.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/fs.hpp"

namespace fs = std::filesystem;

namespace workflows {

namespace {

const char* const kStage = "stages.<name>.";

common::Location at(const std::string& file, const YAML::Node& n) {
  return {file, n.Mark().is_null() ? 0 : n.Mark().line + 1};
}

std::string kinds_text() {
  return "fracsim, mapper, assim or command";
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string absolute(const std::string& base, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : fs::path(base) / path).lexically_normal().string();
}

// Is `path` equal to or inside folder `dir` (both normalised, absolute)?
bool inside(const std::string& path, const std::string& dir) {
  if (path == dir) return true;
  return path.size() > dir.size() && path.compare(0, dir.size(), dir) == 0 &&
         path[dir.size()] == '/';
}

struct Parser {
  std::string file, dir, out;
  ProgramLookup lookup;
  YAML::Node root;
  std::vector<std::string> stage_names;

  common::InputError err(const YAML::Node& n, const std::string& key,
                         const std::string& msg) const {
    return common::InputError(at(file, n), key, msg);
  }

  void check_keys(const YAML::Node& map, const std::string& prefix, const std::string& decl_prefix,
                  const std::string& where) const {
    std::vector<std::string> allowed;
    for (const auto& k : workflow_schema().keys()) {
      if (k.path.rfind(decl_prefix, 0) != 0) continue;
      const std::string rest = k.path.substr(decl_prefix.size());
      if (!rest.empty() && rest.find('.') == std::string::npos) allowed.push_back(rest);
    }
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string msg = "unknown key in " + where;
      const std::string s = common::suggest(key, allowed);
      if (!s.empty()) msg += " (did you mean '" + s + "'?)";
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw err(kv.first, prefix + key, msg + "; expected one of: " + list);
    }
  }

  std::string scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) throw err(n, key, "expected a string");
    return n.as<std::string>();
  }

  std::vector<std::string> string_list(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) throw err(n, key, "expected a list of strings, e.g. [a, b]");
    std::vector<std::string> v;
    for (std::size_t i = 0; i < n.size(); ++i)
      v.push_back(scalar(n[i], fmt::format("{}[{}]", key, i)));
    return v;
  }

  // ${...} in a value of stage `st` at node `n`.
  std::string subst(const std::string& text, Stage& st, const YAML::Node& n,
                    const std::string& key) const {
    const common::Location where = at(file, n);
    auto resolve = [&](const std::string& name) -> std::string {
      const auto fail = [&](const std::string& m) { return common::InputError(where, key, m); };
      if (name == "out") {
        if (st.kind != "command")
          throw fail("${out} is only defined in command stages (project stages get --out)");
        return st.work;
      }
      if (name == "workflow.dir") return dir;
      if (name == "workflow.out") return out;
      if (name.rfind("stages.", 0) == 0) {
        const std::string rest = name.substr(7);
        const auto dot = rest.rfind('.');
        const std::string target = dot == std::string::npos ? rest : rest.substr(0, dot);
        const std::string field = dot == std::string::npos ? "" : rest.substr(dot + 1);
        if (field != "out")
          throw fail("${" + name + "}: expected ${stages.NAME.out} (a stage's output folder)");
        if (std::find(stage_names.begin(), stage_names.end(), target) == stage_names.end()) {
          std::string msg = "${" + name + "}: unknown stage '" + target + "'";
          const std::string s = common::suggest(target, stage_names);
          if (!s.empty()) msg += " (did you mean '" + s + "'?)";
          std::string list;
          for (const auto& a : stage_names) list += (list.empty() ? "" : ", ") + a;
          throw fail(msg + "; stages: " + list);
        }
        st.references.push_back({target, where, key});
        return (fs::path(out) / target).string();
      }
      if (name.rfind("bin.", 0) == 0 && name.size() > 4) {
        // Not found: the bare name, so the stage fails when it starts, naming the program
        // (`workflow check` warns).
        const auto p = lookup(name.substr(4));
        return p ? *p : name.substr(4);
      }
      if (name.rfind("env.", 0) == 0 && name.size() > 4) {
        const char* v = std::getenv(name.substr(4).c_str());
        if (!v)
          throw fail("${" + name + "}: environment variable " + name.substr(4) + " is not set");
        return v;
      }
      throw fail("${" + name +
                 "}: unknown name; expected stages.NAME.out, out, workflow.dir, workflow.out, "
                 "bin.PROGRAM or env.VARIABLE");
    };
    return substitute(text, resolve, where, key);
  }

  YAML::Node subst_node(const YAML::Node& n, Stage& st, const std::string& key) const {
    if (n.IsScalar()) {
      YAML::Node s(subst(n.as<std::string>(), st, n, key));
      return s;
    }
    if (n.IsSequence()) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < n.size(); ++i)
        seq.push_back(subst_node(n[i], st, fmt::format("{}[{}]", key, i)));
      return seq;
    }
    if (n.IsMap()) {
      YAML::Node m(YAML::NodeType::Map);
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        m[k] = subst_node(kv.second, st, key + "." + k);
      }
      return m;
    }
    return YAML::Node(YAML::NodeType::Null);
  }

  Stage stage(const YAML::Node& key_node, const YAML::Node& n) const {
    Stage st;
    st.name = key_node.as<std::string>();
    st.where = at(file, key_node);
    const std::string p = "stages." + st.name + ".";
    if (!valid_name(st.name))
      throw err(key_node, "stages." + st.name,
                "a stage name uses letters, digits, '_' and '-' only (it names a folder)");
    if (!n.IsMap()) throw err(key_node, "stages." + st.name, "expected a map of stage keys");
    check_keys(n, p, kStage, "a stage");
    if (!n["kind"]) throw err(key_node, p + "kind", "missing: expected " + kinds_text());
    st.kind = scalar(n["kind"], p + "kind");
    if (!is_project_kind(st.kind) && st.kind != "command")
      throw err(n["kind"], p + "kind", "'" + st.kind + "': expected " + kinds_text());
    st.out = (fs::path(out) / st.name).string();
    st.work = (fs::path(out) / ".workflow" / "tmp" / st.name).string();

    if (is_project_kind(st.kind)) {
      if (!n["config"])
        throw err(key_node, p + "config", "missing: a " + st.kind + " stage needs its YAML file");
      if (n["run"]) throw err(n["run"], p + "run", "only command stages have `run`; use `args`");
      st.config =
          absolute(dir, subst(scalar(n["config"], p + "config"), st, n["config"], p + "config"));
      if (const YAML::Node s = n["set"]) {
        if (!s.IsMap()) throw err(s, p + "set", "expected a map of dotted key paths to values");
        for (const auto& kv : s) {
          const std::string k = kv.first.as<std::string>();
          if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos)
            throw err(kv.first, p + "set." + k,
                      "expected a dotted key path such as fractures.file");
          st.set.emplace_back(k, subst_node(kv.second, st, p + "set." + k));
        }
      }
      if (const YAML::Node a = n["args"]) {
        const auto list = string_list(a, p + "args");
        for (std::size_t j = 0; j < list.size(); ++j)
          st.args.push_back(subst(list[j], st, a[j], fmt::format("{}args[{}]", p, j)));
      }
    } else {
      for (const char* k : {"config", "set", "args"})
        if (n[k])
          throw err(n[k], p + k,
                    std::string("only fracsim, mapper and assim stages have `") + k +
                        "`; a command stage lists its argument vectors in `run`");
      const YAML::Node r = n["run"];
      if (!r)
        throw err(key_node, p + "run", "missing: a command stage needs `run` (argument vectors)");
      if (!r.IsSequence() || r.size() == 0)
        throw err(r, p + "run",
                  "expected an argument vector [program, arg, ...] or a list of them (no shell "
                  "strings)");
      const bool nested = r[0].IsSequence();
      for (std::size_t i = 0; i < (nested ? r.size() : 1); ++i) {
        const YAML::Node argv = nested ? r[i] : r;
        const std::string k = nested ? fmt::format("{}run[{}]", p, i) : p + "run";
        if (!argv.IsSequence() || argv.size() == 0)
          throw err(argv, k, "expected a non-empty argument vector [program, arg, ...]");
        std::vector<std::string> v;
        for (std::size_t j = 0; j < argv.size(); ++j) {
          const std::string kj = fmt::format("{}[{}]", k, j);
          if (!argv[j].IsScalar())
            throw err(
                argv[j], kj,
                nested ? "expected a string" : "expected a string (mixing lists and strings?)");
          v.push_back(subst(argv[j].as<std::string>(), st, argv[j], kj));
        }
        if (v[0].empty()) throw err(argv, k, "empty program name");
        st.run.push_back(v);
      }
    }
    if (const YAML::Node e = n["env"]) {
      if (!e.IsMap()) throw err(e, p + "env", "expected a map NAME: value");
      for (const auto& kv : e) {
        const std::string k = kv.first.as<std::string>();
        if (k.empty() || k.find('=') != std::string::npos)
          throw err(kv.first, p + "env." + k, "not a valid environment variable name");
        st.env.emplace_back(
            k, subst(scalar(kv.second, p + "env." + k), st, kv.second, p + "env." + k));
      }
    }
    if (const YAML::Node in = n["inputs"]) {
      const auto list = string_list(in, p + "inputs");
      for (std::size_t j = 0; j < list.size(); ++j)
        st.inputs.push_back(
            absolute(dir, subst(list[j], st, in[j], fmt::format("{}inputs[{}]", p, j))));
    }
    if (const YAML::Node o = n["outputs"]) {
      const auto list = string_list(o, p + "outputs");
      for (std::size_t j = 0; j < list.size(); ++j) {
        const fs::path rel = fs::path(list[j]).lexically_normal();
        if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
          throw err(o[j], fmt::format("{}outputs[{}]", p, j),
                    "expected a path inside the stage's output folder (relative, no '..')");
        st.outputs.push_back(rel.string());
      }
    }
    if (const YAML::Node a = n["after"]) {
      const auto list = string_list(a, p + "after");
      for (std::size_t j = 0; j < list.size(); ++j) {
        const std::string key = fmt::format("{}after[{}]", p, j);
        if (std::find(stage_names.begin(), stage_names.end(), list[j]) == stage_names.end()) {
          std::string msg = "unknown stage '" + list[j] + "'";
          const std::string s = common::suggest(list[j], stage_names);
          if (!s.empty()) msg += " (did you mean '" + s + "'?)";
          throw err(a[j], key, msg);
        }
        st.after.push_back(list[j]);
        st.references.push_back({list[j], at(file, a[j]), key});
      }
    }
    if (n["description"]) scalar(n["description"], p + "description");
    return st;
  }
};

std::string canonical_json(const Stage& st) {
  nlohmann::json j;
  j["kind"] = st.kind;
  j["config"] = st.config;
  nlohmann::json set = nlohmann::json::array();
  for (const auto& [k, v] : st.set) {
    YAML::Emitter e;
    e << YAML::Flow << v;
    set.push_back({k, std::string(e.c_str())});
  }
  j["set"] = set;
  j["args"] = st.args;
  j["run"] = st.run;
  j["env"] = st.env;
  j["inputs"] = st.inputs;
  j["outputs"] = st.outputs;
  j["after"] = st.after;
  j["out"] = st.out;
  return j.dump();
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

bool is_project_kind(const std::string& kind) {
  return kind == "fracsim" || kind == "mapper" || kind == "assim";
}

const Stage* Workflow::find(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

const common::Schema& workflow_schema() {
  static const common::Schema schema = [] {
    common::Schema s;
    s.string("description", std::nullopt, "Free text: what the workflow does.");
    s.string("out", "out/<file name without .yaml>",
             "Output root OUT, relative to the workflow file's folder (`--out` overrides, "
             "relative to the current folder). Stage NAME writes OUT/NAME, its log "
             "OUT/logs/NAME.log, its record of success OUT/.workflow/NAME.json.");
    s.section("stages",
              "The stages, a map NAME -> stage (names: letters, digits, '_', '-'). They run "
              "in dependency order, file order among independent ones.")
        .required = true;
    const std::string p = kStage;
    s.section("stages.<name>", "One stage; NAME is also the name of its output folder OUT/NAME.");
    s.choice(p + "kind", {"fracsim", "mapper", "assim", "command"}, std::nullopt,
             "fracsim/mapper/assim: `EXE run CONFIG --out OUT/NAME ARGS...` with the project's "
             "executable; command: the argument vectors of `run`.")
        .required = true;
    s.string(p + "description", std::nullopt, "Free text.");
    s.string(p + "config", std::nullopt,
             "Project kinds (required): the scene / map / assim YAML, relative to the workflow "
             "file. Its content is an input of the stage.");
    s.section(p + "set",
              "Project kinds: overrides of the config, dotted key path -> value (a number indexes "
              "a list, 0-based: hypotheses.0.mask), e.g. "
              "`fractures.file: ${stages.frac.out}/result.h5`. The edited file is written to "
              "OUT/.workflow/config/NAME.yaml (relative paths left in it then start from there: "
              "override them with absolute paths or ${...}).");
    s.string(p + "args", "[]", "List of strings. Project kinds: extra command-line arguments.");
    s.string(p + "run", std::nullopt,
             "List of strings, or a list of such lists. Command kind (required): an argument "
             "vector [program, arg, ...] or a list of them, "
             "run in order, each must exit 0; never a shell string. The program is looked up "
             "like ${bin.NAME} when it has no '/'. Runs in the workflow file's folder; write "
             "into ${out}.");
    s.section(p + "env", "Environment variables set for the stage's programs, NAME: value.");
    s.string(
        p + "inputs", "[]",
        "List of strings: files or folders (relative to the workflow file) whose content decides "
        "whether the stage is up to date; ${stages.X.out}/... makes X a dependency.");
    s.string(p + "outputs", "[]",
             "List of strings: paths inside the stage's folder that must exist after success; "
             "references into the folder from other stages must name one of them.");
    s.string(p + "after", "[]",
             "List of stage names that must run first without a file passing between them.");
    return s;
  }();
  return schema;
}

ProgramLookup default_program_lookup() {
  const std::string here = self_dir();
  return [here](const std::string& name) -> std::optional<std::string> {
    auto ok = [](const fs::path& p) {
      std::error_code ec;
      return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
    };
    if (name.find('/') != std::string::npos)
      return ok(name) ? std::optional<std::string>(fs::absolute(name).string()) : std::nullopt;
    if (const char* bin = std::getenv("FRACPIPE_BIN_DIR"); bin && *bin)
      if (ok(fs::path(bin) / name)) return (fs::absolute(fs::path(bin) / name)).string();
    if (!here.empty() && fs::path(here).filename() == "workflows") {
      const fs::path build = fs::path(here).parent_path();
      for (const char* sub : {"fracsim", "mapper", "assim", "flow", "workflows"})
        if (ok(build / sub / name)) return (build / sub / name).string();
    }
    if (const char* path = std::getenv("PATH")) {
      std::stringstream ss(path);
      std::string d;
      while (std::getline(ss, d, ':'))
        if (!d.empty() && ok(fs::path(d) / name))
          return (fs::absolute(fs::path(d) / name)).string();
    }
    return std::nullopt;
  };
}

std::string substitute(const std::string& text,
                       const std::function<std::string(const std::string& name)>& resolve,
                       const common::Location& where, const std::string& key) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 3, "$${") == 0) {
      out += "${";
      i += 3;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string::npos)
      throw common::InputError(
          where, key, "unclosed '${' in '" + text + "': expected ${name} ($${ for a literal ${)");
    const std::string name = text.substr(i + 2, close - i - 2);
    if (name.empty()) throw common::InputError(where, key, "empty ${} in '" + text + "'");
    out += resolve(name);
    i = close + 1;
  }
  return out;
}

std::optional<std::vector<std::string>> topological_order(
    const std::vector<std::string>& names,
    const std::map<std::string, std::vector<std::string>>& deps, std::vector<std::string>* cycle) {
  std::map<std::string, int> pending;
  for (const auto& n : names) {
    std::set<std::string> d;
    if (auto it = deps.find(n); it != deps.end()) d.insert(it->second.begin(), it->second.end());
    pending[n] = static_cast<int>(d.size());
  }
  std::vector<std::string> order;
  std::set<std::string> done;
  while (order.size() < names.size()) {
    bool progressed = false;
    for (const auto& n : names) {
      if (done.count(n)) continue;
      bool ready = true;
      if (auto it = deps.find(n); it != deps.end())
        for (const auto& d : it->second) ready = ready && done.count(d) > 0;
      if (!ready) continue;
      order.push_back(n);
      done.insert(n);
      progressed = true;
      break;  // restart: keep file order among the ready ones
    }
    if (progressed) continue;
    // A cycle: walk from any remaining node along not-done dependencies until a repeat.
    if (cycle) {
      cycle->clear();
      std::string cur;
      for (const auto& n : names)
        if (!done.count(n)) {
          cur = n;
          break;
        }
      std::vector<std::string> path;
      while (std::find(path.begin(), path.end(), cur) == path.end()) {
        path.push_back(cur);
        std::string next;
        for (const auto& d : deps.at(cur))
          if (!done.count(d)) {
            next = d;
            break;
          }
        cur = next;
      }
      cycle->assign(std::find(path.begin(), path.end(), cur), path.end());
      cycle->push_back(cur);
    }
    return std::nullopt;
  }
  return order;
}

Workflow load_workflow(const std::string& path, const LoadOptions& options) {
  std::string text;
  try {
    text = common::read_file(path);
  } catch (const common::RunError&) {
    throw common::InputError({path, 0}, "", "cannot read the workflow file");
  }
  return load_workflow_string(text, path, options);
}

Workflow load_workflow_string(const std::string& text, const std::string& file,
                              const LoadOptions& options) {
  Parser ps;
  ps.file = file;
  ps.dir = fs::absolute(fs::path(file)).parent_path().lexically_normal().string();
  ps.lookup = options.lookup ? options.lookup : default_program_lookup();
  try {
    ps.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw common::InputError({file, e.mark.is_null() ? 0 : e.mark.line + 1}, "",
                             "YAML syntax error: " + e.msg);
  }
  if (!ps.root.IsMap()) throw common::InputError({file, 0}, "", "expected a map with `stages`");
  ps.check_keys(ps.root, "", "", "the workflow");
  if (const YAML::Node d = ps.root["description"]) ps.scalar(d, "description");
  if (!options.out.empty())
    ps.out = fs::absolute(options.out).lexically_normal().string();
  else if (const YAML::Node o = ps.root["out"])
    ps.out = absolute(ps.dir, ps.scalar(o, "out"));
  else
    ps.out = absolute(ps.dir, "out/" + fs::path(file).stem().string());
  const YAML::Node stages = ps.root["stages"];
  if (!stages)
    throw common::InputError({file, 0}, "stages", "missing: expected a map NAME -> stage");
  if (!stages.IsMap() || stages.size() == 0)
    throw ps.err(stages, "stages", "expected a non-empty map NAME -> stage");
  for (const auto& kv : stages) ps.stage_names.push_back(kv.first.as<std::string>());

  Workflow wf;
  wf.file = file;
  wf.dir = ps.dir;
  wf.out = ps.out;
  for (const auto& kv : stages) wf.stages.push_back(ps.stage(kv.first, kv.second));

  // Dependencies, and references into a stage's folder must name a declared output.
  std::map<std::string, std::vector<std::string>> deps;
  for (auto& st : wf.stages) {
    std::set<std::string> d;
    for (const auto& r : st.references) d.insert(r.stage);
    st.depends.assign(d.begin(), d.end());
    deps[st.name] = st.depends;
    for (std::size_t j = 0; j < st.inputs.size(); ++j) {
      for (const auto& up : wf.stages) {
        if (!inside(st.inputs[j], up.out) || up.outputs.empty()) continue;
        const bool declared = std::any_of(up.outputs.begin(), up.outputs.end(), [&](const auto& o) {
          return inside(st.inputs[j], (fs::path(up.out) / o).string());
        });
        if (!declared)
          throw ps.err(stages[st.name]["inputs"][j],
                       fmt::format("stages.{}.inputs[{}]", st.name, j),
                       "'" + st.inputs[j] + "' is not among the declared outputs of stage '" +
                           up.name + "'");
      }
    }
  }
  std::vector<std::string> cycle;
  const auto order = topological_order(ps.stage_names, deps, &cycle);
  if (!order) {
    // Locate the cycle at the reference from its first stage to the next one.
    const Stage* first = wf.find(cycle[0]);
    const Reference* ref = nullptr;
    for (const auto& r : first->references)
      if (r.stage == cycle[1]) {
        ref = &r;
        break;
      }
    std::string chain;
    for (const auto& c : cycle) chain += (chain.empty() ? "" : " -> ") + c;
    throw common::InputError(ref ? ref->where : first->where,
                             ref ? ref->key : "stages." + first->name,
                             "dependency cycle: " + chain + " (each needs the one after it first)");
  }
  for (const auto& n : *order)
    for (std::size_t i = 0; i < wf.stages.size(); ++i)
      if (wf.stages[i].name == n) wf.order.push_back(i);

  // Files that must exist now: configurations and inputs that no stage produces.
  for (auto& st : wf.stages) {
    const YAML::Node n = stages[st.name];
    const auto produced = [&](const std::string& p) {
      return std::any_of(wf.stages.begin(), wf.stages.end(),
                         [&](const Stage& s) { return inside(p, s.out); });
    };
    std::error_code ec;
    if (!st.config.empty() && !produced(st.config) && !fs::is_regular_file(st.config, ec))
      throw ps.err(n["config"], "stages." + st.name + ".config", "no such file: " + st.config);
    for (std::size_t j = 0; j < st.inputs.size(); ++j)
      if (!produced(st.inputs[j]) && !fs::exists(st.inputs[j], ec))
        throw ps.err(n["inputs"][j], fmt::format("stages.{}.inputs[{}]", st.name, j),
                     "no such file or folder: " + st.inputs[j]);
    st.canonical = canonical_json(st);
  }
  return wf;
}

}  // namespace workflows
