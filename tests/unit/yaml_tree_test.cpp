// YamlDocument (src/io/yaml_tree.hpp): the tree libyaml's events build is the tree yaml-cpp's
// YAML::Load builds, node by node (kind, scalar text, line and column), on every YAML file in the
// repository and on the forms of YAML a network file may use; a text libyaml refuses goes to
// yaml-cpp, whose error the loader reports.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <yaml-cpp/depthguard.h>

#include "io/yaml_tree.hpp"

namespace surge {
namespace {

std::string readFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

const char* kindName(YamlKind kind) {
  switch (kind) {
    case YamlKind::undefined: return "undefined";
    case YamlKind::null: return "null";
    case YamlKind::scalar: return "scalar";
    case YamlKind::sequence: return "list";
    case YamlKind::map: return "mapping";
  }
  return "?";
}

// Every difference between two trees, one "path: what" line each; `depth` bounds a tree with an
// alias inside its own anchor.
void compareTrees(const YamlValue& expected, const YamlValue& actual, const std::string& path, std::string& differences,
                  int depth = 0) {
  auto differ = [&](const std::string& what) { differences += path + ": " + what + "\n"; };
  if (depth > 50) return;
  if (expected.Type() != actual.Type()) return differ(std::string(kindName(expected.Type())) + " against " + kindName(actual.Type()));
  if (expected.Mark().line != actual.Mark().line || expected.Mark().column != actual.Mark().column) {
    differ("at " + std::to_string(expected.Mark().line) + ":" + std::to_string(expected.Mark().column) + " against " +
           std::to_string(actual.Mark().line) + ":" + std::to_string(actual.Mark().column));
  }
  if (expected.Scalar() != actual.Scalar()) differ("'" + expected.Scalar() + "' against '" + actual.Scalar() + "'");
  if (expected.size() != actual.size()) return differ("size " + std::to_string(expected.size()) + " against " + std::to_string(actual.size()));
  for (std::size_t i = 0; i < expected.items().size(); ++i) {
    compareTrees(expected.items()[i], actual.items()[i], path + "/" + std::to_string(i), differences, depth + 1);
  }
  for (std::size_t i = 0; i < expected.entries().size(); ++i) {
    const auto& [key, value] = expected.entries()[i];
    compareTrees(key, actual.entries()[i].first, path + "/key", differences, depth + 1);
    compareTrees(value, actual.entries()[i].second, path + "/" + (key.IsScalar() ? key.Scalar() : "?"), differences, depth + 1);
  }
}

struct Comparison {
  std::string differences;  // empty when the trees agree
  bool byLibyaml = false;
  std::string yamlCppError, ourError;  // what each threw, if anything
};

Comparison compareWithYamlCpp(const std::string& text) {
  Comparison comparison;
  YamlDocument expected, actual;
  try {
    expected = YamlDocument::fromYamlCpp(YAML::Load(text));
  } catch (const YAML::Exception& error) {
    comparison.yamlCppError = error.what();
  }
  try {
    actual = YamlDocument::parse(text);
    comparison.byLibyaml = actual.parsedByLibyaml();
  } catch (const YAML::Exception& error) {
    comparison.ourError = error.what();
  }
  if (comparison.yamlCppError.empty() && comparison.ourError.empty()) {
    compareTrees(expected.root(), actual.root(), "", comparison.differences);
  }
  return comparison;
}

TEST(YamlTree, EveryYamlFileInTheRepositoryReadsAsYamlCppReadsIt) {
  int files = 0, byLibyaml = 0;
  for (const char* folder : {"networks", "tests", "docs", "examples", "bench"}) {
    const std::filesystem::path root = std::filesystem::path(SURGE_SOURCE_DIR) / folder;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
      if (entry.path().extension() != ".yaml" && entry.path().extension() != ".yml") continue;
      ++files;
      const Comparison comparison = compareWithYamlCpp(readFile(entry.path()));
      EXPECT_EQ(comparison.differences, "") << entry.path();
      EXPECT_EQ(comparison.ourError, comparison.yamlCppError) << entry.path();
      byLibyaml += comparison.byLibyaml;
      // Every network shipped to users takes the fast path.
      if (entry.path().string().find("/networks/") != std::string::npos) {
        EXPECT_TRUE(comparison.byLibyaml) << entry.path();
      }
    }
  }
  EXPECT_GT(files, 50);
  EXPECT_GT(byLibyaml, 40);
}

TEST(YamlTree, TheFormsOfYamlANetworkFileMayUseReadAsYamlCppReadsThem) {
  const char* texts[] = {
      "",
      "# only a comment\n",
      "name: a\n",
      "---\nname: a\n...\n",
      "name: a\n---\nname: b\n",  // the first document only
      "a:\nb: ~\nc: null\nd: Null\ne: NULL\nf: \"null\"\ng: 'null'\nh: !!str null\ni:\n",
      "nodes:\n  - {name: r, type: reservoir, head: 60.0}\n  - name: j\n    type: junction\n    demand:\n",
      "nodes:\n- {name: r, head: 6.0e+1}\n- [1, 2, {a: b}]\n-\n- - x\n  - y\n",
      "text: |\n  two\n  lines\nfolded: >\n  one\n  line\nquoted: \"a\\tb\\u00e9\"\nsingle: 'it''s'\n",
      "plain: a\n  continued\n  here\nflow: {a: 1,\n  b: [x,\n  y]}\n",
      "defaults: &d {friction: steady, dx: 1.0}\npipes:\n  - *d\n  - {name: p, <<: *d}\n",
      "? [a, b]\n: 1\n? {c: d}\n: 2\n",
      "a: 1\na: 2\n",
      "list: [a, , b]\n",
      "empty: {}\nnone: []\n",
      "key with spaces: 1\n\"quoted key\": 2\n? complex\n: 3\n",
      "a: 1 # trailing comment\n# between\nb:   2\n",
      "\xEF\xBB\xBFname: bom\nnext: {a: 1}\n",
      "a: {n: \"V\xC3\xADtkovsk\xC3\xBD\", m: 1}\nb: [\xE2\x82\xAC, x]\n",  // columns count bytes, as yaml-cpp's
      "a: 1\r\nb:\r\n  - x\r\n",
      "a: # nothing\n\n  # still nothing\nb: 1\n",
      "a: {x: }\nb: [x, {y: }]\n",
      "---\n",
      "a: &anchored\nb: !!str\n",
      "a: \xC2\x85" "b\n",  // NEL, a line break to libyaml only
      "a: [1, 2\n",                 // unclosed flow list
      "a: {b: 1\n",                // unclosed flow mapping
      "a:\n  b: 1\n c: 2\n",       // bad indentation
      "a:\n\tb: 1\n",              // tab indentation
      "a: *missing\n",             // alias without anchor
      "a: b: c\n",
      "- a\nb: c\n",
      "a: 'unterminated\n",
  };
  for (const char* text : texts) {
    const Comparison comparison = compareWithYamlCpp(text);
    EXPECT_EQ(comparison.differences, "") << "text:\n" << text;
    EXPECT_EQ(comparison.ourError, comparison.yamlCppError) << "text:\n" << text;
  }
}

// Where the two parsers part: texts that yaml-cpp refused and libyaml reads, as YAML allows (a '?'
// inside a plain scalar in a flow mapping), and an anchor written against a key in a flow mapping,
// whose name yaml-cpp ran on into the ':'. The loader then reports what it finds in the tree (an
// unknown key, a key that is not a name, a value that is not a number) where it reported a syntax
// error or another unknown key: an error either way, at the same line (docs/performance.md).
TEST(YamlTree, WhereTheParsersDifferTheTextIsStillRead) {
  EXPECT_THROW(YAML::Load("a: {b: 1?0, t? ype: x}\n"), YAML::Exception);
  const YamlDocument document = YamlDocument::parse("a: {b: 1?0, t? ype: x}\n");
  ASSERT_TRUE(document.parsedByLibyaml());
  EXPECT_EQ(document.root()["a"]["b"].Scalar(), "1?0");
  EXPECT_EQ(document.root()["a"]["t? ype"].Scalar(), "x");
  const YamlDocument anchored = YamlDocument::parse("a: {x: 1,&length: 100.0}\n");
  ASSERT_EQ(anchored.root()["a"].entries().size(), 2u);
  EXPECT_TRUE(anchored.root()["a"].entries()[1].first.IsNull());  // yaml-cpp: the key '100.0'
  EXPECT_EQ(anchored.root()["a"].entries()[1].second.Scalar(), "100.0");
}

TEST(YamlTree, AnAliasIsTheNodeOfItsAnchor) {
  const YamlDocument document = YamlDocument::parse("a: &shared {x: 1}\nb: *shared\nc: &self [*self]\n");
  ASSERT_TRUE(document.parsedByLibyaml());
  EXPECT_TRUE(document.root()["a"].is(document.root()["b"]));
  EXPECT_TRUE(document.root()["c"].items().at(0).is(document.root()["c"]));  // a list inside itself
}

TEST(YamlTree, NestingIsRefusedWhereYamlCppRefusesIt) {
  const std::string deep = "nodes: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_THROW(YamlDocument::parse(deep), YAML::DeepRecursion);
  // yaml-cpp refuses a node at depth 500 (the root at 1): lists, mappings, a leaf scalar, a value
  // left out; one level less reads alike on both.
  for (int levels : {497, 498, 499}) {
    std::string lists = "a: " + std::string(levels, '[') + std::string(levels, ']') + "\n";
    std::string maps, blockMaps;
    for (int i = 0; i < levels; ++i) maps += "{a: ";
    maps += "1" + std::string(levels, '}') + "\n";
    for (int i = 0; i < levels; ++i) blockMaps += std::string(2 * i, ' ') + "a:\n";
    for (const std::string& text : {lists, maps, blockMaps}) {
      const Comparison comparison = compareWithYamlCpp(text);
      EXPECT_EQ(comparison.differences, "") << levels << " levels";
      EXPECT_EQ(comparison.ourError, comparison.yamlCppError) << levels << " levels";
      if (comparison.yamlCppError.empty()) {
        EXPECT_TRUE(comparison.byLibyaml) << levels << " levels";
      }
    }
  }
}

}  // namespace
}  // namespace surge
