#pragma once
/// @file
/// A built, immutable diagram: blocks, wiring, evaluation order and Context layout.

#include <memory>
#include <string>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/context_layout.h"

namespace idlearn {

/// The wiring of a set of blocks, checked and ordered by DiagramBuilder::Build(). Immutable and
/// thread-safe: many Contexts (one per Simulator) may run the same Diagram concurrently.
class Diagram {
 public:
  Diagram(Diagram&&) = default;
  Diagram& operator=(Diagram&&) = default;

  int num_blocks() const { return static_cast<int>(blocks_.size()); }
  const Block& block(int index) const { return *blocks_.at(index); }
  /// Block called `name`; throws std::invalid_argument listing the diagram's blocks.
  const Block& GetBlock(const std::string& name) const;
  /// The output port connected to `input`.
  OutputPort source_of(InputPort input) const;

  /// Base tick of the diagram: the shortest update period (every period is an integer multiple of it);
  /// 0 if no block has a periodic update.
  double tick_period_sec() const { return tick_period_sec_; }
  /// Ticks between two updates of block `index` (0 if it has no periodic update).
  std::int64_t update_period_ticks(int index) const { return update_period_ticks_.at(index); }
  int continuous_state_size() const { return layout_->continuous_size; }

  /// A Context with every block's default state and workspace (allocates; do it before the loop).
  std::unique_ptr<Context> CreateContext() const;

  /// Evaluates every output port, in dependency order, at the Context's tick and state.
  void EvaluateOutputs(Context& context) const;
  /// Runs the periodic updates due at context.tick() from the evaluated outputs, then commits them all.
  void ApplyDiscreteUpdates(Context& context) const;
  /// Sets the continuous state to `x` and writes its time derivatives into `xdot` (inputs held).
  void CalcTimeDerivatives(Context& context, const double* x, double* xdot) const;

  /// Graphviz rendering of the blocks (records with their ports) and the connections.
  std::string ToDot() const;

 private:
  friend class DiagramBuilder;
  struct Connection {
    OutputPort from;
    InputPort to;
  };
  Diagram() = default;

  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<Connection> connections_;
  std::vector<std::vector<OutputPort>> sources_;  // per block, per input port
  std::vector<OutputPort> evaluation_order_;
  std::vector<std::int64_t> update_period_ticks_;
  std::vector<int> updating_blocks_;
  std::vector<int> continuous_blocks_;
  double tick_period_sec_ = 0.0;
  std::shared_ptr<ContextLayout> layout_;
};

}  // namespace idlearn
