#include "blocks/framework/context.h"

#include <stdexcept>
#include <string>

#include "blocks/framework/block.h"

namespace idlearn {

Context::Context(std::vector<const Block*> blocks, std::shared_ptr<const ContextLayout> layout)
    : blocks_(std::move(blocks)),
      layout_(std::move(layout)),
      signals_(layout_->signal_size, 0.0),
      discrete_(layout_->discrete_size, 0.0),
      next_discrete_(layout_->discrete_size, 0.0),
      continuous_(layout_->continuous_size, 0.0) {
  workspaces_.reserve(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = *blocks_[b];
    const BlockLayout& bl = layout_->blocks[b];
    for (int g = 0; g < block.num_discrete_states(); ++g) {
      const Eigen::VectorXd& initial = block.default_discrete_state(g);
      VectorView(discrete_.data() + bl.discrete_offsets[g], initial.size()) = initial;
    }
    if (bl.continuous_size > 0) {
      VectorView(continuous_.data() + bl.continuous_begin, bl.continuous_size) = block.default_continuous_state();
    }
    workspaces_.push_back(block.MakeWorkspace());
  }
  next_discrete_ = discrete_;
}

int Context::IndexOf(const Block& block) const {
  const int index = block.index();
  if (index < 0 || index >= num_blocks() || blocks_[index] != &block) {
    throw std::invalid_argument("block '" + block.name() + "' is not part of this Context's diagram");
  }
  return index;
}

ConstVectorView Context::output(OutputPort port) const {
  const int b = IndexOf(*port.block);
  return ConstVectorView(signals_.data() + layout_->blocks[b].output_offsets[port.index],
                         port.block->output_size(port.index));
}

ConstVectorView Context::discrete_state(const Block& block, DiscreteStateIndex index) const {
  const int b = IndexOf(block);
  block.CheckDiscreteStateIndex(index);
  return ConstVectorView(discrete_.data() + layout_->blocks[b].discrete_offsets.at(index.value),
                         block.default_discrete_state(index.value).size());
}

void Context::SetDiscreteState(const Block& block, DiscreteStateIndex index,
                               const Eigen::Ref<const Eigen::VectorXd>& value) {
  const int b = IndexOf(block);
  block.CheckDiscreteStateIndex(index);
  const auto expected = block.default_discrete_state(index.value).size();
  if (value.size() != expected) {
    throw std::invalid_argument("discrete state '" + block.discrete_state_name(index.value) + "' of block " +
                                block.Describe() + " has size " + std::to_string(expected) + ", got " +
                                std::to_string(value.size()));
  }
  const int offset = layout_->blocks[b].discrete_offsets[index.value];
  VectorView(discrete_.data() + offset, expected) = value;
  VectorView(next_discrete_.data() + offset, expected) = value;
  outputs_current_ = false;
}

ConstVectorView Context::continuous_state(const Block& block) const {
  const BlockLayout& bl = layout_->blocks[IndexOf(block)];
  return ConstVectorView(continuous_.data() + bl.continuous_begin, bl.continuous_size);
}

void Context::SetContinuousState(const Block& block, const Eigen::Ref<const Eigen::VectorXd>& value) {
  const BlockLayout& bl = layout_->blocks[IndexOf(block)];
  if (value.size() != bl.continuous_size) {
    throw std::invalid_argument("continuous state of block " + block.Describe() + " has size " +
                                std::to_string(bl.continuous_size) + ", got " + std::to_string(value.size()));
  }
  VectorView(continuous_.data() + bl.continuous_begin, bl.continuous_size) = value;
  outputs_current_ = false;
}

}  // namespace idlearn
