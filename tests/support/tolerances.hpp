#pragma once
// Named tolerances, each with its reason (OPM ToleranceAndUnitFixture style).
namespace fracpipe::tol {
// Algebra on O(1)-conditioned kernels in double precision.
inline constexpr double kRoundOff = 1e-12;
// Sparse factorisations of lattice stiffness matrices: the weak anchor (1e-9 x bond
// stiffness) against walls at 10 x bond stiffness gives a condition number near 1e10, so
// two correct factorisations agree to cond x machine epsilon ~ 1e-6 at worst; measured
// 1.3e-8 after 20 downdates on a 12 x 12 m sample.
inline constexpr double kFactorAgreement = 1e-7;
// Calibration of E' (issue 2): within 3% when measured by an independent test.
inline constexpr double kModulus = 0.03;
// Sneddon crack (issue 2): max opening within 5%, profile relative L2 within 10%. The
// lattice resolves the crack with ~40 particles along 2a; tip position is uncertain by
// about a particle radius, i.e. ~2.5% of a.
inline constexpr double kSneddonMax = 0.05;
inline constexpr double kSneddonProfile = 0.10;
// Direct vs relaxation solvers at the same residual (issue 2).
inline constexpr double kSolverAgreement = 1e-6;
// Patch test: interior mean stress uniform within 5% (random packing fluctuations).
inline constexpr double kPatch = 0.05;
}  // namespace fracpipe::tol
