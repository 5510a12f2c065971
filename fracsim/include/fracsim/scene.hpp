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
  int load_steps = 1;
  int snapshot_every = 1;
};

// Reads and validates a scene; throws common::InputError (FILE:LINE: key: ...) on any
// problem, including combinations the schema alone cannot check (r_min > r_max, domain
// smaller than a particle, a crack outside the domain).
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace fracsim
