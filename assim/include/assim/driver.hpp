#pragma once
// The EnKF driver (`assim run`, `assim resume`): sequential EnKF over the assimilation cycles
// for every fracture hypothesis side by side, members as separate processes through the
// queue, a checkpoint after every cycle, then the forecast, the re-runs and the ranking of
// the hypotheses (seed 7.4.1.3: Table 7.1 consistency, Table 7.2 / eq. 7.15 RMS).
//
// DIR/members/<hypothesis>/<k>/   input.h5, output.h5, log of member k
// DIR/checkpoint/                 case.yaml, meta.json, observations.csv, truth.h5,
//                                 state.h5 (ensembles + next cycle, one atomic file),
//                                 cycles/<k>.h5 (what assim.h5 will hold for cycle k)
// DIR/assim.h5, DIR/summary.json  written at the end (INTERFACES.md, assim output)
#include <string>

#include <nlohmann/json.hpp>

#include "assim/case.hpp"

namespace assim {

// `member_exe`: the program the queue starts as `member_exe member DIR/members/<h>/<k>`
// (the assim executable itself); unused with queue.kind = inline.
nlohmann::json run_case(const std::string& case_path, const std::string& out_dir,
                        const std::string& member_exe);
nlohmann::json resume_case(const std::string& out_dir, const std::string& member_exe);

// RMS of eq. 7.15 over all entries, each difference divided by its measurement sd.
double normalized_rms(const Eigen::MatrixXd& sim, const Eigen::MatrixXd& obs,
                      const Eigen::VectorXd& sd);

}  // namespace assim
