// Genesis timing: bench_genesis [n_discs ...] (default 5000 20000 50000), r in [0.4, 0.6] m,
// square box sized for porosity 0.18.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fracsim/packing.hpp"

int main(int argc, char** argv) {
  std::vector<long> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::atol(argv[k]));
  if (sizes.empty()) sizes = {5000, 20000, 50000};
  for (long n : sizes) {
    fracsim::PackingParams p;
    const double er2 = (p.r_min * p.r_min + p.r_min * p.r_max + p.r_max * p.r_max) / 3.0;
    const double side = std::sqrt(n * M_PI * er2 / (1 - p.porosity_target));
    p.box.width = p.box.height = side;
    const auto t0 = std::chrono::steady_clock::now();
    const fracsim::Packing pk = fracsim::generate_packing(p);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "n=%zu box=%.2f m time=%.3f s sweeps=%d max_overlap=%.4g porosity=%.4f "
        "coordination=%.3f bonds=%zu shortfall=%d\n",
        pk.size(), side, s, pk.relax_sweeps, pk.max_overlap, pk.porosity, pk.coordination,
        pk.bonds.size(), pk.placement_shortfall);
  }
}
