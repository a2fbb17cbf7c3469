#include "blocks/framework/block_context.h"

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"

namespace idlearn {

double BlockContext::time_sec() const { return context_->time_sec(); }

std::int64_t BlockContext::tick() const { return context_->tick(); }

ConstVectorView BlockContext::input(InputPort port) const {
  const BlockLayout& bl = context_->layout().blocks[block_index_];
  return ConstVectorView(context_->signals() + bl.input_offsets[port.index], port.block->input_size(port.index));
}

ConstVectorView BlockContext::discrete_state(DiscreteStateIndex index) const {
  context_->block(block_index_).CheckDiscreteStateIndex(index);
  const BlockLayout& bl = context_->layout().blocks[block_index_];
  return ConstVectorView(context_->discrete() + bl.discrete_offsets[index.value], bl.discrete_group_size(index.value));
}

ConstVectorView BlockContext::continuous_state() const {
  const BlockLayout& bl = context_->layout().blocks[block_index_];
  return ConstVectorView(context_->continuous() + bl.continuous_begin, bl.continuous_size);
}

std::uint64_t BlockContext::random_seed() const {
  // SplitMix64 finaliser of (seed, block index): distinct, well-mixed streams per block.
  std::uint64_t z = context_->random_seed() + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(block_index_ + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

BlockWorkspace* BlockContext::raw_workspace() const { return context_->workspace(block_index_); }

VectorView DiscreteValues::get(DiscreteStateIndex index) {
  context_->block(block_index_).CheckDiscreteStateIndex(index);
  const BlockLayout& bl = context_->layout().blocks[block_index_];
  return VectorView(context_->next_discrete() + bl.discrete_offsets[index.value], bl.discrete_group_size(index.value));
}

}  // namespace idlearn
