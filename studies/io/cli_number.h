// Unsigned command-line values (seeds, run indices): 0 … 2^64 − 1 in decimal digits only,
// through ParseUint64 (core/config/number_text.h), the reader of the same values in YAML. A
// sign, fraction, exponent or a value beyond 2^64 − 1 is a usage error (exit code 1) naming
// the flag — never wrapped ("-1" is not 18446744073709551615) or saturated.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/config/number_text.h"

namespace roverhm {

namespace cli_number_detail {
inline uint64_t Parse(const std::string& flag, const std::string& text) {
  const std::optional<uint64_t> v = ParseUint64(text);
  if (!v) throw CLI::ValidationError(flag, "'" + text + "' is not " + Uint64RangeText());
  return *v;
}
}  // namespace cli_number_detail

// An unsigned option with a default (shown in --help).
inline CLI::Option* AddUint64Option(CLI::App* cmd, const std::string& flag, uint64_t& target,
                                    const std::string& description) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, flag](const std::string& s) { target = cli_number_detail::Parse(flag, s); }, description)
      ->type_name("UINT64")
      ->default_str(std::to_string(target));
}

// An unsigned option without a default (absent: nullopt).
inline CLI::Option* AddUint64Option(CLI::App* cmd, const std::string& flag, std::optional<uint64_t>& target,
                                    const std::string& description) {
  return cmd
      ->add_option_function<std::string>(
          flag, [&target, flag](const std::string& s) { target = cli_number_detail::Parse(flag, s); }, description)
      ->type_name("UINT64");
}

}  // namespace roverhm
