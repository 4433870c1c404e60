#pragma once
// Case-file parameters: every key is declared once with its default, unit, allowed range and help.
// Reading a TOML case file or a --set override checks each key against its declaration.
#include <array>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace hfdib {

using Vec3d = std::array<double, 3>;
using Vec3i = std::array<long long, 3>;
using ParamValue = std::variant<bool, long long, double, std::string, Vec3d, Vec3i>;

enum class ParamType { Boolean, Integer, Real, Choice, Vec3, Int3 };

struct ParamSpec {
  std::string key;       ///< dotted key, e.g. "fluid.viscosity"
  ParamType type;
  ParamValue defaultValue;
  std::string unit;      ///< SI unit, "-" for dimensionless, "" for none
  double minValue = 0;   ///< inclusive lower bound (numeric types, each component)
  double maxValue = 0;   ///< inclusive upper bound
  std::vector<std::string> choices;  ///< allowed strings (Choice)
  std::string help;      ///< one sentence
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

  std::vector<ParamSpec> specs_;
  std::map<std::string, size_t> index_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, bool> explicitKeys_;
};

/// Formats a value as TOML.
std::string formatValue(const ParamValue& v);

}  // namespace hfdib
