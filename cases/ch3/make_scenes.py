#!/usr/bin/python3
"""Writes the chapter 3 scenes (seed Tables 3.1 and 3.2) at two resolutions:

  full/  the dissertation's: particle radii 0.4-0.6 ft in 200 ft x 200 ft (~51 000 discs)
  test/  radii 1.6-2.4 ft (~3 200 discs), what the test suite runs

Fixed by the seed: E = 40 GPa, nu = 0.269, 100 nD, porosity 0.1, S_Hmax = 48 MPa along y,
S_hmin = ratio x S_Hmax along x, 50 bbl/min, the viscosities, spacings and treatments.
Chosen here (the seed does not say): critical strain 3e-4 (sd 10%), critical rotation
5e-3 rad, the 100 ft formation height the 2D rate is spread over, pumping times, the
perforation notch (2 well radii + 6 r_max), the wellbore radius (r_max); the two-cluster
simultaneous scenes split the rate equally between the clusters (rate_split: equal, the
limit of limited-entry perforation friction: the seed's section 3.1.1 has both fractures
initiate and grow together, which one shared wellbore pressure does not guarantee: at test
resolution it let one fracture take nearly all the fluid). Run from the
repository root:  cases/ch3/make_scenes.py  (the YAML files are committed).
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
RES = {"full": (0.4, 0.6), "test": (1.6, 2.4)}


def scene(name, doc, wells, ratio=0.9, viscosity=10, modulus=40, strain=3.0e-4, end=180,
          res="test"):
    r0, r1 = RES[res]
    # At full resolution the walls other than the well's are the intact far field: the bonds
    # within 4 ft of them do not break (4 mean diameters; without it packing seed 11 has a
    # weak spot 0.8 m from the right wall that its in-situ stress alone breaks, and that
    # later bursts end the runs at: cases/ch3/README.md).
    margin = ", intact_margin: 4 ft" if res == "full" else ""
    lines = [f"# Chapter 3: {doc}",
             f"# ({res} resolution; written by cases/ch3/make_scenes.py)",
             "seed: 11",
             "domain: {width: 200 ft, height: 200 ft, thickness: 100 ft" + margin + "}",
             f"particles: {{r_min: {r0} ft, r_max: {r1} ft}}",
             "rock:",
             f"  youngs_modulus: {modulus:g} GPa",
             "  poisson_ratio: 0.269",
             "  permeability: 100 nD",
             "  porosity: 0.1",
             f"  critical_strain: {{mean: {strain:.3g}, sd: {strain / 10:.3g}}}",
             "  critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}",
             f"stress: {{s_hmin: {48 * ratio:.4g} MPa, s_hmax: 48 MPa}}",
             f"fluid: {{viscosity: {viscosity:g} cP}}",
             "flow: {residual_aperture: 10 um}",
             "wells:"]
    for w in wells:
        lines += [f"  - name: {w['name']}",
                  f"    from: [10 ft, {w['y']} ft]",
                  f"    to: [190 ft, {w['y']} ft]",
                  f"    completion: {w.get('completion', 'cemented')}",
                  f"    shut_in: {w.get('shut_in', 'free')}",
                  f"    rate_split: {w.get('rate_split', 'pressure')}",
                  "    clusters:"]
        for x, st in w["clusters"]:
            lines.append(f"      - {{at: [{x:g} ft, {w['y']} ft], stage: {st}}}")
        lines.append("    stages:")
        for a, b in w.get("stages", [(0, end)]):
            lines.append(f"      - {{start: {a:g} s, end: {b:g} s, rate: 50 bbl/min}}")
    # At full resolution the runs end when a fracture reaches the container, as the seed's
    # do (and because a wall disc cut loose there is pushed out: 191 m at 21 000 discs).
    stop = ", stop_at_boundary: true" if res == "full" else ""
    lines += [f"time: {{end: {end:g} s, step: 0.5 s, max_step: 5 s{stop}}}",
              "output: {snapshot_every: 10}", ""]
    os.makedirs(os.path.join(HERE, res), exist_ok=True)
    with open(os.path.join(HERE, res, name + ".yaml"), "w") as f:
        f.write("\n".join(lines))


def all_scenes(res):
    # "The horizontal wellbore is located at the bottom of the domain" (seed 3.1.1, 3.1.3):
    # the well's line runs along the bottom row of discs, the wall is its symmetry plane and
    # the fractures grow up into the 200 ft (before 2026-12-17 it sat 20 ft up, and the
    # downward wings reached the wall after 6 m).
    bottom = RES[res][1]
    for s in (40, 60, 80):
        for ratio in (0.9, 0.5):
            cl = [(100 - s / 2, 0), (100 + s / 2, 0)]
            scene(f"two_simultaneous_{s}ft_ratio{ratio}",
                  f"two clusters {s} ft apart pumped together, S_hmin/S_Hmax = {ratio} "
                  "(section 3.1.1, Table 3.1)",
                  [{"name": "W", "y": bottom, "clusters": cl, "rate_split": "equal"}],
                  ratio=ratio, res=res)
    for treat in ("fixed", "free"):
        # The right cluster first for 2 min, 30 s shut-in, then the left one for 2 min.
        scene(f"two_sequential_30ft_{treat}",
              f"two clusters 30 ft apart pumped one after the other, {treat} treatment of the "
              "first fracture after shut-in (section 3.1.2)",
              [{"name": "W", "y": bottom, "clusters": [(115, 0), (85, 1)], "shut_in": treat,
                "stages": [(0, 120), (150, 270)]}], end=270, res=res)
    six = [(100 + 30 * (k - 2.5), 0) for k in range(6)]
    for mu in (10, 800):
        scene(f"six_clusters_{mu}cP",
              f"six clusters 30 ft apart, {mu} cP (sections 3.1.3, 3.1.4.1; 800 cP = 80 x)",
              [{"name": "W", "y": bottom, "clusters": six}], ratio=0.5, viscosity=mu, res=res)
    scene("six_clusters_less_brittle",
          "six clusters, less brittle rock: 0.8 E and a 1.5x larger critical strain "
          "(section 3.1.4.2)",
          [{"name": "W", "y": bottom, "clusters": six}], ratio=0.5, modulus=32,
          strain=4.5e-4, res=res)
    for ratio in (0.5, 0.9, 0.981):
        scene(f"six_clusters_ratio{ratio}_200cP",
              f"six clusters on a central well, S_hmin/S_Hmax = {ratio}, 200 cP "
              "(section 3.1.4.3, Table 3.2)",
              [{"name": "W", "y": 100, "clusters": six}], ratio=ratio, viscosity=200, res=res)
    for comp in ("cemented", "open_hole"):
        scene(f"six_clusters_{comp}",
              f"six clusters on a central {comp.replace('_', ' ')} well, S_hmin = 0.5 S_Hmax "
              "(section 3.1.4.4)",
              [{"name": "W", "y": 100, "clusters": six, "completion": comp}], ratio=0.5,
              res=res)
    for tag, x2 in (("aligned", 100), ("offset_100ft", 150)):
        x1 = 100 if tag == "aligned" else 50
        scene(f"two_laterals_{tag}",
              f"two laterals 120 ft apart, one cluster each, {tag.replace('_', ' ')} "
              "(section 3.2)",
              [{"name": "A", "y": 40, "clusters": [(x1, 0)]},
               {"name": "B", "y": 160, "clusters": [(x2, 0)]}], ratio=0.9, res=res)


for res in RES:
    all_scenes(res)
