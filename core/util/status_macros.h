// File: status_macros.h
// VTS_RETURN_IF_ERROR and VTS_ASSIGN_OR_RETURN: the semantics of upstream abseil's
// ABSL_RETURN_IF_ERROR / ABSL_ASSIGN_OR_RETURN, which Debian's abseil 20220623 lacks.
// Swap these out for the upstream macros when abseil is upgraded.
#pragma once

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define VTS_STATUS_CONCAT_INNER_(a, b) a##b
#define VTS_STATUS_CONCAT_(a, b) VTS_STATUS_CONCAT_INNER_(a, b)

#define VTS_RETURN_IF_ERROR(expr)                  \
  do {                                             \
    ::absl::Status vts_status_ = (expr);           \
    if (!vts_status_.ok()) return vts_status_;     \
  } while (false)

#define VTS_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return std::move(tmp).status();   \
  lhs = std::move(tmp).value()

#define VTS_ASSIGN_OR_RETURN(lhs, expr) \
  VTS_ASSIGN_OR_RETURN_IMPL_(VTS_STATUS_CONCAT_(vts_statusor_, __LINE__), lhs, expr)
