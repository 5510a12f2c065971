#include <cmath>
#include <fstream>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "common/config.hpp"
#include "test_util.hpp"

using common::Config;
using common::InputError;
using common::Schema;
namespace dim = common::dim;

namespace {

Schema make_schema() {
  Schema s;
  s.section("rock", "Rock properties");
  auto& e = s.quantity("rock.youngs_modulus", dim::kPressure, "30 GPa", "Young's modulus");
  e.min = 0;
  e.min_exclusive = true;
  auto& nu = s.number("rock.poisson_ratio", 0.25, "Poisson's ratio");
  nu.min = 0;
  nu.max = 0.5;
  s.quantity("rock.permeability", dim::kPermeability, "1 mD", "Permeability");
  s.section("injection", "Pumping schedule");
  s.quantity("injection.rate", dim::kRate, std::nullopt, "Injection rate").required = true;
  s.quantity("injection.stress", dim::kPressure, "48 MPa", "Minimum horizontal stress");
  s.quantity("injection.duration", dim::kTime, std::nullopt, "Pumping time (optional)");
  s.integer("mesh.elements", 100, "Elements per crack").min = 1;
  s.boolean("output.vtk", true, "Write VTK files");
  s.choice("solver.method", {"direct", "relaxation"}, "direct", "Linear solver");
  s.string("name", "run", "Run name");
  s.vector("well.position", dim::kLength, 3, "[0 m, 0 m, 1000 m]", "Perforation position");
  s.list("cracks", "Initial cracks");
  s.quantity("cracks[].length", dim::kLength, "10 m", "Crack length");
  s.quantity("cracks[].angle", dim::kAngle, "0 deg", "Strike");
  s.quantity("cracks[].height", dim::kLength, std::nullopt, "Height (optional)");
  s.integer("seed", 1, "Random seed");
  return s;
}

const char kMinimal[] = "injection:\n  rate: 80 bbl/min\n";

Config load(const std::string& text) {
  return Config::load_string(text, "cfg.yaml", make_schema());
}

// Loads `text` expecting an InputError whose what() starts with `prefix` ("cfg.yaml:3:
// rock.youngs_modulus: ") and contains every string of `parts`.
void expect_error(const std::string& text, const std::string& prefix,
                  std::initializer_list<std::string> parts) {
  try {
    load(text);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.substr(0, prefix.size()), prefix) << what;
    for (const auto& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << what << "\nlacks: " << p;
  }
}

}  // namespace

TEST(ConfigErrors, EmptyFile) {
  expect_error("", "cfg.yaml:1: (document): ", {"empty", "expected a map"});
  expect_error("# only a comment\n\n", "cfg.yaml:1: (document): ", {"empty"});
}

TEST(ConfigErrors, UnreadableFile) {
  try {
    Config::load_file("/nonexistent/dir/case.yaml", make_schema());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/case.yaml: cannot read", 0), 0u)
        << e.what();
  }
}

TEST(ConfigErrors, NotYaml) {
  // yaml-cpp notices the unterminated flow list only at the end (line 3); the error points
  // at the bracket left open and its key.
  expect_error("name: x\nrock: [1, 2\n", "cfg.yaml:2: rock: ", {"not valid YAML"});
  expect_error("rock:\n  a: 1\n b: 2\n", "cfg.yaml:3: (document): ", {"not valid YAML"});
}

TEST(ConfigErrors, TopLevelNotAMap) {
  expect_error("- a\n- b\n", "cfg.yaml:1: (document): ", {"expected a map", "got a list"});
  expect_error("hello\n", "cfg.yaml:1: (document): ", {"expected a map", "\"hello\""});
}

TEST(ConfigErrors, UnknownKeySuggestsCorrection) {
  expect_error(std::string(kMinimal) + "rock:\n  youngs_modulas: 3 GPa\n",
               "cfg.yaml:4: rock.youngs_modulas: ",
               {"unknown key 'youngs_modulas'", "did you mean 'youngs_modulus'?"});
}

TEST(ConfigErrors, UnknownKeyWithoutSuggestionListsKnownKeys) {
  expect_error(std::string(kMinimal) + "rock:\n  zzz: 3\n", "cfg.yaml:4: rock.zzz: ",
               {"unknown key 'zzz'", "known keys here: youngs_modulus, poisson_ratio"});
}

TEST(ConfigErrors, UnknownKeyInWrongSection) {
  expect_error(std::string(kMinimal) + "youngs_modulus: 3 GPa\n",
               "cfg.yaml:3: youngs_modulus: ", {"belongs elsewhere", "rock.youngs_modulus"});
}

TEST(ConfigErrors, UnknownKeyInListItem) {
  expect_error(std::string(kMinimal) + "cracks:\n  - length: 3 m\n  - lenght: 4 m\n",
               "cfg.yaml:5: cracks[1].lenght: ", {"did you mean 'length'?"});
}

TEST(ConfigErrors, MissingRequiredKeyLocatedAtParent) {
  expect_error("name: a\ninjection:\n  stress: 40 MPa\n", "cfg.yaml:2: injection.rate: ",
               {"missing required key 'rate'", "expected a volume rate"});
}

TEST(ConfigErrors, MissingRequiredKeyWhenSectionAbsent) {
  expect_error("name: a\n", "cfg.yaml:1: injection.rate: ", {"missing required key 'rate'"});
}

TEST(ConfigErrors, NullValueCountsAsMissing) {
  expect_error("name: a\ninjection:\n  rate:\n",
               "cfg.yaml:3: injection.rate: ", {"missing required key", "given without a value"});
}

TEST(ConfigErrors, WrongKindMapWhereScalarExpected) {
  expect_error(std::string(kMinimal) + "rock:\n  youngs_modulus:\n    value: 3 GPa\n",
               "cfg.yaml:5: rock.youngs_modulus: ", {"expected a pressure", "got a map"});
}

TEST(ConfigErrors, WrongKindScalarWhereSectionExpected) {
  expect_error(std::string(kMinimal) + "rock: 5\n",
               "cfg.yaml:3: rock: ", {"expected a map of settings", "got \"5\""});
}

TEST(ConfigErrors, WrongKindListExpected) {
  expect_error(std::string(kMinimal) + "cracks: 5\n",
               "cfg.yaml:3: cracks: ", {"expected a list of maps"});
  expect_error(std::string(kMinimal) + "cracks: [5]\n",
               "cfg.yaml:3: cracks[0]: ", {"expected a map", "got \"5\""});
}

TEST(ConfigErrors, WrongUnitDimension) {
  expect_error("injection:\n  rate: 80 bbl/min\n  stress: 40 GPa/s\n",
               "cfg.yaml:3: injection.stress: ",
               {"expected a pressure (e.g. '48 MPa'), got \"40 GPa/s\" which is pressure/time"});
}

TEST(ConfigErrors, BareNumberNeedsUnit) {
  expect_error("injection:\n  rate: 80\n",
               "cfg.yaml:2: injection.rate: ", {"needs a unit", "expected a volume rate"});
}

TEST(ConfigErrors, UnknownUnit) {
  expect_error("injection:\n  rate: 80 bbl/mni\n",
               "cfg.yaml:2: injection.rate: ", {"unknown unit 'mni'", "did you mean 'min'?"});
}

TEST(ConfigErrors, OutOfRangeNamesBoundInDefaultUnit) {
  expect_error(std::string(kMinimal) + "rock:\n  youngs_modulus: -5 GPa\n",
               "cfg.yaml:4: rock.youngs_modulus: ", {"out of range", "must be > 0 GPa", "-5 GPa"});
  expect_error(std::string(kMinimal) + "rock:\n  poisson_ratio: 0.7\n",
               "cfg.yaml:4: rock.poisson_ratio: ", {"must be <= 0.5", "allowed: >= 0, <= 0.5"});
  expect_error(std::string(kMinimal) + "mesh:\n  elements: 0\n",
               "cfg.yaml:4: mesh.elements: ", {"must be >= 1"});
}

TEST(ConfigErrors, NanAndInfRejected) {
  expect_error(std::string(kMinimal) + "rock:\n  poisson_ratio: .nan\n",
               "cfg.yaml:4: rock.poisson_ratio: ", {"not a finite number"});
  expect_error(std::string(kMinimal) + "rock:\n  youngs_modulus: .inf\n",
               "cfg.yaml:4: rock.youngs_modulus: ", {"not a finite number"});
  expect_error(std::string(kMinimal) + "seed: nan\n",
               "cfg.yaml:3: seed: ", {"not a finite number", "expected an integer"});
}

TEST(ConfigErrors, StringNotAmongChoices) {
  expect_error(std::string(kMinimal) + "solver:\n  method: iterative\n",
               "cfg.yaml:4: solver.method: ",
               {"expected one of 'direct' or 'relaxation'", "got \"iterative\""});
  expect_error(std::string(kMinimal) + "solver:\n  method: relaxtion\n",
               "cfg.yaml:4: solver.method: ", {"did you mean 'relaxation'?"});
}

TEST(ConfigErrors, VectorWrongLength) {
  expect_error(std::string(kMinimal) + "well:\n  position: [0 m, 1 m]\n",
               "cfg.yaml:4: well.position: ", {"wrong length", "3 values", "got 2 values"});
  expect_error(std::string(kMinimal) + "well:\n  position: 5 m\n",
               "cfg.yaml:4: well.position: ", {"expected a list of 3 values", "got \"5 m\""});
  expect_error(std::string(kMinimal) + "well:\n  position: [0 m, 1 m, 2 s]\n",
               "cfg.yaml:4: well.position[2]: ", {"expected a length"});
}

TEST(ConfigErrors, WrongIntegerAndBool) {
  expect_error(std::string(kMinimal) + "seed: 3.5\n",
               "cfg.yaml:3: seed: ", {"expected an integer", "\"3.5\""});
  expect_error(std::string(kMinimal) + "output:\n  vtk: maybe\n",
               "cfg.yaml:4: output.vtk: ", {"expected true or false", "\"maybe\""});
}

TEST(ConfigErrors, DuplicateKey) {
  expect_error(std::string(kMinimal) + "seed: 1\nseed: 2\n",
               "cfg.yaml:4: seed: ", {"duplicate key", "line 3"});
}

TEST(Config, DefaultsAndHas) {
  const Config c = load(kMinimal);
  EXPECT_TRUE(c.has("injection.rate"));
  EXPECT_TRUE(c.has("injection"));
  EXPECT_FALSE(c.has("rock"));
  EXPECT_FALSE(c.has("rock.youngs_modulus"));
  EXPECT_FALSE(c.has("injection.duration"));
  EXPECT_DOUBLE_EQ(c.quantity("injection.rate"), 80 * 0.158987294928 / 60);
  EXPECT_EQ(c.quantity("rock.youngs_modulus"), 30e9);
  EXPECT_EQ(c.number("rock.poisson_ratio"), 0.25);
  EXPECT_EQ(c.quantity("injection.stress"), 48e6);
  EXPECT_EQ(c.integer("mesh.elements"), 100);
  EXPECT_TRUE(c.boolean("output.vtk"));
  EXPECT_EQ(c.string("solver.method"), "direct");
  EXPECT_EQ(c.string("name"), "run");
  EXPECT_EQ(c.vector("well.position"), (std::vector<double>{0, 0, 1000}));
  EXPECT_EQ(c.list_size("cracks"), 0u);
  EXPECT_EQ(c.integer("seed"), 1);
  // An optional key without default has no value.
  EXPECT_THROW(c.quantity("injection.duration"), std::logic_error);
}

TEST(Config, ExplicitValues) {
  const Config c = load(
      "injection:\n  rate: 0.1 m^3/s\n  duration: 30 min\nrock:\n  youngs_modulus: 4000000 psi\n"
      "output: {vtk: false}\nsolver:\n  method: relaxation\nname: 'my run'\n"
      "well:\n  position: [1 ft, 2 ft, 3 ft]\nseed: 123456789012\n");
  EXPECT_TRUE(c.has("rock.youngs_modulus"));
  EXPECT_TRUE(c.has("injection.duration"));
  EXPECT_EQ(c.quantity("injection.duration"), 1800);
  EXPECT_DOUBLE_EQ(c.quantity("rock.youngs_modulus"), 4e6 * 6894.757293168361);
  EXPECT_FALSE(c.boolean("output.vtk"));
  EXPECT_EQ(c.string("solver.method"), "relaxation");
  EXPECT_EQ(c.string("name"), "my run");
  EXPECT_DOUBLE_EQ(c.vector("well.position")[2], 3 * 0.3048);
  EXPECT_EQ(c.integer("seed"), 123456789012L);
  EXPECT_EQ(c.location("rock.youngs_modulus").line, 5);
  EXPECT_EQ(c.location("rock").line, 4);
  EXPECT_EQ(c.location("rock.poisson_ratio").line, 0);
}

TEST(Config, ListItems) {
  const Config c = load(std::string(kMinimal) +
                        "cracks:\n  - length: 3 m\n    height: 1 m\n  - angle: 90 deg\n"
                        "  - {length: 5 ft, angle: 0.5 rad}\n");
  ASSERT_EQ(c.list_size("cracks"), 3u);
  EXPECT_TRUE(c.has("cracks"));
  EXPECT_TRUE(c.has("cracks[2]"));
  EXPECT_FALSE(c.has("cracks[3]"));
  EXPECT_EQ(c.quantity("cracks[0].length"), 3);
  EXPECT_EQ(c.quantity("cracks[1].length"), 10);  // default per item
  EXPECT_FALSE(c.has("cracks[1].length"));
  EXPECT_TRUE(c.has("cracks[0].height"));
  EXPECT_FALSE(c.has("cracks[1].height"));
  EXPECT_DOUBLE_EQ(c.quantity("cracks[1].angle"), std::acos(-1.0) / 2);
  EXPECT_DOUBLE_EQ(c.quantity("cracks[2].length"), 5 * 0.3048);
  EXPECT_EQ(c.quantity("cracks[2].angle"), 0.5);
  EXPECT_EQ(c.location("cracks[1]").line, 6);
  EXPECT_EQ(c.location("cracks[1].angle").line, 6);
  EXPECT_THROW(c.quantity("cracks[3].length"), std::logic_error);
  const common::InputError e = c.error("cracks[2].length", "longer than the domain");
  EXPECT_STREQ(e.what(), "cfg.yaml:7: cracks[2].length: longer than the domain");
}

TEST(Config, UndeclaredOrWrongKindLookupIsLogicError) {
  const Config c = load(kMinimal);
  EXPECT_THROW(c.quantity("rock.density"), std::logic_error);
  EXPECT_THROW(c.has("nope"), std::logic_error);
  EXPECT_THROW(c.string("seed"), std::logic_error);
  EXPECT_EQ(c.number("seed"), 1.0);  // integers read as numbers are fine
}

TEST(Config, SuggestUsesEditDistance) {
  const std::vector<std::string> keys = {"youngs_modulus", "poisson_ratio", "permeability"};
  EXPECT_EQ(common::suggest("youngs_modulas", keys), "youngs_modulus");
  EXPECT_EQ(common::suggest("poisson_ration", keys), "poisson_ratio");
  EXPECT_EQ(common::suggest("permaebility", keys), "permeability");  // transposition
  EXPECT_EQ(common::suggest("PERMEABILITY", keys), "permeability");
  EXPECT_EQ(common::suggest("viscosity", keys), "");
  EXPECT_EQ(common::suggest("x", {"m"}), "");
}

TEST(Config, BadDefaultIsProgrammingError) {
  Schema s;
  EXPECT_THROW(s.quantity("a", dim::kPressure, "48 MPa/s", "bad"), std::logic_error);
  EXPECT_THROW(s.choice("b", {"x", "y"}, "z", "not a choice"), std::logic_error);
  EXPECT_THROW(s.vector("c", dim::kLength, 2, "[1 m]", "too short"), std::logic_error);
  EXPECT_THROW(s.quantity("d", dim::kLength, "3", "no unit"), std::logic_error);
}

TEST(Config, DefaultOutsideRangeIsLogicErrorAtLoad) {
  Schema s;
  s.quantity("a", dim::kPressure, "-1 MPa", "below its own minimum").min = 0;
  EXPECT_THROW(Config::load_string("a: 1 MPa\n", "x.yaml", s), std::logic_error);
}

TEST(Config, DuplicateDeclarationIsLogicError) {
  Schema s;
  s.number("a", 1.0, "a");
  EXPECT_THROW(s.number("a", 2.0, "again"), std::logic_error);
  // Declaring a section after its children is fine (it was created implicitly).
  s.number("sec.x", 1.0, "x");
  EXPECT_NO_THROW(s.section("sec", "A section"));
  EXPECT_EQ(s.find("sec")->doc, "A section");
}

TEST(Config, CopyableAndOutlivesSchema) {
  Config copy;
  {
    const Config c = load(kMinimal);
    copy = c;
  }
  EXPECT_EQ(copy.quantity("injection.stress"), 48e6);
  EXPECT_EQ(copy.file(), "cfg.yaml");
  EXPECT_EQ(copy.text(), kMinimal);
}

TEST(Config, LoadFile) {
  const std::string path = common_test::scratch_dir() + "/case.yaml";
  std::ofstream(path) << kMinimal << "rock:\n  youngs_modulus: 3 GPa\n";
  const Config c = Config::load_file(path, make_schema());
  EXPECT_EQ(c.quantity("rock.youngs_modulus"), 3e9);
  EXPECT_EQ(c.file(), path);
  std::ofstream(path) << kMinimal << "rock:\n  youngs_modulus: 3 GPa/s\n";
  try {
    Config::load_file(path, make_schema());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":4: rock.youngs_modulus: ", 0), 0u) << e.what();
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.key_path(), "rock.youngs_modulus");
  }
}

TEST(Config, EffectiveYamlListsAllLeavesAndReloads) {
  const Config c = load(std::string(kMinimal) +
                        "rock:\n  youngs_modulus: 3 GPa\nname: \"a \\\"quoted\\\" name\"\n"
                        "cracks:\n  - length: 2 ft\n  - {}\n");
  const std::string y = c.effective_yaml();
  for (const char* key :
       {"youngs_modulus: 3000000000 Pa\n", "poisson_ratio: 0.25  # default",
        "stress: 48000000 Pa  # default", "method: \"direct\"", "elements: 100", "vtk: true",
        "position: [0 m, 0 m, 1000 m]", "- length: 0.6096 m", "# duration: (not set)", "seed: 1"})
    EXPECT_NE(y.find(key), std::string::npos) << key << "\n" << y;
  const Config again = Config::load_string(y, "effective.yaml", make_schema());
  EXPECT_EQ(again.quantity("rock.youngs_modulus"), 3e9);
  EXPECT_EQ(again.quantity("injection.rate"), c.quantity("injection.rate"));
  EXPECT_EQ(again.string("name"), "a \"quoted\" name");
  EXPECT_EQ(again.list_size("cracks"), 2u);
  EXPECT_EQ(again.quantity("cracks[0].length"), c.quantity("cracks[0].length"));
  EXPECT_EQ(again.vector("well.position"), c.vector("well.position"));
}

TEST(Config, ReferenceMarkdown) {
  const std::string md = make_schema().reference_markdown("Case file");
  EXPECT_EQ(md.rfind("# Case file\n", 0), 0u);
  EXPECT_NE(md.find("| key | kind/unit | default | range/choices | doc |"), std::string::npos);
  EXPECT_NE(md.find("| `rock.youngs_modulus` | pressure [Pa] | `30 GPa` | > 0 GPa | Young's "
                    "modulus |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `injection.rate` | volume rate [m^3/s] | **required** |"),
            std::string::npos);
  EXPECT_NE(md.find("`direct`, `relaxation`"), std::string::npos);
  EXPECT_NE(md.find("`cracks[].length`"), std::string::npos);
}
