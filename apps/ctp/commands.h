#pragma once
/// Subcommands of the `ctp` executable. Each registers its options on the CLI11 app and returns
/// the function that runs it (returning the process exit status).

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>

#include "ctp/common/enum_names.h"

namespace ctp::app {

using Runner = std::function<int()>;

/// True if all of `s` is one number of type T (std::from_chars: no sign for unsigned types, no
/// overflow, nothing left over).
template <class T>
bool parses_as(const std::string& s, T& v) {
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return !s.empty() && ec == std::errc{} && p == end;
}

/// A finite number from lo to hi (CLI::Range lets NaN through).
inline CLI::Validator finite_number(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0.0;
        if (parses_as(s, v) && v >= lo && v <= hi) return {};
        char range[64];
        std::snprintf(range, sizeof range, "%g to %g", lo, hi);
        return "expected a number from " + std::string(range) + ", got '" + s + "'";
      },
      "NUMBER");
}

/// For options of unsigned type: a whole number from 0 to 2^64 - 1, digits only. CLI11 alone
/// would take "-1" or a number beyond 64 bits as 2^64 - 1 without a word (an iteration budget
/// that never ends, a seed other than the one typed), and "010" as octal 8. Attach it with
/// `->transform(...)`: it rewrites the value in plain decimal (a `check` could not).
inline CLI::Validator unsigned_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::uint64_t v = 0;
        if (parses_as(s, v)) {
          s = std::to_string(v);  // decimal as typed: CLI11 would read a leading 0 as octal (010 -> 8)
          return {};
        }
        return "expected a whole number from 0 to 18446744073709551615, got '" + s + "'";
      },
      "UINT");
}

/// For options of int type: a whole number in decimal, an optional minus sign, within int's
/// range. CLI11 alone would also take "0x10", "+5" or "010" (octal 8). Attach it with
/// `->transform(...)` (it rewrites the value in plain decimal); the option's own range is checked
/// where the option is used.
inline CLI::Validator integer_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        int v = 0;
        if (parses_as(s, v)) {
          s = std::to_string(v);
          return {};
        }
        return "expected a whole number from -2147483648 to 2147483647 in decimal, got '" + s + "'";
      },
      "INT");
}

/// One of the names of enum E (its table, common/enum_names.h), spelt exactly.
template <class E>
CLI::Validator named_value() {
  std::string names;
  for (const auto& n : names_of<E>()) names += (names.empty() ? "" : "|") + std::string(n.name);
  return CLI::Validator(
      [](std::string& s) -> std::string {
        return find_named<E>(s) ? std::string() : "expected " + choices_of<E>() + ", got '" + s + "'";
      },
      names);
}

template <class T>
struct EnumOf {
  using type = T;
};
template <class E>
struct EnumOf<std::optional<E>> {
  using type = E;
};

/// An option that sets `target` (an enum, or an optional one left unset when the option is not
/// given) from one of the enum's names; any other word is refused while parsing, naming the
/// option and the names (exit status 2). --help shows the names and a plain enum's default.
template <class T>
CLI::Option* add_named_option(CLI::App& app, const std::string& flag, T& target, const std::string& help) {
  constexpr bool kOptional = !std::is_enum_v<T>;
  using E = typename EnumOf<T>::type;
  CLI::Option* opt = app.add_option_function<std::string>(
      flag, [&target](const std::string& s) { target = *find_named<E>(s); }, help);
  opt->check(named_value<E>());
  if constexpr (!kOptional) opt->default_str(std::string(name_of(target)));
  return opt;
}

Runner register_paths(CLI::App& app);
/// `ctp solve`: benchmark episodes of Tiger / RockSample / Tag with ABT or POMCP (cmd_solve.cc).
Runner register_solve(CLI::App& app);
/// `ctp pool`: pools the episodes of `ctp solve --json` reports of one configuration (cmd_solve.cc).
Runner register_pool(CLI::App& app);
/// `ctp simulate`: one closed-loop left turn from a scenario file (cmd_simulate.cc).
Runner register_simulate(CLI::App& app);
/// `ctp analyze-ctp`: CTP validation on recorded INTERACTION tracks (apps/ctp/cmd_analyze_ctp.cc).
Runner register_analyze_ctp(CLI::App& app);
/// `ctp intentions`: the intention filter scored on recorded drivers (apps/ctp/cmd_intentions.cc).
Runner register_intentions(CLI::App& app);
/// `ctp sweep`: planners compared over a scenario sweep, in parallel, resumable, sharded (cmd_sweep.cc).
Runner register_sweep(CLI::App& app);
/// `ctp merge`: joins the outputs of sweep shards (cmd_sweep.cc).
Runner register_merge(CLI::App& app);
/// `ctp params`: the reference of every file parameter, from their declarations (cmd_params.cc).
Runner register_params(CLI::App& app);
/// The reference tables `ctp params` prints, in Markdown (docs/scenarios.md holds them).
std::string params_markdown();

}  // namespace ctp::app
