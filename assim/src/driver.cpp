#include "assim/driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "assim/forward.hpp"
#include "assim/opm_case.hpp"
#include "common/fs.hpp"
#include "common/h5.hpp"
#include "common/process.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"

namespace fs = std::filesystem;

namespace assim {

double normalized_rms(const Eigen::MatrixXd& sim, const Eigen::MatrixXd& obs,
                      const Eigen::VectorXd& sd) {
  const Eigen::MatrixXd e = (sim - obs).array().rowwise() / sd.transpose().array();
  return std::sqrt(e.squaredNorm() / static_cast<double>(e.size()));
}

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> flat(const Mat& m) {  // column-major: a cells x N matrix is N rows x cells
  return {m.data(), m.data() + m.size()};
}
std::vector<double> flat_rows(const Mat& m) {  // row-major of m as stored rows x cols
  RowMat r = m;
  return {r.data(), r.data() + r.size()};
}
Mat unflat(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols) {
  if (static_cast<Eigen::Index>(v.size()) != rows * cols)
    throw common::RunError("checkpoint: dataset of unexpected size");
  return Eigen::Map<const Mat>(v.data(), rows, cols);
}
Mat unflat_rows(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols) {
  if (static_cast<Eigen::Index>(v.size()) != rows * cols)
    throw common::RunError("checkpoint: dataset of unexpected size");
  return Eigen::Map<const RowMat>(v.data(), rows, cols);
}

struct Ensemble {
  Mat ln_k, pressure;      // cells x N
  std::vector<int> alive;  // 1 / 0 per member
};

struct Failure {
  std::string hypothesis;
  int member = 0, cycle = 0, exit_code = 0;
  std::string stage, log, message;
};

nlohmann::json to_json(const Failure& f) {
  return {{"hypothesis", f.hypothesis}, {"member", f.member},       {"cycle", f.cycle},
          {"stage", f.stage},           {"exit_code", f.exit_code}, {"log", f.log},
          {"message", f.message}};
}

struct TruthData {
  Vec ln_k;
  Observations obs;  // noisy
  Mat clean;         // noise-free data
};

// Synthetic truth (seed 7.4.1.2): a field from the prior's variogram, the fractures, its own
// initial pressure; measurements = its data + N(0, R).
TruthData make_truth(const Case& c, const std::string& workdir) {
  TruthData t;
  GaussianField f(c.nx, c.ny, c.dx, c.dy, c.ln_k_sd, c.range);
  Rng rng({static_cast<std::uint64_t>(c.truth.seed), static_cast<std::uint64_t>(Stream::kTruth)});
  t.ln_k = f.sample(rng, 1).col(0).array() + c.ln_k_mean;
  for (int cell : c.truth.open) t.ln_k(cell) = c.truth.open_ln_k;
  for (int cell : c.truth.sealed) t.ln_k(cell) = c.truth.sealed_ln_k;
  MemberInput in;
  in.cycles = c.cycles + c.forecast_cycles;
  in.ln_k = t.ln_k;
  in.pressure = Vec::Constant(c.cells(), c.truth.initial_pressure);
  t.clean = forward_run(c, in, workdir).data;
  Rng noise({static_cast<std::uint64_t>(c.truth.seed),
             static_cast<std::uint64_t>(Stream::kObservationNoise)});
  const Vec sd = c.data_variances().cwiseSqrt();
  t.obs.data = t.clean + (noise.normal_matrix(c.data(), in.cycles).array().colwise() * sd.array())
                             .matrix()
                             .transpose();
  for (int k = 0; k < in.cycles; ++k) t.obs.time.push_back((k + 1) * c.interval);
  return t;
}

class Driver {
 public:
  Driver(Case c, std::string dir, std::string exe)
      : c_(std::move(c)), dir_(std::move(dir)), exe_(std::move(exe)) {
    ck_ = dir_ + "/checkpoint";
  }

  void start(const Observations& obs, const TruthData* truth) {
    fs::create_directories(ck_ + "/cycles");
    common::write_file_atomic(ck_ + "/case.yaml", c_.text);
    nlohmann::json meta = {{"case_file", fs::absolute(c_.file).string()},
                           {"case_dir", fs::absolute(c_.dir).string()},
                           {"version", common::version()},
                           {"seed", c_.seed}};
    common::write_json_atomic(ck_ + "/meta.json", meta);
    write_observations_csv(c_, obs, ck_ + "/observations.csv");
    if (truth) {
      common::H5Writer w(ck_ + "/truth.h5.tmp");
      w.write("/ln_k", flat(truth->ln_k));
      w.write("/data", flat_rows(truth->clean), c_.data());
      w.close();
      fs::rename(ck_ + "/truth.h5.tmp", ck_ + "/truth.h5");
    }
    obs_ = obs;
    // Prior: the same ensemble for every hypothesis (common random numbers).
    GaussianField prior(c_.nx, c_.ny, c_.dx, c_.dy, c_.ln_k_sd, c_.range);
    Rng rng({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPrior)});
    Ensemble e;
    e.ln_k = prior.sample(rng, c_.members).array() + c_.ln_k_mean;
    e.pressure = Mat::Constant(c_.cells(), c_.members, c_.initial_pressure);
    if (esmda() && c_.esmda_p0_sd > 0) {  // the initial pressure as an ES-MDA parameter
      Rng prng(
          {static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPrior), 2});
      const Mat z = prng.normal_matrix(1, c_.members);
      for (int j = 0; j < c_.members; ++j)
        e.pressure.col(j).setConstant(c_.initial_pressure + c_.esmda_p0_sd * z(0, j));
    }
    e.alive.assign(c_.members, 1);
    ens_.assign(c_.hypotheses.size(), e);
    next_cycle_ = 0;
    save_state();
  }

  void load() {
    obs_ = read_observations_csv(c_, ck_ + "/observations.csv");
    common::H5Reader r(ck_ + "/state.h5");
    next_cycle_ = static_cast<int>(r.read_int_attribute("/", "next_cycle"));
    ens_.clear();
    for (const auto& h : c_.hypotheses) {
      Ensemble e;
      const std::string g = "/" + h.name;
      e.ln_k = unflat(r.read_double(g + "/ln_k"), c_.cells(), c_.members);
      e.pressure = unflat(r.read_double(g + "/pressure"), c_.cells(), c_.members);
      for (auto a : r.read_int(g + "/alive")) e.alive.push_back(static_cast<int>(a));
      ens_.push_back(e);
    }
    const auto j = nlohmann::json::parse(common::read_file(ck_ + "/failed.json"));
    for (const auto& f : j)
      failures_.push_back(Failure{f["hypothesis"], f["member"], f["cycle"], f["exit_code"],
                                  f["stage"], f["log"], f["message"]});
  }

  nlohmann::json run() {
    const auto t0 = std::chrono::steady_clock::now();
    const Vec r = c_.data_variances();
    const int records = esmda() ? static_cast<int>(c_.esmda_alphas.size()) : c_.cycles;
    for (int k = next_cycle_; k < records; ++k) {
      if (esmda())
        esmda_iteration(k, r);
      else
        cycle(k, r);
      next_cycle_ = k + 1;
      save_state();
    }
    return finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

 private:
  std::string member_dir(std::size_t h, int j) const {
    return fmt::format("{}/members/{}/{}", dir_, c_.hypotheses[h].name, j);
  }

  bool fails(int j, int k) const {
    return k >= c_.fail_from_cycle &&
           std::find(c_.fail_members.begin(), c_.fail_members.end(), j) != c_.fail_members.end();
  }

  // Runs every alive member of every hypothesis over `cycles` cycles from cycle k.
  // Returns outputs (empty data for failures) and marks the failed members dead.
  std::vector<std::vector<MemberOutput>> forward(int k, int cycles, const std::string& stage) {
    struct Ref {
      std::size_t h;
      int j;
    };
    std::vector<Ref> refs;
    std::vector<MemberInput> inputs;
    for (std::size_t h = 0; h < ens_.size(); ++h)
      for (int j = 0; j < c_.members; ++j) {
        if (!ens_[h].alive[j]) continue;
        MemberInput in;
        in.t0 = k * c_.interval;
        in.cycles = cycles;
        in.ln_k = ens_[h].ln_k.col(j);
        in.pressure = ens_[h].pressure.col(j);
        in.fail = fails(j, k);
        in.delay_s = c_.member_delay_s;
        refs.push_back({h, j});
        inputs.push_back(in);
      }
    std::vector<std::vector<MemberOutput>> out(ens_.size(), std::vector<MemberOutput>(c_.members));
    std::vector<JobOutcome> outcomes(refs.size());
    if (c_.inline_runs) {
      for (std::size_t i = 0; i < refs.size(); ++i) {
        outcomes[i].name = fmt::format("{}-{}", c_.hypotheses[refs[i].h].name, refs[i].j);
        outcomes[i].attempts = 1;
        try {
          out[refs[i].h][refs[i].j] =
              forward_run(c_, inputs[i], fs::absolute(member_dir(refs[i].h, refs[i].j)).string());
          outcomes[i].ok = true;
          outcomes[i].exit_code = 0;
        } catch (const std::exception& e) {
          outcomes[i].exit_code = 1;
          outcomes[i].message = e.what();
        }
      }
    } else {
      std::vector<Job> jobs;
      const std::string case_yaml = fs::absolute(ck_ + "/case.yaml").string();
      for (std::size_t i = 0; i < refs.size(); ++i) {
        const std::string md = fs::absolute(member_dir(refs[i].h, refs[i].j)).string();
        write_member_input(md, case_yaml, inputs[i]);
        Job job;
        job.name = fmt::format("{}-{}", c_.hypotheses[refs[i].h].name, refs[i].j);
        job.argv = {exe_, "member", md};
        job.workdir = md;
        job.log = md + "/member.log";
        jobs.push_back(job);
      }
      if (!queue_) queue_ = make_queue(c_.queue);
      outcomes = queue_->run(jobs);
      for (std::size_t i = 0; i < refs.size(); ++i) {
        if (!outcomes[i].ok) continue;
        try {
          out[refs[i].h][refs[i].j] =
              read_member_output(member_dir(refs[i].h, refs[i].j), c_, cycles);
        } catch (const std::exception& e) {
          outcomes[i].ok = false;
          outcomes[i].message = e.what();
        }
      }
    }
    for (std::size_t i = 0; i < refs.size(); ++i) {
      if (outcomes[i].ok) continue;
      Ensemble& e = ens_[refs[i].h];
      e.alive[refs[i].j] = 0;
      Failure f{c_.hypotheses[refs[i].h].name,
                refs[i].j,
                k,
                outcomes[i].exit_code,
                stage,
                outcomes[i].log,
                outcomes[i].message};
      spdlog::warn("member {} of hypothesis {} failed in cycle {} ({}); left out: {}", f.member,
                   f.hypothesis, k, stage, f.message);
      failures_.push_back(f);
    }
    for (std::size_t h = 0; h < ens_.size(); ++h) {
      const int alive = static_cast<int>(std::count(ens_[h].alive.begin(), ens_[h].alive.end(), 1));
      if (alive < std::max(2.0, std::ceil(c_.min_member_fraction * c_.members)))
        throw common::RunError(
            fmt::format("hypothesis {}: only {} of {} members remain after cycle {} (ensemble."
                        "min_member_fraction = {}); member logs under {}/members/",
                        c_.hypotheses[h].name, alive, c_.members, k, c_.min_member_fraction, dir_));
    }
    return out;
  }

  void cycle(int k, const Vec& r) {
    const auto outs = forward(k, 1, "assimilation");
    const int n = c_.cells(), nd = c_.data(), N = c_.members;
    Rng me_rng({static_cast<std::uint64_t>(c_.seed),
                static_cast<std::uint64_t>(Stream::kModelError), static_cast<std::uint64_t>(k)});
    Rng pe_rng({static_cast<std::uint64_t>(c_.seed),
                static_cast<std::uint64_t>(Stream::kPerturbation), static_cast<std::uint64_t>(k)});
    if (!me_field_)
      me_field_ =
          std::make_unique<GaussianField>(c_.nx, c_.ny, c_.dx, c_.dy, c_.me_ln_k_sd, c_.me_range);
    // One draw for all N members whatever failed, shared by the hypotheses.
    const Mat z_m = me_field_->sample(me_rng, N);
    const Mat z_s = c_.me_pressure_sd * me_rng.normal_matrix(n, N);
    const Mat z_d = (c_.me_data_factor * r).cwiseSqrt().asDiagonal() * me_rng.normal_matrix(nd, N);
    const Mat z_f = me_rng.normal_matrix(n, N);  // fracture cells, variance mode
    const Vec d_obs = obs_.data.row(k).transpose();
    const Mat D_all = perturb_observations(d_obs, r, N, 1.0, pe_rng);
    common::H5Writer w(ck_ + fmt::format("/cycles/{}.h5.tmp", k));
    w.attribute("/", "time", (k + 1) * c_.interval);
    w.write("/observed", flat(d_obs));
    const bool full = k % c_.ensemble_every == 0 || k == c_.cycles - 1;
    for (std::size_t h = 0; h < ens_.size(); ++h) {
      Ensemble& e = ens_[h];
      std::vector<int> cols;
      for (int j = 0; j < N; ++j)
        if (e.alive[j]) cols.push_back(j);
      const int Na = static_cast<int>(cols.size());
      CovarianceMethod cm{c_.cm_mode, c_.c1, c_.tau1, c_.c2, c_.tau2, c_.hypotheses[h].cells};
      const Vec trend = cm.trend(k, n);  // seed eq. 7.13
      const Vec extra = cm.extra_sd(k, n);
      Mat X(n + n + nd, Na), D(nd, Na);
      for (int a = 0; a < Na; ++a) {
        const int j = cols[a];
        // seed eq. 7.4: forecast plus model error w_j ~ (trend, Psi)
        X.col(a).head(n) = e.ln_k.col(j) + z_m.col(j) + trend + extra.cwiseProduct(z_f.col(j));
        X.col(a).segment(n, n) = outs[h][j].pressure + z_s.col(j);
        X.col(a).tail(nd) = outs[h][j].data.row(0).transpose() + z_d.col(j);
        D.col(a) = D_all.col(j);
      }
      Mat Xf = X;
      const AnalysisReport rep = enkf_analysis(X, D, r, c_.analysis);
      Mat prior = Mat::Constant(n, N, NAN), post = Mat::Constant(n, N, NAN);
      Mat pred = Mat::Constant(nd, N, NAN), upd = Mat::Constant(nd, N, NAN);
      for (int a = 0; a < Na; ++a) {
        const int j = cols[a];
        prior.col(j) = Xf.col(a).head(n);
        post.col(j) = X.col(a).head(n);
        pred.col(j) = Xf.col(a).tail(nd);
        upd.col(j) = X.col(a).tail(nd);
        e.ln_k.col(j) = X.col(a).head(n);
        e.pressure.col(j) = X.col(a).segment(n, n);
      }
      const std::string g = "/" + c_.hypotheses[h].name;
      auto sd = [](const Mat& Y) {
        return Vec(((Y.colwise() - Y.rowwise().mean()).rowwise().squaredNorm() /
                    std::max<double>(Y.cols() - 1, 1))
                       .cwiseSqrt());
      };
      const Mat pf = Xf.topRows(n), pa = X.topRows(n);
      w.write(g + "/prior_mean", flat(Vec(pf.rowwise().mean())));
      w.write(g + "/prior_sd", flat(sd(pf)));
      w.write(g + "/posterior_mean", flat(Vec(pa.rowwise().mean())));
      w.write(g + "/posterior_sd", flat(sd(pa)));
      w.write(g + "/predicted", flat(pred), nd);
      w.write(g + "/updated_data", flat(upd), nd);
      w.write(g + "/alive", std::vector<std::int32_t>(e.alive.begin(), e.alive.end()));
      if (full) {
        w.write(g + "/prior", flat(prior), n);
        w.write(g + "/posterior", flat(post), n);
      }
      w.attribute(g, "solve", rep.solve);
      w.attribute(g, "rank", static_cast<std::int64_t>(rep.rank));
      w.attribute(g, "update_seconds", rep.seconds);
      const double drms = normalized_rms(Mat(pred.rowwise().mean().transpose()),
                                         Mat(d_obs.transpose()), r.cwiseSqrt());
      spdlog::info(
          "cycle {}/{} {}: {} members, data misfit {:.3g} sd, update {:.2g} s ({} rank "
          "{})",
          k + 1, c_.cycles, c_.hypotheses[h].name, Na, drms, rep.seconds, rep.solve, rep.rank);
      (void)Na;
    }
    w.close();
    fs::rename(ck_ + fmt::format("/cycles/{}.h5.tmp", k), ck_ + fmt::format("/cycles/{}.h5", k));
  }

  bool esmda() const { return c_.method == "esmda"; }

  // ES-MDA (Emerick & Reynolds 2013), iteration i: every member re-runs from t = 0 (the
  // initial pressure) over all assimilation cycles; the parameters are updated with all
  // K x nd data at once, the observation errors inflated by alpha_i (sum 1/alpha = 1).
  // No model error (a smoother has no forecast step to add it to). The hypotheses enter
  // through the prior: their open / sealed cells get the total shift the sequential
  // trend of eq. 7.13 would apply over the cycles, sum_t +c1 e^{-t/tau1} / -c2 e^{-t/tau2}.
  void esmda_iteration(int i, const Vec& r) {
    const int n = c_.cells(), nd = c_.data(), N = c_.members, K = c_.cycles, W = K * nd;
    const int P = c_.esmda_p0_sd > 0 ? 1 : 0;  // the initial pressure row, when estimated
    const int I = static_cast<int>(c_.esmda_alphas.size());
    const double alpha = c_.esmda_alphas[i];
    if (i == 0)
      for (std::size_t h = 0; h < ens_.size(); ++h) {
        CovarianceMethod cm{c_.cm_mode, c_.c1, c_.tau1, c_.c2, c_.tau2, c_.hypotheses[h].cells};
        Vec shift = Vec::Zero(n);
        for (int t = 0; t < K; ++t) shift += cm.trend(t, n);
        ens_[h].ln_k.colwise() += shift;
      }
    const auto outs = forward(0, K, fmt::format("esmda-{}", i + 1));
    Rng pe_rng({static_cast<std::uint64_t>(c_.seed),
                static_cast<std::uint64_t>(Stream::kPerturbation),
                static_cast<std::uint64_t>(1000000 + i)});
    Vec r_all(W), d_obs(W);
    for (int k = 0; k < K; ++k) {
      r_all.segment(k * nd, nd) = r;
      d_obs.segment(k * nd, nd) = obs_.data.row(k).transpose();
    }
    const Mat D_all = perturb_observations(d_obs, r_all, N, alpha, pe_rng);
    common::H5Writer w(ck_ + fmt::format("/cycles/{}.h5.tmp", i));
    w.attribute("/", "time", K * c_.interval);
    w.attribute("/", "alpha", alpha);
    w.write("/observed", flat(d_obs));
    const bool full = i % c_.ensemble_every == 0 || i == I - 1;
    for (std::size_t h = 0; h < ens_.size(); ++h) {
      Ensemble& e = ens_[h];
      std::vector<int> cols;
      for (int j = 0; j < N; ++j)
        if (e.alive[j]) cols.push_back(j);
      const int Na = static_cast<int>(cols.size());
      Mat X(n + P + W, Na), D(W, Na);
      for (int a = 0; a < Na; ++a) {
        const int j = cols[a];
        X.col(a).head(n) = e.ln_k.col(j);
        if (P) X(n, a) = e.pressure(0, j);
        for (int k = 0; k < K; ++k)
          X.col(a).segment(n + P + k * nd, nd) = outs[h][j].data.row(k).transpose();
        D.col(a) = D_all.col(j);
      }
      const Mat Xf = X;
      AnalysisOptions opt = c_.analysis;
      opt.alpha = alpha;
      const AnalysisReport rep = enkf_analysis(X, D, r_all, opt);
      Mat prior = Mat::Constant(n, N, NAN), post = Mat::Constant(n, N, NAN);
      Mat pred = Mat::Constant(W, N, NAN), upd = Mat::Constant(W, N, NAN);
      for (int a = 0; a < Na; ++a) {
        const int j = cols[a];
        prior.col(j) = Xf.col(a).head(n);
        post.col(j) = X.col(a).head(n);
        pred.col(j) = Xf.col(a).tail(W);
        upd.col(j) = X.col(a).tail(W);
        e.ln_k.col(j) = X.col(a).head(n);
        if (P) e.pressure.col(j).setConstant(X(n, a));
      }
      const std::string g = "/" + c_.hypotheses[h].name;
      auto sd = [](const Mat& Y) {
        return Vec(((Y.colwise() - Y.rowwise().mean()).rowwise().squaredNorm() /
                    std::max<double>(Y.cols() - 1, 1))
                       .cwiseSqrt());
      };
      const Mat pf = Xf.topRows(n), pa = X.topRows(n);
      w.write(g + "/prior_mean", flat(Vec(pf.rowwise().mean())));
      w.write(g + "/prior_sd", flat(sd(pf)));
      w.write(g + "/posterior_mean", flat(Vec(pa.rowwise().mean())));
      w.write(g + "/posterior_sd", flat(sd(pa)));
      if (P) {
        w.write(g + "/initial_pressure_prior", flat(Vec(Xf.row(n).transpose())));
        w.write(g + "/initial_pressure_posterior", flat(Vec(X.row(n).transpose())));
      }
      w.write(g + "/predicted", flat(pred), W);
      w.write(g + "/updated_data", flat(upd), W);
      w.write(g + "/alive", std::vector<std::int32_t>(e.alive.begin(), e.alive.end()));
      if (full) {
        w.write(g + "/prior", flat(prior), n);
        w.write(g + "/posterior", flat(post), n);
      }
      w.attribute(g, "solve", rep.solve);
      w.attribute(g, "rank", static_cast<std::int64_t>(rep.rank));
      w.attribute(g, "update_seconds", rep.seconds);
      const Vec pm = Xf.bottomRows(W).rowwise().mean();
      const double drms = std::sqrt(((pm - d_obs).array().square() / r_all.array()).mean());
      spdlog::info(
          "ES-MDA iteration {}/{} (alpha {:.3g}) {}: {} members, data misfit {:.3g} sd, update "
          "{:.2g} s ({} rank {})",
          i + 1, I, alpha, c_.hypotheses[h].name, Na, drms, rep.seconds, rep.solve, rep.rank);
    }
    w.close();
    fs::rename(ck_ + fmt::format("/cycles/{}.h5.tmp", i), ck_ + fmt::format("/cycles/{}.h5", i));
  }

  void save_state() {
    {
      common::H5Writer w(ck_ + "/state.h5.tmp");
      w.attribute("/", "next_cycle", static_cast<std::int64_t>(next_cycle_));
      for (std::size_t h = 0; h < ens_.size(); ++h) {
        const std::string g = "/" + c_.hypotheses[h].name;
        w.write(g + "/ln_k", flat(ens_[h].ln_k), c_.cells());
        w.write(g + "/pressure", flat(ens_[h].pressure), c_.cells());
        w.write(g + "/alive",
                std::vector<std::int32_t>(ens_[h].alive.begin(), ens_[h].alive.end()));
      }
      w.close();
    }
    nlohmann::json f = nlohmann::json::array();
    for (const auto& x : failures_) f.push_back(to_json(x));
    // failed.json first: a kill between the two files leaves a state that re-runs the cycle
    // and records its failures again (they are then de-duplicated in the summary).
    common::write_json_atomic(ck_ + "/failed.json", f);
    fs::rename(ck_ + "/state.h5.tmp", ck_ + "/state.h5");
  }

  // Runs the model with one parameter field from t = 0 and the biased initial pressure over
  // every time with observations (seed 7.4.1.3 method 1).
  Mat rerun(const Vec& ln_k, int cycles, const std::string& name, double p0) const {
    MemberInput in;
    in.cycles = cycles;
    in.ln_k = ln_k;
    in.pressure = Vec::Constant(c_.cells(), p0);
    return forward_run(c_, in, fs::absolute(dir_ + "/runs/rerun-" + name).string()).data;
  }

  nlohmann::json finish(double seconds) {
    const int n = c_.cells(), nd = c_.data(), N = c_.members, K = c_.cycles;
    const Vec r = c_.data_variances(), sd = r.cwiseSqrt();
    const int T = std::min<int>(static_cast<int>(obs_.time.size()), K + c_.forecast_cycles);
    const int F = std::min(c_.forecast_cycles, T - K);
    // Forecast from the updated states (criterion 2 needs its first step).
    std::vector<std::vector<MemberOutput>> fc;
    if (F > 0) {
      if (esmda()) {  // from t = 0 over the assimilation and forecast cycles; keep the forecast
        fc = forward(0, K + F, "forecast");
        for (auto& hv : fc)
          for (auto& m : hv)
            if (m.data.rows() == K + F) m.data = Mat(m.data.bottomRows(F));
      } else {
        fc = forward(K, F, "forecast");
      }
    }
    // Records: one per assimilation cycle (enkf) or per ES-MDA iteration (each with the data
    // of every cycle).
    const int R = esmda() ? static_cast<int>(c_.esmda_alphas.size()) : K;
    const int W = esmda() ? K * nd : nd;
    const bool synthetic = fs::exists(ck_ + "/truth.h5");
    Vec truth_ln_k;
    Mat truth_data;
    if (synthetic) {
      common::H5Reader tr(ck_ + "/truth.h5");
      truth_ln_k = unflat(tr.read_double("/ln_k"), n, 1).col(0);
      truth_data = unflat_rows(tr.read_double("/data"), K + c_.forecast_cycles, nd);
    }
    const Mat obs_T = obs_.data.topRows(T);
    // Prior ensemble mean (cycle 0 prior without model error = the initial ensemble); read
    // it back from the first cycle file's prior mean minus nothing: recompute instead.
    GaussianField prior(c_.nx, c_.ny, c_.dx, c_.dy, c_.ln_k_sd, c_.range);
    Rng rng({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPrior)});
    const Vec prior_mean = (prior.sample(rng, N).array() + c_.ln_k_mean).matrix().rowwise().mean();
    const Mat rerun_prior = rerun(prior_mean, T, "prior", c_.initial_pressure);
    const double data_rms_initial = normalized_rms(rerun_prior, obs_T, sd);

    common::OutputDir out(dir_);
    common::H5Writer w(out.path("assim.h5"));
    w.attribute("/", "units", "SI; parameters are ln(k / 1 mD)");
    w.attribute("/", "scene", c_.text);
    w.attribute("/", "version", common::version());
    w.attribute("/", "seed", static_cast<std::int64_t>(c_.seed));
    w.attribute("/", "method", c_.method);  // esmda: /cycles/<i> are assimilations
    w.attribute("/", "forward", c_.forward);
    w.write("/observations/time", obs_.time);
    w.write("/observations/data", flat_rows(obs_.data), nd);
    w.write("/observations/sd", flat(sd));
    std::vector<std::string> names;
    for (const auto& ws : c_.wells) names.push_back(ws.name);
    w.attribute("/observations", "wells", fmt::format("{}", fmt::join(names, ",")));
    w.write("/prior_mean", flat(prior_mean));
    w.write("/rerun_prior", flat_rows(rerun_prior), nd);
    if (synthetic) {
      w.write("/truth/ln_k", flat(truth_ln_k));
      w.write("/truth/data", flat_rows(truth_data), nd);
      w.write("/truth/open_cells",
              std::vector<std::int32_t>(c_.truth.open.begin(), c_.truth.open.end()));
      w.write("/truth/sealed_cells",
              std::vector<std::int32_t>(c_.truth.sealed.begin(), c_.truth.sealed.end()));
    }
    // Per-cycle records from the checkpoint: what an interrupted and resumed run writes is
    // exactly what an uninterrupted one does.
    std::vector<Mat> post_mean(ens_.size(), Mat(R, n)), post_sd(ens_.size(), Mat(R, n)),
        prior_mean_c(ens_.size(), Mat(R, n)), pred_mean(ens_.size(), Mat(R, W)),
        upd_mean(ens_.size(), Mat(R, W));
    std::vector<Vec> last_upd(ens_.size());
    for (int k = 0; k < R; ++k) {
      common::H5Reader cr(ck_ + fmt::format("/cycles/{}.h5", k));
      const std::string top = fmt::format("/cycles/{}", k);
      w.write(top + "/time", std::vector<double>{cr.read_double_attribute("/", "time")});
      w.write(top + "/observed", cr.read_double("/observed"));
      for (std::size_t h = 0; h < ens_.size(); ++h) {
        const std::string g = "/" + c_.hypotheses[h].name;
        const std::string hg = "/hypotheses" + g + top;
        auto mean_of = [](const Mat& m) {  // over members, skipping NaN columns
          Vec s = Vec::Zero(m.rows());
          int cnt = 0;
          for (Eigen::Index j = 0; j < m.cols(); ++j)
            if (m.col(j).allFinite()) {
              s += m.col(j);
              ++cnt;
            }
          return Vec(s / std::max(cnt, 1));
        };
        const Mat pred = unflat(cr.read_double(g + "/predicted"), W, N);
        const Mat upd = unflat(cr.read_double(g + "/updated_data"), W, N);
        pred_mean[h].row(k) = mean_of(pred).transpose();
        upd_mean[h].row(k) = mean_of(upd).transpose();
        if (k == R - 1) last_upd[h] = mean_of(upd).tail(nd);  // the last cycle's data
        prior_mean_c[h].row(k) = unflat(cr.read_double(g + "/prior_mean"), n, 1).col(0).transpose();
        post_mean[h].row(k) =
            unflat(cr.read_double(g + "/posterior_mean"), n, 1).col(0).transpose();
        post_sd[h].row(k) = unflat(cr.read_double(g + "/posterior_sd"), n, 1).col(0).transpose();
        const bool full = cr.exists(g + "/prior");
        const std::string dst = h == 0 ? top : hg;  // /cycles/<k> is the first hypothesis
        w.write(dst + "/predicted", cr.read_double(g + "/predicted"), W);
        w.write(dst + "/updated_data", cr.read_double(g + "/updated_data"), W);
        if (full) {
          w.write(dst + "/prior", cr.read_double(g + "/prior"), n);
          w.write(dst + "/posterior", cr.read_double(g + "/posterior"), n);
        }
      }
    }
    nlohmann::json hyps = nlohmann::json::array();
    std::vector<double> rms_h, cons_h;
    for (std::size_t h = 0; h < ens_.size(); ++h) {
      const std::string g = "/hypotheses/" + c_.hypotheses[h].name;
      w.write(g + "/prior_mean", flat_rows(prior_mean_c[h]), n);
      w.write(g + "/posterior_mean", flat_rows(post_mean[h]), n);
      w.write(g + "/posterior_sd", flat_rows(post_sd[h]), n);
      w.write(g + "/predicted_mean", flat_rows(pred_mean[h]), W);
      w.write(g + "/updated_data_mean", flat_rows(upd_mean[h]), W);
      w.write(g + "/open_cells", std::vector<std::int32_t>(c_.hypotheses[h].cells.open.begin(),
                                                           c_.hypotheses[h].cells.open.end()));
      w.write(g + "/sealed_cells", std::vector<std::int32_t>(c_.hypotheses[h].cells.sealed.begin(),
                                                             c_.hypotheses[h].cells.sealed.end()));
      const Vec final_mean = post_mean[h].row(R - 1).transpose();
      nlohmann::json hj = {{"name", c_.hypotheses[h].name}};
      // Criterion 2 (Table 7.1): jump from the last updated data to the first forecast.
      double consistency = NAN;
      if (F > 0) {
        Mat fcast = Mat::Constant(N, F * nd, NAN);
        Vec first = Vec::Zero(nd);
        int cnt = 0;
        for (int j = 0; j < N; ++j) {
          if (!ens_[h].alive[j]) continue;
          const Mat& d = fc[h][j].data;
          for (int f = 0; f < F; ++f) fcast.row(j).segment(f * nd, nd) = d.row(f);
          first += d.row(0).transpose();
          ++cnt;
        }
        first /= std::max(cnt, 1);
        w.write(g + "/forecast", flat_rows(fcast), static_cast<std::size_t>(F * nd));
        w.write(g + "/forecast_first_mean", flat(first));
        consistency = normalized_rms(Mat(first.transpose()), Mat(last_upd[h].transpose()), sd);
        hj["last_updated"] = std::vector<double>(last_upd[h].data(), last_upd[h].data() + nd);
        hj["first_predicted"] = std::vector<double>(first.data(), first.data() + nd);
      }
      // Criterion 1 (Table 7.2, eq. 7.15): re-run the updated field from t = 0.
      // ES-MDA with an estimated initial pressure re-runs from its posterior mean; otherwise
      // from the (biased) initial pressure of the model (seed 7.4.1.3 method 1).
      double p0 = c_.initial_pressure;
      if (esmda() && c_.esmda_p0_sd > 0) {
        double sum = 0;
        int cnt = 0;
        for (int j = 0; j < N; ++j)
          if (ens_[h].alive[j]) {
            sum += ens_[h].pressure(0, j);
            ++cnt;
          }
        p0 = sum / std::max(cnt, 1);
        hj["initial_pressure_final_Pa"] = p0;
      }
      const Mat rr = rerun(final_mean, T, c_.hypotheses[h].name, p0);
      w.write(g + "/rerun", flat_rows(rr), nd);
      const double rms = normalized_rms(rr, obs_T, sd);
      nlohmann::json per_well = nlohmann::json::object();
      for (int wl = 0; wl < nd; ++wl)
        per_well[c_.wells[wl].name] = std::sqrt((rr.col(wl) - obs_T.col(wl)).squaredNorm() / T);
      hj["rms"] = rms;
      hj["consistency"] = consistency;
      hj["rms_per_well_SI"] = per_well;
      if (synthetic) {
        auto cell_rms = [&](const Vec& m, const std::vector<int>& cells) {
          if (cells.empty()) return 0.0;
          double s = 0;
          for (int cc : cells) s += (m(cc) - truth_ln_k(cc)) * (m(cc) - truth_ln_k(cc));
          return std::sqrt(s / cells.size());
        };
        hj["parameter_rms_final"] = std::sqrt((final_mean - truth_ln_k).squaredNorm() / n);
        hj["open_fracture_error_initial"] = cell_rms(prior_mean, c_.truth.open);
        hj["open_fracture_error_final"] = cell_rms(final_mean, c_.truth.open);
        hj["sealed_fracture_error_initial"] = cell_rms(prior_mean, c_.truth.sealed);
        hj["sealed_fracture_error_final"] = cell_rms(final_mean, c_.truth.sealed);
      }
      hj["members_alive"] = std::count(ens_[h].alive.begin(), ens_[h].alive.end(), 1);
      rms_h.push_back(rms);
      cons_h.push_back(consistency);
      hyps.push_back(hj);
    }
    auto best_of = [](const std::vector<double>& v) {
      std::size_t b = 0;
      for (std::size_t i = 1; i < v.size(); ++i)
        if (v[i] < v[b] || std::isnan(v[b])) b = i;
      return b;
    };
    const std::size_t best = best_of(rms_h), best_c = best_of(cons_h);
    nlohmann::json s = common::summary_header(c_.seed, c_.text);
    s["members"] = N;
    s["cycles"] = K;
    s["forward"] = c_.forward;
    s["method"] = c_.method;
    if (esmda()) s["esmda_alphas"] = c_.esmda_alphas;
    s["forecast_cycles"] = F;
    s["queue"] = c_.inline_runs ? "inline" : c_.queue.kind;
    // A failure recorded twice (kill between checkpoint files, then resume) is listed once.
    nlohmann::json failed = nlohmann::json::array();
    std::set<std::string> seen;
    for (const auto& f : failures_) {
      const std::string key = fmt::format("{}/{}/{}/{}", f.hypothesis, f.member, f.cycle, f.stage);
      if (seen.insert(key).second) failed.push_back(to_json(f));
    }
    s["failed_members"] = failed;
    s["data_rms_initial"] = data_rms_initial;
    s["data_rms_final"] = rms_h[best];
    s["data_rms_unit"] = "measurement standard deviations (eq. 7.15 on data / sd)";
    if (synthetic) {
      s["parameter_rms_initial"] = std::sqrt((prior_mean - truth_ln_k).squaredNorm() / n);
      s["parameter_rms_final"] = hyps[best]["parameter_rms_final"];
    } else {
      s["parameter_rms_initial"] = nullptr;
      s["parameter_rms_final"] = nullptr;
    }
    s["hypotheses"] = hyps;
    s["best_hypothesis"] = c_.hypotheses[best].name;
    s["best_by_consistency"] = c_.hypotheses[best_c].name;
    s["seconds"] = seconds;  // of this invocation (run or resume)
    w.close();
    common::write_json_atomic(out.path("summary.json"), s);
    out.commit();
    if (c_.figures) {
      // Figures are a view of assim.h5, made after it is complete; a failure is reported,
      // not fatal (the results stand without them).
      fs::create_directories(dir_ + "/figures");
      const int rc = common::run_program(
          {"/usr/bin/python3", ASSIM_PLOT_SCRIPT, dir_ + "/assim.h5", dir_ + "/figures"},
          dir_ + "/figures/plot.log");
      if (rc != 0) spdlog::warn("figures failed (exit {}); see {}/figures/plot.log", rc, dir_);
    }
    spdlog::info("done: best hypothesis {} (rms {:.3g}), by consistency {}", s["best_hypothesis"],
                 rms_h[best], s["best_by_consistency"]);
    return s;
  }

  Case c_;
  std::string dir_, exe_, ck_;
  Observations obs_;
  std::vector<Ensemble> ens_;
  std::vector<Failure> failures_;
  int next_cycle_ = 0;
  std::unique_ptr<Queue> queue_;
  std::unique_ptr<GaussianField> me_field_;
};

}  // namespace

nlohmann::json run_case(const std::string& case_path, const std::string& out_dir,
                        const std::string& member_exe) {
  if (is_opm_case_file(case_path)) return run_opm_case(case_path, out_dir, member_exe);
  // Everything that can be wrong with the input is found before DIR is touched.
  Case c = load_case(case_path, true);
  if (!c.inline_runs) (void)make_queue(c.queue);  // invalid queue options: InputError
  spdlog::debug("effective configuration:\n{}", c.effective);
  Observations obs;
  std::unique_ptr<TruthData> truth;
  if (c.truth.enabled) {
    truth = std::make_unique<TruthData>(
        make_truth(c, fs::absolute(fs::path(out_dir) / "runs" / "truth").string()));
    obs = truth->obs;
  } else {
    obs = read_observations_csv(c, c.observations_file);
  }
  fs::create_directories(out_dir);
  if (fs::exists(out_dir + "/checkpoint")) fs::remove_all(out_dir + "/checkpoint");
  if (fs::exists(out_dir + "/members")) fs::remove_all(out_dir + "/members");
  Driver d(c, out_dir, member_exe);
  d.start(obs, truth.get());
  return d.run();
}

nlohmann::json resume_case(const std::string& out_dir, const std::string& member_exe) {
  const std::string ck = out_dir + "/checkpoint";
  if (!fs::exists(ck + "/meta.json") || !fs::exists(ck + "/state.h5"))
    throw common::InputError(common::Location{out_dir, 0}, "",
                             "no checkpoint here (expected checkpoint/meta.json and state.h5 "
                             "written by `assim run`)");
  const auto meta = nlohmann::json::parse(common::read_file(ck + "/meta.json"));
  if (meta.value("forward", "") == "opm") return resume_opm_case(out_dir, member_exe);
  const Case c =
      load_case_text(common::read_file(ck + "/case.yaml"), meta["case_file"].get<std::string>(),
                     meta["case_dir"].get<std::string>(), true);
  if (meta["version"] != common::version())
    spdlog::warn("checkpoint written by {} is resumed by {}", meta["version"].get<std::string>(),
                 common::version());
  Driver d(c, out_dir, member_exe);
  d.load();
  return d.run();
}

}  // namespace assim
