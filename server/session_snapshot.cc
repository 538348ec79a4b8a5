// File: session_snapshot.cc
#include "server/session_snapshot.h"

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "core/util/digest.h"
#include "wire/client_text.h"
#include "wire/proto_convert.h"

namespace vts::server {
namespace {

absl::Status Corrupt(const std::string& id, absl::string_view what) {
  return absl::DataLossError(
      absl::StrCat("stored session ", wire::QuoteClientText(id), " cannot be restored: ", what));
}

}  // namespace

void SessionToSnapshot(const Session& session, internal::v1::SessionSnapshot* out) {
  const agent::Agent& agent = *session.agent;
  const agent::AgentState state = agent.state();
  out->set_format(kSnapshotFormat);
  out->set_model(session.model);
  out->set_tenant(session.tenant);
  wire::SettingsToProto(agent.options().planner, out->mutable_settings());
  wire::FilterSettingsToProto(agent.options().filter, out->mutable_filter());
  wire::TaskToProto(session.task, out->mutable_task());
  out->set_step(state.belief.step);
  const ParticleSet& p = state.belief.particles;
  out->set_num_particles(p.size());
  out->set_state_dim(p.dim());
  out->mutable_states()->Assign(p.states.data(), p.states.data() + p.states.size());
  out->mutable_weights()->Assign(p.weights.data(), p.weights.data() + p.weights.size());
  out->set_has_observation(state.last_features.has_value());
  if (state.last_features.has_value()) {
    const Features& f = *state.last_features;
    out->mutable_features()->Assign(f.data(), f.data() + f.size());
  }
  internal::v1::RngState* rng = out->mutable_rng();
  for (uint64_t word : state.rng.words) rng->add_words(word);
  rng->set_has_spare_normal(state.rng.has_spare_normal);
  rng->set_spare_normal(state.rng.spare_normal);
  out->set_depleted(state.depleted);
  if (session.last_call.has_value()) {
    internal::v1::AppliedCall* call = out->mutable_last_call();
    call->set_expected_step(session.last_call->expected_step);
    call->set_fingerprint(session.last_call->fingerprint);
    call->set_response(session.last_call->response);
  }
}

// Field 100, wire type 1 (fixed64): the varint tag 801 is the two bytes A1 06.
constexpr char kDigestTag[] = "\xA1\x06";
constexpr size_t kDigestBytes = 2 + 8;

std::string SerializeSession(const Session& session) {
  internal::v1::SessionSnapshot snapshot;
  SessionToSnapshot(session, &snapshot);
  std::string bytes = snapshot.SerializeAsString();
  const uint64_t digest = Fnv1a64(bytes);
  bytes.append(kDigestTag, 2);
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((digest >> (8 * i)) & 0xff));
  return bytes;
}

absl::StatusOr<Session> SessionFromSnapshot(const std::string& id,
                                            const internal::v1::SessionSnapshot& s,
                                            const SessionAgentFactory& make_agent) {
  if (s.format() != kSnapshotFormat) {
    return Corrupt(id, absl::StrCat("format ", s.format(), ", this server reads ", kSnapshotFormat));
  }
  const int64_t n = s.num_particles(), dim = s.state_dim();
  if (n < 1 || dim < 1 || s.states_size() != n * dim || s.weights_size() != n) {
    return Corrupt(id, absl::StrCat(n, "x", dim, " particles with ", s.states_size(),
                                    " state values and ", s.weights_size(), " weights"));
  }
  if (s.rng().words_size() != 4) {
    return Corrupt(id, absl::StrCat("random state has ", s.rng().words_size(), " words, not 4"));
  }
  absl::StatusOr<domain::TaskOverrides> task = wire::TaskFromProto(s.task());
  if (!task.ok()) return Corrupt(id, task.status().message());
  absl::StatusOr<std::unique_ptr<agent::Agent>> agent =
      make_agent(s.model(), s.settings(), s.filter(), *task);
  if (!agent.ok()) {
    if (agent.status().code() != absl::StatusCode::kInvalidArgument) return agent.status();
    return Corrupt(id, agent.status().message());
  }

  agent::AgentState state;
  state.belief.step = s.step();
  state.belief.particles.Resize(static_cast<int>(n), static_cast<int>(dim));
  std::copy(s.states().begin(), s.states().end(), state.belief.particles.states.data());
  std::copy(s.weights().begin(), s.weights().end(), state.belief.particles.weights.data());
  if (s.has_observation()) {
    state.last_features = Eigen::Map<const Features>(s.features().data(), s.features_size());
  }
  for (int i = 0; i < 4; ++i) state.rng.words[i] = s.rng().words(i);
  state.rng.has_spare_normal = s.rng().has_spare_normal();
  state.rng.spare_normal = s.rng().spare_normal();
  state.depleted = s.depleted();
  if (absl::Status st = (*agent)->Restore(std::move(state)); !st.ok()) {
    return Corrupt(id, st.message());
  }

  Session session;
  session.id = id;
  session.tenant = s.tenant();
  session.model = s.model();
  session.task = std::move(*task);
  session.agent = std::move(*agent);
  if (s.has_last_call()) {
    session.last_call = AppliedCall{s.last_call().expected_step(), s.last_call().fingerprint(),
                                    s.last_call().response()};
  }
  return session;
}

absl::StatusOr<Session> ParseSession(const std::string& id, absl::string_view bytes,
                                     const SessionAgentFactory& make_agent) {
  internal::v1::SessionSnapshot snapshot;
  const size_t body = bytes.size() - std::min(bytes.size(), kDigestBytes);
  if (bytes.size() < kDigestBytes || bytes.substr(body, 2) != absl::string_view(kDigestTag, 2) ||
      !snapshot.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) ||
      snapshot.digest() != Fnv1a64(bytes.substr(0, body))) {
    return Corrupt(id, absl::StrCat("the ", bytes.size(),
                                    " stored bytes are not a complete snapshot (digest)"));
  }
  return SessionFromSnapshot(id, snapshot, make_agent);
}

}  // namespace vts::server
