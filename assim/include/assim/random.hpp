#pragma once
// Seeded random numbers for the EnKF. Every draw of a run comes from a stream named by
// (seed, purpose, cycle, ...): the stream of cycle k does not depend on what earlier cycles
// drew, so a resumed run draws exactly what an uninterrupted one would, and hypotheses run
// side by side see the same prior and the same perturbations (common random numbers).
//
// Normals come from our own Box-Muller transform over std::mt19937_64 (whose output is fixed
// by the standard), not from std::normal_distribution, whose algorithm is implementation-
// defined: the same seed gives the same numbers with any standard library.
#include <cstdint>
#include <initializer_list>
#include <random>

#include <Eigen/Dense>

namespace assim {

class Rng {
 public:
  // Stream from a list of integers (seed first), hashed by std::seed_seq.
  Rng(std::initializer_list<std::uint64_t> key);
  double uniform();  // in (0, 1): 53 random bits, never 0
  double normal();   // N(0, 1) by Box-Muller (both values of a pair are used)
  Eigen::MatrixXd normal_matrix(Eigen::Index rows, Eigen::Index cols);  // column by column

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// Purposes of the streams (the second key entry).
enum class Stream : std::uint64_t {
  kPrior = 1,
  kModelError = 2,
  kObservationNoise = 3,
  kPerturbation = 4,
  kTruth = 5,
};

}  // namespace assim
