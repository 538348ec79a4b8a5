// File: zpg_nets.h
// ZpgNets: a domain's three trained networks Z, P and G with their Adam optimizers (Z and P at the
// Z/P learning rate, G at its own), saved to and loaded from a checkpoint folder as z.pt, p.pt,
// g.pt and z_opt.pt, p_opt.pt, g_opt.pt. Both trainers hold their networks this way. Includes
// torch: for core/training's .cc files only.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <string>

namespace vts::training {

template <typename Z, typename P, typename G>
struct ZpgNets {
  Z z;
  P p;
  G g;
  torch::optim::Adam z_opt, p_opt, g_opt;

  // The networks are built in the order z, p, g, so their initial weights follow torch's seed.
  template <typename Architecture>
  ZpgNets(const Architecture& arch, double zp_lr, double g_lr)
      : z(arch),
        p(arch),
        g(arch),
        z_opt(z->parameters(), torch::optim::AdamOptions(zp_lr)),
        p_opt(p->parameters(), torch::optim::AdamOptions(zp_lr)),
        g_opt(g->parameters(), torch::optim::AdamOptions(g_lr)) {}

  void Save(const std::string& dir) {
    ForEach(dir, [](auto& part, const std::string& file) { torch::save(part, file); });
  }
  void Load(const std::string& dir) {
    ForEach(dir, [](auto& part, const std::string& file) { torch::load(part, file); });
  }

 private:
  template <typename F>
  void ForEach(const std::string& dir, F f) {
    const std::filesystem::path d(dir);
    f(z, (d / "z.pt").string());
    f(p, (d / "p.pt").string());
    f(g, (d / "g.pt").string());
    f(z_opt, (d / "z_opt.pt").string());
    f(p_opt, (d / "p_opt.pt").string());
    f(g_opt, (d / "g_opt.pt").string());
  }
};

}  // namespace vts::training
