#pragma once
// The input format of the receive-path fuzz target, shared with the seed writer: one byte that
// picks the receiving agent (its index modulo the agent count), then records
//
//   op (1 byte) | n (1 byte) | payload (n bytes, cut short at the end of the input)
//
// where op's top two bits say what the record is and its low six bits are the envelope key:
//   0  an output message            1  an output message, then one control step
//   2  n control steps (no payload) 3  a run-control message
// Keys 0..63 cover the coordinator, every agent of the fuzz scenario and unknown senders.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace tasksync::fuzz {

enum class Op : std::uint8_t { kOutput = 0, kOutputThenStep = 1, kSteps = 2, kControl = 3 };

/// The run id the fuzz target's control validator expects.
inline constexpr const char* kRunId = "fuzz";

struct Record {
  Op op;
  std::uint32_t key;
  std::span<const std::uint8_t> payload;  ///< kOutput, kOutputThenStep, kControl
  int steps;                              ///< kSteps
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> input) : input_(input) {}

  /// The first byte (0 when the input is empty).
  std::uint8_t receiver_byte() { return input_.empty() ? 0 : input_[at_++]; }

  std::optional<Record> next() {
    if (input_.size() - at_ < 2) return std::nullopt;
    const std::uint8_t op = input_[at_], n = input_[at_ + 1];
    at_ += 2;
    Record record{static_cast<Op>(op >> 6), static_cast<std::uint32_t>(op & 0x3f), {}, 0};
    if (record.op == Op::kSteps) {
      record.steps = n;
      return record;
    }
    const std::size_t length = std::min<std::size_t>(n, input_.size() - at_);
    record.payload = input_.subspan(at_, length);
    at_ += length;
    return record;
  }

 private:
  std::span<const std::uint8_t> input_;
  std::size_t at_ = 0;
};

/// Appends one message record; payloads longer than 255 bytes are cut (as the reader would).
inline void append(std::vector<std::uint8_t>& out, Op op, std::uint32_t key, std::span<const std::uint8_t> payload) {
  const std::size_t length = std::min<std::size_t>(payload.size(), 255);
  out.push_back(static_cast<std::uint8_t>((static_cast<unsigned>(op) << 6) | (key & 0x3f)));
  out.push_back(static_cast<std::uint8_t>(length));
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(length));
}

inline void append_steps(std::vector<std::uint8_t>& out, int steps) {
  out.push_back(static_cast<std::uint8_t>(static_cast<unsigned>(Op::kSteps) << 6));
  out.push_back(static_cast<std::uint8_t>(steps));
}

}  // namespace tasksync::fuzz
