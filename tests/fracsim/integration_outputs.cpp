// cases/quickstart.yaml through the executable: the output folder (result.h5, result.xdmf,
// summary.json) is complete, carries its provenance, and opens in h5py and VTK (Debian's
// /usr/bin/python3; the first python3 on PATH may be a pyenv without those modules).
// One test: the quickstart run (~10 s) is shared by all checks.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include "support/process.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/h5.hpp"
#include "common/summary.hpp"

extern char** environ;

namespace fs = std::filesystem;

using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {

const std::string kFracsim = FRACPIPE_BINARY_DIR "/fracsim/fracsim";
const std::string kScene = FRACPIPE_SOURCE_DIR "/cases/quickstart.yaml";
const std::string kPython = "/usr/bin/python3";
constexpr int kSkipStatus = 77;  // the python snippets exit 77 when a module is missing

struct PyResult {
  int status = -1;
  std::string out, err;
};

// /usr/bin/python3 -c CODE ARGS... (paths go in as arguments, never into the code).
PyResult python(const fs::path& dir, const std::string& tag, const std::string& code,
                const std::vector<std::string>& args) {
  std::vector<std::string> argv{kPython, "-c", code};
  argv.insert(argv.end(), args.begin(), args.end());
  PyResult r;
  const fs::path out = dir / (tag + ".out"), err = dir / (tag + ".err");
  r.status = run_process(argv, out, err, {{"PYTHONDONTWRITEBYTECODE", "1"}});
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// h5py: prints a JSON object with what it read.
const char* kH5pyCheck = R"PY(
import json, sys
try:
    import h5py
except ImportError:
    sys.exit(77)
with h5py.File(sys.argv[1], "r") as f:
    def text(v):
        return v.decode() if isinstance(v, bytes) else str(v)
    out = {
        "units": text(f.attrs["units"]),
        "seed": int(f.attrs["seed"]),
        "version": text(f.attrs["version"]),
        "n_x": int(f["particles/x"].shape[0]),
        "xy_shape": list(f["particles/xy"].shape),
        "n_bonds": int(f["bonds/i"].shape[0]),
        "n_events": int(f["events/time"].shape[0]),
        "n_snapshots": len(f["snapshots"].keys()),
        "r_min": float(f["particles/r"][()].min()),
    }
print(json.dumps(out))
)PY";

// The XDMF index against result.h5: every DataItem points at an existing dataset of the
// declared dimensions and number type. Prints "ok N" (N data items) or the problems.
const char* kXdmfStructure = R"PY(
import os, sys
import xml.etree.ElementTree as ET
try:
    import h5py
except ImportError:
    sys.exit(77)
xdmf = sys.argv[1]
base = os.path.dirname(xdmf)
root = ET.parse(xdmf).getroot()
problems, n = [], 0
for item in root.iter("DataItem"):
    n += 1
    if item.get("Format") != "HDF":
        problems.append("not HDF: %s" % ET.tostring(item)); continue
    fname, _, dset = item.text.strip().partition(":")
    path = os.path.join(base, fname)
    if not os.path.exists(path):
        problems.append("missing file " + fname); continue
    with h5py.File(path, "r") as f:
        if dset not in f:
            problems.append("missing dataset " + dset); continue
        d = f[dset]
        dims = [int(x) for x in item.get("Dimensions").split()]
        if list(d.shape) != dims:
            problems.append("%s: shape %s, Dimensions %s" % (dset, d.shape, dims))
        kind = {"Float": "f", "Int": "i", "UInt": "u"}.get(item.get("NumberType", "Float"))
        if d.dtype.kind != kind or d.dtype.itemsize != int(item.get("Precision", "4")):
            problems.append("%s: dtype %s, NumberType %s Precision %s" % (
                dset, d.dtype, item.get("NumberType"), item.get("Precision")))
for grid in root.iter("Grid"):
    topo = grid.find("Topology")
    geo = grid.find("Geometry")
    if topo is None or geo is None:
        continue
    if topo.get("TopologyType") == "Polyvertex":
        rows = int(geo.find("DataItem").get("Dimensions").split()[0])
        if int(topo.get("NumberOfElements")) != rows:
            problems.append("grid %s: %s vertices, %d points" % (
                grid.get("Name"), topo.get("NumberOfElements"), rows))
print("ok %d" % n if not problems else "\n".join(problems))
)PY";

// ParaView's XDMF reader (Debian's python3-paraview; Debian's python3-vtk9 is built
// without one): prints the point count of the "particles" grid.
const char* kVtkXdmf = R"PY(
import sys
try:
    from paraview.simple import XDMFReader
    from paraview import servermanager
except ImportError:
    sys.exit(77)
r = XDMFReader(FileNames=[sys.argv[1]])
r.UpdatePipeline()
out = servermanager.Fetch(r)
if out is None:
    sys.exit("the XDMF reader produced no output")
def points(obj, name):
    if obj.IsA("vtkCompositeDataSet"):
        for i in range(obj.GetNumberOfBlocks()):
            meta = obj.GetMetaData(i)
            block = obj.GetBlock(i)
            if block is None:
                continue
            if meta is not None and meta.Get(obj.NAME()) == name:
                return block.GetNumberOfPoints()
            n = points(block, name)
            if n is not None:
                return n
        return None
    return obj.GetNumberOfPoints()
n = points(out, "particles")
if n is None:
    sys.exit("no 'particles' grid in the XDMF output")
print(n)
)PY";

TEST(Outputs, QuickstartFolderIsCompleteAndReadable) {
  const fs::path dir = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "integration_outputs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";

  const int rc =
      run_process({kFracsim, "run", kScene, "--out", out.string(), "--quiet"}, dir / "fracsim.out",
                  dir / "fracsim.err", {{"FRACPIPE_CACHE", (dir / "cache").string()}});
  ASSERT_EQ(rc, 0) << slurp(dir / "fracsim.err");

  // The folder: the three files and nothing half-written.
  for (const char* f : {"result.h5", "result.xdmf", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name.rfind(".partial", 0), 0u) << "leftover " << name;
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "leftover " << name;
  }

  // summary.json
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* k : {"version", "seed", "scene_sha256", "particles", "bonds", "broken_bonds",
                        "effects", "timing_s", "elastic"})
    EXPECT_TRUE(j.contains(k)) << "summary.json lacks " << k;
  ASSERT_TRUE(j.contains("elastic"));
  EXPECT_GT(j["elastic"].value("plane_strain_modulus_Pa", 0.0), 0.0);
  ASSERT_TRUE(j["elastic"].contains("poisson_ratio"));
  EXPECT_TRUE(j["elastic"]["poisson_ratio"].is_number());
  EXPECT_EQ(j.at("seed").get<long>(), 7);
  const std::string scene_text = slurp(kScene);
  EXPECT_EQ(j.at("scene_sha256").get<std::string>(), common::sha256_hex(scene_text));
  const long n = j.at("particles").get<long>();
  EXPECT_GT(n, 5000);
  EXPECT_GT(j.at("bonds").get<long>(), n);
  EXPECT_GE(j.at("broken_bonds").get<long>(), 0);
  const auto effects = j.at("effects").get<std::vector<std::string>>();
  for (const char* e : {"mechanics", "in_situ_stress", "flow", "wells"})
    EXPECT_NE(std::find(effects.begin(), effects.end(), e), effects.end()) << e;
  EXPECT_GT(j.at("timing_s").value("total", 0.0), 0.0);
  // Every key, and every key of a fracture entry, is described in docs/fracsim-output.md.
  {
    const std::string doc = slurp(fs::path(FRACPIPE_SOURCE_DIR) / "docs" / "fracsim-output.md");
    for (const auto& [key, value] : j.items())
      EXPECT_NE(doc.find("`" + key + "`"), std::string::npos)
          << "summary.json key " << key << " is not in docs/fracsim-output.md";
    ASSERT_TRUE(j.contains("fractures"));
    for (const auto& f : j["fractures"])
      for (const auto& [key, value] : f.items())
        EXPECT_NE(doc.find("`" + key + "`"), std::string::npos)
            << "fractures[] key " << key << " is not in docs/fracsim-output.md";
  }

  // result.h5 root attributes (C++ reader).
  {
    const common::H5Reader h((out / "result.h5").string());
    EXPECT_EQ(h.read_string_attribute("/", "units"), "SI");
    EXPECT_EQ(h.read_string_attribute("/", "scene"), scene_text);
    EXPECT_EQ(h.read_string_attribute("/", "version"), j.at("version").get<std::string>());
    EXPECT_EQ(h.read_int_attribute("/", "seed"), 7);
    EXPECT_EQ(h.shape("/particles/x"), std::vector<std::size_t>{static_cast<std::size_t>(n)});
  }

  // h5py.
  const PyResult h5py = python(dir, "h5py", kH5pyCheck, {(out / "result.h5").string()});
  if (h5py.status == kSkipStatus) GTEST_SKIP() << kPython << " has no h5py";
  ASSERT_EQ(h5py.status, 0) << h5py.err;
  const nlohmann::json hp = nlohmann::json::parse(h5py.out);
  EXPECT_EQ(hp.at("units"), "SI");
  EXPECT_EQ(hp.at("seed"), 7);
  EXPECT_EQ(hp.at("version"), j.at("version"));
  EXPECT_EQ(hp.at("n_x").get<long>(), n);
  EXPECT_EQ(hp.at("xy_shape"), nlohmann::json::array({n, 2}));
  EXPECT_EQ(hp.at("n_bonds"), j.at("bonds"));
  EXPECT_EQ(hp.at("n_events"), j.at("events"));
  EXPECT_GT(hp.at("n_snapshots").get<long>(), 0);
  EXPECT_GT(hp.at("r_min").get<double>(), 0.0);

  // The XDMF index points at what result.h5 holds.
  const PyResult xs =
      python(dir, "xdmf-structure", kXdmfStructure, {(out / "result.xdmf").string()});
  ASSERT_EQ(xs.status, 0) << xs.err;
  EXPECT_EQ(xs.out.rfind("ok ", 0), 0u) << xs.out;

  // ParaView's XDMF reader (python3-paraview, installed by setup.sh).
  const PyResult vx = python(dir, "vtk", kVtkXdmf, {(out / "result.xdmf").string()});
  if (vx.status == kSkipStatus) {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
    GTEST_SKIP() << kPython << ": paraview.simple is not available (python3-paraview)";
  }
  ASSERT_EQ(vx.status, 0) << vx.out << vx.err;
  EXPECT_EQ(std::stol(vx.out), n) << "particles ParaView read from result.xdmf";
  EXPECT_EQ(vx.err.find("ERROR"), std::string::npos) << vx.err;

  fs::remove_all(dir);
}

}  // namespace
