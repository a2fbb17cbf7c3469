#include "blocks/framework/signal_logger.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "blocks/framework/block.h"

namespace idlearn {

SignalLogger::SignalLogger(int capacity) : capacity_(capacity) {
  if (capacity < 1) throw std::invalid_argument("SignalLogger: capacity must be >= 1");
  Reallocate();
}

void SignalLogger::Reallocate() {
  // A new matrix swapped in, never data_.resize(): if the allocation fails, data_ keeps its valid buffer
  // (Eigen's resize frees the old buffer first and would leave a dangling pointer behind a failed one).
  Eigen::MatrixXd grown(capacity_, width_);
  data_.swap(grown);
}

void SignalLogger::AddSignal(OutputPort port, const std::string& label) {
  if (rows_ > 0) throw std::logic_error("SignalLogger: AddSignal after recording started");
  if (port.block == nullptr) throw std::invalid_argument("SignalLogger: null port for '" + label + "'");
  for (const LoggedSignal& s : signals_) {
    if (s.label == label) throw std::invalid_argument("SignalLogger: label '" + label + "' used twice");
  }
  const int width = port.block->output_size(port.index);
  signals_.push_back({port, label, width, width_});
  width_ += width;
  Reallocate();
}

void SignalLogger::Record(const Context& context) {
  if (rows_ >= capacity_) {
    ++dropped_;
    return;
  }
  data_(rows_, 0) = context.time_sec();
  for (const LoggedSignal& s : signals_) {
    data_.row(rows_).segment(s.column, s.width) = context.output(s.port).transpose();
  }
  ++rows_;
}

int SignalLogger::ColumnOf(const std::string& label) const {
  for (const LoggedSignal& s : signals_) {
    if (s.label == label) return s.column;
  }
  throw std::invalid_argument("SignalLogger: no signal labelled '" + label + "'");
}

Eigen::Block<const Eigen::MatrixXd> SignalLogger::Signal(const std::string& label) const {
  const int column = ColumnOf(label);
  for (const auto& s : signals_) {
    if (s.column == column) return data_.block(0, column, rows_, s.width);
  }
  throw std::logic_error("unreachable");
}

std::vector<std::string> SignalLogger::ColumnNames() const {
  std::vector<std::string> names{"time_sec"};
  for (const auto& s : signals_) {
    for (int i = 0; i < s.width; ++i) names.push_back(s.label + "[" + std::to_string(i) + "]");
  }
  return names;
}

std::string SignalLogger::ToCsv() const {
  std::ostringstream csv;
  const auto names = ColumnNames();
  for (std::size_t i = 0; i < names.size(); ++i) csv << (i ? "," : "") << names[i];
  csv << "\n" << std::setprecision(10);
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < width_; ++c) csv << (c ? "," : "") << data_(r, c);
    csv << "\n";
  }
  return csv.str();
}

}  // namespace idlearn
