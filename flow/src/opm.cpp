#include "flow/opm.hpp"

#include <chrono>
#include <filesystem>
#include <opm/io/eclipse/ESmry.hpp>

#include "common/error.hpp"
#include "common/process.hpp"

namespace fs = std::filesystem;

namespace flow::opm {

FlowRun run_flow(const std::string& deck, const std::string& output_dir,
                 const std::vector<std::string>& extra_args, const std::string& executable) {
  if (!fs::is_regular_file(deck))
    throw common::InputError({deck, 0}, "deck", "Eclipse deck not found");
  std::error_code ec;
  fs::create_directories(output_dir, ec);
  if (ec) throw common::RunError("cannot create " + output_dir + ": " + ec.message());
  const std::string name = fs::path(deck).stem().string();
  FlowRun run;
  run.log = (fs::path(output_dir) / (name + ".flow.log")).string();
  run.summary = (fs::path(output_dir) / name).string();
  std::vector<std::string> argv{executable, deck, "--output-dir=" + output_dir};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = common::run_program(argv, run.log);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != 0)
    throw common::RunError("OPM Flow failed on " + deck + " (exit status " +
                           std::to_string(status) + "); see its log " + run.log);
  if (!fs::exists(run.summary + ".SMSPEC"))
    throw common::RunError("OPM Flow wrote no " + run.summary + ".SMSPEC for " + deck +
                           "; see its log " + run.log);
  return run;
}

struct Summary::Impl {
  std::string path;
  std::unique_ptr<Opm::EclIO::ESmry> smry;
};

Summary::Summary(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  std::string spec = path;
  if (fs::path(spec).extension() != ".SMSPEC") spec += ".SMSPEC";
  if (!fs::exists(spec)) throw common::RunError("summary file " + spec + " not found");
  try {
    impl_->smry = std::make_unique<Opm::EclIO::ESmry>(spec);
    impl_->smry->loadData();
  } catch (const std::exception& e) {
    throw common::RunError("cannot read summary " + spec + ": " + e.what());
  }
}

Summary::~Summary() = default;
Summary::Summary(Summary&&) noexcept = default;
Summary& Summary::operator=(Summary&&) noexcept = default;

bool Summary::has(const std::string& key) const {
  return impl_->smry->hasKey(key);
}

std::vector<std::string> Summary::keys() const {
  return impl_->smry->keywordList();
}

namespace {
void require(const Opm::EclIO::ESmry& s, const std::string& path, const std::string& key) {
  if (s.hasKey(key)) return;
  const std::string mnemonic = key.substr(0, key.find(':'));
  std::string similar;
  for (const auto& k : s.keywordList(mnemonic + "*")) similar += (similar.empty() ? "" : ", ") + k;
  throw common::RunError("summary " + path + " has no vector " + key +
                         (similar.empty() ? "" : " (it has " + similar + ")"));
}
std::vector<double> widen(const std::vector<float>& v) {
  return {v.begin(), v.end()};
}
}  // namespace

std::vector<double> Summary::get(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return widen(impl_->smry->get(key));
}

std::vector<double> Summary::get_report(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return widen(impl_->smry->get_at_rstep(key));
}

std::string Summary::unit(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return impl_->smry->get_unit(key);
}

const std::string& Summary::path() const {
  return impl_->path;
}

}  // namespace flow::opm
