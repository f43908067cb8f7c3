// Internal helpers for the C ABI: the thread-local error message and the guard that
// turns every C++ exception into a status code before it can cross the boundary.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "appld/appld.h"
#include "appld/types.hpp"

namespace appld::capi {

void setError(const std::string& message);

template <typename F>
int guarded(F&& body) {
  try {
    body();
    return APPLD_OK;
  } catch (const appld::Error& e) {
    setError(e.what());
    return APPLD_ERR_INVALID;
  } catch (const std::bad_alloc&) {
    setError("out of memory");
    return APPLD_ERR_INTERNAL;
  } catch (const std::exception& e) {
    setError(std::string("internal error: ") + e.what());
    return APPLD_ERR_INTERNAL;
  } catch (...) {
    setError("internal error: unknown exception");
    return APPLD_ERR_INTERNAL;
  }
}

inline void requireNonNull(const void* p, const char* what) {
  if (p == nullptr) throw appld::Error(std::string(what) + " is NULL");
}

inline Pose2D readPose(const double* p3, const char* what) {
  requireNonNull(p3, what);
  const Pose2D p{p3[0], p3[1], p3[2]};
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    throw appld::Error(std::string(what) + " is not finite");
  }
  return p;
}

// *length_out = the text's length; the text and a NUL go to `out` when it is not NULL
// (capacity must then hold both).
inline void copyText(const std::string& text, char* out, int64_t capacity, int64_t* length_out) {
  requireNonNull(length_out, "length_out");
  *length_out = static_cast<int64_t>(text.size());
  if (out == nullptr) return;
  if (capacity < static_cast<int64_t>(text.size()) + 1) {
    throw appld::Error("out holds " + std::to_string(capacity) + " bytes, the text needs " +
                       std::to_string(text.size() + 1));
  }
  std::memcpy(out, text.c_str(), text.size() + 1);
}

}  // namespace appld::capi
