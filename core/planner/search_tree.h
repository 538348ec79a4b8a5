// File: search_tree.h
// SearchTree: the PFT-DPW tree as struct-of-arrays with int32 ids, plus the particle arena that
// holds every belief node's particles in one preallocated block. Clear() forgets the nodes but keeps
// the capacity, so a workspace reused across decisions stops allocating once it has seen its
// largest tree. Children are singly linked lists (first_child / next_sibling), which keeps nodes
// fixed-size; widening keeps lists short (a handful of entries).
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.h"

namespace vts::planner {

class SearchTree {
 public:
  static constexpr int32_t kNone = -1;

  // Belief nodes.
  std::vector<int32_t> belief_visits;
  std::vector<int32_t> belief_first_action;
  std::vector<int32_t> belief_next_sibling;  // next belief child of the same action node
  std::vector<int32_t> belief_depth;
  std::vector<float> belief_reward;          // expected reward of the transition into this node
  std::vector<unsigned char> belief_terminal;
  std::vector<int32_t> belief_num_actions;   // number of action children
  std::vector<uint32_t> belief_tried_mask;   // bit a set when action a is a child (≤ 32 actions)

  // Action nodes.
  std::vector<int32_t> action_index;
  std::vector<int32_t> action_visits;
  std::vector<double> action_q;
  std::vector<int32_t> action_first_belief;
  std::vector<int32_t> action_next_sibling;
  std::vector<int32_t> action_num_beliefs;

  // Reserves room for `belief_nodes` nodes of `particles` × `state_dim` each.
  void Reserve(int belief_nodes, int particles, int state_dim);
  void Clear(int particles, int state_dim);

  int num_beliefs() const { return static_cast<int>(belief_visits.size()); }
  int num_actions() const { return static_cast<int>(action_index.size()); }

  int32_t AddBelief(int depth, float reward, bool terminal);
  int32_t AddAction(int32_t parent_belief, int action);
  void LinkBelief(int32_t parent_action, int32_t belief);

  // Particles of belief node `b` (rows particles_, uniform weights unless it is the root).
  Eigen::Map<StateMatrix> Particles(int32_t b) {
    return Eigen::Map<StateMatrix>(arena_.data() + static_cast<size_t>(b) * node_floats_,
                                   particles_, state_dim_);
  }

 private:
  int particles_ = 0;
  int state_dim_ = 0;
  size_t node_floats_ = 0;
  std::vector<float> arena_;
};

}  // namespace vts::planner
