// YAML network file → NetworkDefinition. Keeps going after an error so that every problem in the
// file is reported in one pass, each with file:line:col, what is wrong and what was expected.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "io/yaml_tree.hpp"
#include "surge/loader.hpp"
#include "surge/valve_maneuver.hpp"
#include "surge/weighting.hpp"

namespace surge {
namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + names[i];
  return text;
}

// Shared state of one file read: its name and the diagnostics so far.
struct ReadContext {
  std::string file;
  DiagnosticList diagnostics;

  SourceLocation at(const YamlValue& node) const {
    const YamlMark mark = node.Mark();
    if (mark.line < 0) return {file, 0, 0};
    return {file, mark.line + 1, mark.column + 1};
  }
  void error(const YamlValue& node, std::string message) { diagnostics.error(at(node), std::move(message)); }
};

std::string describeKind(const YamlValue& node) {
  switch (node.Type()) {
    case YamlKind::map: return "a mapping";
    case YamlKind::sequence: return "a list";
    case YamlKind::null: return "nothing";
    case YamlKind::scalar: return "'" + node.Scalar() + "'";
    default: return "an undefined value";
  }
}

// A scalar as yaml-cpp converts it (YAML::convert<T>: numbers through a stream, booleans from
// true/yes/on and their kin), so that the file reads as it did when yaml-cpp parsed it.
template <class T>
bool decodeScalar(const YamlValue& value, T& result) {
  return value.IsScalar() && YAML::convert<T>::decode(YAML::Node(value.Scalar()), result);
}

// Units are written "m", "m/s", ... or, for pure numbers, "-" with an optional note such as
// "- (Courant number)"; the two read differently in a sentence.
bool dimensionless(const std::string& unit) { return !unit.empty() && unit.front() == '-'; }
std::string inUnit(const std::string& unit) {
  if (!dimensionless(unit)) return " in " + unit;
  return unit.size() > 2 ? " " + unit.substr(2) : " (dimensionless)";
}
std::string withUnit(const std::string& value, const std::string& unit) {
  return dimensionless(unit) ? value : value + " " + unit;
}

// Reads one YAML mapping: reports unknown keys (with a "did you mean"), missing and wrongly typed
// values. Every accessor returns an empty optional after reporting a problem.
class MapReader {
 public:
  MapReader(ReadContext& context, const YamlValue& map, std::string what, std::vector<std::string> knownKeys)
      : context_(context), map_(map), what_(std::move(what)), known_(std::move(knownKeys)) {
    if (!map_.IsMap()) {
      context_.error(map_, what_ + " must be a mapping of keys to values (got " + describeKind(map_) + ")");
      valid_ = false;
      return;
    }
    std::map<std::string, SourceLocation> firstSeen;
    for (auto it = map_.entries().begin(); it != map_.entries().end(); ++it) {
      if (!it->first.IsScalar()) {
        // A list or mapping used as a key ("? [a, b]: 1") has no name to report or look up.
        context_.error(it->first, "a key in " + what_ + " must be a plain name (got " + describeKind(it->first) +
                                      "; expected one of: " + joinNames(known_) + ")");
        continue;
      }
      const std::string key = it->first.Scalar();
      // YAML keeps both entries of a repeated key but lookups see only the first, so the second
      // value would be silently ignored.
      const auto [first, inserted] = firstSeen.emplace(key, context_.at(it->first));
      if (!inserted) {
        context_.error(it->first, "duplicate key '" + key + "' in " + what_ + ", first given at " +
                                      formatLocation(first->second) + " (expected each key once)");
        continue;
      }
      entries_.emplace_back(key, it->second);
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string message = "unknown key '" + key + "' in " + what_;
      const std::string suggestion = closestName(key, known_);
      if (!suggestion.empty()) {
        message += "; did you mean '" + suggestion + "'?";
        misspelt_.insert(suggestion);
      }
      message += " (expected one of: " + joinNames(known_) + ")";
      context_.error(it->first, message);
    }
  }

  bool valid() const { return valid_; }
  bool has(const std::string& key) const {
    const YamlValue& entry = value(key);
    return valid_ && entry && !entry.IsNull();
  }
  YamlValue node(const std::string& key) const { return valid_ ? value(key) : YamlValue(); }
  SourceLocation locationOf(const std::string& key) const {
    return has(key) ? context_.at(value(key)) : context_.at(map_);
  }
  SourceLocation location() const { return context_.at(map_); }

  // A key written with nothing after it ("head:"): present, but its value is null.
  bool blank(const std::string& key) const {
    const YamlValue& entry = value(key);
    return valid_ && entry && entry.IsNull();
  }

  void missing(const std::string& key, const std::string& expected) {
    if (blank(key)) {
      context_.error(keyNode(key), "'" + key + "' in " + what_ + " has no value (expected " + expected + ")");
      return;
    }
    // A misspelt key was already reported with "did you mean '<key>'"; saying the key is missing
    // as well would report the same mistake twice.
    if (misspelt_.count(key)) return;
    context_.error(map_, what_ + " is missing '" + key + "' (expected " + expected + ")");
  }

  // An empty value is an error even for an optional key: leaving the key out gives the default,
  // writing it without a value is more likely a value that was forgotten.
  std::optional<std::string> text(const std::string& key, bool required, const std::string& expected = "a name") {
    if (!has(key)) {
      if ((required || blank(key)) && valid_) missing(key, expected);
      return std::nullopt;
    }
    const YamlValue& value = this->value(key);
    if (!value.IsScalar()) {
      context_.error(value, "'" + key + "' in " + what_ + " must be a single value (got " + describeKind(value) + ")");
      return std::nullopt;
    }
    return value.Scalar();
  }

  // The name of a node, pipe or probe (`defining`), or a reference to one. Each defined name becomes
  // an HDF5 group in results.h5, where "/" separates groups and "." is the group itself; without
  // this check such a name passes `check` and the run fails only when writing its results.
  std::optional<std::string> name(const std::string& key, bool required, bool defining) {
    std::optional<std::string> word = text(key, required);
    if (!word) return word;
    if (word->empty()) {
      context_.error(value(key), "'" + key + "' in " + what_ + " is an empty name (expected a name)");
      return std::nullopt;
    }
    if (defining && word->find('/') != std::string::npos) {
      context_.error(value(key), "'" + key + "' in " + what_ + " contains '/' (expected a name without '/', as " +
                                    "each name becomes a group in results.h5)");
      return std::nullopt;
    }
    if (defining && *word == ".") {
      context_.error(value(key), "'" + key + "' in " + what_ + " is '.' (expected another name, as each name " +
                                    "becomes a group in results.h5)");
      return std::nullopt;
    }
    return word;
  }

  // A finite number in SI units; `positive` rejects zero and negative values, `nonNegative` negatives.
  enum class Sign { any, positive, nonNegative };
  std::optional<double> number(const std::string& key, bool required, Sign sign, const std::string& unit) {
    if (!has(key)) {
      if ((required || blank(key)) && valid_) missing(key, "a number" + inUnit(unit));
      return std::nullopt;
    }
    return numberFrom(context_, value(key), "'" + key + "' in " + what_, sign, unit);
  }

  static std::optional<double> numberFrom(ReadContext& context, const YamlValue& value, const std::string& what,
                                          Sign sign, const std::string& unit) {
    double number = 0.0;
    if (!decodeScalar(value, number)) {
      context.error(value, what + " must be a number" + inUnit(unit) + " (got " + describeKind(value) + ")");
      return std::nullopt;
    }
    if (!std::isfinite(number)) {
      context.error(value, what + " must be a finite number" + inUnit(unit) + " (got " + value.Scalar() + ")");
      return std::nullopt;
    }
    if (sign == Sign::positive && !(number > 0.0)) {
      context.error(value, what + " must be positive (got " + withUnit(value.Scalar(), unit) + ")");
      return std::nullopt;
    }
    if (sign == Sign::nonNegative && number < 0.0) {
      context.error(value, what + " must not be negative (got " + withUnit(value.Scalar(), unit) + ")");
      return std::nullopt;
    }
    return number;
  }

  std::optional<int> positiveInteger(const std::string& key) {
    if (!has(key)) {
      if (blank(key)) missing(key, "a whole number ≥ 1");
      return std::nullopt;
    }
    const YamlValue& value = this->value(key);
    long long count = 0;
    if (!decodeScalar(value, count) || count < 1 || count > 100000000) {
      context_.error(value, "'" + key + "' in " + what_ + " must be a whole number ≥ 1 (got " + describeKind(value) + ")");
      return std::nullopt;
    }
    return static_cast<int>(count);
  }

  // A whole number ≥ 0 (counts such as steps).
  std::optional<int> count(const std::string& key) {
    if (!has(key)) {
      if (blank(key)) missing(key, "a whole number ≥ 0");
      return std::nullopt;
    }
    const YamlValue& value = this->value(key);
    long long number = 0;
    if (!decodeScalar(value, number) || number < 0 || number > 100000000) {
      context_.error(value, "'" + key + "' in " + what_ + " must be a whole number ≥ 0 (got " + describeKind(value) + ")");
      return std::nullopt;
    }
    return static_cast<int>(number);
  }

  // true or false.
  std::optional<bool> flag(const std::string& key) {
    if (!has(key)) {
      if (blank(key)) missing(key, "true or false");
      return std::nullopt;
    }
    const YamlValue& value = this->value(key);
    bool result = false;
    if (!decodeScalar(value, result)) {
      context_.error(value, "'" + key + "' in " + what_ + " must be true or false (got " + describeKind(value) + ")");
      return std::nullopt;
    }
    return result;
  }

  // One of a fixed set of names; an unknown name lists the known ones.
  template <class Enum>
  std::optional<Enum> choice(const std::string& key, std::optional<Enum> (*fromName)(const std::string&),
                             const std::vector<std::string>& names) {
    const std::optional<std::string> word = text(key, false, "one of: " + joinNames(names));
    if (!word) return std::nullopt;
    if (std::optional<Enum> value = fromName(*word)) return value;
    std::string message = "unknown " + key + " '" + *word + "' in " + what_;
    const std::string suggestion = closestName(*word, names);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    context_.error(value(key), message + " (expected one of: " + joinNames(names) + ")");
    return std::nullopt;
  }

 private:
  // The value of `key`, or an undefined value when the mapping has no such key. Looked up in the
  // entries read once by the constructor, which hold each key's first entry only.
  const YamlValue& value(const std::string& key) const {
    static const YamlValue absent;
    for (const auto& [name, entry] : entries_) {
      if (name == key) return entry;
    }
    return absent;
  }

  // The key itself, for problems with a value that has no position of its own.
  YamlValue keyNode(const std::string& key) const {
    for (const auto& [name, entry] : map_.entries()) {
      if (name.IsScalar() && name.Scalar() == key) return name;
    }
    return map_;
  }

  ReadContext& context_;
  YamlValue map_;
  std::string what_;
  std::vector<std::string> known_;
  std::vector<std::pair<std::string, YamlValue>> entries_;  // each key's first entry, in file order
  std::set<std::string> misspelt_;  // known keys suggested for an unknown key
  bool valid_ = true;
};

using Sign = MapReader::Sign;

std::optional<NodeKind> nodeKindFromName(const std::string& name) {
  if (name == "reservoir") return NodeKind::reservoir;
  if (name == "junction") return NodeKind::junction;
  if (name == "dead_end") return NodeKind::dead_end;
  if (name == "end_valve") return NodeKind::end_valve;
  if (name == "inline_valve") return NodeKind::inline_valve;
  return std::nullopt;
}
const std::vector<std::string> kNodeKindNames = {"reservoir", "junction", "dead_end", "end_valve", "inline_valve"};

std::optional<ManeuverDefinition::Kind> maneuverKindFromName(const std::string& name) {
  using Kind = ManeuverDefinition::Kind;
  if (name == "none") return Kind::none;
  if (name == "instantaneous") return Kind::instantaneous;
  if (name == "linear") return Kind::linear;
  if (name == "power") return Kind::power;
  if (name == "table") return Kind::table;
  return std::nullopt;
}
const std::vector<std::string> kManeuverNames = {"none", "instantaneous", "linear", "power", "table"};

// A list of at least two [time s, value] pairs with increasing times (maneuver openings, reservoir
// heads). `key` and `what` (its owner) name the list in messages; values are non-negative unless the unit is "m".
std::vector<std::pair<double, double>> readTimeTable(ReadContext& context, const YamlValue& list, const std::string& key,
                                                     const std::string& what, const std::string& valueName,
                                                     const std::string& unit) {
  std::vector<std::pair<double, double>> table;
  const std::string pair = "[time s, " + valueName + " " + unit + "]";
  if (!list.IsSequence() || list.size() < 2) {
    context.error(list, "'" + key + "' of " + what + " must be a list of at least two " + pair + " pairs (got " +
                            describeKind(list) + ")");
    return table;
  }
  const Sign valueSign = unit == "m" ? Sign::any : Sign::nonNegative;
  double previousTime = -INFINITY;
  std::string previousTimeText;  // as written, for the message
  for (const YamlValue& point : list.items()) {
    if (!point.IsSequence() || point.size() != 2) {
      context.error(point, "each point of " + what + " must be a pair " + pair + " (got " + describeKind(point) + ")");
      continue;
    }
    const YamlValue& timeEntry = point.items()[0];
    const auto time = MapReader::numberFrom(context, timeEntry, "a point time", Sign::nonNegative, "s");
    const auto value = MapReader::numberFrom(context, point.items()[1], "a point " + valueName, valueSign, unit);
    if (!time || !value) continue;
    if (!(*time > previousTime)) {
      context.error(timeEntry, "point times of " + what + " must increase (got " + timeEntry.Scalar() + " s after " +
                                   previousTimeText + " s)");
    }
    previousTime = *time;
    previousTimeText = timeEntry.Scalar();
    table.emplace_back(*time, *value);
  }
  return table;
}

ManeuverDefinition readManeuver(ReadContext& context, const YamlValue& yaml, const std::string& owner) {
  using Kind = ManeuverDefinition::Kind;
  ManeuverDefinition maneuver;
  maneuver.location = context.at(yaml);
  const std::string what = "the maneuver of " + owner;
  // Read the type first so the set of allowed keys can depend on it.
  std::optional<Kind> kind;
  if (yaml.IsMap() && yaml["type"] && yaml["type"].IsScalar()) kind = maneuverKindFromName(yaml["type"].Scalar());
  std::vector<std::string> keys = {"type"};
  if (kind == Kind::instantaneous) keys.push_back("time");
  if (kind == Kind::linear || kind == Kind::power) keys.insert(keys.end(), {"start", "end", "final_opening"});
  if (kind == Kind::power) keys.push_back("exponent");
  if (kind == Kind::table) keys.push_back("points");
  if (!kind) keys.insert(keys.end(), {"time", "start", "end", "exponent", "final_opening", "points"});
  MapReader reader(context, yaml, what, keys);
  if (!reader.valid()) return maneuver;
  if (!reader.has("type")) {
    reader.missing("type", "one of " + joinNames(kManeuverNames));
    return maneuver;
  }
  const std::optional<Kind> chosen = reader.choice<Kind>("type", maneuverKindFromName, kManeuverNames);
  if (!chosen) return maneuver;
  maneuver.kind = *chosen;
  switch (maneuver.kind) {
    case Kind::none: break;
    case Kind::instantaneous:
      maneuver.startTime = reader.number("time", true, Sign::nonNegative, "s").value_or(0.0);
      maneuver.endTime = maneuver.startTime;
      break;
    case Kind::linear:
    case Kind::power: {
      const auto start = reader.number("start", true, Sign::nonNegative, "s");
      const auto end = reader.number("end", true, Sign::nonNegative, "s");
      if (start && end && !(*end > *start)) {
        context.error(yaml["end"], "'end' of " + what + " must be later than 'start' (got " + yaml["end"].Scalar() +
                                       " s ≤ " + yaml["start"].Scalar() + " s)");
      }
      maneuver.startTime = start.value_or(0.0);
      maneuver.endTime = end.value_or(0.0);
      if (maneuver.kind == Kind::power) {
        maneuver.exponent = reader.number("exponent", true, Sign::positive, "- (dimensionless)").value_or(1.0);
      }
      const auto finalOpening = reader.number("final_opening", false, Sign::nonNegative, "- (fraction of the initial opening)");
      maneuver.finalOpening = finalOpening.value_or(0.0);
      break;
    }
    case Kind::table: {
      const YamlValue points = reader.node("points");
      if (!reader.has("points")) {
        reader.missing("points", "a list of [time s, opening -] pairs");
        break;
      }
      maneuver.points = readTimeTable(context, points, "points", what, "opening", "-");
      break;
    }
  }
  return maneuver;
}

// Whether a node or pipe entry has a usable name for its messages ("pipe 'p'" rather than "a pipe").
bool hasPlainName(const YamlValue& yaml) {
  return yaml.IsMap() && yaml["name"] && yaml["name"].IsScalar() && !yaml["name"].Scalar().empty();
}

void readNode(ReadContext& context, const YamlValue& yaml, NetworkDefinition& network) {
  NodeDefinition node;
  node.location = context.at(yaml);
  std::optional<NodeKind> kind;
  if (yaml.IsMap() && yaml["type"] && yaml["type"].IsScalar()) kind = nodeKindFromName(yaml["type"].Scalar());
  std::vector<std::string> keys = {"name", "type", "elevation"};
  const std::vector<std::string> valveKeys = {"initial_flow", "loss_coefficient", "diameter", "maneuver"};
  if (kind == NodeKind::reservoir) keys.push_back("head");
  if (kind == NodeKind::junction) keys.insert(keys.end(), {"demand", "emitter_coefficient"});
  if (kind == NodeKind::end_valve || kind == NodeKind::inline_valve) keys.insert(keys.end(), valveKeys.begin(), valveKeys.end());
  if (!kind) {
    keys.insert(keys.end(), {"head", "demand", "emitter_coefficient"});
    keys.insert(keys.end(), valveKeys.begin(), valveKeys.end());
  }
  const std::string label = hasPlainName(yaml) ? "node '" + yaml["name"].Scalar() + "'" : "a node";
  MapReader reader(context, yaml, label, keys);
  if (!reader.valid()) return;
  node.name = reader.name("name", true, true).value_or("");
  if (!reader.has("type")) {
    reader.missing("type", "one of " + joinNames(kNodeKindNames));
    return;
  }
  const std::optional<NodeKind> chosen = reader.choice<NodeKind>("type", nodeKindFromName, kNodeKindNames);
  if (!chosen) return;
  node.kind = *chosen;
  node.elevation = reader.number("elevation", false, Sign::any, "m").value_or(0.0);
  switch (node.kind) {
    case NodeKind::reservoir:
      // `head: 50` or `head: [[0, 50], [2, 55]]`, a table of (t s, H m) points.
      if (reader.has("head") && reader.node("head").IsSequence()) {
        node.headTable = readTimeTable(context, reader.node("head"), "head", "the head table of " + label, "head", "m");
        node.head = node.headTable.empty() ? 0.0 : interpolateTable(node.headTable, 0.0);
      } else {
        node.head = reader.number("head", true, Sign::any, "m").value_or(0.0);
      }
      break;
    case NodeKind::junction:
      node.demand = reader.number("demand", false, Sign::any, "m³/s").value_or(0.0);
      node.emitterCoefficient = reader.number("emitter_coefficient", false, Sign::positive, "m^2.5/s").value_or(0.0);
      break;
    case NodeKind::dead_end: break;
    case NodeKind::end_valve:
    case NodeKind::inline_valve:
      // Q0 either fixed (the seed's style) or following from a loss coefficient and the steady state.
      if (reader.has("initial_flow") && reader.has("loss_coefficient")) {
        context.error(reader.node("loss_coefficient"), label + " gives both 'initial_flow' and 'loss_coefficient' "
                                                               "(expected one of them)");
      } else if (reader.has("loss_coefficient")) {
        node.lossCoefficient = reader.number("loss_coefficient", true, Sign::positive, "- (dimensionless)");
      } else if (reader.has("initial_flow") || reader.blank("initial_flow")) {
        node.initialFlow = reader.number("initial_flow", true, Sign::positive, "m³/s").value_or(0.0);
      } else {
        context.error(yaml, label + " has neither 'initial_flow' nor 'loss_coefficient' (expected one of them: Q0 "
                                    "in m³/s, or K (-) so that the steady state gives Q0)");
      }
      node.valveDiameter = reader.number("diameter", false, Sign::positive, "m");
      if (reader.has("diameter") && !reader.has("loss_coefficient")) {
        context.error(reader.node("diameter"), "'diameter' of " + label + " is used only with 'loss_coefficient' "
                                                  "(expected it together with a loss coefficient, or no diameter)");
      }
      if (reader.has("maneuver")) {
        node.maneuver = readManeuver(context, reader.node("maneuver"), label);
      } else {
        // "maneuver:" with nothing after it would otherwise leave the valve open for the whole run.
        if (reader.blank("maneuver")) {
          reader.missing("maneuver", "a mapping with 'type', one of " + joinNames(kManeuverNames));
        }
        node.maneuver.location = reader.location();
      }
      break;
  }
  network.nodes.push_back(std::move(node));
}

// The name itself when it is one of the shipped Zielke exponential-sum sets (for MapReader::choice).
std::optional<std::string> shippedWeightingSet(const std::string& name) {
  if (zielkeWeightingSet(name)) return name;
  return std::nullopt;
}

// `friction: <model>` or `friction: {model: <model>, <options of that model>}` (docs/friction.md).
std::optional<FrictionDefinition> readFriction(ReadContext& context, MapReader& owner, const std::string& ownerLabel) {
  if (!owner.has("friction")) {
    if (owner.blank("friction")) owner.missing("friction", "a model name or a mapping with 'model'");
    return std::nullopt;
  }
  FrictionDefinition friction;
  friction.location = owner.locationOf("friction");
  const YamlValue yaml = owner.node("friction");
  if (!yaml.IsMap()) {
    const std::optional<FrictionModel> model = owner.choice<FrictionModel>("friction", frictionFromName, knownFrictionNames());
    if (!model) return std::nullopt;
    friction.model = *model;
    return friction;
  }
  // The allowed options depend on the model, so read it first.
  std::optional<FrictionModel> model;
  if (yaml["model"] && yaml["model"].IsScalar()) model = frictionFromName(yaml["model"].Scalar());
  std::vector<std::string> keys = {"model"};
  if (!model || isConvolution(*model)) keys.push_back("update");
  if (!model || *model == FrictionModel::zielke) keys.push_back("weights");
  if (!model || *model == FrictionModel::vardy_brown) keys.push_back("wall");
  if (!model || *model == FrictionModel::iab) keys.push_back("coefficient");
  MapReader reader(context, yaml, "the friction of " + ownerLabel, keys);
  if (!reader.valid()) return std::nullopt;
  if (!reader.has("model")) {
    reader.missing("model", "one of: " + joinNames(knownFrictionNames()));
    return std::nullopt;
  }
  const std::optional<FrictionModel> chosen = reader.choice<FrictionModel>("model", frictionFromName, knownFrictionNames());
  if (!chosen) return std::nullopt;
  friction.model = *chosen;
  bool valid = true;
  if (isConvolution(friction.model) && reader.has("update")) {
    const auto update = reader.choice<ConvolutionUpdate>("update", convolutionUpdateFromName, knownConvolutionUpdateNames());
    if (update) friction.update = *update; else valid = false;
  }
  if (friction.model == FrictionModel::zielke && reader.has("weights")) {
    const auto set = reader.choice<std::string>("weights", shippedWeightingSet, zielkeWeightingSetNames());
    if (set) friction.weights = *set; else valid = false;
  }
  if (friction.model == FrictionModel::vardy_brown && reader.has("wall")) {
    const auto wall = reader.choice<PipeWall>("wall", pipeWallFromName, knownPipeWallNames());
    if (wall) friction.wall = *wall; else valid = false;
  }
  if (friction.model == FrictionModel::iab) {
    friction.coefficient = reader.number("coefficient", false, Sign::positive, "- (dimensionless)");
    if (reader.has("coefficient") && !friction.coefficient) valid = false;
  }
  if (!valid) return std::nullopt;
  return friction;
}

// `sph: {smoothing_ratio, alpha, beta, integrator, force, presmoothing_steps}`: each key given replaces
// the value of `base` (the defaults), the others are kept (docs/sph.md).
std::optional<SphSettings> readSph(ReadContext& context, MapReader& owner, const std::string& ownerLabel,
                                   const SphSettings& base) {
  if (!owner.has("sph")) {
    if (owner.blank("sph")) owner.missing("sph", "a mapping of SPH options");
    return std::nullopt;
  }
  MapReader reader(context, owner.node("sph"), "the sph options of " + ownerLabel,
                   {"smoothing_ratio", "alpha", "beta", "integrator", "force", "presmoothing_steps"});
  if (!reader.valid()) return std::nullopt;
  SphSettings settings = base;
  settings.smoothingRatio = reader.number("smoothing_ratio", false, Sign::positive, "- (h/Δx)").value_or(settings.smoothingRatio);
  settings.alpha = reader.number("alpha", false, Sign::nonNegative, "- (dimensionless)").value_or(settings.alpha);
  settings.beta = reader.number("beta", false, Sign::nonNegative, "- (dimensionless)").value_or(settings.beta);
  settings.integrator =
      reader.choice<SphIntegrator>("integrator", sphIntegratorFromName, knownSphIntegratorNames()).value_or(settings.integrator);
  settings.force = reader.flag("force").value_or(settings.force);
  settings.presmoothingSteps = reader.count("presmoothing_steps").value_or(settings.presmoothingSteps);
  return settings;
}

// `moc: {interpolation: none | space_line}` on a pipe (docs/yaml-reference.md, theory.md §4).
void readMocOptions(ReadContext& context, MapReader& owner, const std::string& ownerLabel, SolverKind solver,
                    PipeDefinition& pipe) {
  if (!owner.has("moc")) {
    if (owner.blank("moc")) owner.missing("moc", "a mapping with 'interpolation'");
    return;
  }
  MapReader reader(context, owner.node("moc"), "the moc options of " + ownerLabel, {"interpolation"});
  if (!reader.valid()) return;
  pipe.interpolationLocation = reader.locationOf("interpolation");
  pipe.interpolation = reader.choice<MocInterpolation>("interpolation", mocInterpolationFromName, knownMocInterpolationNames())
                           .value_or(MocInterpolation::none);
  if (solver == SolverKind::sph && pipe.interpolation != MocInterpolation::none) {
    context.error(reader.node("interpolation"), "SPH " + ownerLabel +
                                                    " gives 'moc: {interpolation: ...}' (expected it on an MOC pipe "
                                                    "only; an SPH pipe always runs at its own Courant number)");
  }
}

void readPipe(ReadContext& context, const YamlValue& yaml, NetworkDefinition& network) {
  PipeDefinition pipe;
  pipe.location = context.at(yaml);
  const std::string label = hasPlainName(yaml) ? "pipe '" + yaml["name"].Scalar() + "'" : "a pipe";
  MapReader reader(context, yaml, label,
                   {"name", "from", "to", "length", "diameter", "wave_speed", "roughness", "solver", "friction", "sph",
                    "dx", "reaches", "moc"});
  if (!reader.valid()) return;
  pipe.name = reader.name("name", true, true).value_or("");
  pipe.startNode = reader.name("from", true, false).value_or("");
  pipe.endNode = reader.name("to", true, false).value_or("");
  pipe.startNodeLocation = reader.locationOf("from");
  pipe.endNodeLocation = reader.locationOf("to");
  pipe.length = reader.number("length", true, Sign::positive, "m").value_or(0.0);
  pipe.diameter = reader.number("diameter", true, Sign::positive, "m").value_or(0.0);
  pipe.waveSpeed = reader.number("wave_speed", true, Sign::positive, "m/s").value_or(0.0);
  pipe.roughness = reader.number("roughness", false, Sign::nonNegative, "m").value_or(0.0);
  pipe.solver = reader.choice<SolverKind>("solver", solverFromName, knownSolverNames());
  pipe.friction = readFriction(context, reader, label);
  pipe.sph = readSph(context, reader, label, network.defaultSph);
  readMocOptions(context, reader, label, pipe.solver.value_or(network.defaultSolver), pipe);
  pipe.dx = reader.number("dx", false, Sign::positive, "m");
  pipe.reaches = reader.positiveInteger("reaches");
  if (reader.has("dx") && reader.has("reaches")) {
    context.error(reader.node("reaches"), label + " gives both 'dx' and 'reaches' (expected one of them)");
  }
  network.pipes.push_back(std::move(pipe));
}

std::vector<std::pair<std::string, SourceLocation>> readNameList(ReadContext& context, const YamlValue& yaml,
                                                                  const std::string& what) {
  std::vector<std::pair<std::string, SourceLocation>> names;
  if (!yaml.IsSequence()) {
    context.error(yaml, what + " must be a list of pipe names (got " + describeKind(yaml) + ")");
    return names;
  }
  for (const YamlValue& item : yaml.items()) {
    if (!item.IsScalar()) {
      context.error(item, "each entry of " + what + " must be a pipe name (got " + describeKind(item) + ")");
      continue;
    }
    names.emplace_back(item.Scalar(), context.at(item));
  }
  return names;
}

void readOutputs(ReadContext& context, const YamlValue& yaml, OutputDefinition& outputs) {
  MapReader reader(context, yaml, "outputs", {"sampling_interval", "probes", "profiles", "envelopes"});
  if (!reader.valid()) return;
  outputs.samplingInterval = reader.number("sampling_interval", false, Sign::positive, "s");
  if (reader.has("probes")) {
    const YamlValue probes = reader.node("probes");
    if (!probes.IsSequence()) {
      context.error(probes, "'probes' in outputs must be a list of {name, pipe, x} (got " + describeKind(probes) + ")");
    } else {
      for (const YamlValue& item : probes.items()) {
        MapReader probeReader(context, item, "a probe", {"name", "pipe", "x"});
        if (!probeReader.valid()) continue;
        ProbeDefinition probe;
        probe.location = context.at(item);
        probe.pipe = probeReader.name("pipe", true, false).value_or("");
        probe.position = probeReader.number("x", true, Sign::nonNegative, "m").value_or(0.0);
        const std::string defaultName = probe.pipe + "@" + std::to_string(probe.position);
        probe.name = probeReader.name("name", false, true).value_or(defaultName);
        outputs.probes.push_back(std::move(probe));
      }
    }
  }
  if (reader.has("profiles")) {
    MapReader profileReader(context, reader.node("profiles"), "outputs.profiles", {"pipes", "interval"});
    if (profileReader.valid()) {
      if (profileReader.has("pipes")) {
        // `all`: the full history of every pipe (docs/yaml-reference.md); a list names pipes.
        const YamlValue pipes = profileReader.node("pipes");
        if (pipes.IsScalar() && pipes.Scalar() == "all") {
          outputs.profileEveryPipe = true;
        } else if (pipes.IsScalar()) {
          context.error(pipes, "outputs.profiles.pipes is '" + pipes.Scalar() +
                                   "' (expected a list of pipe names, or 'all' for every pipe)");
        } else {
          outputs.profilePipes = readNameList(context, pipes, "outputs.profiles.pipes");
        }
      } else {
        profileReader.missing("pipes", "a list of pipe names, or 'all'");
      }
      outputs.profileInterval = profileReader.number("interval", false, Sign::positive, "s");
    }
  }
  if (reader.has("envelopes")) outputs.envelopePipes = readNameList(context, reader.node("envelopes"), "outputs.envelopes");
}

void readDocument(ReadContext& context, const YamlValue& root, NetworkDefinition& network) {
  MapReader top(context, root, "the network file",
                {"name", "description", "fluid", "simulation", "defaults", "nodes", "pipes", "outputs"});
  if (!top.valid()) return;
  network.name = top.text("name", false).value_or("");
  network.description = top.text("description", false).value_or("");

  if (top.has("fluid")) {
    MapReader fluid(context, top.node("fluid"), "fluid",
                    {"density", "kinematic_viscosity", "gravity", "vapour_pressure", "atmospheric_pressure"});
    if (fluid.valid()) {
      FluidDefinition& f = network.fluid;
      f.density = fluid.number("density", false, Sign::positive, "kg/m³").value_or(f.density);
      f.kinematicViscosity = fluid.number("kinematic_viscosity", false, Sign::positive, "m²/s").value_or(f.kinematicViscosity);
      f.gravity = fluid.number("gravity", false, Sign::positive, "m/s²").value_or(f.gravity);
      f.vapourPressure = fluid.number("vapour_pressure", false, Sign::nonNegative, "Pa (absolute)").value_or(f.vapourPressure);
      f.atmosphericPressure =
          fluid.number("atmospheric_pressure", false, Sign::positive, "Pa").value_or(f.atmosphericPressure);
    }
  }

  if (top.has("simulation")) {
    MapReader simulation(context, top.node("simulation"), "simulation", {"duration", "time_step"});
    if (simulation.valid()) {
      network.durationLocation = simulation.locationOf("duration");
      network.duration = simulation.number("duration", true, Sign::positive, "s").value_or(0.0);
      // "time_step:" with nothing after it is as incomplete as "time_step: {}".
      if (simulation.blank("time_step")) simulation.missing("time_step", "a mapping with 'courant' or 'dt'");
      if (simulation.has("time_step")) {
        MapReader timeStep(context, simulation.node("time_step"), "simulation.time_step",
                           {"courant", "dt", "max_wave_speed_adjustment", "max_step_reduction"});
        if (timeStep.valid()) {
          network.timeStep.location = timeStep.location();
          network.timeStep.courant = timeStep.number("courant", false, Sign::positive, "- (Courant number)");
          network.timeStep.dt = timeStep.number("dt", false, Sign::positive, "s");
          network.timeStep.maxWaveSpeedAdjustment =
              timeStep.number("max_wave_speed_adjustment", false, Sign::positive, "- (fraction, 0.05 = 5 %)")
                  .value_or(network.timeStep.maxWaveSpeedAdjustment);
          if (auto reduction = timeStep.number("max_step_reduction", false, Sign::nonNegative, "- (fraction, 0.1 = 10 %)")) {
            if (*reduction > 0.5) {
              context.error(timeStep.node("max_step_reduction"),
                            "simulation.time_step.max_step_reduction is " + std::to_string(*reduction) +
                                " (expected a fraction in [0, 0.5]: below Δt_max/2 every pipe can be made exact by "
                                "doubling its reaches, so a further search only adds cost)");
            }
            network.timeStep.maxStepReduction = std::min(*reduction, 0.5);
          }
          if (timeStep.has("courant") && timeStep.has("dt")) {
            context.error(timeStep.node("dt"), "simulation.time_step gives both 'courant' and 'dt' (expected one of them)");
          }
          if (!timeStep.has("courant") && !timeStep.has("dt")) {
            context.error(simulation.node("time_step"), "simulation.time_step is empty (expected 'courant' or 'dt')");
          }
        }
      }
    }
  } else {
    top.missing("simulation", "a mapping with 'duration' in s");
  }

  if (top.has("defaults")) {
    MapReader defaults(context, top.node("defaults"), "defaults", {"solver", "friction", "sph", "dx"});
    if (defaults.valid()) {
      network.defaultSolver = defaults.choice<SolverKind>("solver", solverFromName, knownSolverNames()).value_or(network.defaultSolver);
      network.defaultFriction = readFriction(context, defaults, "defaults").value_or(network.defaultFriction);
      network.defaultSph = readSph(context, defaults, "defaults", network.defaultSph).value_or(network.defaultSph);
      network.defaultDx = defaults.number("dx", false, Sign::positive, "m");
    }
  }

  for (const char* section : {"nodes", "pipes"}) {
    if (!top.has(section)) {
      top.missing(section, std::string("a list of ") + section);
      continue;
    }
    const YamlValue list = top.node(section);
    if (!list.IsSequence()) {
      context.error(list, std::string("'") + section + "' must be a list (got " + describeKind(list) + ")");
      continue;
    }
    // Reported here, where the list has a position; validateNetwork only knows it is empty.
    if (list.size() == 0) {
      context.error(list, std::string("'") + section + "' is an empty list (expected " +
                              (std::string(section) == "nodes" ? "at least two nodes" : "at least one pipe") + ")");
      continue;
    }
    for (const YamlValue& item : list.items()) {
      if (std::string(section) == "nodes") {
        readNode(context, item, network);
      } else {
        readPipe(context, item, network);
      }
    }
  }
  if (top.has("outputs")) readOutputs(context, top.node("outputs"), network.outputs);
}

// yaml-cpp's parser messages name the grammar rule that failed; add what the writer most likely
// has to change.
std::string syntaxHint(const std::string& message, const std::string& text, int line) {
  // A tab in the indentation of the offending line is the usual cause of "illegal map value" and
  // "end of map not found": YAML indents with spaces only.
  std::istringstream lines(text);
  std::string lineText;
  int lineIndex = 0;  // 0-based, as yaml-cpp counts
  while (std::getline(lines, lineText) && lineIndex < line) ++lineIndex;
  const std::size_t indentEnd = lineText.find_first_not_of(" \t");
  if (lineText.substr(0, indentEnd).find('\t') != std::string::npos) return "expected spaces for indentation, not tabs";
  if (message == YAML::ErrorMsg::END_OF_MAP_FLOW) return "expected a '}' closing the '{' of a flow mapping";
  if (message == YAML::ErrorMsg::END_OF_SEQ_FLOW) return "expected a ']' closing the '[' of a flow list";
  if (message == YAML::ErrorMsg::END_OF_MAP || message == YAML::ErrorMsg::END_OF_SEQ ||
      message == YAML::ErrorMsg::MAP_VALUE || message == YAML::ErrorMsg::BLOCK_ENTRY) {
    return "expected the keys of one mapping, or the entries of one list, to start in the same column";
  }
  if (message == YAML::ErrorMsg::UNKNOWN_ANCHOR) return "expected an '&name' anchor before the '*name' alias";
  return "expected a valid YAML document";
}

// Diagnostics are collected section by section (unknown keys of a mapping before its missing
// ones, graph checks after reading); the user reads them in file order.
[[noreturn]] void throwInInputOrder(const DiagnosticList& diagnostics) {
  std::vector<Diagnostic> sorted = diagnostics.all();
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.location.line, a.location.column) < std::tie(b.location.line, b.location.column);
  });
  throw InputError(std::move(sorted));
}

// A file that cannot be read at all: the problem has no line or column.
[[noreturn]] void throwFileError(const std::string& path, const std::string& message) {
  DiagnosticList diagnostics;
  diagnostics.error({path, 0, 0}, message);
  throw InputError(diagnostics.all());
}

}  // namespace

NetworkDefinition loadNetworkText(const std::string& text, const std::string& sourceName) {
  ReadContext context{sourceName, {}};
  NetworkDefinition network;
  network.sourceFile = sourceName;
  network.sourceText = text;
  YamlDocument document;
  try {
    document = YamlDocument::parse(text);
  } catch (const YAML::DeepRecursion& error) {
    // yaml-cpp's guard against runaway nesting says only "bad file".
    context.diagnostics.error({sourceName, error.mark.line + 1, error.mark.column + 1},
                              "YAML syntax error: mappings and lists are nested " + std::to_string(error.depth()) +
                                  " or more levels deep (expected a network file nested a few levels deep)");
    context.diagnostics.throwIfAny();
  } catch (const YAML::ParserException& error) {
    context.diagnostics.error({sourceName, error.mark.line + 1, error.mark.column + 1},
                              "YAML syntax error: " + error.msg + " (" +
                                  syntaxHint(error.msg, text, error.mark.line) + ")");
    context.diagnostics.throwIfAny();
  } catch (const YAML::Exception& error) {
    context.diagnostics.error({sourceName, 0, 0},
                              std::string("cannot read YAML: ") + error.what() + " (expected a valid YAML document)");
    context.diagnostics.throwIfAny();
  }
  const YamlValue root = document.root();
  if (!root || root.IsNull()) {
    context.diagnostics.error({sourceName, 1, 1}, "the network file is empty (expected a mapping with nodes and pipes)");
    context.diagnostics.throwIfAny();
  }
  readDocument(context, root, network);
  if (!context.diagnostics.empty()) throwInInputOrder(context.diagnostics);
  validateNetwork(network);
  return network;
}

NetworkDefinition loadNetworkFile(const std::string& path) {
  // A directory opens as a stream on Linux and reads as empty text, which would be reported as
  // an empty network file; say what it is instead.
  std::error_code status;
  if (std::filesystem::is_directory(path, status)) {
    throwFileError(path, "this is a directory (expected a YAML network file)");
  }
  if (!std::filesystem::exists(path, status) && !status) {
    throwFileError(path, "no such file (expected the path of a YAML network file)");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throwFileError(path, "cannot open the network file (expected a readable YAML file; check its permissions)");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throwFileError(path, "cannot read the network file (expected a readable YAML file)");
  return loadNetworkText(text.str(), path);
}

std::string closestName(const std::string& word, const std::vector<std::string>& candidates) {
  // Levenshtein distance; suggest only when the edit is small relative to the word.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t d = distance(word, candidate);
    if (d < bestDistance) {
      bestDistance = d;
      best = candidate;
    }
  }
  return best;
}

}  // namespace surge
