#include "fracsim/scene.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace fracsim {

using common::dim::kAngle;
using common::dim::kLength;
using common::dim::kNone;
using common::dim::kPressure;

const common::Schema& scene_schema() {
  static const common::Schema schema = [] {
    common::Schema s;
    s.integer("seed", 1, "Random seed: the same scene and seed give the same result, bit for bit.")
        .min = 0;
    s.choice("view", {"plan", "side"}, "plan",
             "Plan view (x = S_hmin, y = S_Hmax, thickness = fracture height) or side view.");
    s.section("domain", "The rectangular rock sample, walls on all four sides.");
    auto& w = s.quantity("domain.width", kLength, std::nullopt, "Width along x.");
    w.required = true;
    w.min = 0;
    w.min_exclusive = true;
    auto& h = s.quantity("domain.height", kLength, std::nullopt, "Height along y.");
    h.required = true;
    h.min = 0;
    h.min_exclusive = true;
    s.vector("domain.origin", kLength, 2, "[0 m, 0 m]", "Lower-left corner.");
    s.choice("domain.boundary", {"walls", "sneddon_far_field"}, "walls",
             "walls: four frictionless walls (in-situ stress by their displacement); "
             "sneddon_far_field: edge particles held at the exact infinite-medium "
             "displacement of the single pressurised crack (verification).");
    auto& im = s.quantity(
        "domain.intact_margin", kLength, "0 m",
        "Bonds of particles within this distance of a wall (their edge) do not break, except "
        "at a wall a well lies on: the walls stand for the intact far field. A fracture stops "
        "growing at the margin, as the seed's fractures cease to grow near its boundary; with "
        "time.stop_at_boundary the run ends when a wet fracture comes within one particle "
        "diameter of it. 0: every bond can break.");
    im.min = 0;
    auto& t = s.quantity("domain.thickness", kLength, "1 m",
                         "Out-of-plane thickness (fracture height in plan view).");
    t.min = 0;
    t.min_exclusive = true;

    s.section("particles", "Rock genesis (seed 2.2.1).");
    auto& rmin = s.quantity("particles.r_min", kLength, std::nullopt, "Smallest disc radius.");
    rmin.required = true;
    rmin.min = 0;
    rmin.min_exclusive = true;
    auto& rmax = s.quantity("particles.r_max", kLength, std::nullopt, "Largest disc radius.");
    rmax.required = true;
    rmax.min = 0;
    rmax.min_exclusive = true;
    auto& rf = s.number("particles.reduce_factor", 0.625, "Radius factor during placement.");
    rf.min = 0;
    rf.min_exclusive = true;
    rf.max = 1;
    auto& pt = s.number("particles.porosity_target", 0.18,
                        "Sets the disc count; 2D random packings jam near 16% porosity.");
    pt.min = 0.1;
    pt.max = 0.6;
    auto& bg = s.number("particles.bond_gap", 0.25,
                        "Bond when the surface gap < this x (r_i + r_j) (seed 2.2.1.4).");
    bg.min = 0;
    bg.max = 1;
    auto& ot = s.number("particles.overlap_tolerance", 0.01,
                        "Relax until the largest overlap / mean radius is below this.");
    ot.min = 1e-6;
    ot.max = 0.5;
    s.choice("particles.layout", {"random", "hexagonal"}, "random",
             "random: the seed's genesis (placement, relaxation). hexagonal: a regular "
             "triangular lattice of equal discs (needs r_min = r_max), rows along x with the "
             "domain centre midway between two rows, for verification: every crack tip along "
             "a row sees the same bonds. The walls hold the discs within r_min of them: all row "
             "ends on a side wall (gaps 0 and r), the top and bottom rows when the height leaves "
             "them a gap of at most r.");
    s.boolean("particles.cache", true, "Reuse packings with identical parameters (cache dir).");

    s.section("rock", "Elastic and strength properties.");
    auto& E = s.quantity("rock.youngs_modulus", kPressure, std::nullopt, "Young's modulus E.");
    E.required = true;
    E.min = 0;
    E.min_exclusive = true;
    auto& nu = s.number("rock.poisson_ratio", 0.25,
                        "Poisson's ratio; E' = E / (1 - nu^2) is matched exactly.");
    nu.min = 0;
    nu.max = 0.5;
    nu.max_exclusive = true;
    s.section("rock.critical_strain", "Critical tensile strain of the bonds (Gaussian).");
    auto& em = s.number("rock.critical_strain.mean", 1e-3, "Mean.");
    em.min = 0;
    em.min_exclusive = true;
    s.number("rock.critical_strain.sd", 1e-4, "Standard deviation.").min = 0;
    s.section("rock.critical_rotation", "Critical rotation of the bonds (Gaussian).");
    auto& rm = s.quantity("rock.critical_rotation.mean", kAngle, "0.01 rad", "Mean.");
    rm.min = 0;
    rm.min_exclusive = true;
    s.quantity("rock.critical_rotation.sd", kAngle, "0.001 rad", "Standard deviation.").min = 0;

    s.section("stress", "In-situ stress, compressive positive, applied by wall displacement.");
    s.quantity("stress.s_hmin", kPressure, "0 MPa", "Minimum horizontal stress, along x.").min = 0;
    s.quantity("stress.s_hmax", kPressure, "0 MPa", "Maximum horizontal stress, along y.").min = 0;

    s.section("mechanics", "Equilibrium solver and lattice calibration.");
    s.choice("mechanics.solver", {"direct", "relaxation"}, "direct",
             "direct: CHOLMOD factor with rank updates; relaxation: the seed's damped scheme.");
    s.choice("mechanics.failure_strain", {"total", "induced"}, "total",
             "What the failure criterion measures. total: strain and rotation from the "
             "stress-free packing, in-situ compression included (DESIGN 3.3; a bond at a "
             "crack tip must first undo its in-situ compression, which raises the breakdown "
             "pressure by about S_hmin / (E' eps_c) of its unconfined value at any "
             "resolution: docs/verification.md); induced: from the state the in-situ "
             "stress left, as linear fracture mechanics superposes it (net pressure "
             "independent of the confinement; but a bond can then fail while still in "
             "compression where a fracture relieves the confinement: measured on the "
             "chapter 3 scenes as a cloud of breaks around the fractures; with fluid in the "
             "cracks a crack pore's pressure stretches the face bonds beside it, which then "
             "break below the closure stress: measured, a notch filled at half its closure; "
             "fracsim warns).");
    s.boolean("mechanics.calibrate_poisson", true,
              "Tune the beam shear ratio toward the Poisson ratio (where reachable).");
    auto& sr =
        s.number("mechanics.shear_ratio", 0.5, "Beam G/E when not calibrating the Poisson ratio.");
    sr.min = 1e-3;
    sr.max = 1e3;
    auto& cs = s.number("mechanics.calibration_strain", 1e-4, "Strain of the biaxial test.");
    cs.min = 1e-8;
    cs.max = 1e-2;
    auto& wf = s.number("mechanics.wall_stiffness", 10.0, "Wall spring / mean bond stiffness.");
    wf.min = 1e-3;
    wf.max = 1e6;
    auto& bp = s.integer("mechanics.bonds_per_solve", 1,
                         "Bonds broken per re-solve (the seed breaks one at a time).");
    bp.min = 1;
    bp.max = 1000;
    auto& bb = s.integer("mechanics.burst_bonds_per_solve", 1,
                         "Bonds broken per re-solve in a step kept as an unstable burst "
                         "(time.max_breaks_per_step), at least mechanics.bonds_per_solve.");
    bb.min = 1;
    bb.max = 1000;
    auto& bsep = s.number("mechanics.batch_separation", 4.0,
                          "With more than one bond per re-solve, the bonds broken together lie at "
                          "least this many of their mean lengths apart (worst first).");
    bsep.min = 0;
    bsep.max = 1e6;
    auto& mb = s.integer("mechanics.max_breaks_per_step", 100000, "Guard against runaway failure.");
    mb.min = 1;
    s.section("mechanics.relaxation", "The damped relaxation solver.");
    auto& rt = s.number("mechanics.relaxation.tolerance", 1e-8, "Relative residual to stop at.");
    rt.min = 1e-15;
    rt.max = 1;
    auto& ms = s.integer("mechanics.relaxation.max_sweeps", 2000000, "Sweep limit.");
    ms.min = 1;
    auto& dm = s.number("mechanics.relaxation.damping", 0.0,
                        "Damping per sweep in (0, 1); 0 selects the adaptive damping.");
    dm.min = 0;
    dm.max = 1;
    dm.max_exclusive = true;

    s.list("cracks", "Pre-existing straight cracks (bonds cut; cohesion 0 = open).");
    s.vector("cracks[].center", kLength, 2, std::nullopt, "Centre [x, y].").required = true;
    auto& cl = s.quantity("cracks[].length", kLength, std::nullopt, "Total length 2a.");
    cl.required = true;
    cl.min = 0;
    cl.min_exclusive = true;
    s.quantity("cracks[].angle", kAngle, "0 deg", "Angle from the x axis.");
    s.quantity("cracks[].pressure", kPressure, "0 MPa",
               "Internal pressure on the faces (no flow computed), ramped over load.steps.")
        .min = 0;
    s.quantity("cracks[].fluid_pressure", kPressure, "0 MPa",
               "Injection runs: initial pressure of the fluid in the crack's pores (a notch "
               "filled before pumping, e.g. at the closure stress so a confined notch is open "
               "to the fluid from the start); the other pores start at 0.")
        .min = 0;
    auto& co = s.number("cracks[].cohesion", 0.0, "Strength factor of the cut bonds; 0: open.");
    co.min = 0;
    co.max = 0;  // only open cracks are modelled so far (natural fractures: later issue)

    s.section("load", "Quasi-static loading.");
    auto& ls = s.integer("load.steps", 1, "Crack pressure ramp steps (equilibrate + break each).");
    ls.min = 1;
    ls.max = 100000;
    s.section("fluid", "The injected fluid (single phase, slightly compressible).");
    auto& mu = s.quantity("fluid.viscosity", common::dim::kViscosity, "1 cP", "Viscosity.");
    mu.min = 0;
    mu.min_exclusive = true;
    s.quantity("fluid.compressibility", common::dim::kCompressibility, "4.5e-10 1/Pa",
               "Fluid compressibility c_f.")
        .min = 0;
    s.boolean("fluid.cavitation", true,
              "true: the liquid cavitates at fluid.cavitation_pressure (a fluid lag): a pore "
              "opening faster than fluid reaches it stays at that pressure with part of its "
              "volume unfilled, and inflow fills it first. false: the liquid takes any "
              "tension (measured: -2 GPa in broken rock beside a fracture).");
    s.quantity("fluid.cavitation_pressure", common::dim::kPressure, "0 MPa",
               "With fluid.cavitation: the pressure the liquid cannot go below, gauge like "
               "every pore pressure (0 = the initial pore pressure; minus the reservoir's "
               "pore pressure for vapour in a tight matrix).");
    s.quantity("rock.permeability", common::dim::kPermeability, "100 nD",
               "Matrix permeability (flow lattice).")
        .min = 0;
    auto& po = s.number("rock.porosity", 0.1, "Matrix porosity (flow lattice storage).");
    po.min = 0;
    po.max = 1;
    s.quantity("rock.compressibility", common::dim::kCompressibility, "0 1/Pa",
               "Rock (pore) compressibility c_R.")
        .min = 0;
    s.quantity("flow.residual_aperture", kLength, "0 m",
               "Added to the opening of every broken bond's throat (k = b^2/12).")
        .min = 0;
    auto& sf = s.number(
        "flow.stale_factor", 0.1,
        "Conductance and storage changes of at most this fraction are left out of the flow "
        "factor; iterative refinement on the exact mass residual makes up for them (it "
        "contracts by this fraction per solve) and refactors when it cannot; the answer is "
        "the same to round-off, and the six-cluster scene at 10 000 discs ran in 0.75 of "
        "the time (docs/benchmarks.md). 0: every change updates or refactors the factor.");
    sf.min = 0;
    sf.max = 0.5;
    s.boolean("flow.voids_stay_open", false,
              "true: a void (an unbonded pair next to a wet crack) that opened in a coupling "
              "iteration stays open, at the residual aperture if its pair has closed, until "
              "the time step ends; rounds then converge where voids switching on and off made "
              "them cycle (six clusters at 10 303 discs: half the time), but fluid reaches "
              "cracks through voids that broken bonds do not join to their perforation, so "
              "per-cluster fracture measures can miss them (docs/benchmarks.md). false: each "
              "iteration opens exactly the voids whose pair separates.");
    s.quantity("flow.loose_grain_aperture", kLength, "1 mm",
               "Least hydraulic aperture of the throats around a particle broken loose (no "
               "intact path to held rock, so it takes no fluid force): they belong to the "
               "crack and conduct at least as a fracture this wide, so the fluid flows past "
               "the grains it carries instead of being sealed in among them (only the "
               "conductance: their volume is still the pairs' opening). 0: those throats "
               "are like any other.")
        .min = 0;
    s.section("flow.coupling", "Flow-mechanics iterations within a time step.");
    auto& ci = s.integer("flow.coupling.max_iterations", 30, "Iteration limit per step.");
    ci.min = 1;
    auto& ct = s.number("flow.coupling.tolerance", 1e-4,
                        "Relative pressure change between iterations to stop at.");
    ct.min = 1e-14;
    ct.max = 1;
    auto& cr = s.number("flow.coupling.relaxation", 0.5,
                        "Under-relaxation of the pressure handed to the mechanics: the first "
                        "iteration of a step (every method), then every iteration with none, "
                        "aitken's starting factor, and the fallback step of iqn-ils.");
    cr.min = 0;
    cr.min_exclusive = true;
    cr.max = 1;
    s.choice("flow.coupling.acceleration", {"iqn-ils", "aitken", "none"}, "iqn-ils",
             "iqn-ils: interface quasi-Newton from all iterations of the step (least "
             "squares); aitken: dynamic under-relaxation from the last two iterations; none: "
             "the fixed flow.coupling.relaxation.");
    s.boolean("flow.coupling.fixed_stress", true,
              "true: each round of coupling iterations first measures the wet crack pores' "
              "compliance (two mechanics solves: the crack pressures and the same plus a small "
              "uniform rise, dV/dp per pore) and each iteration's flow solve takes it as extra "
              "storage about the pressure the mechanics saw (a fixed-stress split), so the "
              "flow answer already sees the crack open under its own pressure change; the "
              "fixed point is the same, and the step's closing flow solve is without it "
              "(measured, six-cluster scenes at 10 303 discs, 10 runs: 0.58 of the wall time, "
              "docs/benchmarks.md section 5). false: the flow answer at the displacements of "
              "the last iteration.");
    s.boolean("flow.coupling.restart_stagnant", false,
              "iqn-ils only. true: when a quasi-Newton step leaves the residual as it was "
              "(changed by less than 1e-3 of itself), the step's history is dropped and a "
              "relaxed step taken; the model had put its root where the flow-mechanics map "
              "has none (it jumps where wet throats, contacts or cavitated pores switch) and "
              "kept returning the same iterate. Measured (docs/benchmarks.md section 5): the "
              "18 chapter 3 test scenes 147 unconverged rounds against 193, 4% fewer passes; "
              "the full-resolution 60 ft pair at ratio 0.9, 18 against 30, 6% fewer passes; "
              "but the ten KGD packings of kgd.yaml 28 against 19, 3% more passes. Off by "
              "default until the slow tests are rerun with it.");
    s.list("injection", "Point sources (seed ch. 4): fluid injected into the pore at a point.");
    s.vector("injection[].at", kLength, 2, std::nullopt, "Where [x, y].").required = true;
    auto& rate = s.quantity("injection[].rate", common::dim::kRate, std::nullopt,
                            "Volume rate over the thickness h (e.g. '50 bbl/min').");
    rate.required = true;
    rate.min = 0;
    s.list("wells",
           "Wellbores (DESIGN 3.5): a line of particles with perforation clusters fed "
           "from one wellbore pressure by a total pump rate, stage by stage.");
    s.string("wells[].name", std::nullopt, "Name (outputs use it).").required = true;
    s.vector("wells[].from", kLength, 2, std::nullopt, "One end [x, y].").required = true;
    s.vector("wells[].to", kLength, 2, std::nullopt, "Other end [x, y].").required = true;
    s.choice("wells[].completion", {"cemented", "open_hole"}, "cemented",
             "cemented: wellbore particles held and their bonds do not break (the cement sheath), "
             "fluid enters only at perforations; "
             "open_hole: wellbore bonds do not break and the whole wall takes fluid.");
    s.quantity("wells[].radius", kLength, "0 m",
               "Particles within this distance of the line are the wellbore (0: r_max).")
        .min = 0;
    s.quantity("wells[].perforation_length", kLength, "0 m",
               "Total length of each perforation notch across the well (0: 2 radius + 6 r_max).")
        .min = 0;
    s.choice("wells[].shut_in", {"free", "fixed"}, "free",
             "After a stage ends its fractures stay free (fluid-filled, fluid conserved) or "
             "fixed (propped: their particles held where they are).");
    s.choice("wells[].rate_split", {"pressure", "equal"}, "pressure",
             "How a stage's rate reaches its clusters. pressure: all clusters see one "
             "wellbore pressure and the split comes out of the solve (no perforation "
             "friction); equal: each pumping cluster takes rate / n, the limit of "
             "limited-entry perforation friction (cemented wells only; the wellbore pressure "
             "reported is the highest cluster pressure).");
    s.list("wells[].clusters", "Perforation clusters.");
    s.vector("wells[].clusters[].at", kLength, 2, std::nullopt,
             "Where [x, y]; moved onto the well's line.")
        .required = true;
    s.quantity("wells[].clusters[].angle", kAngle, "90 deg",
               "Perforation direction relative to the well's direction.");
    auto& cls = s.integer("wells[].clusters[].stage", 0, "The stage that pumps into it (index).");
    cls.min = 0;
    s.list("wells[].stages",
           "Pumping stages in time (sequential fracturing: one per cluster set).");
    s.quantity("wells[].stages[].start", common::dim::kTime, "0 s", "Start of pumping.").min = 0;
    s.quantity("wells[].stages[].end", common::dim::kTime, std::nullopt, "Shut-in time.").required =
        true;
    auto& srate = s.quantity("wells[].stages[].rate", common::dim::kRate, std::nullopt,
                             "Total pump rate into the wellbore over the thickness h.");
    srate.required = true;
    srate.min = 0;
    s.quantity("wells[].stages[].viscosity", common::dim::kViscosity, "0 cP",
               "Fluid viscosity of the stage (0: fluid.viscosity).")
        .min = 0;
    s.section("time", "Time stepping of the coupled flow-mechanics run (with injection).");
    auto& te = s.quantity("time.end", common::dim::kTime, "60 s", "End of injection.");
    te.min = 0;
    te.min_exclusive = true;
    auto& ts = s.quantity("time.step", common::dim::kTime, "1 s", "Initial time step.");
    ts.min = 0;
    ts.min_exclusive = true;
    auto& tm = s.quantity("time.max_step", common::dim::kTime, "10 s", "Largest time step.");
    tm.min = 0;
    tm.min_exclusive = true;
    auto& tg = s.number("time.growth", 1.5,
                        "Factor the step grows by after a step in which no bond broke (up to "
                        "time.max_step); an accuracy/cost knob (bench_kgd row grow3).");
    tg.min = 1;
    tg.min_exclusive = true;
    tg.max = 10;
    auto& tb =
        s.integer("time.max_breaks_per_step", 50,
                  "Cut the time step when more bonds break in one step; after three cuts at the "
                  "same time, or below 1e-2 of time.step, the step is kept as an unstable "
                  "burst (summary unstable_bursts).");
    tb.min = 1;
    s.boolean("time.stop_at_boundary", false,
              "End the run when a fracture joined to the fluid reaches a particle touching the "
              "container (or within one diameter of domain.intact_margin), or throws one out, or "
              "an unstable burst (time.max_breaks_per_step) "
              "breaks a bond there, wet or not (the seed's runs end at the boundary; the walls "
              "hold the far field by imposed displacements, which a fracture cannot cut).");

    s.section("output", "What result.h5 holds.");
    auto& se = s.integer("output.snapshot_every", 1, "Snapshot every k load steps (0: none).");
    se.min = 0;
    return s;
  }();
  return schema;
}

namespace {
Scene from_config(const common::Config& c) {
  Scene s;
  s.file = c.file();
  s.text = c.text();
  s.effective = c.effective_yaml();
  s.seed = c.integer("seed");
  s.view = c.string("view");
  const auto origin = c.vector("domain.origin");
  s.packing.box =
      Box{origin[0], origin[1], c.quantity("domain.width"), c.quantity("domain.height")};
  s.thickness = c.quantity("domain.thickness");
  s.intact_margin = c.quantity("domain.intact_margin");
  if (s.intact_margin > 0.25 * std::min(s.packing.box.width, s.packing.box.height))
    throw c.error("domain.intact_margin",
                  fmt::format("intact margin {:.4g} m leaves too little breakable rock in a "
                              "{:.4g} m x {:.4g} m domain; expected at most a quarter of the "
                              "smaller side",
                              s.intact_margin, s.packing.box.width, s.packing.box.height));
  s.packing.r_min = c.quantity("particles.r_min");
  s.packing.r_max = c.quantity("particles.r_max");
  if (s.packing.r_min > s.packing.r_max)
    throw c.error("particles.r_min", fmt::format("r_min = {} m is larger than r_max = {} m; "
                                                 "expected r_min <= r_max",
                                                 s.packing.r_min, s.packing.r_max));
  const double dmax = 2 * s.packing.r_max;
  if (s.packing.box.width < 4 * dmax || s.packing.box.height < 4 * dmax)
    throw c.error(s.packing.box.width < 4 * dmax ? "domain.width" : "domain.height",
                  fmt::format("domain {} m x {} m is too small for particles of diameter up to "
                              "{} m; expected at least 4 particle diameters each way",
                              s.packing.box.width, s.packing.box.height, dmax));
  s.packing.hexagonal = c.string("particles.layout") == "hexagonal";
  if (s.packing.hexagonal && s.packing.r_min != s.packing.r_max)
    throw c.error("particles.layout",
                  fmt::format("a hexagonal layout has equal discs; expected r_min = r_max, got "
                              "r_min = {} m and r_max = {} m",
                              s.packing.r_min, s.packing.r_max));
  s.packing.reduce_factor = c.number("particles.reduce_factor");
  s.packing.porosity_target = c.number("particles.porosity_target");
  s.packing.bond_gap_factor = c.number("particles.bond_gap");
  s.packing.overlap_tolerance = c.number("particles.overlap_tolerance");
  s.packing_cache = c.boolean("particles.cache");
  s.packing.eps_c_mean = c.number("rock.critical_strain.mean");
  s.packing.eps_c_sd = c.number("rock.critical_strain.sd");
  s.packing.phi_c_mean = c.quantity("rock.critical_rotation.mean");
  s.packing.phi_c_sd = c.quantity("rock.critical_rotation.sd");
  s.packing.seed = static_cast<std::uint64_t>(s.seed);
  s.youngs_modulus = c.quantity("rock.youngs_modulus");
  s.poisson_ratio = c.number("rock.poisson_ratio");
  s.s_hmin = c.quantity("stress.s_hmin");
  s.s_hmax = c.quantity("stress.s_hmax");
  s.solver = c.string("mechanics.solver");
  s.calibrate_poisson = c.boolean("mechanics.calibrate_poisson");
  s.failure_from_in_situ = c.string("mechanics.failure_strain") == "induced";
  s.mech.shear_ratio = c.number("mechanics.shear_ratio");
  s.mech.wall_stiffness_factor = c.number("mechanics.wall_stiffness");
  s.calibration_strain = c.number("mechanics.calibration_strain");
  s.breaking.bonds_per_solve = static_cast<int>(c.integer("mechanics.bonds_per_solve"));
  s.breaking.max_breaks = c.integer("mechanics.max_breaks_per_step");
  s.breaking.batch_separation = c.number("mechanics.batch_separation");
  s.burst_bonds_per_solve = static_cast<int>(c.integer("mechanics.burst_bonds_per_solve"));
  s.relaxation.tolerance = c.number("mechanics.relaxation.tolerance");
  s.relaxation.max_sweeps = c.integer("mechanics.relaxation.max_sweeps");
  s.relaxation.damping = c.number("mechanics.relaxation.damping");
  const Box& b = s.packing.box;
  for (std::size_t k = 0; k < c.list_size("cracks"); ++k) {
    const std::string pre = fmt::format("cracks[{}].", k);
    Crack cr;
    const auto ctr = c.vector(pre + "center");
    cr.cx = ctr[0];
    cr.cy = ctr[1];
    cr.half_length = 0.5 * c.quantity(pre + "length");
    cr.angle = c.quantity(pre + "angle");
    cr.pressure = c.quantity(pre + "pressure");
    cr.fluid_pressure = c.quantity(pre + "fluid_pressure");
    cr.cohesion = c.number(pre + "cohesion");
    for (double sgn : {-1.0, 1.0}) {
      const double ex = cr.cx + sgn * cr.half_length * cr.tx();
      const double ey = cr.cy + sgn * cr.half_length * cr.ty();
      if (ex <= b.x0 || ex >= b.x1() || ey <= b.y0 || ey >= b.y1())
        throw c.error(pre + "center",
                      fmt::format("crack end ({:.4g} m, {:.4g} m) lies outside the domain "
                                  "[{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m; expected the whole "
                                  "crack inside",
                                  ex, ey, b.x0, b.x1(), b.y0, b.y1()));
    }
    s.cracks.push_back(cr);
  }
  s.boundary = c.string("domain.boundary");
  if (s.boundary == "sneddon_far_field" && s.intact_margin > 0)
    throw c.error("domain.intact_margin",
                  "an intact margin needs walls; expected domain.boundary: walls (the "
                  "sneddon_far_field edge is held at the exact solution) or no margin");
  if (s.boundary == "sneddon_far_field") {
    if (s.cracks.size() != 1)
      throw c.error("domain.boundary",
                    fmt::format("sneddon_far_field needs exactly one crack, the scene has {}",
                                s.cracks.size()));
    if (s.s_hmin > 0 || s.s_hmax > 0)
      throw c.error("domain.boundary",
                    "sneddon_far_field cannot be combined with in-situ stress (walls apply it); "
                    "expected stress.s_hmin = stress.s_hmax = 0");
  }
  s.viscosity = c.quantity("fluid.viscosity");
  s.fluid_compressibility = c.quantity("fluid.compressibility");
  s.cavitation = c.boolean("fluid.cavitation");
  s.cavitation_pressure = c.quantity("fluid.cavitation_pressure");
  s.permeability = c.quantity("rock.permeability");
  s.porosity = c.number("rock.porosity");
  s.rock_compressibility = c.quantity("rock.compressibility");
  s.residual_aperture = c.quantity("flow.residual_aperture");
  for (std::size_t k = 0; k < c.list_size("injection"); ++k) {
    const std::string pre = fmt::format("injection[{}].", k);
    const auto at = c.vector(pre + "at");
    if (at[0] <= b.x0 || at[0] >= b.x1() || at[1] <= b.y0 || at[1] >= b.y1())
      throw c.error(pre + "at", fmt::format("injection point ({:.4g} m, {:.4g} m) lies outside "
                                            "the domain; expected a point inside it",
                                            at[0], at[1]));
    s.injections.push_back({at[0], at[1], c.quantity(pre + "rate")});
  }
  for (std::size_t w = 0; w < c.list_size("wells"); ++w) {
    const std::string pre = fmt::format("wells[{}].", w);
    Scene::Well well;
    well.name = c.string(pre + "name");
    for (const Scene::Well& o : s.wells)
      if (o.name == well.name)
        throw c.error(pre + "name", fmt::format("well name '{}' is used twice; expected unique "
                                                "names",
                                                well.name));
    const auto a = c.vector(pre + "from"), e = c.vector(pre + "to");
    well.x0 = a[0], well.y0 = a[1], well.x1 = e[0], well.y1 = e[1];
    for (const auto& [key, pt] : {std::pair{"from", a}, std::pair{"to", e}})
      if (pt[0] < b.x0 || pt[0] > b.x1() || pt[1] < b.y0 || pt[1] > b.y1())
        throw c.error(pre + key, fmt::format("({:.4g} m, {:.4g} m) lies outside the domain; "
                                             "expected a point inside it",
                                             pt[0], pt[1]));
    const double len = std::hypot(e[0] - a[0], e[1] - a[1]);
    if (!(len > 2 * s.packing.r_max))
      throw c.error(pre + "to", fmt::format("the well is {:.4g} m long; expected at least one "
                                            "particle diameter ({:.4g} m)",
                                            len, 2 * s.packing.r_max));
    well.cemented = c.string(pre + "completion") == "cemented";
    well.radius = c.quantity(pre + "radius");
    if (well.radius == 0) well.radius = s.packing.r_max;
    well.perforation_length = c.quantity(pre + "perforation_length");
    if (well.perforation_length == 0)
      well.perforation_length = 2 * well.radius + 6 * s.packing.r_max;
    well.fixed_after_shut_in = c.string(pre + "shut_in") == "fixed";
    well.equal_split = c.string(pre + "rate_split") == "equal";
    if (well.equal_split && !well.cemented)
      throw c.error(pre + "rate_split",
                    "'equal' needs a cemented well (an open hole's wall takes fluid at the "
                    "wellbore pressure); expected 'pressure' or completion: cemented");
    const double tx = (e[0] - a[0]) / len, ty = (e[1] - a[1]) / len;
    const double well_angle = std::atan2(ty, tx);
    for (std::size_t k = 0; k < c.list_size(pre + "stages"); ++k) {
      const std::string sp = fmt::format("{}stages[{}].", pre, k);
      Scene::Stage st;
      st.start = c.quantity(sp + "start");
      st.end = c.quantity(sp + "end");
      if (!(st.end > st.start))
        throw c.error(sp + "end",
                      fmt::format("end {:.4g} s is not after start {:.4g} s", st.end, st.start));
      st.rate = c.quantity(sp + "rate");
      st.viscosity = c.quantity(sp + "viscosity");
      if (st.viscosity == 0) st.viscosity = s.viscosity;
      well.stages.push_back(st);
    }
    if (well.stages.empty())
      throw c.error(pre + "name",
                    "the well has no stages; expected at least one "
                    "(wells[].stages: start, end, rate)");
    for (std::size_t k = 0; k < c.list_size(pre + "clusters"); ++k) {
      const std::string cp = fmt::format("{}clusters[{}].", pre, k);
      const auto at = c.vector(cp + "at");
      // Onto the line, clamped to the well.
      const double along = std::clamp((at[0] - a[0]) * tx + (at[1] - a[1]) * ty, 0.0, len);
      Scene::Cluster cl;
      cl.x = a[0] + along * tx;
      cl.y = a[1] + along * ty;
      cl.angle = well_angle + c.quantity(cp + "angle");
      cl.stage = static_cast<int>(c.integer(cp + "stage"));
      if (cl.stage >= static_cast<int>(well.stages.size()))
        throw c.error(cp + "stage", fmt::format("stage {} does not exist; the well has {} "
                                                "stage(s), numbered from 0",
                                                cl.stage, well.stages.size()));
      // The notch may leave the domain through one wall only: a well along a wall (the
      // seed's chapter 3 wells lie at the bottom of the domain) is perforated into the rock.
      auto inside = [&](double x, double y) {
        return x > b.x0 && x < b.x1() && y > b.y0 && y < b.y1();
      };
      int ends_inside = 0;
      for (double sg : {-0.5, 0.5})
        ends_inside += inside(cl.x + sg * well.perforation_length * std::cos(cl.angle),
                              cl.y + sg * well.perforation_length * std::sin(cl.angle));
      if (!inside(cl.x, cl.y) || ends_inside == 0)
        throw c.error(cp + "at",
                      "the perforation reaches outside the domain; expected it "
                      "inside, or through one wall at most for a well along that wall "
                      "(move the cluster or shorten wells[].perforation_length)");
      well.clusters.push_back(cl);
    }
    if (well.clusters.empty() && well.cemented)
      throw c.error(pre + "name",
                    "a cemented well needs at least one cluster "
                    "(wells[].clusters) to take fluid");
    s.wells.push_back(std::move(well));
  }
  // One fluid at a time: stages pumping together must agree on the viscosity.
  for (const Scene::Well& w1 : s.wells)
    for (const Scene::Stage& a1 : w1.stages)
      for (const Scene::Well& w2 : s.wells)
        for (const Scene::Stage& a2 : w2.stages)
          if (a1.start < a2.end && a2.start < a1.end && a1.viscosity != a2.viscosity)
            throw c.error("wells",
                          "two stages pumping at the same time have different "
                          "viscosities; expected one fluid at a time");
  s.flow_stale_factor = c.number("flow.stale_factor");
  s.flow_voids_stay_open = c.boolean("flow.voids_stay_open");
  s.flow_loose_grain_aperture = c.quantity("flow.loose_grain_aperture");
  s.coupling_max_iterations = static_cast<int>(c.integer("flow.coupling.max_iterations"));
  s.coupling_tolerance = c.number("flow.coupling.tolerance");
  s.coupling_relaxation = c.number("flow.coupling.relaxation");
  s.coupling_acceleration = parse_coupling_acceleration(c.string("flow.coupling.acceleration"));
  s.coupling_fixed_stress = c.boolean("flow.coupling.fixed_stress");
  s.coupling_restart_stagnant = c.boolean("flow.coupling.restart_stagnant");
  s.end_time = c.quantity("time.end");
  s.time_step = c.quantity("time.step");
  s.max_time_step = c.quantity("time.max_step");
  s.time_growth = c.number("time.growth");
  s.max_breaks_per_time_step = static_cast<int>(c.integer("time.max_breaks_per_step"));
  s.stop_at_boundary = c.boolean("time.stop_at_boundary");
  s.load_steps = static_cast<int>(c.integer("load.steps"));
  s.snapshot_every = static_cast<int>(c.integer("output.snapshot_every"));
  return s;
}
}  // namespace

Scene load_scene(const std::string& path) {
  return from_config(common::Config::load_file(path, scene_schema()));
}
Scene parse_scene(const std::string& text, const std::string& name) {
  return from_config(common::Config::load_string(text, name, scene_schema()));
}

}  // namespace fracsim
