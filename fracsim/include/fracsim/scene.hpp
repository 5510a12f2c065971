#pragma once
// A fracsim scene: the YAML a user writes, declared key by key (docs/scene-reference.md is
// generated from these declarations by `fracsim keys`).
#include <string>
#include <vector>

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
  std::string boundary =
      "walls";  // or "sneddon_far_field"  // out-of-plane (m): volumes and rates per this height
  PackingParams packing;
  bool packing_cache = true;
  double youngs_modulus = 0, poisson_ratio = 0.25;
  double plane_strain_modulus() const {
    return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  }
  bool calibrate_poisson = true;
  double calibration_strain = 1e-4;
  MechParams mech;
  double s_hmin = 0, s_hmax = 0;  // compressive positive; S_hmin along x, S_Hmax along y
  std::string solver = "direct";
  RelaxationOptions relaxation;
  BreakOptions breaking;
  std::vector<Crack> cracks;
  // Flow (built and run only when the scene injects: DESIGN 3.7).
  double viscosity = 1e-3, fluid_compressibility = 4.5e-10;
  double permeability = 0, porosity = 0.1, rock_compressibility = 0;
  double residual_aperture = 0;
  struct Injection {
    double x = 0, y = 0, rate = 0;  // m, m, m^3/s over the thickness
  };
  std::vector<Injection> injections;
  bool has_flow() const { return !injections.empty(); }
  double end_time = 60, time_step = 1, max_time_step = 10;
  int max_breaks_per_time_step = 50;
  int coupling_max_iterations = 30;
  double coupling_tolerance = 1e-4, coupling_relaxation = 0.5;
  int load_steps = 1;
  int snapshot_every = 1;
};

// Reads and validates a scene; throws common::InputError (FILE:LINE: key: ...) on any
// problem, including combinations the schema alone cannot check (r_min > r_max, domain
// smaller than a particle, a crack outside the domain).
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace fracsim
