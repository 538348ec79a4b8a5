// File: limits.h
// Every bound the service puts on one request, in one place (docs/service.md, "Limits", lists them
// with the planner's own bounds in core/planner/planner_options.h and the --max_message_mb flag).
// Each keeps the work and memory one call can cause proportional to what an honest client needs.
#pragma once

#include <cstddef>

namespace vts::wire {

// An encoded (PNG/JPEG) observation image, before its header is read. The models take images of
// a few kilobytes; the header must declare exactly the model's shape, so this only bounds the
// bytes a decoder is given.
inline constexpr size_t kMaxEncodedImageBytes = 1 << 20;
// Values in a vector observation (the domains take a handful).
inline constexpr int kMaxObservationValues = 1024;
// TaskOverrides.extra_traps: every decision's rollouts test every trap.
inline constexpr int kMaxExtraTraps = 32;
// Bytes of a session id or a model name; longer ones are rejected before any lookup.
inline constexpr size_t kMaxNameBytes = 128;
// Characters of a client-sent string that an error message or log line quotes (QuoteClientText).
inline constexpr size_t kQuotedPrefixChars = 32;

}  // namespace vts::wire
