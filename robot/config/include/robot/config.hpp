#pragma once
// Strict YAML configuration. A config is a plain struct with defaults and ONE field list:
//
//   struct GroundConfig {
//     double lateralFriction = 1.0;
//     template <class V> void fields(V& v) { v("lateral_friction", lateralFriction); }
//     void validate() const { config::require(lateralFriction >= 0, "lateral_friction", lateralFriction, ">= 0"); }
//   };
//
// An enum field is read and written by name: specialise EnumNames<E> with its table (see below).
//
// load() reads a file into it (absent keys keep their defaults; an unknown key, a wrong type, a
// non-finite number or a failed validate() is a ConfigError naming the file, the key path and the
// value; a map of open keys merges into its defaults key by key); save() writes the resolved config
// back, so every run folder holds exactly what ran.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace robot::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws ConfigError("<key> = <value>: must be <what>") unless ok (for validate()).
template <class T>
void require(bool ok, const std::string& key, const T& value, const std::string& what) {
  if (ok) return;
  std::ostringstream s;
  s << "key '" << key << "' = " << value << ": must be " << what;
  throw ConfigError(s.str());
}

/// Throws ConfigError("<key>: must be <what>") unless ok.
inline void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw ConfigError("key '" + key + "': must be " + what);
}

/// A command-line number: the whole of `text` read as a finite double; otherwise a ConfigError naming
/// the option ("--loss 'x' is not a number").
inline double commandLineNumber(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double x = std::nan("");
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used == 0 || used != text.size() || !std::isfinite(x)) {
    throw ConfigError(option + " '" + text + "' is not a number");
  }
  return x;
}

/// The names of a config enum, so that it is read and written as text (the strings become enums at load,
/// and nothing compares strings afterwards):
///   template <> struct robot::config::EnumNames<Solver> {
///     static constexpr std::pair<Solver, const char*> table[] = {{Solver::Ddp, "ddp"}, {Solver::Ipopt, "ipopt"}};
///   };
template <class E>
struct EnumNames;

/// The name of an enum value ("?" for a value outside its table).
template <class E>
const char* name(E value) {
  for (const auto& [e, text] : EnumNames<E>::table) {
    if (e == value) return text;
  }
  return "?";
}

/// "'a', 'b' or 'c'": the names of an enum, for error messages.
template <class E>
std::string names() {
  std::string list;
  const std::size_t n = std::size(EnumNames<E>::table);
  for (std::size_t i = 0; i < n; ++i) {
    list += (i == 0 ? "'" : i + 1 == n ? " or '" : ", '") + std::string(EnumNames<E>::table[i].second) + "'";
  }
  return list;
}

/// The enum value named `text`, if one is.
template <class E>
std::optional<E> findName(const std::string& text) {
  for (const auto& [e, candidate] : EnumNames<E>::table) {
    if (text == candidate) return e;
  }
  return std::nullopt;
}

/// The enum value named `text`; a ConfigError naming `key`, the value and the names otherwise.
template <class E>
E fromName(const std::string& text, const std::string& key) {
  if (const std::optional<E> e = findName<E>(text)) return *e;
  throw ConfigError("key '" + key + "' = " + text + ": must be " + names<E>());
}

namespace detail {

template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<int&>()))>> : std::true_type {};
// (fields() is a template: probing with int& only checks that the member template exists.)

template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().validate())>> : std::true_type {};

template <class T>
struct IsEigen : std::is_base_of<Eigen::MatrixBase<T>, T> {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsMap : std::false_type {};
template <class T>
struct IsMap<std::map<std::string, T>> : std::true_type {};

inline std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

class Reader {
 public:
  Reader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) throw ConfigError(where() + "expected a mapping of keys");
  }

  template <class T>
  void operator()(const char* key, T& value) {
    known_.insert(key);
    if (!node_ || node_.IsNull()) return;
    const YAML::Node child = node_[key];
    if (!child) return;
    readValue(child, join(path_, key), value);
  }

  void finish() const {
    if (!node_ || node_.IsNull()) return;
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      // (YAML forbids it; yaml-cpp keeps both and a lookup reads the first: the second would be ignored)
      if (!seen.insert(key).second) throw ConfigError("key '" + join(path_, key) + "' appears twice");
      if (!known_.count(key)) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw ConfigError("unknown key '" + join(path_, key) + "' (known here: " + list + ")");
      }
    }
  }

  template <class T>
  static void readValue(const YAML::Node& node, const std::string& path, T& value) {
    if constexpr (HasFields<T>::value) {
      Reader r(node, path);
      value.fields(r);
      r.finish();
    } else if constexpr (IsEigen<T>::value) {
      if (!node.IsSequence()) throw ConfigError("key '" + path + "': expected a list of numbers");
      const int n = static_cast<int>(node.size());
      if (T::SizeAtCompileTime != Eigen::Dynamic && n != T::SizeAtCompileTime) {
        throw ConfigError("key '" + path + "': expected " + std::to_string(T::SizeAtCompileTime) + " numbers, got " +
                          std::to_string(n));
      }
      value.resize(n);
      for (int i = 0; i < n; ++i) readValue(node[i], path + "[" + std::to_string(i) + "]", value[i]);
    } else if constexpr (IsMap<T>::value) {
      // an open set of keys (e.g. a solver's own option names), checked by whoever applies them. It
      // merges into the defaults key by key; a null value (`key: ~`) removes a default key.
      if (!node.IsMap()) throw ConfigError("key '" + path + "': expected a mapping");
      std::set<std::string> seen;
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        if (!seen.insert(key).second) throw ConfigError("key '" + join(path, key) + "' appears twice");
        if (kv.second.IsNull()) {
          value.erase(key);
          continue;
        }
        typename T::mapped_type item = value.count(key) ? value.at(key) : typename T::mapped_type{};
        readValue(kv.second, join(path, key), item);
        value[key] = item;
      }
    } else if constexpr (IsVector<T>::value) {
      if (!node.IsSequence()) throw ConfigError("key '" + path + "': expected a list");
      value.clear();
      for (std::size_t i = 0; i < node.size(); ++i) {
        typename T::value_type item{};
        readValue(node[i], path + "[" + std::to_string(i) + "]", item);
        value.push_back(item);
      }
    } else if constexpr (std::is_enum_v<T>) {
      if (!node.IsScalar()) throw ConfigError("key '" + path + "': expected one of " + names<T>());
      value = fromName<T>(node.as<std::string>(), path);
    } else {
      try {
        value = node.as<T>();
      } catch (const YAML::Exception&) {
        std::ostringstream s;
        s << "key '" << path << "': cannot read " << YAML::Dump(node) << " as "
          << (std::is_same_v<T, bool> ? "a boolean" : std::is_arithmetic_v<T> ? "a number" : "a string");
        throw ConfigError(s.str());
      }
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(value)) throw ConfigError("key '" + path + "' = " + YAML::Dump(node) + ": must be a finite number");
      }
    }
  }

 private:
  std::string where() const { return path_.empty() ? std::string() : "key '" + path_ + "': "; }
  YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    out_ << YAML::Key << key << YAML::Value;
    writeValue(out_, value);
  }
  template <class T>
  static void writeValue(YAML::Emitter& out, const T& value) {
    if constexpr (HasFields<T>::value) {
      out << YAML::BeginMap;
      Writer w(out);
      const_cast<T&>(value).fields(w);
      out << YAML::EndMap;
    } else if constexpr (IsEigen<T>::value) {
      out << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < value.size(); ++i) out << value[i];
      out << YAML::EndSeq;
    } else if constexpr (IsMap<T>::value) {
      out << YAML::BeginMap;
      for (const auto& [key, item] : value) {
        out << YAML::Key << key << YAML::Value;
        writeValue(out, item);
      }
      out << YAML::EndMap;
    } else if constexpr (IsVector<T>::value) {
      out << YAML::BeginSeq;
      for (const auto& item : value) writeValue(out, item);
      out << YAML::EndSeq;
    } else if constexpr (std::is_enum_v<T>) {
      out << config::name(value);
    } else {
      out << value;
    }
  }

 private:
  YAML::Emitter& out_;
};

// Validates nested structs first, so that an error names the full key path (e.g. 'controller.wbc.kp').
class Validator {
 public:
  explicit Validator(std::string path) : path_(std::move(path)) {}
  template <class T>
  void operator()(const char* key, T& value) {
    visit(value, join(path_, key));
  }
  template <class T>
  static void visit(T& value, const std::string& path) {
    if constexpr (HasFields<T>::value) {
      Validator v(path);
      value.fields(v);
      if constexpr (HasValidate<T>::value) {
        try {
          value.validate();
        } catch (const ConfigError& e) {
          std::string what = e.what();
          const std::size_t at = what.find("key '");
          if (!path.empty() && at != std::string::npos) what.insert(at + 5, path + ".");
          throw ConfigError(what);
        }
      }
    } else if constexpr (IsVector<T>::value) {
      for (std::size_t i = 0; i < value.size(); ++i) visit(value[i], path + "[" + std::to_string(i) + "]");
    } else if constexpr (IsMap<T>::value) {
      for (auto& [key, item] : value) visit(item, join(path, key));
    }
  }

 private:
  std::string path_;
};

template <class T>
void validateAll(T& value) {
  Validator::visit(value, "");
}

}  // namespace detail

/// Validates a config struct built in code as the loader does: nested structs first, an error naming
/// the key path (e.g. 'penalty_init.friction').
template <class T>
void validate(const T& value) {
  T copy = value;  // (fields() is not const)
  detail::validateAll(copy);
}

/// Reads `node` into `value` (see the top of this file); `source` names the origin in errors.
template <class T>
void fromYaml(const YAML::Node& node, T& value, const std::string& source) {
  try {
    detail::Reader::readValue(node, "", value);
    detail::validateAll(value);
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
}

/// Parses a YAML file; ConfigError "<path>: cannot open the <what> file" or "<path>:<line>:<column>:
/// malformed YAML: ..." otherwise.
inline YAML::Node loadFile(const std::string& path, const std::string& what = "config") {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the " + what + " file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": malformed YAML: " + e.msg);
  }
}

/// Loads a YAML file into a config struct initialised with its defaults.
template <class T>
T load(const std::string& path) {
  T value{};
  fromYaml(loadFile(path), value, path);
  return value;
}

/// The same from YAML text.
template <class T>
T parse(const std::string& text, const std::string& source = "<string>") {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  T value{};
  fromYaml(node, value, source);
  return value;
}

/// The config as YAML text (every field, resolved).
template <class T>
std::string toYaml(const T& value) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  detail::Writer::writeValue(out, value);
  return std::string(out.c_str()) + "\n";
}

/// Writes toYaml(value) to `path`.
template <class T>
void save(const T& value, const std::string& path) {
  std::ofstream file(path);
  if (!file) throw ConfigError(path + ": cannot write the config file");
  file << toYaml(value);
}

}  // namespace robot::config
