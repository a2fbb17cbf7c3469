#include "blocks/framework/diagram_builder.h"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace idlearn {
namespace {

std::string PortName(const Block& block, bool input, int index) {
  return "'" + block.name() + "." + (input ? block.input_name(index) : block.output_name(index)) + "'";
}

}  // namespace

void DiagramBuilder::RethrowNamingBlock(const std::string& name, const std::exception& error) {
  const std::string message = "block '" + name + "': " + error.what();
  if (dynamic_cast<const std::invalid_argument*>(&error)) throw std::invalid_argument(message);
  if (dynamic_cast<const std::out_of_range*>(&error)) throw std::out_of_range(message);
  if (dynamic_cast<const std::domain_error*>(&error)) throw std::domain_error(message);
  if (dynamic_cast<const std::logic_error*>(&error)) throw std::logic_error(message);
  if (dynamic_cast<const std::range_error*>(&error)) throw std::range_error(message);
  if (dynamic_cast<const std::overflow_error*>(&error)) throw std::overflow_error(message);
  if (dynamic_cast<const std::runtime_error*>(&error)) throw std::runtime_error(message);
  throw;  // another type (e.g. std::bad_alloc): unchanged
}

Block& DiagramBuilder::AddBlock(const std::string& name, std::unique_ptr<Block> block) {
  if (!block) throw std::invalid_argument("DiagramBuilder::AddBlock: null block '" + name + "'");
  block->name_ = name;
  block->index_ = static_cast<int>(blocks_.size());
  blocks_.push_back(std::move(block));
  return *blocks_.back();
}

void DiagramBuilder::Connect(OutputPort from, InputPort to) { connections_.emplace_back(from, to); }

Diagram DiagramBuilder::Build() {
  const int n = static_cast<int>(blocks_.size());
  std::map<const Block*, int> index_of;
  std::map<std::string, int> name_of;
  for (int b = 0; b < n; ++b) {
    const Block& block = *blocks_[b];
    if (block.name().empty()) throw std::invalid_argument("block #" + std::to_string(b) + " has an empty name");
    auto [it, inserted] = name_of.emplace(block.name(), b);
    if (!inserted) {
      throw std::invalid_argument("duplicate block name '" + block.name() + "' (blocks #" + std::to_string(it->second) +
                                  " and #" + std::to_string(b) + ")");
    }
    index_of[&block] = b;
    if (block.continuous_state_size() > 0 && !block.has_time_derivatives()) {
      throw std::logic_error("block " + block.Describe() + " declares " +
                             std::to_string(block.continuous_state_size()) +
                             " continuous state variable(s) but no time derivatives; call "
                             "DeclareTimeDerivatives(&" +
                             block.type_name() + "::<method>) in its constructor");
    }
  }

  // Names a port of a block that may be foreign (never added, or of another builder) or null.
  auto describe_port = [](const Block* block, bool input, int index) -> std::string {
    if (block == nullptr) return input ? "a null input port" : "a null output port";
    const bool valid = index >= 0 && index < (input ? block->num_inputs() : block->num_outputs());
    const std::string port =
        valid ? (input ? block->input_name(index) : block->output_name(index)) : "#" + std::to_string(index);
    return std::string(input ? "input '" : "output '") + (block->name().empty() ? "(unnamed block)" : block->name()) +
           "." + port + "'";
  };
  std::vector<std::vector<OutputPort>> sources(n);
  for (int b = 0; b < n; ++b) sources[b].assign(blocks_[b]->num_inputs(), OutputPort{});
  for (const auto& [from, to] : connections_) {
    const bool from_known = from.block != nullptr && index_of.count(from.block) != 0;
    const bool to_known = to.block != nullptr && index_of.count(to.block) != 0;
    if (!from_known || !to_known) {
      const std::string connection = "Connect(" + describe_port(from.block, false, from.index) + " -> " +
                                     describe_port(to.block, true, to.index) + "): ";
      const bool null_side = !from_known ? from.block == nullptr : to.block == nullptr;
      throw std::invalid_argument(
          connection + "the " + (!from_known ? "output" : "input") + " side " +
          (null_side ? "is a null port" : "belongs to a block that was not added to this builder"));
    }
    const int out_size = from.block->output_size(from.index);
    const int in_size = to.block->input_size(to.index);
    if (out_size != in_size) {
      throw std::invalid_argument("size mismatch: output " + PortName(*from.block, false, from.index) + " has " +
                                  std::to_string(out_size) + " values but input " +
                                  PortName(*to.block, true, to.index) + " expects " + std::to_string(in_size));
    }
    OutputPort& source = sources[index_of[to.block]][to.index];
    if (source.block != nullptr) {
      throw std::invalid_argument("input " + PortName(*to.block, true, to.index) + " is connected twice: from " +
                                  PortName(*source.block, false, source.index) + " and from " +
                                  PortName(*from.block, false, from.index));
    }
    source = from;
  }
  for (int b = 0; b < n; ++b) {
    for (int i = 0; i < blocks_[b]->num_inputs(); ++i) {
      if (sources[b][i].block == nullptr) {
        throw std::invalid_argument("input " + PortName(*blocks_[b], true, i) + " is not connected");
      }
    }
  }

  // Evaluation order of output ports: depth-first topological sort; a back edge is an algebraic loop.
  std::vector<std::vector<int>> out_id(n);
  std::vector<OutputPort> outputs;
  for (int b = 0; b < n; ++b) {
    for (int o = 0; o < blocks_[b]->num_outputs(); ++o) {
      out_id[b].push_back(static_cast<int>(outputs.size()));
      outputs.push_back(OutputPort{blocks_[b].get(), o});
    }
  }
  std::vector<int> mark(outputs.size(), 0);  // 0 new, 1 on the path, 2 done
  std::vector<OutputPort> order;
  std::vector<std::pair<int, int>> path;  // (output id, input index through which we left it)
  std::function<void(int)> visit = [&](int id) {
    const OutputPort port = outputs[id];
    const int b = port.block->index();
    mark[id] = 1;
    for (int input : port.block->output_dependencies(port.index)) {
      const OutputPort source = sources[b][input];
      const int sid = out_id[source.block->index()][source.index];
      path.emplace_back(id, input);
      if (mark[sid] == 1) {
        std::ostringstream cycle;
        cycle << "algebraic loop: ";
        std::size_t start = 0;
        while (path[start].first != sid) ++start;
        for (std::size_t k = start; k < path.size(); ++k) {
          const OutputPort p = outputs[path[k].first];
          const OutputPort s = sources[p.block->index()][path[k].second];
          // p reads input path[k].second, which s feeds.
          if (k == start) cycle << PortName(*s.block, false, s.index);
          cycle << " -> " << PortName(*p.block, true, path[k].second) << " -> " << PortName(*p.block, false, p.index);
        }
        cycle << " (each output reads the input before it directly; break the loop with a block whose output "
                 "depends only on its state)";
        throw std::logic_error(cycle.str());
      }
      if (mark[sid] == 0) visit(sid);
      path.pop_back();
    }
    mark[id] = 2;
    order.push_back(port);
  };
  for (std::size_t id = 0; id < outputs.size(); ++id) {
    if (mark[id] == 0) visit(static_cast<int>(id));
  }

  // Base tick: the shortest update period; every other period must be an integer multiple of it.
  double tick = 0.0;
  for (const auto& block : blocks_) {
    if (block->has_periodic_update() && (tick == 0.0 || block->update_period_sec() < tick)) {
      tick = block->update_period_sec();
    }
  }
  std::vector<std::int64_t> period_ticks(n, 0);
  std::vector<int> updating, continuous;
  for (int b = 0; b < n; ++b) {
    const Block& block = *blocks_[b];
    if (block.has_periodic_update()) {
      const double ratio = block.update_period_sec() / tick;
      const double rounded = std::round(ratio);
      if (std::abs(ratio - rounded) > 1e-9 * rounded) {
        throw std::invalid_argument(
            "block '" + block.name() + "' updates every " + std::to_string(block.update_period_sec()) +
            " s, not an integer multiple of the diagram's base tick " + std::to_string(tick) + " s");
      }
      period_ticks[b] = static_cast<std::int64_t>(rounded);
      updating.push_back(b);
    }
    if (block.continuous_state_size() > 0) continuous.push_back(b);
  }

  auto layout = std::make_shared<ContextLayout>();
  layout->blocks.resize(n);
  for (int b = 0; b < n; ++b) {
    const Block& block = *blocks_[b];
    BlockLayout& bl = layout->blocks[b];
    for (int o = 0; o < block.num_outputs(); ++o) {
      bl.output_offsets.push_back(layout->signal_size);
      layout->signal_size += block.output_size(o);
    }
    bl.discrete_begin = layout->discrete_size;
    for (int g = 0; g < block.num_discrete_states(); ++g) {
      bl.discrete_offsets.push_back(layout->discrete_size);
      layout->discrete_size += static_cast<int>(block.default_discrete_state(g).size());
    }
    bl.discrete_size = layout->discrete_size - bl.discrete_begin;
    bl.continuous_begin = layout->continuous_size;
    bl.continuous_size = block.continuous_state_size();
    layout->continuous_size += bl.continuous_size;
  }
  for (int b = 0; b < n; ++b) {
    for (const OutputPort& source : sources[b]) {
      layout->blocks[b].input_offsets.push_back(layout->blocks[source.block->index()].output_offsets[source.index]);
    }
  }

  Diagram diagram;
  diagram.blocks_ = std::move(blocks_);
  for (const auto& [from, to] : connections_) diagram.connections_.push_back({from, to});
  diagram.sources_ = std::move(sources);
  diagram.evaluation_order_ = std::move(order);
  diagram.update_period_ticks_ = std::move(period_ticks);
  diagram.updating_blocks_ = std::move(updating);
  diagram.continuous_blocks_ = std::move(continuous);
  diagram.tick_period_sec_ = tick;
  diagram.layout_ = std::move(layout);
  blocks_.clear();
  connections_.clear();
  return diagram;
}

}  // namespace idlearn
