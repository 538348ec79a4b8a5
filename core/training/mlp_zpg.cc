#include "core/training/mlp_zpg.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace vts::training {

ZNetImpl::ZNetImpl(const std::vector<int>& obs_dims, const std::vector<int>& joint_dims) {
  obs = register_module("obs", MlpNet(obs_dims, false));
  joint = register_module("joint", MlpNet(joint_dims, false));
}

torch::Tensor ZNetImpl::Logit(torch::Tensor m, torch::Tensor s) {
  return joint->forward(torch::cat({m, s}, -1)).squeeze(-1);
}

void FillNormal(Rng& rng, torch::Tensor& t) {
  float* p = t.data_ptr<float>();
  for (int64_t i = 0; i < t.numel(); ++i) p[i] = static_cast<float>(rng.Normal());
}

models::TensorMap ExportMlpZpgTensors(ZNet& z, ProposalNet& p, CvaeNet& g) {
  models::TensorMap out;
  ExportMlp("z_obs", z->obs, out);
  ExportMlp("z_joint", z->joint, out);
  ExportProposal(p, out);
  ExportCvaeDecoder(g, out);
  return out;
}

std::vector<std::string> MlpZpgTask::loss_names() const {
  return {"p_loss", "z_loss", "g_loss", "g_nll", "g_kl"};
}

int MlpZpgTask::total_steps() const { return std::max(schedule_.zp_steps, schedule_.g_steps); }

namespace {

// `base` decayed along a half cosine from 1 at step 0 to `final` at step `total`.
double Decayed(double base, double final, int step, int total) {
  if (final == 1.0 || total <= 1) return base;
  const double t = std::min(1.0, static_cast<double>(step) / (total - 1));
  return base * (final + (1.0 - final) * 0.5 * (1.0 + std::cos(M_PI * t)));
}

void SetLr(torch::optim::Adam& opt, double lr) {
  for (auto& group : opt.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
}

// The energy score of K samples x [B, K, 2] against y [B, 2], averaged over the batch.
torch::Tensor EnergyScore(const torch::Tensor& x, const torch::Tensor& y) {
  const int64_t k = x.size(1);
  // A small ε keeps the norm's gradient finite where two points coincide.
  const auto norm = [](const torch::Tensor& d) { return (d.pow(2).sum(-1) + 1e-12).sqrt(); };
  const torch::Tensor to_truth = norm(x - y.unsqueeze(1)).mean(1);
  const torch::Tensor pairwise = norm(x.unsqueeze(2) - x.unsqueeze(1)).sum({1, 2}) /
                                 static_cast<double>(k * std::max<int64_t>(k - 1, 1));
  return (to_truth - 0.5 * pairwise).mean();
}

}  // namespace

void MlpZpgTask::SetLearningRates(int step) {
  if (schedule_.lr_final == 1.0) return;
  const double zp = Decayed(schedule_.zp_lr, schedule_.lr_final, step, schedule_.zp_steps);
  SetLr(nets_.z_opt, zp);
  SetLr(nets_.p_opt, zp);
  SetLr(nets_.g_opt, Decayed(schedule_.g_lr, schedule_.lr_final, step, schedule_.g_steps));
}

StepLosses MlpZpgTask::Step(int step, Rng& rng) {
  StepLosses losses(5);
  SetLearningRates(step);
  if (step < schedule_.zp_steps) ZpStep(SampleZp(rng), losses);
  if (step < schedule_.g_steps) GStep(SampleG(step, rng), losses);
  return losses;
}

std::vector<std::string> MlpZpgTask::log_columns() const { return {"g_sigma"}; }

std::vector<std::string> MlpZpgTask::LogValues(int step) const {
  return {absl::StrCat(absl::SixDigits(torch::exp(nets_.g->log_sigma).mean().item<double>()))};
}

void MlpZpgTask::SaveState(const std::string& dir) { nets_.Save(dir); }
void MlpZpgTask::LoadState(const std::string& dir) { nets_.Load(dir); }

models::TensorMap MlpZpgTask::ExportTensors() {
  return ExportMlpZpgTensors(nets_.z, nets_.p, nets_.g);
}

void MlpZpgTask::ZpStep(const ZpBatch& b, StepLosses& losses) {
  const int64_t k = b.perturbed.size(1);
  // P step: make Z believe the proposals. Z's features are held fixed.
  torch::Tensor s_hat = nets_.p->forward(b.obs, b.noise);
  {
    const torch::Tensor m = nets_.z->Features(b.obs).detach().unsqueeze(1).expand({-1, k, -1});
    torch::Tensor p_loss = -torch::log_sigmoid(nets_.z->Logit(m, s_hat)).mean();
    if (schedule_.p_energy > 0) p_loss = p_loss + schedule_.p_energy * EnergyScore(s_hat, b.states);
    nets_.p_opt.zero_grad();
    p_loss.backward();
    nets_.p_opt.step();
    losses[0] = p_loss.item<double>();
  }
  // Z step: true pairs up, perturbed particles and (detached) proposals down.
  const torch::Tensor m = nets_.z->Features(b.obs);
  const torch::Tensor m_k = m.unsqueeze(1).expand({-1, k, -1});
  torch::Tensor negatives = torch::log_sigmoid(-nets_.z->Logit(m_k, b.perturbed)).mean() +
                            torch::log_sigmoid(-nets_.z->Logit(m_k, s_hat.detach())).mean();
  double sets = 2.0;
  if (schedule_.uniform_negatives) {
    negatives = negatives + torch::log_sigmoid(-nets_.z->Logit(m_k, b.uniform)).mean();
    sets = 3.0;
  }
  const torch::Tensor z_loss =
      -torch::log_sigmoid(nets_.z->Logit(m, b.states)).mean() - negatives / sets;
  nets_.z_opt.zero_grad();
  z_loss.backward();
  nets_.z_opt.step();
  losses[1] = z_loss.item<double>();
}

void MlpZpgTask::GStep(const GBatch& b, StepLosses& losses) {
  const CvaeNetImpl::Loss g = nets_.g->Compute(b.states, b.obs, b.noise, schedule_.g_beta);
  nets_.g_opt.zero_grad();
  g.total.backward();
  nets_.g_opt.step();
  losses[2] = g.total.item<double>();
  losses[3] = g.nll.item<double>();
  losses[4] = g.kl.item<double>();
}

}  // namespace vts::training
