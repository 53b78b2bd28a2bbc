// Tests of the strict YAML reader: typed getters return the file's values, and every error case produces
// the exact one-line message `<file>: key '<path>': expected <what>, got <found>`.
#include "perceptive/config/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::writeFixture;

// ------------------------------------------------------------------------------------------ file level

TEST(YamlFile, MissingFileNamesPath) {
  const std::string p = test::testDir().string() + "/does_not_exist.yaml";
  EXPECT_EQ(configError([&] { YamlFile f(p); }),
            p + ": cannot open file (expected a readable YAML file)");
}

TEST(YamlFile, DirectoryIsNotAFile) {
  const std::string p = test::testDir().string();
  EXPECT_EQ(configError([&] { YamlFile f(p); }),
            p + ": cannot open file (expected a readable YAML file)");
}

TEST(YamlFile, SyntaxErrorGivesLineAndColumn) {
  // Line 2 is indented by one space under a scalar value: yaml-cpp reports an illegal map value there.
  const std::string p = writeFixture("bad.yaml", "a: 1\n b: 2\n");
  EXPECT_EQ(configError([&] { YamlFile f(p); }),
            p + ": YAML syntax error at line 2, column 3: illegal map value");
}

TEST(YamlFile, UnterminatedFlowSequence) {
  const std::string p = writeFixture("bad.yaml", "x: 1\ny: [1, 2\nz: 3\n");
  EXPECT_EQ(configError([&] { YamlFile f(p); }),
            p + ": YAML syntax error at line 3, column 2: end of sequence flow not found");
}

TEST(YamlFile, TopLevelMustBeAMap) {
  const std::string empty = writeFixture("empty.yaml", "# only a comment\n");
  EXPECT_EQ(configError([&] { YamlFile f(empty); }),
            empty + ": top level: expected a map, got an empty document");
  const std::string seq = writeFixture("seq.yaml", "- 1\n- 2\n");
  EXPECT_EQ(configError([&] { YamlFile f(seq); }), seq + ": top level: expected a map, got a sequence of 2");
}

TEST(YamlFile, DuplicateKeyAnywhereIsRejected) {
  const std::string p = writeFixture("dup.yaml", "a: 1\nb:\n  c: 1\n  d: 2\n  c: 3\n");
  EXPECT_EQ(configError([&] { YamlFile f(p); }),
            p + ": key 'b.c': duplicate key (expected each key once per map)");
  const std::string top = writeFixture("dup_top.yaml", "a: 1\na: 2\n");
  EXPECT_EQ(configError([&] { YamlFile f(top); }),
            top + ": key 'a': duplicate key (expected each key once per map)");
}

// ------------------------------------------------------------------------------------------ valid reads

TEST(YamlSection, ReadsTypedValues) {
  const std::string p = writeFixture("ok.yaml",
                                     "x: -2.5\n"
                                     "n: 17\n"
                                     "flag: false\n"
                                     "name: trot\n"
                                     "v: [1.0, 2.0, 3.5]\n"
                                     "list: [0.1, 0.2]\n"
                                     "nested: {inner: {deep: 1e-3}}\n"
                                     "kind: slope\n");
  const YamlFile f(p);
  const YamlSection r = f.root();
  EXPECT_EQ(r.number("x"), -2.5);
  EXPECT_EQ(r.integer("n", ValueRange::atLeast(1)), 17);
  EXPECT_FALSE(r.boolean("flag"));
  EXPECT_EQ(r.string("name"), "trot");
  EXPECT_EQ(r.vector3("v"), Eigen::Vector3d(1.0, 2.0, 3.5));
  const std::array<double, 3> a = r.numbers<3>("v", ValueRange::positive());
  EXPECT_EQ(a[2], 3.5);
  EXPECT_EQ(r.numberList("list", ValueRange::unitInterval(), 2), (std::vector<double>{0.1, 0.2}));
  const YamlSection deep = r.section("nested").section("inner");
  EXPECT_EQ(deep.path(), "nested.inner");
  EXPECT_EQ(deep.keyPath("deep"), "nested.inner.deep");
  EXPECT_EQ(deep.number("deep"), 1e-3);
  EXPECT_EQ(r.choice("kind", {"flat", "slope"}), "slope");
  EXPECT_NO_THROW(f.checkNoUnknownKeys());
}

TEST(YamlSection, KeysInFileOrderAndSequenceOfMaps) {
  const std::string p = writeFixture("seq.yaml",
                                     "zeta: 1\nalpha: 2\nmid: 3\n"
                                     "items:\n  - {x: 1}\n  - {x: 2}\n");
  const YamlFile f(p);
  const YamlSection r = f.root();
  EXPECT_EQ(r.keys(), (std::vector<std::string>{"zeta", "alpha", "mid", "items"}));
  const std::vector<YamlSection> items = r.sections("items", 2);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].path(), "items[1]");
  EXPECT_EQ(items[0].number("x"), 1.0);
  EXPECT_EQ(items[1].number("x"), 2.0);
  EXPECT_NO_THROW(f.checkNoUnknownKeys());  // keys() marked every top-level key as known
}

TEST(YamlSection, BooleanSpellings) {
  const std::string p = writeFixture("b.yaml", "a: true\nb: True\nc: FALSE\n");
  const YamlSection r = YamlFile(p).root();
  EXPECT_TRUE(r.boolean("a"));
  EXPECT_TRUE(r.boolean("b"));
  EXPECT_FALSE(r.boolean("c"));
}

// ------------------------------------------------------------------------------- optional keys, defaults

TEST(YamlSection, OptionalKeysFallBackWhenAbsent) {
  const std::string p = writeFixture("opt.yaml", "present: 0.25\n");
  const YamlFile f(p);
  const YamlSection r = f.root();
  EXPECT_EQ(r.numberOr("absent", 7.5, ValueRange::positive()), 7.5);
  EXPECT_EQ(r.numberOr("present", 7.5, ValueRange::positive()), 0.25);
  EXPECT_EQ(r.integerOr("absent_int", -4), -4);
  EXPECT_TRUE(r.booleanOr("absent_flag", true));
  EXPECT_FALSE(r.booleanOr("absent_flag2", false));
  EXPECT_EQ(r.stringOr("absent_name", "fallback"), "fallback");
  EXPECT_FALSE(r.has("absent"));
  EXPECT_TRUE(r.has("present"));
  EXPECT_NO_THROW(f.checkNoUnknownKeys());
}

TEST(YamlSection, OptionalKeyWhenPresentMustStillBeValid) {
  const std::string p = writeFixture("opt.yaml", "gain: -1\nflag: 3\n");
  const YamlSection r = YamlFile(p).root();
  EXPECT_EQ(configError([&] { r.numberOr("gain", 1.0, ValueRange::positive()); }),
            p + ": key 'gain': expected a number > 0, got -1");
  EXPECT_EQ(configError([&] { r.booleanOr("flag", true); }),
            p + ": key 'flag': expected a boolean (true or false), got 3");
}

// ----------------------------------------------------------------------------------------- missing keys

TEST(YamlSection, MissingKeyNamesPathAndExpectation) {
  const std::string p = writeFixture("m.yaml", "grid: {a: 1}\n");
  const YamlSection r = YamlFile(p).root();
  EXPECT_EQ(configError([&] { r.string("urdf"); }), p + ": key 'urdf': missing (expected a string)");
  EXPECT_EQ(configError([&] { r.section("grid").number("resolution_m", ValueRange::positive()); }),
            p + ": key 'grid.resolution_m': missing (expected a number > 0)");
  EXPECT_EQ(configError([&] { r.integer("count", ValueRange::atLeast(1)); }),
            p + ": key 'count': missing (expected an integer >= 1)");
  EXPECT_EQ(configError([&] { r.boolean("enabled"); }),
            p + ": key 'enabled': missing (expected a boolean (true or false))");
  EXPECT_EQ(configError([&] { r.section("impedance"); }), p + ": key 'impedance': missing (expected a map)");
  EXPECT_EQ(configError([&] { r.vector3("kp"); }),
            p + ": key 'kp': missing (expected a sequence of 3 numbers)");
  EXPECT_EQ(configError([&] { r.sections("items", 1); }),
            p + ": key 'items': missing (expected a sequence of at least 1 maps)");
  EXPECT_EQ(configError([&] { r.choice("generator", {"flat", "slope"}); }),
            p + ": key 'generator': missing (expected one of 'flat', 'slope')");
}

// ------------------------------------------------------------------------------------------- wrong types

TEST(YamlSection, WrongTypeEchoesWhatWasFound) {
  const std::string p = writeFixture("t.yaml",
                                     "cycle_s: fast\n"
                                     "quoted: '3'\n"
                                     "map: {a: 1}\n"
                                     "nothing:\n"
                                     "seq: [1, 2]\n"
                                     "flag: yes\n"
                                     "count: 2.5\n"
                                     "big: 1e3\n"
                                     "empty: ''\n"
                                     "scalar: 5\n"
                                     "inf: .inf\n"
                                     "kind: stairs\n");
  const YamlSection r = YamlFile(p).root();
  EXPECT_EQ(configError([&] { r.number("cycle_s"); }), p + ": key 'cycle_s': expected a number, got 'fast'");
  EXPECT_EQ(configError([&] { r.number("quoted"); }), p + ": key 'quoted': expected a number, got '3'");
  EXPECT_EQ(configError([&] { r.number("map"); }), p + ": key 'map': expected a number, got a map");
  EXPECT_EQ(configError([&] { r.number("nothing"); }), p + ": key 'nothing': expected a number, got null");
  EXPECT_EQ(configError([&] { r.number("seq"); }), p + ": key 'seq': expected a number, got a sequence of 2");
  EXPECT_EQ(configError([&] { r.boolean("flag"); }),
            p + ": key 'flag': expected a boolean (true or false), got 'yes'");
  EXPECT_EQ(configError([&] { r.integer("count"); }), p + ": key 'count': expected an integer, got 2.5");
  EXPECT_EQ(configError([&] { r.integer("big"); }), p + ": key 'big': expected an integer, got 1e3");
  EXPECT_EQ(configError([&] { r.string("empty"); }), p + ": key 'empty': expected a string, got ''");
  EXPECT_EQ(configError([&] { r.string("map"); }), p + ": key 'map': expected a string, got a map");
  EXPECT_EQ(configError([&] { r.section("scalar"); }), p + ": key 'scalar': expected a map, got 5");
  EXPECT_EQ(configError([&] { r.number("inf"); }), p + ": key 'inf': expected a finite number, got .inf");
  EXPECT_EQ(configError([&] { r.choice("kind", {"flat", "slope", "blocks"}); }),
            p + ": key 'kind': expected one of 'flat', 'slope', 'blocks', got 'stairs'");
  EXPECT_EQ(configError([&] { r.sections("seq"); }), p + ": key 'seq[0]': expected a map, got 1");
  EXPECT_EQ(configError([&] { r.sections("map"); }),
            p + ": key 'map': expected a sequence of maps, got a map");
}

// ------------------------------------------------------------------------------------------------ ranges

TEST(YamlSection, OutOfRangeStatesTheInterval) {
  const std::string p = writeFixture("r.yaml",
                                     "kp: {HFE: -3}\n"
                                     "zero: 0\n"
                                     "neg: -0.1\n"
                                     "kappa: 1.5\n"
                                     "phase: 1.0\n"
                                     "max: 0.2\n"
                                     "iters: 0\n"
                                     "top: 4\n");
  const YamlSection r = YamlFile(p).root();
  EXPECT_EQ(configError([&] { r.section("kp").number("HFE", ValueRange::positive()); }),
            p + ": key 'kp.HFE': expected a number > 0, got -3");
  EXPECT_EQ(configError([&] { r.number("zero", ValueRange::positive()); }),
            p + ": key 'zero': expected a number > 0, got 0");
  EXPECT_EQ(r.number("zero", ValueRange::nonNegative()), 0.0);
  EXPECT_EQ(configError([&] { r.number("neg", ValueRange::nonNegative()); }),
            p + ": key 'neg': expected a number >= 0, got -0.1");
  EXPECT_EQ(configError([&] { r.number("kappa", ValueRange::unitInterval()); }),
            p + ": key 'kappa': expected a number in [0, 1], got 1.5");
  EXPECT_EQ(configError([&] { r.number("phase", ValueRange::halfOpen(0.0, 1.0)); }),
            p + ": key 'phase': expected a number in [0, 1), got 1.0");
  EXPECT_EQ(configError([&] { r.number("max", ValueRange::above(0.3)); }),
            p + ": key 'max': expected a number > 0.3, got 0.2");
  EXPECT_EQ(configError([&] { r.integer("iters", ValueRange::atLeast(1)); }),
            p + ": key 'iters': expected an integer >= 1, got 0");
  const ValueRange at_most_3{-std::numeric_limits<double>::infinity(), 3.0, true, true};
  EXPECT_EQ(configError([&] { r.number("top", at_most_3); }),
            p + ": key 'top': expected a number <= 3, got 4");
}

TEST(ValueRange, ContainsAndDescribe) {
  EXPECT_TRUE(ValueRange::halfOpen(0.0, 1.0).contains(0.0));
  EXPECT_FALSE(ValueRange::halfOpen(0.0, 1.0).contains(1.0));
  EXPECT_FALSE(ValueRange::any().contains(std::nan("")));
  EXPECT_TRUE(ValueRange::any().contains(-1e300));
  EXPECT_EQ(ValueRange::any().describe(), "");
  EXPECT_EQ(ValueRange::closed(-0.5, 2.0).describe(), "in [-0.5, 2]");
  EXPECT_EQ((ValueRange{0.0, 1.0, false, false}).describe(), "in (0, 1)");
  EXPECT_EQ(YamlSection::formatNumber(0.6), "0.6");
  EXPECT_EQ(YamlSection::formatNumber(1e-6), "1e-06");
  EXPECT_EQ(YamlSection::formatNumber(0.4 + 0.3 + 0.4), "1.1");
  EXPECT_EQ(YamlSection::formatNumber(4294967295.0), "4294967295");
}

// --------------------------------------------------------------------------------------------- sequences

TEST(YamlSection, SequenceLengthAndElementErrorsAreIndexed) {
  const std::string p = writeFixture("s.yaml",
                                     "task:\n"
                                     "  kp: [100, 100]\n"
                                     "  kd: [1, oops, 3]\n"
                                     "  kv: [1, 2, -1]\n"
                                     "  scalar: 5\n"
                                     "list: []\n"
                                     "items:\n  - {x: 1}\n  - 3\n");
  const YamlSection r = YamlFile(p).root();
  const YamlSection t = r.section("task");
  EXPECT_EQ(configError([&] { t.vector3("kp"); }),
            p + ": key 'task.kp': expected a sequence of 3 numbers, got a sequence of 2");
  EXPECT_EQ(configError([&] { t.vector3("kd"); }), p + ": key 'task.kd[1]': expected a number, got 'oops'");
  EXPECT_EQ(configError([&] { t.vector3("kv", ValueRange::nonNegative()); }),
            p + ": key 'task.kv[2]': expected a number >= 0, got -1");
  EXPECT_EQ(configError([&] { t.numbers<2>("scalar"); }),
            p + ": key 'task.scalar': expected a sequence of 2 numbers, got 5");
  EXPECT_EQ(configError([&] { r.numberList("list", ValueRange::any(), 1); }),
            p + ": key 'list': expected a sequence of at least 1 numbers, got a sequence of 0");
  EXPECT_EQ(configError([&] { r.sections("items"); }), p + ": key 'items[1]': expected a map, got 3");
}

// ------------------------------------------------------------------------------------------ unknown keys

TEST(YamlFile, UnknownTopLevelKeyListsAllowedKeys) {
  const std::string p = writeFixture("u.yaml", "a: 1\nb: 2\nc: 3\n");
  const YamlFile f(p);
  f.root().number("a");
  f.root().numberOr("opt", 0.0);  // asked for but absent: still allowed
  f.root().number("c");
  EXPECT_EQ(configError([&] { f.checkNoUnknownKeys(); }), p + ": key 'b': unknown key (allowed: a, opt, c)");
}

TEST(YamlFile, UnknownNestedKey) {
  const std::string p =
      writeFixture("u.yaml", "grid:\n  length_m:\n    x: 1.6\n    extra: 2\n  res: 0.035\n");
  const YamlFile f(p);
  const YamlSection grid = f.root().section("grid");
  grid.section("length_m").number("x");
  grid.number("res");
  EXPECT_EQ(configError([&] { f.checkNoUnknownKeys(); }),
            p + ": key 'grid.length_m.extra': unknown key (allowed: x)");
}

TEST(YamlFile, UnknownKeyInSequenceElementAndUnreadSection) {
  const std::string p = writeFixture("u.yaml", "items:\n  - {x: 1}\n  - {x: 2, y: 3}\n");
  const YamlFile f(p);
  for (const YamlSection& s : f.root().sections("items")) s.number("x");
  EXPECT_EQ(configError([&] { f.checkNoUnknownKeys(); }), p + ": key 'items[1].y': unknown key (allowed: x)");

  const std::string q = writeFixture("v.yaml", "used: 1\nsection: {k: 1}\n");
  const YamlFile g(q);
  g.root().number("used");
  EXPECT_TRUE(g.root().has("section"));  // known, but nothing inside it was read
  EXPECT_EQ(configError([&] { g.checkNoUnknownKeys(); }),
            q + ": key 'section.k': unknown key (allowed: none)");
}

TEST(YamlSection, RequireKeysAmongRejectsOthers) {
  const std::string p = writeFixture("legs.yaml", "legs: {LF: 1, RF: 2, LX: 3}\n");
  const YamlSection legs = YamlFile(p).root().section("legs");
  EXPECT_EQ(configError([&] { legs.requireKeysAmong({"LF", "RF", "LH", "RH"}); }),
            p + ": key 'legs.LX': unknown key (allowed: LF, RF, LH, RH)");
}

TEST(YamlSection, FailFormatsCrossFieldErrors) {
  const std::string p = writeFixture("f.yaml", "score: {a: 1}\n");
  const YamlSection s = YamlFile(p).root().section("score");
  EXPECT_EQ(configError([&] { s.fail("", "a + b = 1", "1.1"); }),
            p + ": key 'score': expected a + b = 1, got 1.1");
  EXPECT_EQ(configError([&] { s.fail("a", "a unique name", "'x'"); }),
            p + ": key 'score.a': expected a unique name, got 'x'");
}

}  // namespace
}  // namespace perceptive
