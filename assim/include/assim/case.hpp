#pragma once
// An assimilation case (ASSIM.yaml): grid, prior, wells, observations or a synthetic truth,
// schedule, ensemble, model error with the covariance-matrix method, fracture hypotheses,
// queue. Parameters are m = ln(k / 1 mD) per cell (the seed's ln k); states the cell
// pressures (Pa); data one value per well and report time: flowing BHP (Pa) of injectors
// and monitors, production rate (m^3/s, > 0 produced) of producers (seed 7.4.1).
#include <string>
#include <vector>

#include "assim/enkf.hpp"
#include "assim/model_error.hpp"
#include "assim/queue.hpp"
#include "common/config.hpp"
#include "flow/builtin.hpp"

namespace assim {

const common::Schema& assim_schema();

enum class WellKind { kInjector, kProducer, kMonitor };

struct WellSpec {
  std::string name;
  int cell = 0;  // 0-based index
  WellKind kind = WellKind::kMonitor;
  double target = 0;  // injector: rate (m^3/s, > 0); producer: BHP (Pa); monitor: 0
  double radius = 0.1;
  double data_sd = 0;  // measurement error sd (Pa or m^3/s)
};

struct Hypothesis {
  std::string name;
  FractureCells cells;
};

struct Truth {
  bool enabled = false;
  double initial_pressure = 0;
  long seed = 0;
  std::vector<int> open, sealed;
  double open_ln_k = 0, sealed_ln_k = 0;
};

struct Case {
  std::string file, dir, text, effective;  // dir: folder of the file (relative paths)
  long seed = 0;
  std::string forward = "builtin";  // "builtin" | "openfoam"
  int nx = 0, ny = 0;
  double dx = 0, dy = 0, thickness = 0, porosity = 0;
  flow::Fluid fluid;
  double ln_k_mean = 0, ln_k_sd = 0, range = 0;
  double initial_pressure = 0;
  std::vector<WellSpec> wells;
  std::string observations_file;  // "" when synthetic
  Truth truth;
  double interval = 0;
  int cycles = 0, forecast_cycles = 0, steps_per_cycle = 1;
  int members = 0;
  double min_member_fraction = 0.8;
  double me_ln_k_sd = 0, me_range = 0, me_pressure_sd = 0, me_data_factor = 0;
  double c1 = 0, tau1 = 20, c2 = 0, tau2 = 20;
  std::string cm_mode = "trend";
  std::vector<Hypothesis> hypotheses;
  AnalysisOptions analysis;
  std::string method = "enkf";       // "enkf" (sequential) | "esmda" (re-runs from t = 0)
  std::vector<double> esmda_alphas;  // ES-MDA inflation factors, sum 1/alpha = 1
  double esmda_p0_sd = 0;            // ES-MDA: sd of the initial pressure parameter (Pa)
  QueueOptions queue;
  bool inline_runs = false;  // queue.kind = inline: members run inside the driver
  int ensemble_every = 1;
  bool figures = false;
  std::vector<int> fail_members;  // testing.fail_members
  int fail_from_cycle = 0;
  double member_delay_s = 0;  // testing.member_delay: sleep in each member (kill tests)

  int cells() const { return nx * ny; }
  int data() const { return static_cast<int>(wells.size()); }
  Eigen::VectorXd data_variances() const;
  flow::Grid grid(const Eigen::VectorXd& ln_k) const;  // k = exp(m) mD
  std::vector<flow::Well> flow_wells() const;
};

// Parses and validates (common::InputError, located). `read_files`: also read what the
// case points to (observation file, fracture masks), as the driver does; members skip it.
Case load_case_text(const std::string& text, const std::string& name, const std::string& dir,
                    bool read_files = true);
Case load_case(const std::string& path, bool read_files = true);

// Observations: one row per report time (assimilation + forecast cycles when available),
// one column per well, SI.
struct Observations {
  std::vector<double> time;
  Eigen::MatrixXd data;  // rows = times, cols = wells
};
// CSV: header "time_s,<well>,..." (wells in any order, all of them), then rows.
Observations read_observations_csv(const Case& c, const std::string& path);
void write_observations_csv(const Case& c, const Observations& o, const std::string& path);

}  // namespace assim
