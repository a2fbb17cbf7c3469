#pragma once
/// @file
/// A block's read-only view of its part of a Context.

#include <cstdint>

#include "blocks/framework/block_workspace.h"
#include "blocks/framework/port.h"
#include "blocks/framework/vector_view.h"

namespace idlearn {

class Context;

/// What a block's calculations may read: time, its inputs, its own state, its seed and workspace.
/// Cheap to copy (a pointer and an index); valid while the Context lives.
class BlockContext {
 public:
  BlockContext(const Context& context, int block_index) : context_(&context), block_index_(block_index) {}

  /// Simulated time in seconds (tick * tick period, never accumulated).
  double time_sec() const;
  /// Index of the current tick of the simulator's base period.
  std::int64_t tick() const;
  /// Values of input port `port` of this block (the connected output's values).
  ConstVectorView input(InputPort port) const;
  /// Current values of discrete-state group `index` of this block.
  ConstVectorView discrete_state(DiscreteStateIndex index) const;
  /// Current continuous state of this block.
  ConstVectorView continuous_state() const;
  /// Seed of this block in this Context: the Context's seed mixed with the block's index.
  std::uint64_t random_seed() const;
  /// This block's workspace in this Context, as the type its MakeWorkspace() created.
  template <class Workspace>
  Workspace& workspace() const {
    return static_cast<Workspace&>(*raw_workspace());
  }
  int block_index() const { return block_index_; }

 private:
  BlockWorkspace* raw_workspace() const;
  const Context* context_;
  int block_index_;
};

/// The next discrete state of one block, written by its periodic update. Starts as a copy of the
/// current state, so an update need only write what changes.
class DiscreteValues {
 public:
  DiscreteValues(Context& context, int block_index) : context_(&context), block_index_(block_index) {}
  /// Writable next values of discrete-state group `index`.
  VectorView get(DiscreteStateIndex index);

 private:
  Context* context_;
  int block_index_;
};

}  // namespace idlearn
