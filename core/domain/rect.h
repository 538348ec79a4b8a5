// File: rect.h
// An axis-aligned rectangle of the Light-Dark arena (goal, trap and pocket regions).
#pragma once

namespace vts::domain {

// Lower-left corner (x, y); closed (edges count as inside).
struct Rect {
  float x = 0, y = 0, width = 0, height = 0;
  bool Contains(float px, float py) const {
    return px >= x && px <= x + width && py >= y && py <= y + height;
  }
  float cx() const { return x + 0.5f * width; }
  float cy() const { return y + 0.5f * height; }
};

}  // namespace vts::domain
