#include "core/util/flag_ranges.h"

namespace vts {

absl::Status FlagRange::Check() const {
  const auto [in_range, value] = check_();
  if (in_range) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("--", name_, " is ", value, "; must be in ", range_));
}

absl::Status CheckFlagRanges(absl::Span<const FlagRange> ranges) {
  for (const FlagRange& range : ranges) {
    if (absl::Status s = range.Check(); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace vts
