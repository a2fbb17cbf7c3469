#pragma once
/// @file
/// Handles to a block's ports and the declaration of which inputs an output reads.

#include <vector>

namespace idlearn {

class Block;

/// Handle to input port `index` (declaration order) of `block`.
struct InputPort {
  const Block* block = nullptr;
  int index = -1;
};

/// Handle to output port `index` (declaration order) of `block`.
struct OutputPort {
  const Block* block = nullptr;
  int index = -1;
};

/// Index of a discrete-state group of a block (declaration order).
struct DiscreteStateIndex {
  int value = -1;
};

/// Which of its block's input ports an output port reads when it is calculated (its direct
/// feedthrough). Outputs that read no input break algebraic loops; the builder checks the rest.
class DependsOn {
 public:
  /// The output reads every input port of its block (the safe default).
  static DependsOn AllInputs() { return DependsOn(true, {}); }
  /// The output reads only state and time.
  static DependsOn Nothing() { return DependsOn(false, {}); }
  /// The output reads exactly `ports` (all of the declaring block).
  static DependsOn Inputs(std::vector<InputPort> ports) { return DependsOn(false, std::move(ports)); }

  bool all_inputs() const { return all_inputs_; }
  const std::vector<InputPort>& inputs() const { return inputs_; }

 private:
  DependsOn(bool all, std::vector<InputPort> ports) : all_inputs_(all), inputs_(std::move(ports)) {}
  bool all_inputs_;
  std::vector<InputPort> inputs_;
};

}  // namespace idlearn
