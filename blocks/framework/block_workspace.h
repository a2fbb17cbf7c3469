#pragma once
/// @file
/// Per-Context scratch memory of a block.

namespace idlearn {

/// Base of a block's preallocated scratch memory (Pinocchio's `Data` to the block's `Model`): created
/// once per Context by Block::MakeWorkspace(), reused by every calculation, never part of the state.
class BlockWorkspace {
 public:
  virtual ~BlockWorkspace() = default;
};

}  // namespace idlearn
