#pragma once
/// @file
/// Records chosen output ports at every tick into memory sized for the whole run (for runs of a known,
/// modest length; CsvSignalStream streams a log of any length to a file instead).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/port.h"

namespace idlearn {

/// Preallocated log of output-port values, one row per recorded tick: column 0 is the time [s], then the
/// values of each logged port in the order added. Record() never allocates; once `capacity` rows are
/// stored, further records are counted in dropped() and discarded.
class SignalLogger {
 public:
  /// `capacity` >= 1 rows (e.g. the number of ticks of the run).
  /// Throws std::invalid_argument for capacity < 1 and std::bad_alloc (leaving nothing behind) if the rows
  /// do not fit in memory.
  explicit SignalLogger(int capacity);

  /// Logs `port` under the column prefix `label` (columns label[0], label[1], ...). Before recording. Throws
  /// std::bad_alloc with the log unchanged if the wider rows do not fit in memory.
  void AddSignal(OutputPort port, const std::string& label);
  /// Appends the current values of every logged port (called from a Simulator monitor).
  void Record(const Context& context);

  int rows() const { return rows_; }
  int dropped() const { return dropped_; }
  /// Index of the first column of the signal labelled `label`; throws std::invalid_argument if absent.
  int ColumnOf(const std::string& label) const;
  /// The recorded rows: rows() x (1 + total width).
  Eigen::Block<const Eigen::MatrixXd> data() const { return data_.topRows(rows_); }
  /// Values of signal `label` over time: rows() x its width.
  Eigen::Block<const Eigen::MatrixXd> Signal(const std::string& label) const;
  std::vector<std::string> ColumnNames() const;
  /// The log as CSV text with a header row.
  std::string ToCsv() const;

 private:
  void Reallocate();

  struct LoggedSignal {
    OutputPort port;
    std::string label;
    int width;
    int column;
  };
  std::vector<LoggedSignal> signals_;
  Eigen::MatrixXd data_;
  int capacity_;
  int width_ = 1;
  int rows_ = 0;
  int dropped_ = 0;
};

}  // namespace idlearn
