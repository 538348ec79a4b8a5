// File: hallway_renderer.cc
// The ray caster behind HallwayRenderer. Per supersampled pixel: a precomputed camera-frame ray is
// turned by the heading, cast against the ~16 axis-aligned edges of the floor plan, and compared
// with the floor and ceiling planes; the nearest surface is textured procedurally (integer hashes of
// panel / tile indices, so the textures are fixed and need no image files) and dimmed with distance.
#include "core/domain/hallway_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

constexpr float kPi = 3.14159265358979f;

bool InPocket(const Hallway::Pocket& p, float x) { return x >= p.x0 && x <= p.x1; }

// Stateless integer hash (lowbias32) of a pair, mapped to [0, 1): the texture "randomness".
float Hash01(int a, int b) {
  uint32_t h = static_cast<uint32_t>(a) * 0x9E3779B1u ^ (static_cast<uint32_t>(b) + 0x7F4A7C15u);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

void Hsv(float h, float s, float v, float* rgb) {
  const float c = v * s, hp = h * 6.0f;
  const float x = c * (1.0f - std::fabs(std::fmod(hp, 2.0f) - 1.0f));
  float r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  rgb[0] = r + v - c, rgb[1] = g + v - c, rgb[2] = b + v - c;
}

void Set(float* rgb, float r, float g, float b) { rgb[0] = r, rgb[1] = g, rgb[2] = b; }
void Scale(float* rgb, float k) { rgb[0] *= k, rgb[1] *= k, rgb[2] *= k; }
float Frac(float v) { return v - std::floor(v); }

}  // namespace

bool Hallway::OverPocket(float x) {
  for (const Pocket& p : kPockets) {
    if (InPocket(p, x)) return true;
  }
  return false;
}

bool Hallway::IsFree(float x, float y) {
  if (x < 0.0f || x > kLength || y < 0.0f || y > kWidth) return false;
  return y >= kBand || OverPocket(x);
}

HallwayRenderer::HallwayRenderer(HallwayRendererOptions options) : options_(options) {
  const int n = options_.size * options_.supersample;
  const float focal = 0.5f * n / std::tan(0.5f * options_.fov_deg * kPi / 180.0f);
  const float p = options_.pitch_deg * kPi / 180.0f;
  rays_.resize(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    const float up = (0.5f * n - (i + 0.5f)) / focal;
    for (int j = 0; j < n; ++j) {
      const float left = (0.5f * n - (j + 0.5f)) / focal;
      // forward = (cos p, 0, sin p), camera up = (-sin p, 0, cos p) in the heading frame.
      const float a = std::cos(p) - up * std::sin(p);
      const float c = std::sin(p) + up * std::cos(p);
      const float norm = std::sqrt(a * a + left * left + c * c);
      rays_[static_cast<size_t>(i) * n + j] = Ray{a / norm, left / norm, c / norm};
    }
  }
  // 0.5 m panels along the two long walls, each with its own hue and motif: the main "where am I"
  // cue. Tabulated once so that texturing a pixel is a lookup.
  for (int w = 0; w < 2; ++w) {
    for (int k = 0; k < kPanels; ++k) {
      Panel& panel = panels_[w][k];
      const float hue = Hash01(k, w + 1);
      Hsv(hue, 0.6f, 0.6f, panel.low);
      Hsv(hue, 0.6f, 0.85f, panel.high);
      Hsv(Frac(hue + 0.5f), 0.7f, 0.9f, panel.mark);
      panel.motif = static_cast<int>(Hash01(k, w + 11) * 3.0f);
    }
  }
  // The closed outline of the free region, each edge hit only from its free side.
  constexpr float L = Hallway::kLength, W = Hallway::kWidth, B = Hallway::kBand;
  edges_.push_back({false, W, 0.0f, L, +1, Surface::kFar, -1});
  edges_.push_back({true, 0.0f, B, W, -1, Surface::kWest, -1});
  edges_.push_back({true, L, B, W, +1, Surface::kEast, -1});
  float start = 0.0f;
  for (int k = 0; k < static_cast<int>(Hallway::kPockets.size()); ++k) {
    const Hallway::Pocket& pk = Hallway::kPockets[k];
    edges_.push_back({false, B, start, pk.x0, -1, Surface::kNear, -1});
    pocket_edges_[k] = static_cast<int>(edges_.size());
    edges_.push_back({true, pk.x0, 0.0f, B, -1, Surface::kPocketSide, k});
    edges_.push_back({true, pk.x1, 0.0f, B, +1, Surface::kPocketSide, k});
    edges_.push_back({false, 0.0f, pk.x0, pk.x1, -1, Surface::kPocketBack, k});
    start = pk.x1;
  }
  edges_.push_back({false, B, start, L, -1, Surface::kNear, -1});
  corridor_ = {edges_[0], edges_[1], edges_[2], Edge{false, B, 0.0f, L, -1, Surface::kNear, -1}};
}

void HallwayRenderer::WallColour(const Edge& e, float u, float z, float* rgb) const {
  switch (e.surface) {
    case Surface::kFar:
    case Surface::kNear: {
      // 0.5 m panels, each with its own hue and motif: the main "where am I" cue.
      const int panel = std::clamp(static_cast<int>(std::floor(u / 0.5f)), 0, kPanels - 1);
      const Panel& p = panels_[e.surface == Surface::kFar ? 0 : 1][panel];
      const float f = Frac(u / 0.5f);
      if (z < 0.12f) return Set(rgb, 0.22f, 0.16f, 0.10f);               // baseboard
      if (f < 0.04f || f > 0.96f) return Set(rgb, 0.25f, 0.25f, 0.27f);  // panel frame
      if (z > 0.95f && z < 1.05f) return Set(rgb, 0.92f, 0.92f, 0.88f);  // dado rail
      if (z > 2.1f) return Set(rgb, 0.85f, 0.84f, 0.80f);                // upper wall
      const float* c = z < 1.0f ? p.low : p.high;
      if (z > 1.2f && z < 1.9f) {
        bool mark = false;
        if (p.motif == 0) mark = Frac(f * 4.0f) < 0.5f;                        // vertical stripes
        if (p.motif == 1) mark = f > 0.3f && f < 0.7f && z > 1.35f && z < 1.75f;  // a square
        if (p.motif == 2) mark = Frac(z * 5.0f) < 0.5f;                        // horizontal stripes
        if (mark) c = p.mark;
      }
      return Set(rgb, c[0], c[1], c[2]);
    }
    case Surface::kWest:
      Set(rgb, 0.15f, 0.25f, 0.75f);
      if (Frac(u * 4.0f) < 0.1f || Frac(z * 4.0f) < 0.1f) Set(rgb, 0.7f, 0.8f, 0.95f);
      return;
    case Surface::kEast:
      Set(rgb, 0.95f, 0.6f, 0.1f);
      if (Frac((u + z) * 3.0f) < 0.3f) Set(rgb, 0.3f, 0.2f, 0.05f);
      return;
    case Surface::kPocketSide:
    case Surface::kPocketBack:
      if (Hallway::kPockets[e.pocket].kind == Hallway::PocketKind::kGoal) {
        Set(rgb, 0.1f, 0.75f, 0.25f);
        if (Frac(z * 3.0f) < 0.2f) Set(rgb, 0.95f, 0.95f, 0.95f);
      } else {
        Set(rgb, 0.8f, 0.1f, 0.12f);
        if (Frac((u - z) * 4.0f + 0.3f * e.pocket) < 0.35f) Set(rgb, 0.15f, 0.05f, 0.05f);
      }
      if (e.surface == Surface::kPocketSide) Scale(rgb, 0.8f);
      return;
  }
}

bool HallwayRenderer::CastWalls(float x, float y, float dx, float dy, WallHit& hit) const {
  hit.t = std::numeric_limits<float>::infinity();
  hit.edge = nullptr;
  auto test = [&](const Edge& e) {
    const float d = e.vertical ? dx : dy;
    if (d * static_cast<float>(e.facing) <= 0.0f) return;
    const float t = (e.at - (e.vertical ? x : y)) / d;
    if (t < 0.0f || t >= hit.t) return;
    const float u = e.vertical ? y + t * dy : x + t * dx;
    if (u < e.lo || u > e.hi) return;
    hit = WallHit{t, u, &e};
  };
  if (y < Hallway::kBand) {  // inside a pocket: the free region is not convex, test every edge
    for (const Edge& e : edges_) test(e);
    return hit.edge != nullptr;
  }
  // In the (convex) corridor: its four sides first; the south side opens into a pocket only
  // where a pocket is, and then only that pocket's three walls can be hit.
  test(corridor_[0]);
  test(corridor_[1]);
  test(corridor_[2]);
  if (dy < 0.0f) {
    const float t = (Hallway::kBand - y) / dy;
    if (t < hit.t) {
      const float u = x + t * dx;
      for (int k = 0; k < static_cast<int>(Hallway::kPockets.size()); ++k) {
        if (u > Hallway::kPockets[k].x0 && u < Hallway::kPockets[k].x1) {
          hit.t = std::numeric_limits<float>::infinity();
          for (int w = 0; w < 3; ++w) test(edges_[pocket_edges_[k] + w]);
          return hit.edge != nullptr;
        }
      }
      hit = WallHit{t, u, &corridor_[3]};
    }
  }
  return hit.edge != nullptr;
}

void HallwayRenderer::Shade(float x, float y, float dx, float dy, float dz, float* rgb) const {
  WallHit wall;
  CastWalls(x, y, dx, dy, wall);
  const float best = wall.t;
  const Edge* hit = wall.edge;
  const float hit_u = wall.u;
  const float h = options_.camera_height;
  float t = best;
  if (dz < 0.0f && -h / dz < best) {
    t = -h / dz;
    const float fx = x + t * dx, fy = y + t * dy;
    // Tiles tinted from blue-grey (west) to warm grey (east), each tile a little different.
    const float s = std::clamp(fx / Hallway::kLength, 0.0f, 1.0f);
    const int ix = static_cast<int>(std::floor(fx / 0.25f));
    const int iy = static_cast<int>(std::floor(fy / 0.25f));
    const float tone = (((ix + iy) & 1) ? 0.9f : 0.7f) + 0.2f * (Hash01(ix, iy + 100) - 0.5f);
    Set(rgb, (0.45f + 0.2f * s) * tone, 0.5f * tone, (0.62f - 0.22f * s) * tone);
    if (Frac(fx / 0.25f) < 0.06f || Frac(fy / 0.25f) < 0.06f) Set(rgb, 0.2f, 0.2f, 0.2f);
    if (fy < Hallway::kBand) Scale(rgb, 0.75f);  // the pocket floors are in shadow
  } else if (dz > 0.0f && (options_.ceiling_height - h) / dz < best) {
    t = (options_.ceiling_height - h) / dz;
    const float cx = x + t * dx, cy = y + t * dy;
    Set(rgb, 0.75f, 0.75f, 0.72f);
    if (Frac(cx) > 0.35f && Frac(cx) < 0.65f && cy > 0.55f && cy < 0.95f) Set(rgb, 1, 1, 0.95f);
  } else if (hit != nullptr) {
    WallColour(*hit, hit_u, h + t * dz, rgb);
    if (hit->vertical) Scale(rgb, 0.85f);  // walls facing along x get less light
  } else {
    Set(rgb, 0, 0, 0);  // unreachable inside the closed outline; black rather than garbage
    return;
  }
  Scale(rgb, 0.3f + 0.7f * std::exp(-0.18f * t));
}

void HallwayRenderer::Render(float x, float y, float theta, uint8_t* out) const {
  const int size = options_.size, ss = options_.supersample, n = size * ss;
  thread_local std::vector<uint8_t> scratch;
  uint8_t* target = out;
  if (ss > 1) {
    scratch.resize(static_cast<size_t>(n) * n * 3);
    target = scratch.data();
  }
  const float c = std::cos(theta), s = std::sin(theta);
  float rgb[3];
  for (size_t k = 0; k < rays_.size(); ++k) {
    const Ray& r = rays_[k];
    Shade(x, y, r.a * c - r.b * s, r.a * s + r.b * c, r.c, rgb);
    for (int ch = 0; ch < 3; ++ch) {
      target[3 * k + ch] =
          static_cast<uint8_t>(std::clamp(rgb[ch] * 255.0f + 0.5f, 0.0f, 255.0f));
    }
  }
  if (ss > 1) {
    const cv::Mat big(n, n, CV_8UC3, scratch.data());
    cv::Mat small(size, size, CV_8UC3, out);  // wraps `out`: resize writes in place
    cv::resize(big, small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  }
}

std::vector<uint8_t> HallwayRenderer::Render(float x, float y, float theta) const {
  std::vector<uint8_t> out(static_cast<size_t>(options_.size) * options_.size * 3);
  Render(x, y, theta, out.data());
  return out;
}

}  // namespace vts::domain
