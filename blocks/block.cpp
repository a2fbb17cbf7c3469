#include "blocks/block.h"

#include <stdexcept>

namespace idlearn {
namespace {

template <class Declarations>
std::string ListNames(const Declarations& declarations) {
  std::string names;
  for (const auto& d : declarations) names += (names.empty() ? "" : ", ") + d.name;
  return names.empty() ? "(none)" : names;
}

}  // namespace

std::string Block::Describe() const { return name_.empty() ? std::string("(unnamed block)") : "'" + name_ + "'"; }

InputPort Block::input(const std::string& port_name) const {
  for (int i = 0; i < num_inputs(); ++i) {
    if (inputs_[i].name == port_name) return InputPort{this, i};
  }
  throw std::invalid_argument("block " + Describe() + " has no input port '" + port_name +
                              "'; its inputs are: " + ListNames(inputs_));
}

OutputPort Block::output(const std::string& port_name) const {
  for (int i = 0; i < num_outputs(); ++i) {
    if (outputs_[i].name == port_name) return OutputPort{this, i};
  }
  throw std::invalid_argument("block " + Describe() + " has no output port '" + port_name +
                              "'; its outputs are: " + ListNames(outputs_));
}

std::vector<int> Block::output_dependencies(int i) const {
  const DependsOn& depends_on = outputs_.at(i).depends_on;
  std::vector<int> result;
  if (depends_on.all_inputs()) {
    for (int j = 0; j < num_inputs(); ++j) result.push_back(j);
  } else {
    for (const InputPort& port : depends_on.inputs()) result.push_back(port.index);
  }
  return result;
}

void Block::CalcTimeDerivatives(const BlockContext&, VectorView derivatives) const {
  if (derivatives.size() != 0) {
    throw std::logic_error("block " + Describe() +
                           " declares continuous state but does not override CalcTimeDerivatives");
  }
}

InputPort Block::DeclareInputPort(std::string port_name, int size) {
  if (size < 1)
    throw std::logic_error("input port '" + port_name + "' must have size >= 1, got " + std::to_string(size));
  for (const auto& d : inputs_) {
    if (d.name == port_name) throw std::logic_error("input port '" + port_name + "' declared twice");
  }
  inputs_.push_back({std::move(port_name), size});
  return InputPort{this, num_inputs() - 1};
}

OutputPort Block::DeclareOutputPort(std::string port_name, int size, OutputCalc calc, DependsOn depends_on) {
  if (size < 1)
    throw std::logic_error("output port '" + port_name + "' must have size >= 1, got " + std::to_string(size));
  for (const auto& d : outputs_) {
    if (d.name == port_name) throw std::logic_error("output port '" + port_name + "' declared twice");
  }
  for (const InputPort& port : depends_on.inputs()) {
    if (port.block != this || port.index < 0 || port.index >= num_inputs()) {
      throw std::logic_error("output port '" + port_name + "' depends on an input that is not one of this block's");
    }
  }
  outputs_.push_back({std::move(port_name), size, std::move(calc), std::move(depends_on)});
  return OutputPort{this, num_outputs() - 1};
}

DiscreteStateIndex Block::DeclareDiscreteState(std::string state_name, const Eigen::VectorXd& initial) {
  if (initial.size() < 1) throw std::logic_error("discrete state '" + state_name + "' must have size >= 1");
  discrete_.push_back({std::move(state_name), initial});
  return DiscreteStateIndex{num_discrete_states() - 1};
}

void Block::DeclarePeriodicUpdate(double period_sec, UpdateCalc update) {
  if (!(period_sec > 0.0)) throw std::logic_error("update period must be > 0 s, got " + std::to_string(period_sec));
  if (update_) throw std::logic_error("a block declares at most one periodic update");
  update_period_sec_ = period_sec;
  update_ = std::move(update);
}

void Block::DeclareContinuousState(const Eigen::VectorXd& initial) {
  if (initial.size() < 1) throw std::logic_error("continuous state must have size >= 1");
  continuous_initial_ = initial;
}

}  // namespace idlearn
