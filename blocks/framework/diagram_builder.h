#pragma once
/// @file
/// Assembles blocks and connections into a Diagram, checking all wiring at Build().

#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/diagram.h"

namespace idlearn {

/// Collects blocks and connections (after Drake's DiagramBuilder). Nothing is checked until Build(),
/// which throws std::invalid_argument (unknown block, size mismatch, input connected twice, unconnected
/// input, duplicate block name) or std::logic_error (algebraic loop, listing the cycle; continuous state
/// without declared time derivatives).
class DiagramBuilder {
 public:
  /// Constructs a `B` from `args`, names it `name` and adds it. Returns a reference valid for the
  /// lifetime of the built Diagram. An exception from B's constructor is rethrown as the same standard
  /// type (std::invalid_argument, std::out_of_range, std::domain_error, std::logic_error,
  /// std::runtime_error) with the message prefixed by "block 'name': ".
  template <class B, class... Args>
  B& Add(const std::string& name, Args&&... args) {
    static_assert(std::is_base_of_v<Block, B>, "DiagramBuilder::Add<B>: B must derive from idlearn::Block");
    std::unique_ptr<B> block;
    try {
      block = std::make_unique<B>(std::forward<Args>(args)...);
    } catch (const std::exception& e) {
      RethrowNamingBlock(name, e);
    }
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
  [[noreturn]] static void RethrowNamingBlock(const std::string& name, const std::exception& error);

  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<std::pair<OutputPort, InputPort>> connections_;
};

}  // namespace idlearn
