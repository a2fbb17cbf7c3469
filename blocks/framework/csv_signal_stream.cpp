#include "blocks/framework/csv_signal_stream.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "blocks/framework/block.h"

namespace idlearn {
namespace {

/// The longest text of one value with 10 significant digits ("-1.234567891e-308") and its comma.
constexpr std::size_t kMaxValueChars = 24;

}  // namespace

CsvSignalStream::CsvSignalStream(std::ostream& out) : out_(out), row_(kMaxValueChars + 2) {}

void CsvSignalStream::AddSignal(OutputPort port, const std::string& label) {
  if (rows_ > 0) throw std::logic_error("CsvSignalStream: AddSignal after recording started");
  if (port.block == nullptr) throw std::invalid_argument("CsvSignalStream: null port for '" + label + "'");
  for (const std::string& l : labels_) {
    if (l == label) throw std::invalid_argument("CsvSignalStream: label '" + label + "' used twice");
  }
  const int width = port.block->output_size(port.index);
  signals_.push_back({port, width});
  labels_.push_back(label);
  width_ += width;
  row_.resize(static_cast<std::size_t>(width_) * kMaxValueChars + 2);
}

std::vector<std::string> CsvSignalStream::ColumnNames() const {
  std::vector<std::string> names{"time_sec"};
  for (std::size_t s = 0; s < signals_.size(); ++s) {
    for (int i = 0; i < signals_[s].width; ++i) names.push_back(labels_[s] + "[" + std::to_string(i) + "]");
  }
  return names;
}

void CsvSignalStream::Append(double value, bool first) {
  char* at = row_.data() + row_length_;
  if (!first) *at++ = ',';
  const int written = std::snprintf(at, kMaxValueChars, "%.10g", value);
  row_length_ = static_cast<std::size_t>(at - row_.data()) + static_cast<std::size_t>(written);
}

void CsvSignalStream::Record(const Context& context) {
  if (rows_ == 0) {
    const std::vector<std::string> names = ColumnNames();
    for (std::size_t i = 0; i < names.size(); ++i) out_ << (i ? "," : "") << names[i];
    out_ << "\n";
  }
  row_length_ = 0;
  Append(context.time_sec(), true);
  for (const LoggedSignal& s : signals_) {
    const ConstVectorView values = context.output(s.port);
    for (int i = 0; i < s.width; ++i) Append(values[i], false);
  }
  row_[row_length_++] = '\n';
  out_.write(row_.data(), static_cast<std::streamsize>(row_length_));
  ++rows_;
}

}  // namespace idlearn
