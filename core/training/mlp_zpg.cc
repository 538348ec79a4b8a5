#include "core/training/mlp_zpg.h"

#include <algorithm>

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

StepLosses MlpZpgTask::Step(int step, Rng& rng) {
  StepLosses losses(5);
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
    const torch::Tensor p_loss = -torch::log_sigmoid(nets_.z->Logit(m, s_hat)).mean();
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
