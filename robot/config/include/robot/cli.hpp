#pragma once
// A tool's command line, declared once: each option with its value name and help line, parsed strictly.
//
//   robot::cli::CommandLine cli("solo12_walk", "A closed-loop walk of the Solo-12 in Bullet.");
//   cli.option("--config", "FILE", "a walk config", configPath);
//   cli.number("--duration", "S", "s of walking", duration);  // a std::optional<double>: empty if not given
//   return robot::cli::run(argc, argv, cli, [&] { ...; return 0; });
//
// `--help` (or -h) prints "usage: ..." and the option table to stdout (exit 0); an unknown option, a
// missing value or a value that is not a number prints the usage line and the problem to stderr (exit
// 2); any other exception thrown by the body is printed as "error: ..." (exit 1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/config.hpp"

namespace robot::cli {

/// A bad command line (unknown option, missing value, not a number): exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  /// `description` follows the usage line in --help; `epilogue` (if any) ends it.
  CommandLine(std::string program, std::string description, std::string epilogue = "")
      : program_(std::move(program)), description_(std::move(description)), epilogue_(std::move(epilogue)) {}

  /// --name VALUE into a string.
  void option(const std::string& name, const std::string& value, const std::string& help, std::string& target) {
    add(name, value, help, [&target](const std::string&, const std::string& v) { target = v; });
  }
  /// --name X into a double (the whole text a finite number, else UsageError naming the option); the
  /// target stays empty when the option is not given, so that the config's validate() judges any value.
  void number(const std::string& name, const std::string& value, const std::string& help, std::optional<double>& target) {
    add(name, value, help, [&target](const std::string& n, const std::string& v) { target = toNumber(n, v); });
  }
  /// --name N into an int in [lo, hi] (else UsageError naming the option and the range).
  void integer(const std::string& name, const std::string& value, const std::string& help, std::optional<int>& target,
               int lo, int hi) {
    add(name, value, help, [&target, lo, hi](const std::string& n, const std::string& v) { target = toInteger(n, v, lo, hi); });
  }
  /// --name (no value) sets target to true.
  void flag(const std::string& name, const std::string& help, bool& target) {
    options_.push_back({name, "", help, [&target](const std::string&, const std::string&) { target = true; }});
  }
  /// One positional argument (at most one per tool); `required`: its absence is a UsageError.
  void positional(const std::string& value, const std::string& help, std::string& target, bool required) {
    positional_ = {value, "", help, [&target](const std::string&, const std::string& v) { target = v; }};
    positionalRequired_ = required;
  }

  /// Parses argv. Returns false when --help was asked for (the help is printed); throws UsageError.
  bool parse(int argc, char** argv) {
    command_.clear();
    for (int i = 0; i < argc; ++i) command_ += (i ? " " : "") + std::string(argv[i]);
    bool positionalSeen = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        std::fputs(help().c_str(), stdout);
        return false;
      }
      if (!positional_.name.empty() && !positionalSeen && (a.empty() || a[0] != '-')) {
        positional_.apply(positional_.name, a);
        positionalSeen = true;
        continue;
      }
      const Option* o = find(a);
      if (!o) throw UsageError("unknown argument '" + a + "'");
      if (o->value.empty()) {
        o->apply(a, "");
        continue;
      }
      if (i + 1 >= argc) throw UsageError(a + " needs a value (" + o->value + ")");
      o->apply(a, argv[++i]);
    }
    if (positionalRequired_ && !positionalSeen) throw UsageError("missing " + positional_.name);
    return true;
  }

  /// The command line as typed (argv joined), for the run folder's metadata.
  const std::string& command() const { return command_; }
  /// "usage: PROGRAM [--a X] [--b] [POSITIONAL]".
  std::string usage() const {
    std::string u = "usage: " + program_;
    if (!positional_.name.empty()) u += positionalRequired_ ? " " + positional_.name : " [" + positional_.name + "]";
    for (const Option& o : options_) u += " [" + o.name + (o.value.empty() ? "" : " " + o.value) + "]";
    return u;
  }
  std::string help() const {
    std::string h = usage() + "\n" + description_ + "\n";
    std::vector<const Option*> all;
    if (!positional_.name.empty()) all.push_back(&positional_);
    for (const Option& o : options_) all.push_back(&o);
    std::size_t width = 0;
    for (const Option* o : all) width = std::max(width, label(*o).size());
    for (const Option* o : all) h += "  " + label(*o) + std::string(width - label(*o).size() + 2, ' ') + o->help + "\n";
    return h + epilogue_;
  }

  /// The whole text a finite number, else a UsageError naming the option ("--loss 'x' is not a number").
  static double toNumber(const std::string& option, const std::string& text) {
    try {
      return config::commandLineNumber(option, text);
    } catch (const config::ConfigError& e) {
      throw UsageError(e.what());
    }
  }
  /// The whole text a whole number in [lo, hi], else a UsageError naming the option and the range.
  static int toInteger(const std::string& option, const std::string& text, int lo, int hi) {
    const double x = toNumber(option, text);
    if (!(x >= lo && x <= hi) || x != std::floor(x)) {
      throw UsageError(option + " '" + text + "': must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(x);
  }

 private:
  struct Option {
    std::string name, value, help;
    std::function<void(const std::string&, const std::string&)> apply;
  };
  void add(const std::string& name, const std::string& value, const std::string& help,
           std::function<void(const std::string&, const std::string&)> apply) {
    options_.push_back({name, value, help, std::move(apply)});
  }
  const Option* find(const std::string& name) const {
    for (const Option& o : options_) {
      if (o.name == name) return &o;
    }
    return nullptr;
  }
  static std::string label(const Option& o) { return o.value.empty() ? o.name : o.name + " " + o.value; }

  std::string program_, description_, epilogue_, command_;
  std::vector<Option> options_;
  Option positional_;
  bool positionalRequired_ = false;
};

/// The enum value named `text` for a command-line option, else a UsageError naming the option and the names.
template <class E>
E choice(const std::string& option, const std::string& text) {
  if (const std::optional<E> e = config::findName<E>(text)) return *e;
  throw UsageError(option + " '" + text + "': must be " + config::names<E>());
}

/// A tool's main: parses, runs `body` (its return is the exit status) and maps errors to exit statuses
/// (2 and the usage line for a UsageError, 1 and "error: ..." for anything else).
inline int run(int argc, char** argv, CommandLine& cli, const std::function<int()>& body) {
  try {
    if (!cli.parse(argc, argv)) return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s\nerror: %s (--help for more)\n", cli.usage().c_str(), e.what());
    return 2;
  }
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s\nerror: %s (--help for more)\n", cli.usage().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace robot::cli
