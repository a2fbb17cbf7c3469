#include "blocks/framework/diagram.h"

#include <sstream>
#include <stdexcept>

namespace idlearn {

const Block& Diagram::GetBlock(const std::string& name) const {
  std::string names;
  for (const auto& block : blocks_) {
    if (block->name() == name) return *block;
    names += (names.empty() ? "" : ", ") + block->name();
  }
  throw std::invalid_argument("diagram has no block '" + name + "'; its blocks are: " + names);
}

OutputPort Diagram::source_of(InputPort input) const { return sources_.at(input.block->index()).at(input.index); }

std::unique_ptr<Context> Diagram::CreateContext() const {
  std::vector<const Block*> blocks;
  for (const auto& block : blocks_) blocks.push_back(block.get());
  return std::make_unique<Context>(std::move(blocks), layout_);
}

void Diagram::EvaluateOutputs(Context& context) const {
  double* signals = context.signals();
  for (const OutputPort& port : evaluation_order_) {
    const int b = port.block->index();
    port.block->CalcOutput(
        context.block_context(b), port.index,
        VectorView(signals + layout_->blocks[b].output_offsets[port.index], port.block->output_size(port.index)));
  }
  context.set_outputs_current(true);
}

void Diagram::ApplyDiscreteUpdates(Context& context) const {
  const std::int64_t tick = context.tick();
  double* current = context.discrete();
  double* next = context.next_discrete();
  // All due updates read the same current state and outputs; the commit happens after all of them.
  for (int b : updating_blocks_) {
    if (tick % update_period_ticks_[b] != 0) continue;
    const BlockLayout& bl = layout_->blocks[b];
    std::copy(current + bl.discrete_begin, current + bl.discrete_begin + bl.discrete_size, next + bl.discrete_begin);
    DiscreteValues values(context, b);
    blocks_[b]->CalcDiscreteUpdate(context.block_context(b), values);
  }
  for (int b : updating_blocks_) {
    if (tick % update_period_ticks_[b] != 0) continue;
    const BlockLayout& bl = layout_->blocks[b];
    std::copy(next + bl.discrete_begin, next + bl.discrete_begin + bl.discrete_size, current + bl.discrete_begin);
  }
  context.set_outputs_current(false);
}

void Diagram::CalcTimeDerivatives(Context& context, const double* x, double* xdot) const {
  std::copy(x, x + layout_->continuous_size, context.continuous());
  context.set_outputs_current(false);
  for (int b : continuous_blocks_) {
    const BlockLayout& bl = layout_->blocks[b];
    blocks_[b]->CalcTimeDerivatives(context.block_context(b),
                                    VectorView(xdot + bl.continuous_begin, bl.continuous_size));
  }
}

std::string Diagram::ToDot() const {
  std::ostringstream dot;
  dot << "digraph idlearn {\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];\n";
  for (const auto& block : blocks_) {
    dot << "  b" << block->index() << " [label=\"{{";
    for (int i = 0; i < block->num_inputs(); ++i) {
      dot << (i ? "|" : "") << "<i" << i << "> " << block->input_name(i);
    }
    dot << "}|" << block->name();
    if (block->has_periodic_update()) dot << "\\n(every " << block->update_period_sec() << " s)";
    if (block->continuous_state_size() > 0) dot << "\\n(continuous, " << block->continuous_state_size() << " states)";
    dot << "|{";
    for (int o = 0; o < block->num_outputs(); ++o) {
      dot << (o ? "|" : "") << "<o" << o << "> " << block->output_name(o);
    }
    dot << "}}\"];\n";
  }
  for (const Connection& c : connections_) {
    dot << "  b" << c.from.block->index() << ":o" << c.from.index << " -> b" << c.to.block->index() << ":i"
        << c.to.index << " [label=\"" << c.from.block->output_size(c.from.index) << "\"];\n";
  }
  dot << "}\n";
  return dot.str();
}

}  // namespace idlearn
