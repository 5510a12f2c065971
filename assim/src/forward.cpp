#include "assim/forward.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "assim/opm_case.hpp"
#include "common/error.hpp"
#include "common/h5.hpp"
#include "flow/openfoam.hpp"

namespace assim {

namespace {
std::vector<double> to_vec(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}
Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

MemberOutput forward_builtin(const Case& c, const MemberInput& in) {
  if (in.delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(in.delay_s));
  if (in.fail) throw common::RunError("forward run failed on purpose (testing.fail_members)");
  if (in.ln_k.size() != c.cells() || in.pressure.size() != c.cells())
    throw common::RunError("member input has the wrong number of cells");
  flow::BuiltinModel model(c.grid(in.ln_k), c.fluid, c.flow_wells());
  model.set_state(flow::State{in.t0, to_vec(in.pressure), {}});
  MemberOutput out;
  out.data.resize(in.cycles, c.data());
  const double dt = c.interval / c.steps_per_cycle;
  for (int k = 0; k < in.cycles; ++k) {
    flow::StepReport rep;
    for (int s = 0; s < c.steps_per_cycle; ++s) rep = model.step(dt);
    for (int w = 0; w < c.data(); ++w) {
      const WellSpec& ws = c.wells[w];
      // seed 7.4.1: BHP measured where the rate is given, the rate where the BHP is given
      out.data(k, w) = ws.kind == WellKind::kProducer ? -rep.wells[w].rate : rep.wells[w].bhp;
    }
  }
  out.pressure = to_eigen(model.state().pressure);
  if (!out.data.allFinite() || !out.pressure.allFinite())
    throw common::RunError("forward run produced non-finite values");
  return out;
}

MemberOutput forward_openfoam(const Case& c, const MemberInput& in, const std::string& workdir) {
  namespace foam = flow::openfoam;
  if (in.delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(in.delay_s));
  if (in.fail) throw common::RunError("forward run failed on purpose (testing.fail_members)");
  if (in.ln_k.size() != c.cells() || in.pressure.size() != c.cells())
    throw common::RunError("member input has the wrong number of cells");
  if (workdir.empty()) throw common::RunError("forward openfoam: no member folder");
  const std::string dir = (std::filesystem::path(workdir) / "openfoam").string();
  const int steps = in.cycles * c.steps_per_cycle;
  const double dt = c.interval / c.steps_per_cycle;
  const flow::Grid g = c.grid(in.ln_k);
  bool restart = false;
  if (in.t0 > 0 && std::filesystem::exists(dir + "/system/controlDict")) {
    const auto times = foam::time_folders(dir);
    if (!times.empty() && std::abs(std::stod(times.back()) - in.t0) <= 1e-6 * c.interval) {
      foam::write_pressure(dir, times.back(), to_vec(in.pressure));
      foam::write_permeability(dir, times.back(), g.kx, g.ky, g.kz);
      foam::extend(dir, steps);
      restart = true;
    }
  }
  if (!restart) {
    foam::Case fc;
    fc.grid = g;
    fc.fluid = c.fluid;
    fc.wells = c.flow_wells();
    fc.initial_pressure = to_vec(in.pressure);
    fc.dt = dt;
    fc.steps = steps;
    foam::Options o;
    o.write_interval = steps;  // only the end of the run is needed (the next restart)
    if (std::filesystem::exists(dir)) std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    foam::write_case(dir, fc, o);
  }
  foam::run(dir);
  const flow::Series s = foam::read_results(dir, false);
  const auto times = foam::time_folders(dir);
  const std::size_t total = s.time.size();
  if (total < static_cast<std::size_t>(steps) || s.rate.size() != c.wells.size())
    throw common::RunError(dir + ": fewer solver steps or wells in postProcessing than expected");
  MemberOutput out;
  out.data.resize(in.cycles, c.data());
  for (int k = 0; k < in.cycles; ++k) {
    const std::size_t row =
        total - steps + static_cast<std::size_t>((k + 1) * c.steps_per_cycle) - 1;
    for (int w = 0; w < c.data(); ++w)
      out.data(k, w) = c.wells[w].kind == WellKind::kProducer ? -s.rate[w][row] : s.bhp[w][row];
  }
  out.pressure = to_eigen(foam::read_scalar_field(dir, times.back(), "p"));
  if (!out.data.allFinite() || !out.pressure.allFinite())
    throw common::RunError(dir + ": forward run produced non-finite values");
  return out;
}

MemberOutput forward_run(const Case& c, const MemberInput& in, const std::string& workdir) {
  if (c.forward == "openfoam") return forward_openfoam(c, in, workdir);
  return forward_builtin(c, in);
}

void write_member_input(const std::string& dir, const std::string& case_path,
                        const MemberInput& in) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/input.h5";
  {
    common::H5Writer w(path + ".tmp");
    w.write("/ln_k", to_vec(in.ln_k));
    w.write("/pressure", to_vec(in.pressure));
    w.attribute("/", "case", case_path);
    w.attribute("/", "t0", in.t0);
    w.attribute("/", "cycles", static_cast<std::int64_t>(in.cycles));
    w.attribute("/", "fail", static_cast<std::int64_t>(in.fail ? 1 : 0));
    w.attribute("/", "delay_s", in.delay_s);
    w.close();
  }
  std::filesystem::rename(path + ".tmp", path);
  std::filesystem::remove(dir + "/output.h5");
}

MemberOutput read_member_output(const std::string& dir, const Case& c, int cycles) {
  common::H5Reader r(dir + "/output.h5");
  MemberOutput o;
  const auto d = r.read_double("/data");
  if (static_cast<int>(d.size()) != cycles * c.data())
    throw common::RunError(dir + "/output.h5: /data has the wrong size");
  o.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      d.data(), cycles, c.data());
  o.pressure = to_eigen(r.read_double("/pressure"));
  if (o.pressure.size() != c.cells())
    throw common::RunError(dir + "/output.h5: /pressure has the wrong size");
  return o;
}

int member_main(const std::string& dir) {
  try {
    if (common::H5Reader(dir + "/input.h5").exists("/ln_multipliers")) return opm_member_main(dir);
    MemberInput in;
    std::string case_path;
    {
      common::H5Reader r(dir + "/input.h5");
      in.ln_k = to_eigen(r.read_double("/ln_k"));
      in.pressure = to_eigen(r.read_double("/pressure"));
      case_path = r.read_string_attribute("/", "case");
      in.t0 = r.read_double_attribute("/", "t0");
      in.cycles = static_cast<int>(r.read_int_attribute("/", "cycles"));
      in.fail = r.read_int_attribute("/", "fail") != 0;
      in.delay_s = r.read_double_attribute("/", "delay_s");
    }
    const Case c = load_case(case_path, false);
    const MemberOutput o = forward_run(c, in, dir);
    const std::string path = dir + "/output.h5";
    {
      common::H5Writer w(path + ".tmp");
      std::vector<double> d(static_cast<std::size_t>(o.data.size()));
      for (Eigen::Index k = 0; k < o.data.rows(); ++k)
        for (Eigen::Index j = 0; j < o.data.cols(); ++j) d[k * o.data.cols() + j] = o.data(k, j);
      w.write("/data", d, static_cast<std::size_t>(o.data.cols()));
      w.write("/pressure", to_vec(o.pressure));
      w.attribute("/", "t1", in.t0 + in.cycles * c.interval);
      w.close();
    }
    std::filesystem::rename(path + ".tmp", path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "assim member " << dir << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace assim
