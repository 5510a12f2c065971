#pragma once
// OpenFOAM forward model (DESIGN 5, second bullet): the project's own solver
// fracpipeDarcyFoam (flow/openfoam/solver/) for the same equation as the built-in model,
//
//   V phi c_t dp/dt = sum_faces T/mu (p_nb - p) + sum_wells WI (p_w - p),
//
// on the same Cartesian grid with the same harmonic two-point transmissibilities and
// Peaceman indices, so the two agree to the linear solver's tolerance. This runner writes
// a complete case (constant/polyMesh written directly, no blockMesh), runs the solver with
// WM_PROJECT_DIR set and its log captured, checks its exit and reads the results back.
// A case can be continued from its latest time folder after p, K or porosity there were
// edited (the EnKF's restart). SI throughout; rates > 0 are injection, as in builtin.hpp.
#include <string>
#include <utility>
#include <vector>

#include "flow/builtin.hpp"
#include "flow/grid.hpp"

namespace flow {

namespace openfoam {

// WM_PROJECT_DIR every OpenFOAM binary needs (DESIGN 8): $WM_PROJECT_DIR when set, else
// the Debian package's /usr/share/openfoam.
std::string project_dir();

// The fracpipeDarcyFoam executable: $FRACPIPE_DARCYFOAM when set, else the one this build
// made (empty when the build had no OpenFOAM headers: flow/openfoam/fetch_headers.sh).
std::string solver_path();

struct Options {
  // "PCG" (DIC) or "GAMG". PCG is the default: measured (docs/benchmarks.md section 3),
  // GAMG with GaussSeidel never reached the 1e-10 normalised residual on 100x100 and
  // 200x200 grids (every step hit the 10000-iteration cap) while PCG took 212 and 432.
  std::string linear_solver = "PCG";
  // Normalised residual of OpenFOAM's solver for the step's pressure, relTol 0. It does
  // not by itself make a step conservative: OpenFOAM evaluates A p as diag p_i - sum T p_j,
  // whose round-off (eps T |p| a cell; fracture transmissibilities ~1e11 times the storage
  // term, p ~ 4e7 Pa) is far above a step's flow, and in a 100 nD matrix the normalised
  // residual of p_old can already be below 1e-10, so PCG stops after 0-20 iterations. On
  // the quickstart mapper case the plain solve's balance errors were 0.6-159% at 1e-10 and
  // up to 4e-5 at 1e-15. The solver therefore corrects each step (iterative refinement:
  // the residual in flux form, a correction solved from zero, system/fvSolution pCorr
  // and massBalance) until balance_tolerance holds.
  double tolerance = 1e-10;
  // Per-step mass balance the solver enforces: |accumulation - well volume| <= this times
  // max(|accumulation|, |well volume|) (relative_error of postProcessing/balance.csv),
  // with at most max_balance_corrections corrections a step, stopping early when one no
  // longer halves the imbalance (rounding of the stored pressures; a step left above the
  // bound is logged with a warning). The solver works with p relative to the first BHP
  // well's pressure (or the first multi-cell rate well's flowing pressure), so a well in
  // a fracture cell, whose cells sit within millipascals of p_w, has its rate to eps of
  // that difference, not to eps p / (p - p_w) (that floor was 2e-7..4e-6). Measured
  // floors below 1e-7: ~3e-8 for a two-cell rate well in k = 8.7e-9 m^2 fracture cells.
  // docs/scale-out.md has the measurements.
  double balance_tolerance = 1e-7;
  int max_balance_corrections = 10;
  // relTol of each correction's solve (pCorr; from zero, so relative to the residual it
  // corrects). 1e-4: one correction a step on the quickstart case; 1e-2 stalled on a step.
  double correction_rel_tol = 1e-4;
  int write_interval = 1;  // write a time folder every N steps (the last one always)
  // MPI processes of the solver. 1: serial. N > 1: write_case adds
  // system/decomposeParDict (numberOfSubdomains N, method simple: slabs along
  // the grid's longest directions) and run() then runs
  // decomposePar, `mpirun -np N fracpipeDarcyFoam -parallel` and reconstructPar, so the
  // case folder ends up with the same time folders and postProcessing/ as a serial run
  // (docs/scale-out.md). mpirun comes from PATH; Open MPI's own environment variables
  // apply (OMPI_ALLOW_RUN_AS_ROOT, OMPI_MCA_rmaps_base_oversubscribe, ...).
  int processors = 1;
};

// Everything a case needs. Constant time step (controlDict deltaT).
struct Case {
  Grid grid;
  Fluid fluid;
  std::vector<Well> wells;               // control and target fixed for the whole run
  std::vector<double> initial_pressure;  // per cell (Pa); empty: fluid.reference_pressure
  double dt = 0;                         // s, > 0
  int steps = 0;                         // > 0
};

// Writes DIR/{system,constant,0}: polyMesh (patches xmin..zmax, type wall), 0/p, 0/K
// (volVectorField (kx ky kz), m^2), 0/porosity (writePrecision 17, so a restart is exact),
// constant/transportProperties (mu, ct), constant/wells (rw and skin, so the solver
// computes Peaceman's index from the K it starts from; or, when a completion has a
// well_index, WI per completion in m^3 = builtin's index times mu),
// system/{controlDict,fvSchemes,fvSolution} (and system/decomposeParDict when
// options.processors > 1). Replaces an existing case in DIR, processorN/ folders included. Throws
// common::InputError on an invalid case (same checks as BuiltinModel), common::RunError on I/O
// errors.
void write_case(const std::string& dir, const Case& c, const Options& options = {});

// Sets endTime so that the next run() continues `steps` more steps from the latest time
// folder (startFrom latestTime).
void extend(const std::string& dir, int steps);

struct RunInfo {
  std::string log;     // captured solver output
  double seconds = 0;  // wall clock of the solver process (in parallel: decomposePar,
                       // mpirun and reconstructPar together)
  int processors = 1;  // MPI processes the solver ran on
};

// Processors a case runs on: numberOfSubdomains of DIR/system/decomposeParDict, 1 without.
int case_processors(const std::string& dir);

// Runs the solver on DIR from its latest time folder. The log goes to
// DIR/log.fracpipeDarcyFoam (log.fracpipeDarcyFoam.1, .2, ... when a log exists). A
// missing solver or a non-zero exit throws common::RunError naming the log file. With
// case_processors(DIR) = N > 1 it runs in parallel: `decomposePar -force -latestTime`
// (so an edited latest time folder is what the processors start from), `mpirun -np N
// fracpipeDarcyFoam -parallel`, `reconstructPar -newTimes` (the time folders the run
// added), each with its own log.<utility> in DIR.
RunInfo run(const std::string& dir);

// Runs an OpenFOAM utility (e.g. {"checkMesh"}) on DIR with `-case DIR` appended; the log
// goes to DIR/log.<utility>. Throws common::RunError naming the log on a non-zero exit.
RunInfo run_utility(const std::string& dir, const std::vector<std::string>& argv);
// checkMesh; throws common::RunError naming the log unless it reports "Mesh OK.".
void check_mesh(const std::string& dir);

// Time folder names of DIR, sorted by time ("0", "3600", ...).
std::vector<std::string> time_folders(const std::string& dir);
// A cell field of a time folder: scalar (p, porosity) or the components of K.
std::vector<double> read_scalar_field(const std::string& dir, const std::string& time,
                                      const std::string& name);
// K of a time folder as {kx, ky, kz}, each per cell.
std::vector<std::vector<double>> read_permeability(const std::string& dir, const std::string& time);
// Edit a time folder before continuing (the EnKF's update).
void write_pressure(const std::string& dir, const std::string& time, const std::vector<double>& p);
void write_permeability(const std::string& dir, const std::string& time,
                        const std::vector<double>& kx, const std::vector<double>& ky,
                        const std::vector<double>& kz);

// Per-step results from postProcessing/{wells,balance}.csv, well order as in the case
// (`wells` of write_case). Pressures of every written time folder after the first one
// when keep_pressures. Throws common::RunError naming the file when it is missing or bad.
Series read_results(const std::string& dir, bool keep_pressures = true);

// write_case + run + read_results.
Series run_case(const std::string& dir, const Case& c, const Options& options = {},
                bool keep_pressures = true);

}  // namespace openfoam
}  // namespace flow
