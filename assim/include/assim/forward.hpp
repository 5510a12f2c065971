#pragma once
// One member's forward run (seed eq. 7.4, F): from its (updated) parameters and state over
// a number of cycles, reporting the data at the end of each cycle. The driver runs members
// as separate processes (`assim member DIR`) through the queue, or inline.
//
// DIR/input.h5: /ln_k, /pressure (cells), attributes case (path of the case YAML), t0 (s),
//               cycles, fail (test-only: exit non-zero), delay_s
// DIR/output.h5: /data (cycles x wells, SI), /pressure (cells, at the end), attribute t1
#include <string>

#include <Eigen/Dense>

#include "assim/case.hpp"

namespace assim {

struct MemberInput {
  double t0 = 0;
  int cycles = 1;
  Eigen::VectorXd ln_k, pressure;
  bool fail = false;
  double delay_s = 0;
};

struct MemberOutput {
  Eigen::MatrixXd data;  // cycles x wells
  Eigen::VectorXd pressure;
};

// Built-in model (flow::BuiltinModel). Throws common::RunError when `fail` is set.
MemberOutput forward_builtin(const Case& c, const MemberInput& in);

// OpenFOAM (fracpipeDarcyFoam) in WORKDIR/openfoam. When that case's latest time folder is
// at in.t0 (the member's previous cycle ended there), the EnKF restart: p and K of that
// folder are replaced by in.pressure and exp(in.ln_k), endTime is extended by the cycles'
// steps and the solver continues (flow::openfoam::write_pressure, write_permeability,
// extend). Otherwise (first cycle, re-runs from t = 0, a retried or interrupted member)
// a fresh case starting from in.pressure is written. Data at the end of each cycle, as
// forward_builtin; pressure from the last time folder. Same equation, grid,
// transmissibilities and Peaceman indices as the built-in model (flow/openfoam.hpp).
MemberOutput forward_openfoam(const Case& c, const MemberInput& in, const std::string& workdir);

// The case's forward model (`forward` key): builtin ignores `workdir`.
MemberOutput forward_run(const Case& c, const MemberInput& in, const std::string& workdir);

void write_member_input(const std::string& dir, const std::string& case_path,
                        const MemberInput& in);
MemberOutput read_member_output(const std::string& dir, const Case& c, int cycles);
// `assim member DIR`: returns the exit status (0 ok, 1 failure, message on stderr).
int member_main(const std::string& dir);

}  // namespace assim
