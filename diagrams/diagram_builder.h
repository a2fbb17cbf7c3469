#pragma once
/// @file
/// Assembles blocks and connections into a Diagram, checking all wiring at Build().

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocks/block.h"
#include "diagrams/diagram.h"

namespace idlearn {

/// Collects blocks and connections (after Drake's DiagramBuilder). Nothing is checked until Build(),
/// which throws std::invalid_argument (unknown block, size mismatch, input connected twice, unconnected
/// input, duplicate block name) or std::logic_error (algebraic loop, listing the cycle).
class DiagramBuilder {
 public:
  /// Constructs a `B` from `args`, names it `name` and adds it. Returns a reference valid for the
  /// lifetime of the built Diagram.
  template <class B, class... Args>
  B& Add(const std::string& name, Args&&... args) {
    auto block = std::make_unique<B>(std::forward<Args>(args)...);
    B& reference = *block;
    AddBlock(name, std::move(block));
    return reference;
  }
  /// Adds an already constructed block under `name`.
  Block& AddBlock(const std::string& name, std::unique_ptr<Block> block);
  /// Feeds output `from` into input `to`.
  void Connect(OutputPort from, InputPort to);
  /// Checks the wiring, orders the evaluation, lays out the Context. The builder is empty afterwards.
  Diagram Build();

 private:
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<std::pair<OutputPort, InputPort>> connections_;
};

}  // namespace idlearn
