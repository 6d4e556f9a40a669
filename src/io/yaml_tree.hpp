// The tree of a YAML document, as the network loader reads it. libyaml parses the text, at about
// 30 MB/s, where yaml-cpp's YAML::Load took 2 000 instructions a byte (0.29 s of the 0.55 s load of
// the 10 226-pipe grid's 1.4 MB) and built its nodes on shared_ptr; the tree here is plain nodes in
// one container. The tree is the one yaml-cpp builds: the same kinds (a plain `~`, `null`, `Null`,
// `NULL` or nothing is null, a quoted one a scalar), scalars and marks (lines and byte columns from
// 0), every alias the node of its anchor, the first document only (tests/unit/yaml_tree_test.cpp
// compares the two node by node on every YAML file in the repository). A text libyaml does not
// accept is handed to YAML::Load, so that what it reports, or the tree it builds where it is the
// more lenient of the two, is what the loader gets: its messages are the ones the loader
// translates. libyaml in turn reads a few texts that yaml-cpp refused, as YAML allows them (a '?'
// inside a plain scalar in a flow mapping); the loader checks what it finds in them as in any file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace surge {

enum class YamlKind { undefined, null, scalar, sequence, map };

// From 0, as YAML::Mark; -1 for a node that has no place in the text (an absent key's).
struct YamlMark {
  int line = -1, column = -1;
};

struct YamlNode;

// A handle on a node of a YamlDocument, or on nothing (an absent key, the value of `undefined`).
// The names are yaml-cpp's, so that the loader reads it as it read YAML::Node.
class YamlValue {
 public:
  YamlValue() = default;
  explicit YamlValue(const YamlNode* node) : node_(node) {}

  YamlKind Type() const;
  bool IsDefined() const { return Type() != YamlKind::undefined; }
  bool IsNull() const { return Type() == YamlKind::null; }
  bool IsScalar() const { return Type() == YamlKind::scalar; }
  bool IsSequence() const { return Type() == YamlKind::sequence; }
  bool IsMap() const { return Type() == YamlKind::map; }
  explicit operator bool() const { return IsDefined(); }
  // The text of a scalar; empty for anything else.
  const std::string& Scalar() const;
  YamlMark Mark() const;
  // Entries of a list, or of a mapping; 0 for anything else.
  std::size_t size() const;
  // The value of the first entry whose key is the scalar `key` (yaml-cpp's lookup); undefined when
  // there is none or this is not a mapping.
  YamlValue operator[](const std::string& key) const;
  // A list's entries, a mapping's (key, value) pairs in the order written; empty otherwise.
  const std::vector<YamlValue>& items() const;
  const std::vector<std::pair<YamlValue, YamlValue>>& entries() const;
  bool is(const YamlValue& other) const { return node_ == other.node_; }

 private:
  const YamlNode* node_ = nullptr;
};

struct YamlNode {
  YamlKind kind = YamlKind::undefined;
  YamlMark mark;
  std::string scalar;
  std::vector<YamlValue> items;
  std::vector<std::pair<YamlValue, YamlValue>> entries;
};

// One parsed document; its values are valid while it lives (it does not move its nodes).
class YamlDocument {
 public:
  // Parses `text` with libyaml, or when libyaml refuses it with YAML::Load (which may throw its
  // YAML::Exception, for the loader to report).
  static YamlDocument parse(const std::string& text);
  // The tree of a yaml-cpp node (for texts that only yaml-cpp accepts, and for the tests).
  static YamlDocument fromYamlCpp(const YAML::Node& root);

  YamlValue root() const { return root_; }
  // Whether libyaml parsed it (false: YAML::Load did).
  bool parsedByLibyaml() const { return parsedByLibyaml_; }

  YamlDocument() = default;
  YamlDocument(YamlDocument&&) = default;
  YamlDocument& operator=(YamlDocument&&) = default;
  YamlDocument(const YamlDocument&) = delete;
  YamlDocument& operator=(const YamlDocument&) = delete;

 private:
  friend class YamlBuilder;
  YamlNode& add(YamlKind kind, YamlMark mark);
  std::deque<YamlNode> nodes_;  // a deque: adding a node moves none of the others
  YamlValue root_;
  bool parsedByLibyaml_ = false;
};

}  // namespace surge
