// File: hallway_renderer.h
// HallwayRenderer: the project's own first-person view of the 3D Light-Dark hallway (docs/method.md
// §3.1), standing in for the Stanford 2D-3D-S scans of the paper. A ray caster over a closed floor
// plan (corridor y∈[0.25,1.5], three pockets cut into the wall band y<0.25) with vertical walls,
// floor and ceiling, and fixed procedural textures (coloured wall panels that change along x,
// coloured pocket walls, tinted floor tiles, ceiling lights) so that places along the hallway look
// different. Renders a supersampled image and area-downsamples it; deterministic, no noise (noise
// is the domain's sensor model, see light_dark.h).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vts::domain {

// The fixed floor plan shared by the renderer and the LightDark dynamics. Metres; x along the
// hallway (east), y across it (north), the wall band y < kBand is solid except for the pockets.
struct Hallway {
  static constexpr float kLength = 8.5f;  // x ∈ [0, kLength]
  static constexpr float kWidth = 1.5f;   // y ∈ [0, kWidth]; y = kWidth is the far wall
  static constexpr float kBand = 0.25f;   // depth of the wall band / of the pockets
  enum class PocketKind { kGoal, kTrap };
  struct Pocket {
    float x0, x1;
    PocketKind kind;
  };
  static constexpr std::array<Pocket, 3> kPockets{{{1.5f, 2.0f, PocketKind::kTrap},
                                                   {4.0f, 4.5f, PocketKind::kGoal},
                                                   {6.5f, 7.0f, PocketKind::kTrap}}};
  // True when (x, y) is inside the arena and not inside solid wall (pocket edges are free).
  static bool IsFree(float x, float y);
  // True when x lies over a pocket's x-range (closed).
  static bool OverPocket(float x);
};

struct HallwayRendererOptions {
  int size = 32;             // output is size×size×3
  int supersample = 3;       // rendered at (size·supersample)², then INTER_AREA-downsampled
  float camera_height = 0.8f;
  float fov_deg = 75.0f;     // horizontal and vertical
  float pitch_deg = -10.0f;  // negative looks down
  float ceiling_height = 2.6f;
};

class HallwayRenderer {
 public:
  explicit HallwayRenderer(HallwayRendererOptions options = {});

  const HallwayRendererOptions& options() const { return options_; }
  int size() const { return options_.size; }

  // Renders the view from (x, y) looking along heading theta (0 = +x, π/2 = +y) into `out`, which
  // must hold size·size·3 bytes: RGB8, row-major, row 0 at the top. Thread safe (the supersampled
  // scratch image is thread_local, so steady-state rendering does not allocate).
  void Render(float x, float y, float theta, uint8_t* out) const;
  std::vector<uint8_t> Render(float x, float y, float theta) const;

 private:
  struct Ray {
    float a, b, c;  // unit direction in the heading frame: forward, left, up
  };
  enum class Surface : uint8_t { kFar, kNear, kWest, kEast, kPocketSide, kPocketBack };
  // An axis-aligned wall edge of the floor plan, seen only from its free side.
  struct Edge {
    bool vertical;     // x = at (vertical) or y = at (horizontal)
    float at, lo, hi;  // position and extent along the other axis
    int facing;        // sign the ray's direction must have along the normal axis to hit it
    Surface surface;
    int pocket;        // index into Hallway::kPockets for pocket surfaces, else -1
  };

  struct WallHit {
    float t, u;  // ray distance, position along the wall
    const Edge* edge;
  };
  // The nearest wall along the horizontal part (dx, dy) of a ray from (x, y).
  bool CastWalls(float x, float y, float dx, float dy, WallHit& hit) const;
  void Shade(float x, float y, float dx, float dy, float dz, float* rgb) const;
  void WallColour(const Edge& e, float u, float z, float* rgb) const;

  struct Panel {
    float low[3], high[3], mark[3];  // below / above the dado rail, and the motif colour
    int motif;
  };
  static constexpr int kPanels = 17;  // 0.5 m panels over 8.5 m

  HallwayRendererOptions options_;
  std::array<std::array<Panel, kPanels>, 2> panels_;  // far wall, near wall
  std::vector<Ray> rays_;    // one per supersampled pixel, row-major
  std::vector<Edge> edges_;                   // the whole outline
  std::array<Edge, 4> corridor_;              // far, west, east, and the full south line y = kBand
  std::array<int, 3> pocket_edges_{};         // first of each pocket's 3 edges in edges_
};

}  // namespace vts::domain
