// A CSV file with a header row, read by column name: the project's CSV outputs (curves.csv,
// datri-eval --sweep-csv / --timeseries / --trace, datri-launch --trace) gain columns over time,
// so a figure never relies on a column's position.
#pragma once

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace datri::plot {

// Bad input data (a missing file or column, an unreadable value): the message names the file and
// the field.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvTable {
 public:
  // Throws PlotError naming the file when it cannot be read or has no header.
  static CsvTable Read(const std::string& path);
  // `name` is what error messages call the input (a path).
  static CsvTable Parse(std::istream& in, const std::string& name);

  bool Has(const std::string& column) const;
  // The column's values; an empty field is NaN (no value). Throws PlotError naming the file and
  // the column when the column is missing or a field is not a number, and says what `what` the
  // file was expected to be (e.g. "a datri-eval --timeseries file").
  std::vector<double> Column(const std::string& column, const std::string& what = "") const;
  std::size_t rows() const { return cells_.size(); }
  const std::string& name() const { return name_; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
};

// The first of `columns` that the table has, "" when none: files whose first column names the
// swept quantity (latency_mean_ms or target_speed_mps).
std::string FirstPresent(const CsvTable& t, const std::vector<std::string>& columns);

}  // namespace datri::plot
