#pragma once
/// @file
/// Base class of every block: ports, state and periodic update declared in the constructor.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "blocks/framework/block_context.h"
#include "blocks/framework/block_workspace.h"
#include "blocks/framework/port.h"
#include "blocks/framework/vector_view.h"

namespace idlearn {

/// A leaf system of a diagram (after Drake's LeafSystem). A subclass declares, in its constructor, named
/// fixed-size input and output ports, discrete-state groups with a periodic update, and continuous state
/// with CalcTimeDerivatives(). All calculations are const: run-time values live in the Context, so a
/// block is stateless after construction.
///
/// Discrete semantics at every update tick k (output-then-update, a Mealy machine):
/// outputs y[k] = g(x[k], u[k]); then x[k+1] = f(x[k], u[k]) for every block from the same y[k].
class Block {
 public:
  /// Calculates an output port's values.
  using OutputCalc = std::function<void(const BlockContext&, VectorView)>;
  /// Writes the next discrete state from the current state and inputs.
  using UpdateCalc = std::function<void(const BlockContext&, DiscreteValues&)>;
  /// Writes the time derivatives of the continuous state (inputs held at their tick values).
  using DerivativesCalc = std::function<void(const BlockContext&, VectorView)>;

  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  /// Name given by DiagramBuilder::Add (unique in its diagram).
  const std::string& name() const { return name_; }
  /// The block's C++ class, demangled (e.g. "idlearn::OffsetAdapter").
  std::string type_name() const;
  /// "'name' (Class)" once named, else "Class": how messages name this block.
  std::string Describe() const;
  /// Position of the block in its diagram (set by the builder).
  int index() const { return index_; }

  /// Input port called `port_name`; throws std::invalid_argument naming the block and listing its inputs.
  InputPort input(const std::string& port_name) const;
  /// Output port called `port_name`; throws std::invalid_argument naming the block and listing its outputs.
  OutputPort output(const std::string& port_name) const;

  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  const std::string& input_name(int i) const { return inputs_.at(i).name; }
  int input_size(int i) const { return inputs_.at(i).size; }
  const std::string& output_name(int i) const { return outputs_.at(i).name; }
  int output_size(int i) const { return outputs_.at(i).size; }
  /// Input ports read by output `i` (all inputs if declared DependsOn::AllInputs()).
  std::vector<int> output_dependencies(int i) const;

  int num_discrete_states() const { return static_cast<int>(discrete_.size()); }
  const std::string& discrete_state_name(int i) const { return discrete_.at(i).name; }
  const Eigen::VectorXd& default_discrete_state(int i) const { return discrete_.at(i).initial; }
  /// Throws std::out_of_range naming this block and listing its discrete states unless `index` is one of
  /// them.
  void CheckDiscreteStateIndex(DiscreteStateIndex index) const {
    if (index.value < 0 || index.value >= num_discrete_states()) ThrowBadDiscreteStateIndex(index);
  }
  /// Period of the block's periodic update in seconds, or 0 if it has none.
  double update_period_sec() const { return update_period_sec_; }
  bool has_periodic_update() const { return static_cast<bool>(update_); }

  int continuous_state_size() const { return static_cast<int>(continuous_initial_.size()); }
  const Eigen::VectorXd& default_continuous_state() const { return continuous_initial_; }
  /// Whether DeclareTimeDerivatives() was called (Build() requires it for continuous state).
  bool has_time_derivatives() const { return static_cast<bool>(derivatives_); }

  /// Creates this block's scratch memory for one Context (default: none).
  virtual std::unique_ptr<BlockWorkspace> MakeWorkspace() const { return nullptr; }

  // Called by the framework.
  void CalcOutput(const BlockContext& context, int output_index, VectorView values) const {
    outputs_[output_index].calc(context, values);
  }
  void CalcDiscreteUpdate(const BlockContext& context, DiscreteValues& next) const { update_(context, next); }
  /// Time derivatives of the continuous state (inputs held at their tick values), by the declared calculator.
  void CalcTimeDerivatives(const BlockContext& context, VectorView derivatives) const {
    derivatives_(context, derivatives);
  }

 protected:
  Block() = default;

  /// Declares an input port of `size` (>= 1) values. Throws std::logic_error for a duplicate name.
  InputPort DeclareInputPort(std::string port_name, int size);
  /// Declares an output port of `size` values computed by `calc`, reading the inputs in `depends_on`.
  OutputPort DeclareOutputPort(std::string port_name, int size, OutputCalc calc,
                               DependsOn depends_on = DependsOn::AllInputs());
  /// Member-function form: `DeclareOutputPort("tau", 2, &MyBlock::CalcTorque, DependsOn::Nothing())`.
  template <class Derived>
  OutputPort DeclareOutputPort(std::string port_name, int size,
                               void (Derived::*calc)(const BlockContext&, VectorView) const,
                               DependsOn depends_on = DependsOn::AllInputs()) {
    const Derived* self = Self<Derived>("DeclareOutputPort('" + port_name + "')");
    return DeclareOutputPort(
        std::move(port_name), size, [self, calc](const BlockContext& c, VectorView v) { (self->*calc)(c, v); },
        std::move(depends_on));
  }
  /// Declares a discrete-state group starting at `initial`.
  DiscreteStateIndex DeclareDiscreteState(std::string state_name, const Eigen::VectorXd& initial);
  /// Declares the periodic update of all discrete state, every `period_sec` (> 0) seconds from t = 0.
  void DeclarePeriodicUpdate(double period_sec, UpdateCalc update);
  template <class Derived>
  void DeclarePeriodicUpdate(double period_sec, void (Derived::*update)(const BlockContext&, DiscreteValues&) const) {
    const Derived* self = Self<Derived>("DeclarePeriodicUpdate");
    DeclarePeriodicUpdate(period_sec,
                          [self, update](const BlockContext& c, DiscreteValues& n) { (self->*update)(c, n); });
  }
  /// Declares continuous state starting at `initial`; its derivatives come from DeclareTimeDerivatives().
  void DeclareContinuousState(const Eigen::VectorXd& initial);
  /// Declares how the continuous state's time derivatives are calculated (once per block).
  void DeclareTimeDerivatives(DerivativesCalc calc);
  /// Member-function form: `DeclareTimeDerivatives(&MyPlant::CalcDerivatives)`.
  template <class Derived>
  void DeclareTimeDerivatives(void (Derived::*calc)(const BlockContext&, VectorView) const) {
    const Derived* self = Self<Derived>("DeclareTimeDerivatives");
    DeclareTimeDerivatives([self, calc](const BlockContext& c, VectorView v) { (self->*calc)(c, v); });
  }

 private:
  friend class DiagramBuilder;
  struct InputDeclaration {
    std::string name;
    int size;
  };
  struct OutputDeclaration {
    std::string name;
    int size;
    OutputCalc calc;
    DependsOn depends_on;
  };
  struct DiscreteDeclaration {
    std::string name;
    Eigen::VectorXd initial;
  };
  /// `this` as the class whose member function `what` binds; throws std::logic_error if the block is
  /// not a `Derived` (a calculator of another block class).
  template <class Derived>
  const Derived* Self(const std::string& what) const {
    static_assert(std::is_base_of_v<Block, Derived>, "a calculator must be a member function of a Block subclass");
    const Derived* self = dynamic_cast<const Derived*>(this);
    if (self == nullptr) ThrowWrongCalculatorClass(what, typeid(Derived).name());
    return self;
  }
  [[noreturn]] void ThrowWrongCalculatorClass(const std::string& what, const char* mangled_class) const;
  [[noreturn]] void ThrowBadDiscreteStateIndex(DiscreteStateIndex index) const;

  std::string name_;
  int index_ = -1;
  std::vector<InputDeclaration> inputs_;
  std::vector<OutputDeclaration> outputs_;
  std::vector<DiscreteDeclaration> discrete_;
  double update_period_sec_ = 0.0;
  UpdateCalc update_;
  Eigen::VectorXd continuous_initial_;
  DerivativesCalc derivatives_;
};

}  // namespace idlearn
