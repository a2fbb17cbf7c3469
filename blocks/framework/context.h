#pragma once
/// @file
/// All run-time values of one simulation of a diagram, in flat storage allocated once.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "blocks/framework/block_context.h"
#include "blocks/framework/block_workspace.h"
#include "blocks/framework/context_layout.h"
#include "blocks/framework/port.h"
#include "blocks/framework/vector_view.h"

namespace idlearn {

class Block;

/// Everything that changes while a diagram runs: tick and time, port values, discrete and continuous
/// state, seeds and per-block workspaces. Blocks keep none of it, so one Diagram can run many Contexts
/// in parallel threads. Created by Diagram::CreateContext(); all storage is sized there.
class Context {
 public:
  /// Used by Diagram::CreateContext(): allocates storage for `layout` and sets the blocks' defaults.
  Context(std::vector<const Block*> blocks, std::shared_ptr<const ContextLayout> layout);

  double time_sec() const { return time_sec_; }
  std::int64_t tick() const { return tick_; }

  /// Values of output port `port` as last evaluated.
  ConstVectorView output(OutputPort port) const;
  /// Current discrete-state group `index` of `block`. Throws std::invalid_argument for a foreign block,
  /// std::out_of_range naming the block and its states for an index it does not have.
  ConstVectorView discrete_state(const Block& block, DiscreteStateIndex index) const;
  /// Overwrites discrete-state group `index` of `block`; throws std::invalid_argument on a size mismatch.
  void SetDiscreteState(const Block& block, DiscreteStateIndex index, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// Current continuous state of `block`.
  ConstVectorView continuous_state(const Block& block) const;
  /// Overwrites the continuous state of `block`; throws std::invalid_argument on a size mismatch.
  void SetContinuousState(const Block& block, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// Seeds every block's random numbers in this Context (same seed, same numbers).
  void SetRandomSeed(std::uint64_t seed) {
    seed_ = seed;
    outputs_current_ = false;
  }
  std::uint64_t random_seed() const { return seed_; }

  /// The view handed to block `block_index`'s calculations.
  BlockContext block_context(int block_index) const { return BlockContext(*this, block_index); }
  int num_blocks() const { return static_cast<int>(blocks_.size()); }

  /// Sets the tick and time (the Simulator does this every tick; tests of a single block may too).
  void SetTick(std::int64_t tick, double time_sec) {
    tick_ = tick;
    time_sec_ = time_sec;
    outputs_current_ = false;
  }
  /// Whether the output values were evaluated at the current tick, time and state (false after any
  /// Set* call or update until the Diagram evaluates them again).
  bool outputs_current() const { return outputs_current_; }

 private:
  // Raw storage: for the framework only (attorneys below), never for block code.
  friend class BlockContext;
  friend class DiscreteValues;
  friend class Diagram;
  friend class Simulator;
  const ContextLayout& layout() const { return *layout_; }
  double* signals() { return signals_.data(); }
  const double* signals() const { return signals_.data(); }
  double* discrete() { return discrete_.data(); }
  const double* discrete() const { return discrete_.data(); }
  double* next_discrete() { return next_discrete_.data(); }
  double* continuous() { return continuous_.data(); }
  const double* continuous() const { return continuous_.data(); }
  BlockWorkspace* workspace(int block_index) const { return workspaces_[block_index].get(); }
  const Block& block(int block_index) const { return *blocks_[block_index]; }
  void set_outputs_current(bool current) { outputs_current_ = current; }

  int IndexOf(const Block& block) const;
  std::vector<const Block*> blocks_;
  std::shared_ptr<const ContextLayout> layout_;
  std::vector<double> signals_;
  std::vector<double> discrete_;
  std::vector<double> next_discrete_;
  std::vector<double> continuous_;
  std::vector<std::unique_ptr<BlockWorkspace>> workspaces_;
  std::int64_t tick_ = 0;
  double time_sec_ = 0.0;
  std::uint64_t seed_ = 0;
  bool outputs_current_ = false;
};

}  // namespace idlearn
