// workflow: thin main. Parses the command line, calls the library, reports errors
// (exit 2: invalid input, nothing run; exit 1: a stage failed or the run could not start).
#include <iostream>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/version.hpp"
#include "workflows/run.hpp"
#include "workflows/workflow.hpp"

int main(int argc, char** argv) {
  CLI::App app{"workflow: run YAML pipelines of fracsim, mapper, assim and other commands"};
  app.set_version_flag("--version", std::string("workflow ") + common::version());
  app.require_subcommand(1);
  std::string file, out_dir;
  bool force = false, quiet = false;
  std::vector<std::string> only;
  auto* run = app.add_subcommand(
      "run", "Run the stages in dependency order, skipping those that are up to date");
  run->add_option("workflow", file, "Workflow YAML")->required();
  run->add_option("--out", out_dir, "Output root (default: the file's `out`)");
  run->add_flag("--force", force, "Run every stage even when it is up to date");
  run->add_option("--only", only, "Run only this stage and what it depends on (repeatable)");
  run->add_flag("--quiet", quiet, "Warnings and errors only");
  auto* check = app.add_subcommand("check", "Validate a workflow and print its stage order");
  check->add_option("workflow", file, "Workflow YAML")->required();
  check->add_option("--out", out_dir, "Output root (default: the file's `out`)");
  auto* keys = app.add_subcommand("keys", "Print the workflow key reference (markdown)");
  CLI11_PARSE(app, argc, argv);

  common::setup_logging("workflow", quiet);
  try {
    if (keys->parsed()) {
      std::cout << workflows::workflow_schema().reference_markdown("workflow keys");
      return 0;
    }
    workflows::LoadOptions lo;
    lo.out = out_dir;
    const workflows::Workflow wf = workflows::load_workflow(file, lo);
    if (check->parsed()) {
      const auto lookup = workflows::default_program_lookup();
      std::cout << file << ": valid workflow; output root " << wf.out << "\nstage order:\n";
      for (const std::size_t i : wf.order) {
        const auto& st = wf.stages[i];
        std::string deps;
        for (const auto& d : st.depends) deps += (deps.empty() ? "" : ", ") + d;
        std::cout << "  " << st.name << " (" << st.kind << ")"
                  << (deps.empty() ? "" : ", after " + deps) << "\n";
        std::vector<std::string> programs;
        if (workflows::is_project_kind(st.kind)) programs.push_back(st.kind);
        for (const auto& a : st.run) programs.push_back(a[0]);
        for (const auto& p : programs)
          if (!lookup(p))
            spdlog::warn("stage {}: program '{}' not found ($FRACPIPE_BIN_DIR, build tree, PATH)",
                         st.name, p);
      }
      return 0;
    }
    workflows::RunOptions ro;
    ro.force = force;
    ro.only = only;
    const auto report = workflows::run_workflow(wf, ro, std::cout, std::cerr);
    return report.ok() ? 0 : 1;
  } catch (const common::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "workflow: error: " << e.what() << "\n";
    return 1;
  }
}
