// A YAML document's tree from libyaml's events, or from yaml-cpp's nodes (yaml_tree.hpp).
#include "io/yaml_tree.hpp"

#include <yaml.h>

#include <map>
#include <string_view>
#include <tuple>

namespace surge {

namespace {

const std::string kEmptyScalar;
const std::vector<YamlValue> kNoItems;
const std::vector<std::pair<YamlValue, YamlValue>> kNoEntries;

// yaml-cpp's IsNullString: what a plain, untagged scalar reads as null.
bool isNullText(const char* text, std::size_t length) {
  const std::string_view value(text, length);
  return value.empty() || value == "~" || value == "null" || value == "Null" || value == "NULL";
}

// yaml-cpp refuses a node this deep (the root is at depth 1, its entries at 2, ...) with the
// DeepRecursion that the loader reports; libyaml keeps its stack on the heap and would go on, so a
// text that deep goes to yaml-cpp.
constexpr std::size_t kRefusedDepth = 500;

// Texts whose structure or marks the two parsers see differently: UTF-16 and UTF-32 (a NUL byte),
// and the line breaks of YAML 1.1 that yaml-cpp reads as plain characters (NEL, LS, PS).
bool onlyYamlCppReadsAlike(const std::string& text) {
  return text.find('\0') != std::string::npos || text.find("\xC2\x85") != std::string::npos ||
         text.find("\xE2\x80\xA8") != std::string::npos || text.find("\xE2\x80\xA9") != std::string::npos;
}

// libyaml counts a mark's index and column in characters and breaks lines at \r too; yaml-cpp, and
// the file:line:col the loader reports, count bytes from the last \n. Converts libyaml's character
// index into yaml-cpp's line and column, moving forward through the text (the events come in the
// order of the text; a step back starts over).
class MarkCursor {
 public:
  explicit MarkCursor(std::string_view text) : text_(text) {}

  YamlMark at(std::size_t characterIndex) {
    if (characterIndex < character_) *this = MarkCursor(text_);
    while (character_ < characterIndex && byte_ < text_.size()) step();
    return {line_, column_};
  }

  // yaml-cpp's mark for a value that is not written ("head:" with nothing after it): that of the
  // next token, past spaces, line breaks and comments.
  YamlMark nextToken(std::size_t characterIndex) {
    at(characterIndex);
    MarkCursor ahead = *this;
    while (ahead.byte_ < text_.size()) {
      const char c = text_[ahead.byte_];
      if (c == '#') {
        while (ahead.byte_ < text_.size() && text_[ahead.byte_] != '\n') ahead.step();
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        ahead.step();
      } else {
        break;
      }
    }
    return {ahead.line_, ahead.column_};
  }

 private:
  // One character: one to four bytes of UTF-8.
  void step() {
    const unsigned char lead = static_cast<unsigned char>(text_[byte_]);
    const std::size_t length = lead < 0x80 ? 1 : lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
    if (lead == '\n') {
      ++line_;
      column_ = 0;
    } else {
      column_ += static_cast<int>(length);
    }
    byte_ += length;
    ++character_;
  }

  std::string_view text_;
  std::size_t character_ = 0, byte_ = 0;
  int line_ = 0, column_ = 0;
};

}  // namespace

YamlKind YamlValue::Type() const { return node_ ? node_->kind : YamlKind::undefined; }
const std::string& YamlValue::Scalar() const { return IsScalar() ? node_->scalar : kEmptyScalar; }
YamlMark YamlValue::Mark() const { return node_ ? node_->mark : YamlMark{}; }
std::size_t YamlValue::size() const {
  if (IsSequence()) return node_->items.size();
  if (IsMap()) return node_->entries.size();
  return 0;
}
YamlValue YamlValue::operator[](const std::string& key) const {
  if (!IsMap()) return {};
  for (const auto& [name, value] : node_->entries) {
    if (name.IsScalar() && name.Scalar() == key) return value;
  }
  return {};
}
const std::vector<YamlValue>& YamlValue::items() const { return IsSequence() ? node_->items : kNoItems; }
const std::vector<std::pair<YamlValue, YamlValue>>& YamlValue::entries() const {
  return IsMap() ? node_->entries : kNoEntries;
}

YamlNode& YamlDocument::add(YamlKind kind, YamlMark mark) {
  YamlNode& node = nodes_.emplace_back();
  node.kind = kind;
  node.mark = mark;
  return node;
}

// Builds a document from libyaml's events: a stack of the open lists and mappings, each mapping
// with the key that waits for its value.
class YamlBuilder {
 public:
  YamlBuilder(YamlDocument& document, std::string_view text) : document_(document), marks_(text) {}

  // False when libyaml refuses the text, or the tree would not be yaml-cpp's (an alias before its
  // anchor, a node as deep as kRefusedDepth): the caller hands the text to yaml-cpp.
  bool build(const std::string& text) {
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) return false;
    struct Release {
      yaml_parser_t& parser;
      ~Release() { yaml_parser_delete(&parser); }
    } release{parser};
    yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()), text.size());
    for (;;) {
      yaml_event_t event;
      if (!yaml_parser_parse(&parser, &event)) return false;
      const int outcome = take(event);
      yaml_event_delete(&event);
      if (outcome < 0) return false;
      if (outcome > 0) break;
    }
    // A text with no document: yaml-cpp's null node, which has no mark.
    if (!document_.root_) document_.root_ = YamlValue(&document_.add(YamlKind::null, {}));
    return open_.empty();
  }

 private:
  struct Open {
    YamlNode* node;
    YamlValue key;  // a mapping's key that waits for its value
    bool hasKey = false;
  };

  YamlMark markOf(const yaml_event_t& event) { return marks_.at(event.start_mark.index); }

  void anchor(const yaml_char_t* name, const YamlNode& node) {
    if (name) anchors_[reinterpret_cast<const char*>(name)] = &node;
  }

  // Hangs a finished node (or a collection just opened) under the innermost open collection.
  void attach(const YamlNode& node) {
    const YamlValue value(&node);
    if (open_.empty()) {
      document_.root_ = value;
      return;
    }
    Open& parent = open_.back();
    if (parent.node->kind == YamlKind::sequence) {
      parent.node->items.push_back(value);
    } else if (!parent.hasKey) {
      parent.key = value;
      parent.hasKey = true;
    } else {
      parent.node->entries.emplace_back(parent.key, value);
      parent.hasKey = false;
    }
  }

  // 0: go on; 1: the first document is complete; −1: hand the text to yaml-cpp.
  int take(const yaml_event_t& event) {
    const bool addsNode = event.type == YAML_SCALAR_EVENT || event.type == YAML_SEQUENCE_START_EVENT ||
                          event.type == YAML_MAPPING_START_EVENT || event.type == YAML_ALIAS_EVENT;
    if (addsNode && open_.size() + 1 >= kRefusedDepth) return -1;
    switch (event.type) {
      case YAML_DOCUMENT_END_EVENT:
      case YAML_STREAM_END_EVENT: return 1;  // YAML::Load reads the first document only
      case YAML_SCALAR_EVENT: {
        const auto& scalar = event.data.scalar;
        const char* text = reinterpret_cast<const char*>(scalar.value);
        const bool plain = scalar.style == YAML_PLAIN_SCALAR_STYLE && scalar.tag == nullptr;
        const bool null = plain && isNullText(text, scalar.length);
        // A value left out (libyaml's empty scalar, which starts where it ends) has the mark yaml-cpp gives it.
        const bool absent = plain && scalar.anchor == nullptr && event.start_mark.index == event.end_mark.index;
        YamlNode& node = document_.add(null ? YamlKind::null : YamlKind::scalar,
                                       absent ? marks_.nextToken(event.start_mark.index) : markOf(event));
        if (!null) node.scalar.assign(text, scalar.length);
        anchor(scalar.anchor, node);
        attach(node);
        return 0;
      }
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT: {
        const bool list = event.type == YAML_SEQUENCE_START_EVENT;
        YamlNode& node = document_.add(list ? YamlKind::sequence : YamlKind::map, markOf(event));
        anchor(list ? event.data.sequence_start.anchor : event.data.mapping_start.anchor, node);
        attach(node);
        open_.push_back({&node, {}, false});
        return 0;
      }
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        if (open_.empty() || open_.back().hasKey) return -1;
        open_.pop_back();
        return 0;
      case YAML_ALIAS_EVENT: {
        const auto found = anchors_.find(reinterpret_cast<const char*>(event.data.alias.anchor));
        if (found == anchors_.end()) return -1;  // yaml-cpp names the unknown anchor
        attach(*found->second);
        return 0;
      }
      default: return 0;  // stream and document start
    }
  }

  YamlDocument& document_;
  MarkCursor marks_;
  std::vector<Open> open_;
  std::map<std::string, const YamlNode*> anchors_;
};

YamlDocument YamlDocument::parse(const std::string& text) {
  if (!onlyYamlCppReadsAlike(text)) {
    // A byte-order mark is not in either parser's marks: the first line starts after it.
    const std::string_view body = std::string_view(text).substr(text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0);
    YamlDocument document;
    if (YamlBuilder(document, body).build(text)) {
      document.parsedByLibyaml_ = true;
      return document;
    }
  }
  return fromYamlCpp(YAML::Load(text));
}

YamlDocument YamlDocument::fromYamlCpp(const YAML::Node& root) {
  YamlDocument document;
  // yaml-cpp's aliases are the same node under two parents (or inside itself: `&a [*a]`), so
  // each of its nodes is converted once. A node has no identity in yaml-cpp's interface; a
  // scalar's text is its own string, and no two lists or two mappings start at one place.
  using Identity = std::tuple<int, int, int, const void*>;
  std::map<Identity, const YamlNode*> converted;
  auto convert = [&](const YAML::Node& node, auto& self) -> YamlValue {
    if (!node.IsDefined()) return {};
    const Identity identity{static_cast<int>(node.Type()), node.Mark().line, node.Mark().column,
                            node.IsScalar() ? static_cast<const void*>(&node.Scalar()) : nullptr};
    if (const auto found = converted.find(identity); found != converted.end()) return YamlValue(found->second);
    YamlKind kind = YamlKind::null;
    if (node.IsScalar()) kind = YamlKind::scalar;
    if (node.IsSequence()) kind = YamlKind::sequence;
    if (node.IsMap()) kind = YamlKind::map;
    YamlNode& copy = document.add(kind, {node.Mark().line, node.Mark().column});
    converted[identity] = &copy;
    if (node.IsScalar()) copy.scalar = node.Scalar();
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) copy.items.push_back(self(item, self));
    }
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) copy.entries.emplace_back(self(it->first, self), self(it->second, self));
    }
    return YamlValue(&copy);
  };
  document.root_ = convert(root, convert);
  return document;
}

}  // namespace surge
