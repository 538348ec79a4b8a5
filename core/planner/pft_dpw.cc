#include "core/planner/pft_dpw.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/belief/particle_belief.h"
#include "core/models/timed_observation_model.h"
#include "core/planner/child_selection.h"
#include "core/util/weighted_draw.h"

namespace vts::planner {
PftDpwPlanner::PftDpwPlanner(const domain::Domain& domain, const models::ObservationModel& model,
                             PlannerOptions options)
    : domain_(domain), model_(model), options_(options) {}

absl::StatusOr<PlanResult> PftDpwPlanner::Plan(const ParticleSet& root, Rng& rng,
                                               StopCondition stop, PlannerWorkspace& ws) const {
  const auto start = StopCondition::Clock::now();
  const int dim = domain_.spec().state_dim;
  if (root.size() == 0) return absl::InvalidArgumentError("root belief has no particles");
  if (root.dim() != dim || root.weights.size() != root.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("root belief has ", root.size(), "x", root.dim(), " states and ",
                     root.weights.size(), " weights; domain '", domain_.spec().name,
                     "' has state size ", dim));
  }
  if (domain_.spec().num_actions > 32) {
    return absl::InvalidArgumentError("PFT-DPW supports at most 32 actions");
  }
  if (options_.time_budget.count() > 0) stop.WithTimeBudget(options_.time_budget);
  const int64_t max_queries = std::min<int64_t>(stop.max_queries(), options_.max_queries);
  const int threads = std::max(1, options_.threads);
  if (static_cast<int>(ws.trees.size()) < threads) ws.trees.resize(threads);

  PlanResult result;
  // Root actions in the order ties are broken: the serial tree's child list (newest first), or
  // by action index for merged trees.
  std::vector<RootActionStats>& candidates = result.root_actions;
  if (threads == 1) {
    TreeWorkspace& tree_ws = ws.trees[0];
    result.queries = Grow(root, rng, stop, max_queries, tree_ws);
    const SearchTree& tree = tree_ws.tree;
    for (int32_t a = tree.belief_first_action[0]; a != SearchTree::kNone;
         a = tree.action_next_sibling[a]) {
      candidates.push_back({tree.action_index[a], tree.action_q[a], tree.action_visits[a]});
    }
  } else {
    if (ws.team == nullptr || ws.team->size() < threads) {
      ws.team = std::make_unique<ThreadTeam>(threads);
    }
    for (int i = 1; i < threads; ++i) ws.trees[i].rng = rng.Fork();
    ws.team->Run(threads, [&](int i) {
      // Tree i gets max_queries / T simulations, the first max_queries % T trees one more.
      const int64_t share = max_queries / threads + (i < max_queries % threads ? 1 : 0);
      TreeWorkspace& tree_ws = ws.trees[i];
      if (i == 0) {
        tree_ws.queries = Grow(root, rng, stop, share, tree_ws);
        return;
      }
      models::InferenceClock::Take();
      tree_ws.queries = Grow(root, tree_ws.rng, stop, share, tree_ws);
      tree_ws.inference = models::InferenceClock::Take();
    });
    // The caller's clock reports the inference of the whole decision, helpers' included.
    for (int i = 1; i < threads; ++i) models::InferenceClock::Add(ws.trees[i].inference);
    std::array<double, 32> weighted_q{};
    std::array<int, 32> visits{};
    uint32_t tried = 0;
    for (int i = 0; i < threads; ++i) {
      const SearchTree& tree = ws.trees[i].tree;
      result.queries += ws.trees[i].queries;
      for (int32_t a = tree.belief_first_action[0]; a != SearchTree::kNone;
           a = tree.action_next_sibling[a]) {
        const int action = tree.action_index[a];
        tried |= 1u << action;
        visits[action] += tree.action_visits[a];
        weighted_q[action] += tree.action_visits[a] * tree.action_q[a];
      }
    }
    for (int action = 0; action < domain_.spec().num_actions; ++action) {
      if ((tried >> action & 1u) == 0) continue;
      candidates.push_back(
          {action, visits[action] > 0 ? weighted_q[action] / visits[action] : 0.0, visits[action]});
    }
  }
  result.truncated = result.queries < max_queries;

  double best_q = -std::numeric_limits<double>::infinity();
  for (const RootActionStats& a : candidates) {
    if (a.visits > 0 && a.q > best_q) {
      best_q = a.q;
      result.action = a.action;
    }
  }
  std::sort(result.root_actions.begin(), result.root_actions.end(),
            [](const RootActionStats& x, const RootActionStats& y) { return x.action < y.action; });
  if (best_q == -std::numeric_limits<double>::infinity()) {
    result.fallback = true;
    result.action = domain_.GreedyAction(root);
  }
  for (int i = 0; i < threads; ++i) {
    const SearchTree& tree = ws.trees[i].tree;
    result.belief_nodes += tree.num_beliefs();
    result.action_nodes += tree.num_actions();
    for (int b = 0; b < tree.num_beliefs(); ++b) {
      result.max_depth = std::max(result.max_depth, static_cast<int>(tree.belief_depth[b]));
    }
  }
  result.elapsed = std::chrono::duration_cast<std::chrono::microseconds>(
      StopCondition::Clock::now() - start);
  return result;
}

int64_t PftDpwPlanner::Grow(const ParticleSet& root, Rng& rng, const StopCondition& stop,
                            int64_t max_queries, TreeWorkspace& ws) const {
  const int n = options_.particles_per_node;
  const int dim = domain_.spec().state_dim;
  SearchTree& tree = ws.tree;
  tree.Clear(n, dim);
  // Beyond a few thousand nodes the tree grows on demand (time-budgeted searches).
  tree.Reserve(static_cast<int>(std::min<int64_t>(max_queries, 4096)) + 1, n, dim);
  const int32_t root_id = tree.AddBelief(0, 0.0f, false);
  // The root keeps the filter's weighted particles; resample only if the sizes differ.
  if (root.size() == n) {
    tree.Particles(root_id) = root.states;
    ws.root_weights = root.weights;
  } else {
    SystematicResample(root.states, root.weights, rng, tree.Particles(root_id));
    ws.root_weights.setConstant(n, 1.0f / n);
  }
  int64_t queries = 0;
  while (queries < max_queries && !stop.ShouldStop(queries)) {
    Simulate(root_id, options_.max_depth, rng, ws);
    ++queries;
  }
  return queries;
}

int32_t PftDpwPlanner::SelectAction(int32_t b, Rng& rng, TreeWorkspace& ws) const {
  SearchTree& tree = ws.tree;
  const int num_actions = domain_.spec().num_actions;
  const int children = tree.belief_num_actions[b];
  if (children < num_actions && MayWiden(children, tree.belief_visits[b], options_.action_widening_k,
                                         options_.action_widening_alpha)) {
    // Uniform among the actions not yet tried here (no duplicate siblings).
    uint32_t untried = ~tree.belief_tried_mask[b] & ((num_actions == 32) ? ~0u : ((1u << num_actions) - 1));
    if (options_.reward_ordered_widening) untried = BestRewardActions(b, untried, rng, ws);
    int k = rng.UniformInt(std::popcount(untried));
    uint32_t bits = untried;
    while (k-- > 0) bits &= bits - 1;
    return tree.AddAction(b, std::countr_zero(bits));
  }
  int32_t best = SearchTree::kNone;
  double best_ucb = -std::numeric_limits<double>::infinity();
  for (int32_t a = tree.belief_first_action[b]; a != SearchTree::kNone;
       a = tree.action_next_sibling[a]) {
    const double ucb = UcbScore(tree.action_q[a], tree.action_visits[a], tree.belief_visits[b],
                                options_.exploration);
    if (ucb > best_ucb) {
      best_ucb = ucb;
      best = a;
    }
  }
  return best;
}

uint32_t PftDpwPlanner::BestRewardActions(int32_t b, uint32_t actions, Rng& rng,
                                          TreeWorkspace& ws) const {
  if (std::popcount(actions) < 2) return actions;
  SearchTree& tree = ws.tree;
  std::array<double, 32> reward{};
  double best = -std::numeric_limits<double>::infinity();
  for (uint32_t bits = actions; bits != 0; bits &= bits - 1) {
    const int action = std::countr_zero(bits);
    // ws.moved and ws.outcome are scratch here: ExpandBelief recomputes them for the chosen action.
    domain_.Transition(tree.Particles(b), action, rng, ws.moved, ws.outcome);
    // The root keeps the filter's weights; every other node is uniform after resampling.
    reward[action] = b == 0 ? ws.root_weights.dot(ws.outcome.rewards)
                            : ws.outcome.rewards.mean();
    best = std::max(best, reward[action]);
  }
  // Equal up to float rounding of the weighted sums.
  const double tie = 1e-4 * (1.0 + std::fabs(best));
  uint32_t kept = 0;
  for (uint32_t bits = actions; bits != 0; bits &= bits - 1) {
    const int action = std::countr_zero(bits);
    if (reward[action] >= best - tie) kept |= 1u << action;
  }
  return kept;
}

double PftDpwPlanner::Simulate(int32_t b, int depth, Rng& rng, TreeWorkspace& ws) const {
  SearchTree& tree = ws.tree;
  if (depth == 0 || tree.belief_terminal[b]) return 0.0;
  const int32_t a = SelectAction(b, rng, ws);
  const double gamma = domain_.spec().discount;
  double total;
  if (MayWiden(tree.action_num_beliefs[a], tree.action_visits[a], options_.observation_widening_k,
               options_.observation_widening_alpha)) {
    const int32_t child = ExpandBelief(b, a, rng, ws);
    total = tree.belief_reward[child];
    if (!tree.belief_terminal[child]) {
      ws.node_view.states = tree.Particles(child);
      ws.node_view.weights.setConstant(options_.particles_per_node,
                                       1.0f / options_.particles_per_node);
      total += gamma * domain_.RolloutValue(ws.node_view, rng);
    }
  } else {
    int k = rng.UniformInt(tree.action_num_beliefs[a]);
    int32_t child = tree.action_first_belief[a];
    while (k-- > 0) child = tree.belief_next_sibling[child];
    total = tree.belief_reward[child] + gamma * Simulate(child, depth - 1, rng, ws);
  }
  ++tree.belief_visits[b];
  ++tree.action_visits[a];
  tree.action_q[a] += (total - tree.action_q[a]) / tree.action_visits[a];
  if (options_.max_backup == 0.0) return total;
  double best = -std::numeric_limits<double>::infinity();
  for (int32_t c = tree.belief_first_action[b]; c != SearchTree::kNone;
       c = tree.action_next_sibling[c]) {
    if (tree.action_visits[c] > 0) best = std::max(best, tree.action_q[c]);
  }
  return (1.0 - options_.max_backup) * total + options_.max_backup * best;
}

int32_t PftDpwPlanner::ExpandBelief(int32_t parent, int32_t action_node, Rng& rng,
                                    TreeWorkspace& ws) const {
  SearchTree& tree = ws.tree;
  const int n = options_.particles_per_node;
  const int action = tree.action_index[action_node];
  domain_.Transition(tree.Particles(parent), action, rng, ws.moved, ws.outcome);

  // Parent weights: the root's are the filter's, every other node is uniform after resampling.
  ws.weights.resize(n);
  if (parent == 0) {
    ws.weights = ws.root_weights;
  } else {
    ws.weights.setConstant(1.0f / n);
  }
  const float reward = ws.weights.dot(ws.outcome.rewards);
  // Particles that reached the goal leave the belief; if all did, the node is terminal.
  float alive = 0.0f;
  for (int i = 0; i < n; ++i) {
    if (ws.outcome.terminal[i]) ws.weights[i] = 0.0f;
    alive += ws.weights[i];
  }
  const bool terminal = alive <= 0.0f;
  const int32_t child = tree.AddBelief(tree.belief_depth[parent] + 1, reward, terminal);
  tree.LinkBelief(action_node, child);
  if (terminal) return child;
  ws.weights /= alive;

  const int observed = SampleByWeight(ws.weights, rng);
  model_.Generate(ws.moved.row(observed), rng, ws.imagined);
  model_.Density(ws.imagined, ws.moved, ws.scores);
  Eigen::VectorXf& log_weights = ws.node_view.weights;
  log_weights = ws.weights.array().log().matrix();
  belief::ApplyLikelihood(options_.likelihood_rule, ws.scores, log_weights);
  if (!belief::NormalizeLogWeights(log_weights)) log_weights = ws.weights;

  SystematicResample(ws.moved, log_weights, rng, tree.Particles(child));
  return child;
}

}  // namespace vts::planner
