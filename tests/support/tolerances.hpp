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
// Flow lattice (issue: conjugate flow lattice). Permeability recovered by steady linear and
// radial flow through a random Delaunay lattice: within 5% (the two-point flux between
// centroids is not exact on a non-orthogonal lattice; the error is a lattice-averaged bias).
inline constexpr double kFlowPermeability = 0.05;
// Transient 1D diffusion against erfc: max |p - p_exact| / p0 over the free pores.
inline constexpr double kFlowDiffusion = 0.02;
// Parallel-plate transmissivity of a fixed-aperture crack against b^3 / (12 mu).
inline constexpr double kFlowCrack = 0.02;
// Relative mass-balance error of a flow step: round-off of a direct solve with iterative
// refinement; the issue asks for <= 1e-8.
inline constexpr double kMassBalance = 1e-8;
// Built-in forward model (issue 4) against erfc and the line source: within 1% as the issue
// asks (max norm at the compared cells and times; measured errors are printed by the test).
inline constexpr double kBuiltinAnalytic = 0.01;
// Per-step mass balance of the built-in model (accumulation vs well volumes, relative):
// round-off of a direct solve refined in flux form; the issue asks for <= 1e-10.
inline constexpr double kBuiltinMassBalance = 1e-10;
}  // namespace fracpipe::tol
