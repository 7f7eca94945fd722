#include "deploy/plot/csv_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace datri::plot {

namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(line);
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();  // a trailing empty field
  return out;
}

std::string StripCr(std::string s) {
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

}  // namespace

CsvTable CsvTable::Read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PlotError(path + ": cannot read");
  return Parse(in, path);
}

CsvTable CsvTable::Parse(std::istream& in, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::string line;
  if (!std::getline(in, line)) throw PlotError(name + ": empty file (expected a CSV header)");
  t.header_ = SplitLine(StripCr(line));
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = StripCr(line);
    if (line.empty()) continue;
    std::vector<std::string> row = SplitLine(line);
    if (row.size() != t.header_.size())
      throw PlotError(name + ":" + std::to_string(line_no) + ": " + std::to_string(row.size()) +
                      " fields, the header has " + std::to_string(t.header_.size()));
    t.cells_.push_back(std::move(row));
  }
  return t;
}

bool CsvTable::Has(const std::string& column) const {
  return std::find(header_.begin(), header_.end(), column) != header_.end();
}

std::vector<double> CsvTable::Column(const std::string& column, const std::string& what) const {
  const auto it = std::find(header_.begin(), header_.end(), column);
  if (it == header_.end())
    throw PlotError(name_ + ": no column '" + column + "'" +
                    (what.empty() ? std::string() : " (is it " + what + "?)"));
  const auto k = static_cast<std::size_t>(it - header_.begin());
  std::vector<double> out;
  out.reserve(cells_.size());
  for (std::size_t r = 0; r < cells_.size(); ++r) {
    const std::string& s = cells_[r][k];
    if (s.empty()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE)
      throw PlotError(name_ + ":" + std::to_string(r + 2) + ": column '" + column + "': '" + s +
                      "' is not a number");
    out.push_back(v);
  }
  return out;
}

std::string FirstPresent(const CsvTable& t, const std::vector<std::string>& columns) {
  for (const auto& c : columns)
    if (t.Has(c)) return c;
  return "";
}

}  // namespace datri::plot
