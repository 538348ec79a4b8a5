// File: zpg_nets.h
// ZpgNets: a domain's three trained networks, Z (its own), P and G (the shared ProposalNet and
// CvaeNet), with their Adam optimizers (Z and P at the Z/P learning rate, G at its own), saved to
// and loaded from a checkpoint folder as z.pt, p.pt, g.pt and z_opt.pt, p_opt.pt, g_opt.pt. Both
// trainers hold their networks this way. Includes torch: for core/training's .cc files only.
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <string>

#include "core/training/cvae_net.h"
#include "core/training/proposal_net.h"

namespace vts::training {

template <typename Z>
struct ZpgNets {
  Z z;
  ProposalNet p;
  CvaeNet g;
  torch::optim::Adam z_opt, p_opt, g_opt;

  // The networks are built in the order z, p, g, so their initial weights follow torch's seed.
  // Z is the domain's own, P and G take the widths of `arch` (p_obs, p_joint) and `g_shape`.
  template <typename Architecture>
  ZpgNets(const Architecture& arch, const CvaeShape& g_shape, double zp_lr, double g_lr)
      : z(arch),
        p(arch.p_obs, arch.p_joint),
        g(g_shape),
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
