#include "blocks/framework/block.h"

#include <cxxabi.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace idlearn {
namespace {

template <class Declarations>
std::string ListNames(const Declarations& declarations) {
  std::string names;
  for (const auto& d : declarations) names += (names.empty() ? "" : ", ") + d.name;
  return names.empty() ? "(none)" : names;
}

std::string Demangle(const char* mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(abi::__cxa_demangle(mangled, nullptr, nullptr, &status), std::free);
  return status == 0 && demangled ? std::string(demangled.get()) : std::string(mangled);
}

}  // namespace

std::string Block::type_name() const { return Demangle(typeid(*this).name()); }

std::string Block::Describe() const { return name_.empty() ? type_name() : "'" + name_ + "' (" + type_name() + ")"; }

void Block::ThrowWrongCalculatorClass(const std::string& what, const char* mangled_class) const {
  throw std::logic_error(Describe() + ": " + what + " binds a member function of " + Demangle(mangled_class) +
                         ", which this block is not; bind a member function of " + type_name() +
                         " (or of a base class of it)");
}

void Block::ThrowBadDiscreteStateIndex(DiscreteStateIndex index) const {
  std::string states;
  for (int i = 0; i < num_discrete_states(); ++i) {
    states += (i ? ", " : "") + discrete_[i].name + " (#" + std::to_string(i) + ")";
  }
  throw std::out_of_range("block " + Describe() + " has no discrete state #" + std::to_string(index.value) +
                          "; its discrete states are: " + (states.empty() ? "(none)" : states) +
                          " (a DiscreteStateIndex of another block, or one never declared)");
}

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

InputPort Block::DeclareInputPort(std::string port_name, int size) {
  if (size < 1)
    throw std::logic_error(Describe() + ": input port '" + port_name + "' must have size >= 1, got " +
                           std::to_string(size));
  for (const auto& d : inputs_) {
    if (d.name == port_name) throw std::logic_error(Describe() + ": input port '" + port_name + "' declared twice");
  }
  inputs_.push_back({std::move(port_name), size});
  return InputPort{this, num_inputs() - 1};
}

OutputPort Block::DeclareOutputPort(std::string port_name, int size, OutputCalc calc, DependsOn depends_on) {
  if (size < 1)
    throw std::logic_error(Describe() + ": output port '" + port_name + "' must have size >= 1, got " +
                           std::to_string(size));
  for (const auto& d : outputs_) {
    if (d.name == port_name) throw std::logic_error(Describe() + ": output port '" + port_name + "' declared twice");
  }
  if (!calc) throw std::logic_error(Describe() + ": output port '" + port_name + "' has no calculator");
  for (const InputPort& port : depends_on.inputs()) {
    if (port.block != this || port.index < 0 || port.index >= num_inputs()) {
      throw std::logic_error(Describe() + ": output port '" + port_name +
                             "' depends on an input that is not one of this block's");
    }
  }
  outputs_.push_back({std::move(port_name), size, std::move(calc), std::move(depends_on)});
  return OutputPort{this, num_outputs() - 1};
}

DiscreteStateIndex Block::DeclareDiscreteState(std::string state_name, const Eigen::VectorXd& initial) {
  if (initial.size() < 1) {
    throw std::logic_error(Describe() + ": discrete state '" + state_name + "' must have size >= 1");
  }
  for (const auto& d : discrete_) {
    if (d.name == state_name)
      throw std::logic_error(Describe() + ": discrete state '" + state_name + "' declared twice");
  }
  discrete_.push_back({std::move(state_name), initial});
  return DiscreteStateIndex{num_discrete_states() - 1};
}

void Block::DeclarePeriodicUpdate(double period_sec, UpdateCalc update) {
  if (!(period_sec > 0.0) || !std::isfinite(period_sec)) {
    throw std::logic_error(Describe() + ": update period must be finite and > 0 s, got " + std::to_string(period_sec));
  }
  if (update_) throw std::logic_error(Describe() + ": a block declares at most one periodic update");
  if (!update) throw std::logic_error(Describe() + ": periodic update has no calculator");
  update_period_sec_ = period_sec;
  update_ = std::move(update);
}

void Block::DeclareContinuousState(const Eigen::VectorXd& initial) {
  if (initial.size() < 1) throw std::logic_error(Describe() + ": continuous state must have size >= 1");
  if (continuous_initial_.size() > 0) throw std::logic_error(Describe() + ": continuous state declared twice");
  continuous_initial_ = initial;
}

void Block::DeclareTimeDerivatives(DerivativesCalc calc) {
  if (!calc) throw std::logic_error(Describe() + ": time derivatives have no calculator");
  if (derivatives_) throw std::logic_error(Describe() + ": time derivatives declared twice");
  derivatives_ = std::move(calc);
}

}  // namespace idlearn
