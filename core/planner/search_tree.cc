#include "core/planner/search_tree.h"

namespace vts::planner {

void SearchTree::Reserve(int belief_nodes, int particles, int state_dim) {
  for (auto* v : {&belief_visits, &belief_first_action, &belief_next_sibling, &belief_depth,
                  &belief_num_actions}) {
    v->reserve(belief_nodes);
  }
  belief_reward.reserve(belief_nodes);
  belief_terminal.reserve(belief_nodes);
  belief_tried_mask.reserve(belief_nodes);
  for (auto* v : {&action_index, &action_visits, &action_first_belief, &action_next_sibling,
                  &action_num_beliefs}) {
    v->reserve(belief_nodes);
  }
  action_q.reserve(belief_nodes);
  arena_.reserve(static_cast<size_t>(belief_nodes) * particles * state_dim);
}

void SearchTree::Clear(int particles, int state_dim) {
  particles_ = particles;
  state_dim_ = state_dim;
  node_floats_ = static_cast<size_t>(particles) * state_dim;
  for (auto* v : {&belief_visits, &belief_first_action, &belief_next_sibling, &belief_depth,
                  &belief_num_actions, &action_index, &action_visits, &action_first_belief,
                  &action_next_sibling, &action_num_beliefs}) {
    v->clear();
  }
  belief_reward.clear();
  belief_terminal.clear();
  belief_tried_mask.clear();
  action_q.clear();
  arena_.clear();
}

int32_t SearchTree::AddBelief(int depth, float reward, bool terminal) {
  const int32_t id = num_beliefs();
  belief_visits.push_back(0);
  belief_first_action.push_back(kNone);
  belief_next_sibling.push_back(kNone);
  belief_depth.push_back(depth);
  belief_reward.push_back(reward);
  belief_terminal.push_back(terminal ? 1 : 0);
  belief_num_actions.push_back(0);
  belief_tried_mask.push_back(0);
  arena_.resize(arena_.size() + node_floats_);
  return id;
}

int32_t SearchTree::AddAction(int32_t parent_belief, int action) {
  const int32_t id = num_actions();
  action_index.push_back(action);
  action_visits.push_back(0);
  action_q.push_back(0.0);
  action_first_belief.push_back(kNone);
  action_next_sibling.push_back(belief_first_action[parent_belief]);
  action_num_beliefs.push_back(0);
  belief_first_action[parent_belief] = id;
  ++belief_num_actions[parent_belief];
  belief_tried_mask[parent_belief] |= (1u << action);
  return id;
}

void SearchTree::LinkBelief(int32_t parent_action, int32_t belief) {
  belief_next_sibling[belief] = action_first_belief[parent_action];
  action_first_belief[parent_action] = belief;
  ++action_num_beliefs[parent_action];
}

}  // namespace vts::planner
