#pragma once
// A fracsim scene: the YAML a user writes, declared key by key (docs/scene-reference.md is
// generated from these declarations by `fracsim keys`).
#include <string>
#include <vector>

#include "fracsim/coupling.hpp"

#include "common/config.hpp"
#include "fracsim/crack.hpp"
#include "fracsim/mechanics.hpp"
#include "fracsim/packing.hpp"

namespace fracsim {

const common::Schema& scene_schema();

struct Scene {
  std::string file, text;  // where it came from and the text as read (provenance)
  std::string effective;   // effective configuration (defaults filled in)
  long seed = 1;
  std::string view = "plan";
  double thickness = 1.0;
  // Bonds of particles within this distance of a wall no well lies on do not break
  // (domain.intact_margin); 0: none.
  double intact_margin = 0;
  std::string boundary =
      "walls";  // or "sneddon_far_field"  // out-of-plane (m): volumes and rates per this height
  PackingParams packing;
  bool packing_cache = true;
  double youngs_modulus = 0, poisson_ratio = 0.25;
  double plane_strain_modulus() const {
    return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  }
  bool calibrate_poisson = true;
  bool failure_from_in_situ = false;  // mechanics.failure_strain: induced
  double calibration_strain = 1e-4;
  MechParams mech;
  double s_hmin = 0, s_hmax = 0;  // compressive positive; S_hmin along x, S_Hmax along y
  std::string solver = "direct";
  RelaxationOptions relaxation;
  BreakOptions breaking;
  std::vector<Crack> cracks;
  // Flow (built and run only when the scene injects: DESIGN 3.7).
  double viscosity = 1e-3, fluid_compressibility = 4.5e-10;
  bool cavitation = true;          // FlowParams::cavitation (fluid.cavitation)
  double cavitation_pressure = 0;  // Pa, gauge
  double permeability = 0, porosity = 0.1, rock_compressibility = 0;
  double residual_aperture = 0;
  double flow_stale_factor = 0;          // FlowSolverOptions::stale_tolerance
  bool flow_voids_stay_open = false;     // voids opened in a step stay open until it ends
  double flow_loose_grain_aperture = 0;  // m; FlowLattice::set_free_aperture of loose grains
  struct Injection {
    double x = 0, y = 0, rate = 0;  // m, m, m^3/s over the thickness
  };
  std::vector<Injection> injections;
  // Wellbores (DESIGN 3.5): a line of particles; perforation clusters fed from one
  // wellbore pressure unknown by the active stage's total pump rate.
  struct Cluster {
    double x = 0, y = 0;  // on the well's line (m)
    double angle = 0;     // perforation direction from the x axis (rad)
    int stage = 0;        // index into Well::stages
  };
  struct Stage {
    double start = 0, end = 0;  // s
    double rate = 0;            // total pump rate (m^3/s over the thickness)
    double viscosity = 0;       // Pa s
  };
  struct Well {
    std::string name;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the well's line (m)
    bool cemented = true;                   // else open hole (uncemented)
    double radius = 0;                      // particles within this distance are the wellbore
    double perforation_length = 0;          // total notch length through the well (m)
    bool fixed_after_shut_in = false;       // shut-in: fractures held (propped) or free
    // How a stage's rate reaches its clusters: false: one wellbore pressure, the split
    // comes out of the solve; true: each cluster takes rate / n (limited entry's limit).
    bool equal_split = false;
    std::vector<Cluster> clusters;
    std::vector<Stage> stages;
  };
  std::vector<Well> wells;
  bool has_flow() const { return !injections.empty() || !wells.empty(); }
  double end_time = 60, time_step = 1, max_time_step = 10;
  double time_growth = 1.5;  // step factor after a step without breaks
  int max_breaks_per_time_step = 50;
  int burst_bonds_per_solve = 1;  // bonds per re-solve in a kept unstable burst
  bool stop_at_boundary = false;  // end the run when a wet fracture reaches the container
  int coupling_max_iterations = 30;
  double coupling_tolerance = 1e-4, coupling_relaxation = 0.5;
  CouplingAcceleration coupling_acceleration = CouplingAcceleration::kIqnIls;
  bool coupling_fixed_stress = true;       // measured crack compliance as flow storage
  bool coupling_restart_stagnant = false;  // iqn-ils: drop the history when a step stagnates
  int load_steps = 1;
  int snapshot_every = 1;
};

// Reads and validates a scene; throws common::InputError (FILE:LINE: key: ...) on any
// problem, including combinations the schema alone cannot check (r_min > r_max, domain
// smaller than a particle, a crack outside the domain).
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace fracsim
