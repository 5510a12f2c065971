// Direct (CHOLMOD) vs relaxation (damped pseudo-dynamics) on a loaded bonded-disc lattice:
// walls pushed inward plus a pressurised crack in the centre (docs/benchmarks.md).
//
//   bench_mechanics --size N [--breaks 20] [--relax-budget S] [--relax-break-budget S]
//                   [--relax-breaks K] [--damping C | --damping-scan C1,C2,...]
//                   [--scan-budget S] [--json FILE] [--quick]
//
// Two relaxation variants: the solver's default adaptive (Rayleigh-quotient, Underwood)
// damping, and the seed's reference scheme with a CONSTANT damping coefficient c per sweep
// (seed eq. 2.18, RelaxationOptions::damping). --damping-scan runs the from-scratch
// relaxation for each c (each capped at --scan-budget s) and keeps the fastest for the rest
// of the run; --damping C fixes c (as a user of the seed's code would, tuned once on 5k).
//
// One size per process, so VmHWM (peak resident memory) is per size. Timed with
// std::chrono::steady_clock; each measurement is a single run (they are long).
// Phases:
//  (a) direct solve from scratch (analyse + factor + active-set solves + residual) and
//      relaxation from u = 0 to relative residual 1e-8 (both dampings), each capped by a
//      wall-clock budget (max_sweeps = budget / measured time per sweep); a capped run
//      gives a lower bound of the relaxation / direct ratio;
//  (b) bonds near the crack tips broken one at a time: direct re-solve (rank-3 downdate +
//      active-set passes + residual), a fresh factorisation on the same state, a re-solve
//      with no change, the residual alone, and a bench-side CHOLMOD factor of the same K
//      for the cost of one forward/back solve and one rank-3 downdate in isolation; then
//      relaxation per break (both dampings), warm-started from the previous direct
//      equilibrium, capped by a total budget per variant;
//  (c) VmHWM after genesis, after the direct phase and at the end.
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <Eigen/Sparse>
#include <nlohmann/json.hpp>

#include "fracsim/crack.hpp"
#include "fracsim/mechanics.hpp"
#include "fracsim/packing.hpp"

using namespace fracsim;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Process CPU time (s). The machine is shared (other sessions compile and run tests on the
// same 2 cores), so wall times are inflated by time slicing; CPU time of this
// (single-threaded) process is reported beside them and is the more stable of the two.
double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long vm_hwm_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t e = std::min(s.find(',', pos), s.size());
    if (e > pos) v.push_back(std::atof(s.substr(pos, e - pos).c_str()));
    pos = e + 1;
  }
  return v;
}

// One relaxation solve from u0 with damping c (<= 0: adaptive), capped at `budget` seconds
// via max_sweeps = budget / (time per sweep).
struct RelaxRun {
  double seconds = 0, cpu = 0, residual = 0;
  long sweeps = 0, cap = 0;
  bool converged = false;
  Eigen::VectorXd u;
};

RelaxRun run_relaxation(const Model& m, const Eigen::VectorXd& u0, double c, double budget,
                        double s_per_sweep, long min_sweeps) {
  RelaxationOptions ro;
  ro.tolerance = 1e-8;
  ro.damping = c;
  ro.max_sweeps = std::max<long>(min_sweeps, static_cast<long>(budget / s_per_sweep));
  RelaxRun r;
  r.u = u0;
  r.cap = ro.max_sweeps;
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  const SolveStats s = make_relaxation_solver(ro)->solve(m, r.u);
  r.seconds = since(t0);
  r.cpu = cpu_now() - c0;
  r.sweeps = s.iterations;
  r.residual = s.residual;
  r.converged = s.converged;
  return r;
}

std::string damping_name(double c) {
  char buf[64];
  if (c <= 0) return "adaptive";
  std::snprintf(buf, sizeof buf, "constant %g", c);
  return buf;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// The bench's own CHOLMOD factor of the stiffness K of the model's state (beams of intact
// bonds, walls penetrating at u, anchors; no contacts), assembled as in direct_solver.cpp.
// Used only to time one forward/back solve and one rank-3 downdate in isolation.
struct BenchFactor {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  std::vector<int> pinv;
  double analyse_s = 0, factor_s = 0, to_simplicial_s = 0;
  double nnz_L_super = 0, nnz_L = 0;
  bool was_super = false;

  BenchFactor() {
    cholmod_start(&c);
    c.final_ll = false;
    c.print = 0;
  }
  ~BenchFactor() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }

  void build(const Model& m, const Eigen::VectorXd& u) {
    using Trip = Eigen::Triplet<double>;
    std::vector<Trip> t;
    const auto& bonds = m.packing().bonds;
    for (int b = 0; b < m.bonds(); ++b) {
      if (m.state[b] != BondState::kIntact) continue;
      const Bond& bd = bonds[b];
      const int idx[6] = {3 * bd.i, 3 * bd.i + 1, 3 * bd.i + 2,
                          3 * bd.j, 3 * bd.j + 1, 3 * bd.j + 2};
      const auto k = beam_stiffness(m.nx(b), m.ny(b), m.section(b));
      for (int r = 0; r < 6; ++r)
        for (int q = 0; q < 6; ++q)
          if (idx[r] <= idx[q]) t.emplace_back(idx[r], idx[q], k[r * 6 + q]);
    }
    for (int w = 0; w < 4; ++w) {
      const auto e = Model::wall_normal(w);
      const int d = e[0] != 0 ? 0 : 1;
      for (std::size_t k = 0; k < m.wall_candidates(w).size(); ++k)
        if (m.walls.enabled && m.wall_penetration(w, static_cast<int>(k), u) > 0) {
          const int dof = 3 * m.wall_candidates(w)[k] + d;
          t.emplace_back(dof, dof, m.wall_stiffness());
        }
    }
    for (int d = 0; d < m.dofs(); ++d) t.emplace_back(d, d, m.anchor(d));
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> K(m.dofs(), m.dofs());
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
    cholmod_sparse* A =
        cholmod_allocate_sparse(K.rows(), K.cols(), K.nonZeros(), 1, 1, 1, CHOLMOD_REAL, &c);
    std::copy(K.outerIndexPtr(), K.outerIndexPtr() + K.cols() + 1, static_cast<int*>(A->p));
    std::copy(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros(), static_cast<int*>(A->i));
    std::copy(K.valuePtr(), K.valuePtr() + K.nonZeros(), static_cast<double*>(A->x));
    auto t0 = Clock::now();
    L = cholmod_analyze(A, &c);
    analyse_s = since(t0);
    t0 = Clock::now();
    cholmod_factorize(A, L, &c);
    factor_s = since(t0);
    cholmod_free_sparse(&A, &c);
    was_super = L->is_super;
    nnz_L_super = c.lnz;
    t0 = Clock::now();
    if (L->is_super || L->is_ll)
      cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, L, &c);
    to_simplicial_s = since(t0);
    const int* lp = static_cast<const int*>(L->p);
    const int* lnz = static_cast<const int*>(L->nz);
    (void)lp;
    double nz = 0;
    for (std::size_t j = 0; j < L->n; ++j) nz += lnz[j];
    nnz_L = nz;
    const int* perm = static_cast<const int*>(L->Perm);
    pinv.assign(m.dofs(), 0);
    for (int k = 0; k < m.dofs(); ++k) pinv[perm[k]] = k;
  }

  // Median time of `reps` solves L D L' x = b (with the fill-reducing permutation); the
  // median CPU time goes to *cpu.
  double time_solve(const Eigen::VectorXd& rhs, int reps, double* cpu = nullptr) {
    std::vector<double> ts, cs;
    for (int r = 0; r < reps; ++r) {
      cholmod_dense* B = cholmod_allocate_dense(L->n, 1, L->n, CHOLMOD_REAL, &c);
      std::copy(rhs.data(), rhs.data() + rhs.size(), static_cast<double*>(B->x));
      const auto t0 = Clock::now();
      const double c0 = cpu_now();
      cholmod_dense* X = cholmod_solve(CHOLMOD_A, L, B, &c);
      ts.push_back(since(t0));
      cs.push_back(cpu_now() - c0);
      cholmod_free_dense(&X, &c);
      cholmod_free_dense(&B, &c);
    }
    if (cpu) *cpu = median(cs);
    return median(ts);
  }

  // Time of a rank-3 downdate removing bond b's beam (the factor is modified).
  double time_downdate(const Model& m, int b) {
    const Bond& bd = m.packing().bonds[b];
    const int idx[6] = {3 * bd.i, 3 * bd.i + 1, 3 * bd.i + 2, 3 * bd.j, 3 * bd.j + 1, 3 * bd.j + 2};
    const auto w = beam_stiffness_factor(m.nx(b), m.ny(b), m.section(b));
    const auto t0 = Clock::now();
    cholmod_sparse* C = cholmod_allocate_sparse(L->n, 3, 18, 1, 1, 0, CHOLMOD_REAL, &c);
    int* cp = static_cast<int*>(C->p);
    int* ci = static_cast<int*>(C->i);
    double* cx = static_cast<double*>(C->x);
    int pos = 0;
    for (int col = 0; col < 3; ++col) {
      cp[col] = pos;
      std::vector<std::pair<int, double>> e;
      for (int r = 0; r < 6; ++r)
        if (w[col * 6 + r] != 0.0) e.emplace_back(pinv[idx[r]], w[col * 6 + r]);
      std::sort(e.begin(), e.end());
      for (auto& [row, v] : e) {
        ci[pos] = row;
        cx[pos] = v;
        ++pos;
      }
    }
    cp[3] = pos;
    cholmod_updown(false, C, L, &c);
    cholmod_free_sparse(&C, &c);
    return since(t0);
  }
};

struct Args {
  long size = 5000;
  int breaks = 20;
  double relax_budget = 240;        // s, for the from-scratch relaxation
  double relax_break_budget = 240;  // s, total for relaxation per break
  int relax_breaks = 20;
  double damping = 0;         // constant damping for the seed's scheme (0: from scan)
  std::vector<double> scan;   // --damping-scan values
  double scan_budget = 120;   // s, cap of each scan run
  bool tensile = false;       // break only bonds in tension at the first equilibrium
  bool relax = true;          // run the relaxation parts
  double wall_strain = 1e-4;  // walls displaced inward by wall_strain x side / 2
  std::string json;
};

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    auto next = [&]() -> const char* {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (s == "--size") {
      a.size = std::atol(next());
    } else if (s == "--breaks") {
      a.breaks = std::atoi(next());
    } else if (s == "--relax-budget") {
      a.relax_budget = std::atof(next());
    } else if (s == "--relax-break-budget") {
      a.relax_break_budget = std::atof(next());
    } else if (s == "--relax-breaks") {
      a.relax_breaks = std::atoi(next());
    } else if (s == "--damping") {
      a.damping = std::atof(next());
    } else if (s == "--damping-scan") {
      a.scan = parse_list(next());
    } else if (s == "--scan-budget") {
      a.scan_budget = std::atof(next());
    } else if (s == "--tensile") {
      a.tensile = true;
    } else if (s == "--wall-strain") {
      a.wall_strain = std::atof(next());
    } else if (s == "--no-relax") {
      a.relax = false;
    } else if (s == "--json") {
      a.json = next();
    } else if (s == "--quick") {
      a.size = 1500;
      a.breaks = 5;
      a.relax_budget = 20;
      a.relax_break_budget = 20;
      a.relax_breaks = 3;
      a.scan = {0.01, 0.05};
      a.scan_budget = 20;
    } else {
      std::fprintf(stderr,
                   "usage: bench_mechanics [--size N] [--breaks K] [--relax-budget S] "
                   "[--relax-break-budget S] [--relax-breaks K] [--damping C] "
                   "[--damping-scan C1,C2,...] [--scan-budget S] [--tensile] [--no-relax] "
                   "[--wall-strain X] [--json FILE] [--quick]\n");
      return 2;
    }
  }
  spdlog::set_level(spdlog::level::err);
  nlohmann::json out;

  // Genesis: square box sized for N discs, r in [0.4, 0.6] m.
  PackingParams pp;
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = 1;
  const double er2 = (pp.r_min * pp.r_min + pp.r_min * pp.r_max + pp.r_max * pp.r_max) / 3.0;
  const double side = std::sqrt(a.size * M_PI * er2 / (1 - pp.porosity_target));
  pp.box = Box{0, 0, side, side};
  auto t0 = Clock::now();
  const Packing p = generate_packing(pp);
  const double t_gen = since(t0);
  std::printf("size %ld: box %.2f m, %zu particles, %zu bonds, genesis %.2f s, VmHWM %ld MiB\n",
              a.size, side, p.size(), p.bonds.size(), t_gen, vm_hwm_kib() / 1024);
  out["target_size"] = a.size;
  out["tensile_breaks_only"] = a.tensile;
  out["box_m"] = side;
  out["particles"] = p.size();
  out["bonds"] = p.bonds.size();
  out["dofs"] = 3 * p.size();
  out["genesis_s"] = t_gen;
  out["vmhwm_after_genesis_MiB"] = vm_hwm_kib() / 1024.0;

  // Loaded state: walls displaced inward by wall_strain (1e-4) x side / 2, pressurised crack in the
  // centre.
  MechParams mp;
  mp.beam_E = 3e10;
  Model m(p, mp);
  Crack cr;
  cr.cx = side / 2;
  cr.cy = side / 2;
  cr.half_length = side / 10;
  cr.angle = 0.3;
  cr.pressure = 1e6;
  const auto cuts = cut_bonds(p, cr);
  open_crack(m, cuts);
  add_crack_pressure(m, cr, cuts, cr.pressure);
  const double d = a.wall_strain * side / 2;
  out["wall_strain"] = a.wall_strain;
  m.walls.displacement = {d, d, d, d};
  out["crack_cut_bonds"] = cuts.size();
  const std::vector<BondState> state0 = m.state;

  // (a) Direct from scratch.
  Eigen::VectorXd ud;
  auto direct = make_direct_solver();
  t0 = Clock::now();
  double c0 = cpu_now();
  const SolveStats sd = direct->solve(m, ud);
  const double t_direct = since(t0), c_direct = cpu_now() - c0;
  std::printf(
      "(a) direct from scratch: %.3f s (cpu %.3f s), residual %.2e, %ld passes, %ld updates%s\n",
      t_direct, c_direct, sd.residual, sd.iterations, sd.updates,
      sd.converged ? "" : " (NOT CONVERGED)");
  out["direct_converged"] = sd.converged;
  out["direct_s"] = t_direct;
  out["direct_cpu_s"] = c_direct;
  out["direct_residual"] = sd.residual;
  out["direct_passes"] = sd.iterations;
  out["direct_updates"] = sd.updates;
  out["vmhwm_after_direct_MiB"] = vm_hwm_kib() / 1024.0;  // before the bench's own factor

  // Pieces of the from-scratch solve, on the bench's own factor of the same K.
  {
    BenchFactor bf;
    const auto tb = Clock::now();
    c0 = cpu_now();
    bf.build(m, ud);
    const double t_build = since(tb), c_build = cpu_now() - c0;
    Eigen::VectorXd rhs = m.f_ext;
    double c_tri = 0;
    const double t_tri = bf.time_solve(rhs, 5, &c_tri);
    t0 = Clock::now();
    const double rr = relative_residual(m, ud);
    const double t_res = since(t0);
    (void)rr;
    std::printf(
        "    pieces: assemble+analyse+factor+to-simplicial %.3f s (cpu %.3f; analyse %.3f, "
        "factor %.3f [%s], to simplicial LDL' %.3f), nnz(L) %.3g (%.1f per dof); one "
        "forward/back solve %.4f s (cpu %.4f); residual %.4f s\n",
        t_build, c_build, bf.analyse_s, bf.factor_s, bf.was_super ? "supernodal" : "simplicial",
        bf.to_simplicial_s, bf.nnz_L, bf.nnz_L / m.dofs(), t_tri, c_tri, t_res);
    out["factor_build_s"] = t_build;
    out["factor_build_cpu_s"] = c_build;
    out["tri_solve_cpu_s"] = c_tri;
    out["analyse_s"] = bf.analyse_s;
    out["factor_s"] = bf.factor_s;
    out["factor_supernodal"] = bf.was_super;
    out["to_simplicial_s"] = bf.to_simplicial_s;
    out["nnz_L"] = bf.nnz_L;
    out["tri_solve_s"] = t_tri;
    out["residual_s"] = t_res;
  }

  // Relaxation from u = 0: time per sweep from a short run, then max_sweeps from the budget.
  // Variants: adaptive damping, and constant damping (scanned here or given by --damping).
  std::vector<double> dampings;  // the variants run below: adaptive (-1), then constant
  double s_per_sweep = 0;
  if (a.relax) {
    {
      RelaxationOptions probe;
      probe.tolerance = 1e-30;  // never converges: a pure timing run
      probe.max_sweeps = 200;
      Eigen::VectorXd ur = Eigen::VectorXd::Zero(m.dofs());
      t0 = Clock::now();
      make_relaxation_solver(probe)->solve(m, ur);
      s_per_sweep = since(t0) / probe.max_sweeps;
      out["relax_ms_per_sweep_probe"] = 1e3 * s_per_sweep;
    }
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.dofs());
    double best_c = a.damping;
    if (!a.scan.empty()) {
      nlohmann::json scan = nlohmann::json::array();
      double best_t = 1e300;
      for (double c : a.scan) {
        const RelaxRun r = run_relaxation(m, zero, c, a.scan_budget, s_per_sweep, 1000);
        std::printf(
            "(a) damping scan c = %g: %.2f s (cpu %.2f), %ld sweeps (cap %ld), residual %.2e%s\n",
            c, r.seconds, r.cpu, r.sweeps, r.cap, r.residual, r.converged ? "" : " (CAPPED)");
        std::fflush(stdout);
        scan.push_back({{"damping", c},
                        {"s", r.seconds},
                        {"cpu_s", r.cpu},
                        {"sweeps", r.sweeps},
                        {"cap", r.cap},
                        {"residual", r.residual},
                        {"converged", r.converged}});
        // Fastest converged run; if none converged, the lowest residual at the cap.
        const double key = r.converged ? r.seconds : 1e100 * (1 + r.residual);
        if (key < best_t) {
          best_t = key;
          best_c = c;
        }
      }
      out["damping_scan"] = scan;
      out["damping_scan_budget_s"] = a.scan_budget;
      std::printf("(a) damping scan: best constant c = %g\n", best_c);
    }
    dampings.push_back(-1);
    if (best_c > 0) dampings.push_back(best_c);
    out["constant_damping"] = best_c;
    nlohmann::json variants = nlohmann::json::array();
    for (double c : dampings) {
      const RelaxRun r = run_relaxation(m, zero, c, a.relax_budget, s_per_sweep, 1000);
      const double diff = (r.u - ud).norm() / ud.norm();
      std::printf(
          "(a) relaxation from 0, %s damping: %.2f s (cpu %.2f), %ld sweeps (%.3g ms/sweep, "
          "cap %ld), residual %.2e, %s; |u_r - u_d|/|u_d| = %.2e; ratio relaxation/direct "
          "%s%.1f (cpu %s%.1f)\n",
          damping_name(c).c_str(), r.seconds, r.cpu, r.sweeps,
          1e3 * r.seconds / std::max(1L, r.sweeps), r.cap, r.residual,
          r.converged ? "converged" : "CAPPED (not converged)", diff,
          r.converged ? "" : ">= ", r.seconds / t_direct,
          r.converged ? "" : ">= ", r.cpu / c_direct);
      std::fflush(stdout);
      variants.push_back({{"damping", c},
                          {"s", r.seconds},
                          {"cpu_s", r.cpu},
                          {"ratio_relax_over_direct_cpu", r.cpu / c_direct},
                          {"sweeps", r.sweeps},
                          {"cap", r.cap},
                          {"ms_per_sweep", 1e3 * r.seconds / std::max(1L, r.sweeps)},
                          {"residual", r.residual},
                          {"converged", r.converged},
                          {"diff_vs_direct", diff},
                          {"ratio_relax_over_direct", r.seconds / t_direct},
                          {"ratio_is_lower_bound", !r.converged}});
    }
    out["relax_from_scratch"] = variants;
    out["relax_budget_s"] = a.relax_budget;
  }

  // (b) Bonds to break: intact bonds nearest the two crack tips, alternating tips.
  std::vector<int> order;
  {
    const double tips[2][2] = {
        {cr.cx + cr.half_length * cr.tx(), cr.cy + cr.half_length * cr.ty()},
        {cr.cx - cr.half_length * cr.tx(), cr.cy - cr.half_length * cr.ty()}};
    std::vector<std::pair<double, int>> near[2];
    for (int b = 0; b < m.bonds(); ++b) {
      if (m.state[b] != BondState::kIntact) continue;
      if (a.tensile &&
          beam_deformation(m.nx(b), m.ny(b), m.section(b).length, m.bond_dofs(b, ud)).elongation <=
              0)
        continue;
      const Bond& bd = p.bonds[b];
      const double mx = 0.5 * (p.x[bd.i] + p.x[bd.j]), my = 0.5 * (p.y[bd.i] + p.y[bd.j]);
      for (int t = 0; t < 2; ++t)
        near[t].emplace_back(std::hypot(mx - tips[t][0], my - tips[t][1]), b);
    }
    for (auto& v : near) std::sort(v.begin(), v.end());
    if (near[0].size() < static_cast<std::size_t>(a.breaks)) {
      std::fprintf(stderr, "only %zu candidate bonds to break (--tensile: bonds in tension)\n",
                   near[0].size());
      return 1;
    }
    std::vector<char> used(m.bonds(), 0);
    std::size_t k[2] = {0, 0};
    while (static_cast<int>(order.size()) < a.breaks) {
      const int t = static_cast<int>(order.size() % 2);
      while (used[near[t][k[t]].second]) ++k[t];
      order.push_back(near[t][k[t]].second);
      used[order.back()] = 1;
    }
  }

  // Direct per break, plus references on the same state.
  std::vector<double> t_break, t_fresh, t_nochange, t_resid, t_tri, t_down;
  std::vector<double> c_break, c_fresh, c_nochange, c_tri;
  std::vector<long> passes, updates;
  std::vector<double> break_res;
  int not_converged = 0;
  std::vector<Eigen::VectorXd> u_after;  // direct equilibria (for relaxation warm starts)
  Eigen::VectorXd u = ud;
  const Eigen::VectorXd u_initial = ud;
  for (int k = 0; k < a.breaks; ++k) {
    const int b = order[k];
    m.state[b] = BondState::kBroken;
    m.contacts_enabled = true;
    t0 = Clock::now();
    c0 = cpu_now();
    const SolveStats s = direct->solve(m, u);
    t_break.push_back(since(t0));
    c_break.push_back(cpu_now() - c0);
    passes.push_back(s.iterations);
    updates.push_back(s.updates);
    break_res.push_back(s.residual);
    not_converged += !s.converged;
    u_after.push_back(u);
    // Same call with no change: one forward/back solve + switch scan + residual.
    Eigen::VectorXd u2 = u;
    t0 = Clock::now();
    c0 = cpu_now();
    direct->solve(m, u2);
    t_nochange.push_back(since(t0));
    c_nochange.push_back(cpu_now() - c0);
    t0 = Clock::now();
    relative_residual(m, u);
    t_resid.push_back(since(t0));
    // Fresh factorisation of the current state (a new solver, warm u irrelevant).
    if (k < 5 || k == a.breaks - 1) {
      Eigen::VectorXd u3 = u;
      auto fresh = make_direct_solver();
      t0 = Clock::now();
      c0 = cpu_now();
      fresh->solve(m, u3);
      t_fresh.push_back(since(t0));
      c_fresh.push_back(cpu_now() - c0);
    }
    std::printf(
        "(b) break %2d (bond %d): direct re-solve %.4f s (cpu %.4f; %ld passes, %ld updates, "
        "residual %.1e%s); no-change re-solve %.4f s; residual alone %.4f s\n",
        k + 1, b, t_break.back(), c_break.back(), s.iterations, s.updates, s.residual,
        s.converged ? "" : ", NOT CONVERGED", t_nochange.back(), t_resid.back());
  }
  // Bench-side factor: one forward/back solve and one rank-3 downdate, in isolation.
  {
    std::vector<BondState> st = m.state;
    m.state = state0;
    BenchFactor bf;
    bf.build(m, u_initial);
    // 3 x 5 solves spread over the measurement (before, between and after the downdates).
    double ct = 0;
    t_tri.push_back(bf.time_solve(m.f_ext, 5, &ct));
    c_tri.push_back(ct);
    for (int k = 0; k < std::min(a.breaks, 10); ++k) {
      t_down.push_back(bf.time_downdate(m, order[k]));
      if (k == 4) {
        t_tri.push_back(bf.time_solve(m.f_ext, 5, &ct));
        c_tri.push_back(ct);
      }
    }
    t_tri.push_back(bf.time_solve(m.f_ext, 5, &ct));
    c_tri.push_back(ct);
    m.state = st;
  }
  const double tb = median(t_break), tf = median(t_fresh), tn = median(t_nochange),
               tr = median(t_resid), tt = median(t_tri), tdn = median(t_down);
  const double cb = median(c_break), cf = median(c_fresh), cn = median(c_nochange),
               ct = median(c_tri);
  std::printf(
      "(b) direct per break: median %.4f s (mean %.4f; passes median %.0f); fresh factor "
      "median %.3f s (%.0fx slower); no-change re-solve %.4f s; residual %.4f s; one "
      "forward/back solve (bench factor) %.4f s; rank-3 downdate %.5f s; per-break / "
      "forward-back = %.1f, per-break / no-change = %.2f\n",
      tb, mean(t_break), median(std::vector<double>(passes.begin(), passes.end())), tf, tf / tb, tn,
      tr, tt, tdn, tb / tt, tb / tn);
  std::printf(
      "(b) direct per break, cpu: median %.4f s; fresh factor %.3f s (%.0fx); no-change "
      "re-solve %.4f s; one forward/back solve %.4f s; per-break / forward-back = %.2f\n",
      cb, cf, cf / cb, cn, ct, cb / ct);
  out["break_bonds"] = order;
  out["break_direct_s"] = t_break;
  out["break_passes"] = passes;
  out["break_updates"] = updates;
  out["break_residual"] = break_res;
  out["break_not_converged"] = not_converged;
  out["break_nochange_s"] = t_nochange;
  out["break_residual_s"] = t_resid;
  out["break_fresh_s"] = t_fresh;
  out["break_tri_solve_s"] = t_tri;
  out["break_downdate_s"] = t_down;
  out["break_direct_median_s"] = tb;
  out["break_direct_cpu_s"] = c_break;
  out["break_nochange_cpu_s"] = c_nochange;
  out["break_fresh_cpu_s"] = c_fresh;
  out["break_tri_solve_cpu_s"] = c_tri;
  out["break_direct_median_cpu_s"] = cb;
  out["break_fresh_median_cpu_s"] = cf;
  out["break_nochange_median_cpu_s"] = cn;
  out["tri_solve_median_cpu_s"] = ct;
  out["per_break_over_tri_solve"] = tb / tt;
  out["per_break_over_tri_solve_cpu"] = cb / ct;
  out["break_fresh_median_s"] = tf;
  out["break_nochange_median_s"] = tn;
  out["break_residual_median_s"] = tr;
  out["tri_solve_median_s"] = tt;
  out["downdate_median_s"] = tdn;
  out["vmhwm_after_breaks_MiB"] = vm_hwm_kib() / 1024.0;

  // Relaxation per break, warm-started from the previous (direct) equilibrium, per variant.
  if (a.relax) {
    nlohmann::json per = nlohmann::json::array();
    for (double c : dampings) {
      m.state = state0;
      m.contacts_enabled = false;
      std::vector<double> tr_break, cr_break;
      std::vector<long> sweeps;
      std::vector<char> conv;
      const auto tstart = Clock::now();
      for (int k = 0; k < std::min(a.breaks, a.relax_breaks); ++k) {
        const double left = a.relax_break_budget - since(tstart);
        if (left <= 0) break;
        m.state[order[k]] = BondState::kBroken;
        m.contacts_enabled = true;
        // Cap this solve by the remaining budget of this variant.
        const RelaxRun r =
            run_relaxation(m, k == 0 ? u_initial : u_after[k - 1], c, left, s_per_sweep, 100);
        tr_break.push_back(r.seconds);
        cr_break.push_back(r.cpu);
        sweeps.push_back(r.sweeps);
        conv.push_back(r.converged);
        std::printf(
            "(b) relaxation (%s) break %2d: %.3f s (cpu %.3f), %ld sweeps, residual %.1e%s\n",
            damping_name(c).c_str(), k + 1, r.seconds, r.cpu, r.sweeps, r.residual,
            r.converged ? "" : " (CAPPED)");
        std::fflush(stdout);
        if (!r.converged) break;
      }
      const double trm = median(tr_break), crm = median(cr_break);
      const bool all_conv = std::all_of(conv.begin(), conv.end(), [](char x) { return x != 0; });
      per.push_back({{"damping", c},
                     {"s", tr_break},
                     {"sweeps", sweeps},
                     {"converged", conv},
                     {"median_s", trm},
                     {"cpu_s", cr_break},
                     {"median_cpu_s", crm},
                     {"ratio_over_direct_break_cpu", crm / cb},
                     {"median_sweeps", median(std::vector<double>(sweeps.begin(), sweeps.end()))},
                     {"all_converged", all_conv},
                     {"ratio_over_direct_break", trm / tb}});
      std::printf(
          "(b) relaxation (%s) per break: median %.3f s (cpu %.3f) over %zu breaks%s (%s%.0fx "
          "direct; cpu %s%.0fx)\n",
          damping_name(c).c_str(), trm, crm, tr_break.size(), all_conv ? "" : ", last CAPPED",
          all_conv ? "" : ">= ", trm / tb, all_conv ? "" : ">= ", crm / cb);
    }
    out["break_relax"] = per;
    out["relax_break_budget_s"] = a.relax_break_budget;
  }
  out["vmhwm_end_MiB"] = vm_hwm_kib() / 1024.0;
  std::printf(
      "(c) VmHWM: after genesis %.0f MiB, after direct solve %.0f MiB, after "
      "breaks %.0f MiB, end %.0f MiB\n",
      out["vmhwm_after_genesis_MiB"].get<double>(), out["vmhwm_after_direct_MiB"].get<double>(),
      out["vmhwm_after_breaks_MiB"].get<double>(), out["vmhwm_end_MiB"].get<double>());
  if (!a.json.empty()) std::ofstream(a.json) << out.dump(1) << "\n";
  return 0;
}
