// File: flag_ranges.h
// The range of every numeric flag of a binary, declared in one table in its main file and checked
// before the binary does anything else: a value outside its range (NaN included) is refused with
// INVALID_ARGUMENT naming the flag, its value and the range, e.g.
//   --max_message_mb is 2048; must be in [1, 1024] (MiB)
// so that no flag reaches the code as a value it cannot take (a shift that overflows, a negative
// timeout that expires every session). The name comes from the flag itself.
//
//   const vts::FlagRange kRanges[] = {{FLAGS_workers, 1, 256}, {FLAGS_idle_timeout_s, 1.0, 604800.0, "s"}};
//   VTS_RETURN_IF_ERROR(vts::CheckFlagRanges(kRanges));
#pragma once

#include <functional>
#include <string>
#include <type_traits>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace vts {

class FlagRange {
 public:
  // `flag` must outlive the range (flags are globals); `unit` is shown after the range.
  template <typename T>
  FlagRange(const absl::Flag<T>& flag, std::type_identity_t<T> min, std::type_identity_t<T> max,
            absl::string_view unit = "")
      : name_(absl::GetFlagReflectionHandle(flag).Name()),
        range_(absl::StrCat("[", min, ", ", max, "]", unit.empty() ? "" : " (", unit,
                            unit.empty() ? "" : ")")),
        check_([&flag, min, max]() -> std::pair<bool, std::string> {
          static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
          const T value = absl::GetFlag(flag);
          return {value >= min && value <= max, absl::StrCat(value)};
        }) {}

  absl::string_view name() const { return name_; }
  // "[1, 1024] (MiB)"
  const std::string& range() const { return range_; }
  // INVALID_ARGUMENT "--<name> is <value>; must be in <range>" when the flag's value is outside.
  absl::Status Check() const;

 private:
  std::string name_;
  std::string range_;
  std::function<std::pair<bool, std::string>()> check_;
};

// The first flag of `ranges` out of its range, or OK.
absl::Status CheckFlagRanges(absl::Span<const FlagRange> ranges);

}  // namespace vts
