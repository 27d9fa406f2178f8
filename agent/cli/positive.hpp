#pragma once
// The check of every option that takes a positive count or length: CLI11's PositiveNumber names
// its range's upper end, DBL_MAX in 309 digits; this one says what was expected.

#include <CLI/CLI.hpp>
#include <string>

namespace tasksync::cli {

inline const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      double value = 0.0;
      if (CLI::detail::lexical_cast(text, value) && value > 0.0) return {};
      return "expected a positive number, got " + text;
    },
    "POSITIVE");

}  // namespace tasksync::cli
