#include "engine/Parameters.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <toml++/toml.h>

#include "engine/Errors.h"

namespace hfdib {
namespace {

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string formatReal(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string typeName(ParamType t) {
  switch (t) {
    case ParamType::Boolean: return "a boolean";
    case ParamType::Integer: return "an integer";
    case ParamType::Real: return "a number";
    case ParamType::Choice: return "a string";
    case ParamType::Vec3: return "an array of 3 numbers";
    case ParamType::Int3: return "an array of 3 integers";
  }
  return "?";
}

std::string rangeText(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::Boolean: return "true or false";
    case ParamType::Choice: {
      std::string r = "one of";
      for (const auto& c : s.choices) r += " \"" + c + "\"";
      return r;
    }
    case ParamType::Integer:
    case ParamType::Int3:
      return fmt::format("[{}, {}]", static_cast<long long>(s.minValue),
                         static_cast<long long>(s.maxValue));
    default: return fmt::format("[{}, {}]", s.minValue, s.maxValue);
  }
}

std::string nodeText(const toml::node& n) {
  std::ostringstream os;
  if (auto* s = n.as_string()) return "\"" + s->get() + "\"";
  if (auto* a = n.as_array()) {
    std::string out = "[";
    for (size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + nodeText(*a->get(i));
    return out + "]";
  }
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

std::string location(const std::string& source, const toml::node& n) {
  const auto& b = n.source().begin;
  if (b.line == 0) return source;
  return fmt::format("{}:{}", source, b.line);
}

std::optional<double> asNumber(const toml::node& n) {
  if (auto* f = n.as_floating_point()) return f->get();
  if (auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace

std::string formatValue(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, long long>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, double>) return formatReal(x);
        else if constexpr (std::is_same_v<T, std::string>) return "\"" + x + "\"";
        else if constexpr (std::is_same_v<T, Vec3d>)
          return "[" + formatReal(x[0]) + ", " + formatReal(x[1]) + ", " + formatReal(x[2]) + "]";
        else return fmt::format("[{}, {}, {}]", x[0], x[1], x[2]);
      },
      v);
}

void ParameterSet::declare(ParamSpec s) {
  if (index_.count(s.key)) throw std::logic_error("parameter declared twice: " + s.key);
  index_[s.key] = specs_.size();
  values_[s.key] = s.defaultValue;
  specs_.push_back(std::move(s));
}

void ParameterSet::declareBool(const std::string& key, bool def, const std::string& help) {
  declare({key, ParamType::Boolean, def, "", 0, 1, {}, help});
}
void ParameterSet::declareInt(const std::string& key, long long def, long long lo, long long hi,
                              const std::string& unit, const std::string& help) {
  declare({key, ParamType::Integer, def, unit, double(lo), double(hi), {}, help});
}
void ParameterSet::declareReal(const std::string& key, double def, double lo, double hi,
                               const std::string& unit, const std::string& help) {
  declare({key, ParamType::Real, def, unit, lo, hi, {}, help});
}
void ParameterSet::declareChoice(const std::string& key, const std::string& def,
                                 const std::vector<std::string>& choices,
                                 const std::string& help) {
  declare({key, ParamType::Choice, def, "", 0, 0, choices, help});
}
void ParameterSet::declareVec3(const std::string& key, const Vec3d& def, double lo, double hi,
                               const std::string& unit, const std::string& help) {
  declare({key, ParamType::Vec3, def, unit, lo, hi, {}, help});
}
void ParameterSet::declareInt3(const std::string& key, const Vec3i& def, long long lo,
                               long long hi, const std::string& unit, const std::string& help) {
  declare({key, ParamType::Int3, def, unit, double(lo), double(hi), {}, help});
}

const ParamSpec& ParameterSet::spec(const std::string& key) const {
  auto it = index_.find(key);
  if (it == index_.end()) throw std::logic_error("undeclared parameter: " + key);
  return specs_[it->second];
}

void ParameterSet::setValue(const std::string& key, const ParamValue& v, const std::string&) {
  values_[key] = v;
  explicitKeys_[key] = true;
}

namespace {

ParamValue convert(const ParamSpec& s, const toml::node& n, const std::string& where) {
  auto fail = [&](const std::string& why) -> InputError {
    return InputError(fmt::format("{}: key '{}' = {} {}; allowed: {}{}", where, s.key, nodeText(n),
                                  why, rangeText(s), s.unit.empty() ? "" : " (unit " + s.unit + ")"));
  };
  auto checkRange = [&](double x) {
    if (!std::isfinite(x) || x < s.minValue || x > s.maxValue) throw fail("is out of range");
  };
  switch (s.type) {
    case ParamType::Boolean:
      if (auto* b = n.as_boolean()) return b->get();
      throw fail("is not " + typeName(s.type));
    case ParamType::Integer:
      if (auto* i = n.as_integer()) {
        checkRange(double(i->get()));
        return static_cast<long long>(i->get());
      }
      throw fail("is not " + typeName(s.type));
    case ParamType::Real:
      if (auto x = asNumber(n)) {
        checkRange(*x);
        return *x;
      }
      throw fail("is not " + typeName(s.type));
    case ParamType::Choice:
      if (auto* str = n.as_string()) {
        if (std::find(s.choices.begin(), s.choices.end(), str->get()) == s.choices.end())
          throw fail("is not an allowed value");
        return str->get();
      }
      throw fail("is not " + typeName(s.type));
    case ParamType::Vec3:
    case ParamType::Int3: {
      auto* arr = n.as_array();
      if (!arr || arr->size() != 3) throw fail("is not " + typeName(s.type));
      Vec3d d{};
      Vec3i k{};
      for (int c = 0; c < 3; ++c) {
        const toml::node& e = *arr->get(c);
        if (s.type == ParamType::Int3) {
          auto* i = e.as_integer();
          if (!i) throw fail("is not " + typeName(s.type));
          checkRange(double(i->get()));
          k[c] = i->get();
        } else {
          auto x = asNumber(e);
          if (!x) throw fail("is not " + typeName(s.type));
          checkRange(*x);
          d[c] = *x;
        }
      }
      if (s.type == ParamType::Int3) return k;
      return d;
    }
  }
  throw fail("has an unsupported type");
}

}  // namespace

void ParameterSet::readString(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line,
                                 e.description()));
  }
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, node] : t) {
          std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          if (auto* sub = node.as_table()) {
            walk(*sub, key);
            continue;
          }
          auto it = index_.find(key);
          if (it == index_.end()) {
            std::string best;
            size_t bestD = 1000;
            for (const auto& s : specs_) {
              size_t d = editDistance(key, s.key);
              if (d < bestD) bestD = d, best = s.key;
            }
            std::string hint = bestD <= 3 ? " (did you mean '" + best + "'?)" : "";
            throw InputError(fmt::format("{}: unknown key '{}'{}; run 'hfdib --print-defaults' "
                                         "for all keys",
                                         location(source, node), key, hint));
          }
          const ParamSpec& s = specs_[it->second];
          setValue(key, convert(s, node, location(source, node)), source);
        }
      };
  walk(root, "");
}

void ParameterSet::readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open case file '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  readString(ss.str(), path);
}

void ParameterSet::applyOverride(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected key=value", assignment));
  std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  key.erase(std::remove_if(key.begin(), key.end(), ::isspace), key.end());
  auto it = index_.find(key);
  if (it == index_.end()) {
    readString("\"" + key + "\" = 0", "--set");  // reports unknown key with a hint
    return;
  }
  std::string source = "--set " + key;
  toml::table t;
  try {
    t = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    t = toml::parse("v = \"" + value + "\"", source);
  }
  const ParamSpec& s = specs_[it->second];
  setValue(key, convert(s, *t.get("v"), source), source);
}

bool ParameterSet::getBool(const std::string& key) const {
  spec(key);
  return std::get<bool>(values_.at(key));
}
long long ParameterSet::getInt(const std::string& key) const {
  spec(key);
  return std::get<long long>(values_.at(key));
}
double ParameterSet::getReal(const std::string& key) const {
  spec(key);
  return std::get<double>(values_.at(key));
}
const std::string& ParameterSet::getString(const std::string& key) const {
  spec(key);
  return std::get<std::string>(values_.at(key));
}
Vec3d ParameterSet::getVec3(const std::string& key) const {
  spec(key);
  return std::get<Vec3d>(values_.at(key));
}
Vec3i ParameterSet::getInt3(const std::string& key) const {
  spec(key);
  return std::get<Vec3i>(values_.at(key));
}

std::string ParameterSet::toToml(bool commented) const {
  // Group keys by their table (everything before the last dot), in declaration order.
  std::vector<std::string> tables;
  for (const auto& s : specs_) {
    std::string t = s.key.substr(0, s.key.rfind('.'));
    if (std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
  }
  std::string out;
  for (const auto& t : tables) {
    out += "\n[" + t + "]\n";
    for (const auto& s : specs_) {
      if (s.key.substr(0, s.key.rfind('.')) != t) continue;
      if (commented) {
        out += "# " + s.help + "\n# allowed: " + rangeText(s);
        if (!s.unit.empty()) out += "; unit: " + s.unit;
        out += "\n";
      }
      out += s.key.substr(s.key.rfind('.') + 1) + " = " + formatValue(values_.at(s.key)) + "\n";
    }
  }
  return out;
}

std::string ParameterSet::toMarkdown() const {
  std::string out = "| key | default | unit | allowed | description |\n|---|---|---|---|---|\n";
  for (const auto& s : specs_) {
    std::string range = rangeText(s);
    std::replace(range.begin(), range.end(), '|', '/');
    out += fmt::format("| `{}` | `{}` | {} | {} | {} |\n", s.key, formatValue(s.defaultValue),
                       s.unit.empty() ? "" : s.unit, range, s.help);
  }
  return out;
}

}  // namespace hfdib
