#pragma once
/// @file
/// Streams chosen output ports to CSV text as a simulation runs, one row per recorded tick.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/port.h"

namespace idlearn {

/// Writes the values of output ports to a stream as CSV while a simulation runs, so that a log of any
/// length needs no memory beyond one row: a header row "time_sec,label[0],label[1],...", then one row per
/// Record() with the time [s] and every logged port's values in the order added, each with 10 significant
/// digits (the text SignalLogger::ToCsv() writes for the same values). After the first Record() (which also
/// writes the header), Record() formats into a buffer sized by AddSignal() and allocates nothing itself
/// (whether the stream's write allocates is up to the stream: a std::ofstream does not).
class CsvSignalStream {
 public:
  /// Writes to `out`, which must outlive this object.
  explicit CsvSignalStream(std::ostream& out);

  /// Logs `port` under the column prefix `label`. Before the first Record(); throws std::invalid_argument
  /// for a null port or a label used twice, std::logic_error after recording started.
  void AddSignal(OutputPort port, const std::string& label);
  /// Writes the header (before the first row) and one row of the current values (from a Simulator monitor).
  void Record(const Context& context);

  /// Rows written (the header not counted).
  std::int64_t rows() const { return rows_; }
  /// The header's column names: time_sec, then label[i] of every signal.
  std::vector<std::string> ColumnNames() const;

 private:
  struct LoggedSignal {
    OutputPort port;
    int width;
  };
  void Append(double value, bool first);

  std::ostream& out_;
  std::vector<LoggedSignal> signals_;
  std::vector<std::string> labels_;
  std::vector<char> row_;
  std::size_t row_length_ = 0;
  int width_ = 1;
  std::int64_t rows_ = 0;
};

}  // namespace idlearn
