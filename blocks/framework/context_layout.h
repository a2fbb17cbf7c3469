#pragma once
/// @file
/// Where each block's ports and state live in a Context's flat storage (computed once by the Diagram).

#include <vector>

namespace idlearn {

/// Offsets of one block's values inside the flat arrays of a Context.
struct BlockLayout {
  std::vector<int> input_offsets;     ///< per input port: offset of the connected output's values
  std::vector<int> output_offsets;    ///< per output port: offset in the signal array
  std::vector<int> discrete_offsets;  ///< per discrete-state group: offset in the discrete array
  int discrete_begin = 0;             ///< first discrete value of this block
  int discrete_size = 0;              ///< number of discrete values of this block
  int continuous_begin = 0;           ///< first continuous state variable of this block
  int continuous_size = 0;            ///< number of continuous state variables of this block

  /// Size of discrete-state group `group` (a valid index) in the discrete array.
  int discrete_group_size(int group) const {
    const int end = group + 1 < static_cast<int>(discrete_offsets.size()) ? discrete_offsets[group + 1]
                                                                          : discrete_begin + discrete_size;
    return end - discrete_offsets[group];
  }
};

/// Sizes and per-block offsets of all run-time storage of a diagram.
struct ContextLayout {
  std::vector<BlockLayout> blocks;
  int signal_size = 0;
  int discrete_size = 0;
  int continuous_size = 0;
};

}  // namespace idlearn
