#pragma once
// Case-file parameters: every key is declared once with its default, unit, allowed range and help.
// Reading a TOML case file or a --set override checks each key against its declaration.
// Named groups: declareGroup("material", schema) accepts any number of [material.NAME] tables,
// each checked against the schema (keys relative to the table); the keys of an instance are then
// ordinary keys ("material.glass.density") for the getters, --set and the resolved case.
#include <array>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace hfdib {

using Vec3d = std::array<double, 3>;
using Vec3i = std::array<long long, 3>;
using ParamValue = std::variant<bool, long long, double, std::string, Vec3d, Vec3i>;

enum class ParamType { Boolean, Integer, Real, Choice, Vec3, Int3, String };

struct ParamSpec {
  std::string key;       ///< dotted key, e.g. "fluid.viscosity"
  ParamType type;
  ParamValue defaultValue;
  std::string unit;      ///< SI unit, "-" for dimensionless, "" for none
  double minValue = 0;   ///< inclusive lower bound (numeric types, each component)
  double maxValue = 0;   ///< inclusive upper bound
  std::vector<std::string> choices;  ///< allowed strings (Choice)
  std::string help;      ///< one sentence
  std::string group;     ///< the group of an instance key ("material"), empty for plain keys
};

/// A named group of tables [NAME.INSTANCE] sharing one schema.
struct ParamGroup {
  std::string name;
  std::vector<ParamSpec> schema;  ///< keys relative to the instance table ("density")
  std::string help;
  std::vector<std::string> instances;  ///< in file order
};

class ParameterSet {
 public:
  void declareBool(const std::string& key, bool def, const std::string& help);
  void declareInt(const std::string& key, long long def, long long lo, long long hi,
                  const std::string& unit, const std::string& help);
  void declareReal(const std::string& key, double def, double lo, double hi,
                   const std::string& unit, const std::string& help);
  void declareChoice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& choices, const std::string& help);
  void declareVec3(const std::string& key, const Vec3d& def, double lo, double hi,
                   const std::string& unit, const std::string& help);
  void declareInt3(const std::string& key, const Vec3i& def, long long lo, long long hi,
                   const std::string& unit, const std::string& help);
  /// A free string (file paths, names of other tables).
  void declareString(const std::string& key, const std::string& def, const std::string& help);
  /// Declares the group `name`: every [name.INSTANCE] table of a case is checked against the keys
  /// declared in `schema` (relative keys such as "density"; schema's own groups are ignored).
  /// INSTANCE: letters, digits, '_' and '-'.
  void declareGroup(const std::string& name, const ParameterSet& schema, const std::string& help);
  bool hasGroup(const std::string& name) const;
  /// Instance names of a group in the order of the case file (then of --set). Throws
  /// std::logic_error for an undeclared group.
  const std::vector<std::string>& groupInstances(const std::string& group) const;
  const std::vector<ParamGroup>& groups() const { return groups_; }
  /// Where a key got its value: "case.toml:12", "--set KEY", or "" for the default.
  std::string origin(const std::string& key) const;
  /// origin(key) followed by ": " ("case.toml:12: "), or "" for a default: the prefix of an
  /// error message about the key.
  std::string originPrefix(const std::string& key) const {
    const std::string o = origin(key);
    return o.empty() ? "" : o + ": ";
  }
  /// Where the table [group.name] starts ("case.toml:7"), or "" if unknown.
  std::string groupOrigin(const std::string& group, const std::string& name) const;
  bool isDeclared(const std::string& key) const { return index_.count(key) > 0; }

  /// Reads a TOML case file; throws InputError naming the file, key, value and allowed range.
  void readFile(const std::string& path);
  /// Reads TOML text (source is the name used in error messages).
  void readString(const std::string& text, const std::string& source);
  /// Applies one "key=value" override (value in TOML syntax; bare words are taken as strings).
  void applyOverride(const std::string& assignment);

  bool getBool(const std::string& key) const;
  long long getInt(const std::string& key) const;
  double getReal(const std::string& key) const;
  const std::string& getString(const std::string& key) const;
  Vec3d getVec3(const std::string& key) const;
  Vec3i getInt3(const std::string& key) const;
  bool isSet(const std::string& key) const { return explicitKeys_.count(key) > 0; }

  /// The whole resolved case as TOML; with comments (help, unit, range) when commented is true.
  std::string toToml(bool commented) const;
  /// A Markdown table of all keys (docs/CASEFILE.md).
  std::string toMarkdown() const;
  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  const ParamSpec& spec(const std::string& key) const;
  void setValue(const std::string& key, const ParamValue& v, const std::string& where);
  void declare(ParamSpec s);
  ParamGroup* findGroup(const std::string& name);
  void addInstance(ParamGroup& g, const std::string& name, const std::string& where);
  struct Reader;  // the TOML walk (Parameters.cc)
  friend struct Reader;

  std::vector<ParamSpec> specs_;
  std::map<std::string, size_t> index_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, bool> explicitKeys_;
  std::map<std::string, std::string> origins_;
  std::vector<ParamGroup> groups_;
  std::map<std::string, std::string> groupOrigins_;  // "group.name" -> where
};

/// Formats a value as TOML.
std::string formatValue(const ParamValue& v);

}  // namespace hfdib
