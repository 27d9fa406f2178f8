#pragma once
// A parameter out of its range, naming the field it is in (relative to the object checked:
// "jitter.correlation", "faults[1].end"). The owner of a type checks its ranges and throws it; the
// scenario loader puts the file and the rest of the path on it (block_reader.hpp). In netem, the
// lowest layer whose types a scenario sets with range rules of their own.

#include <stdexcept>
#include <string>

namespace tasksync {

class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, const std::string& expected)
      : std::invalid_argument(expected), field_(std::move(field)) {}
  /// Where, relative to the object checked.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace tasksync
