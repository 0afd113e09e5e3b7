// Reads a run log (the CSV orbitd writes, one row per cycle) by column name, for the scenario
// acceptance tests: they judge a run only by what its log says.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace orbit::test {

class RunLog {
 public:
  explicit RunLog(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::string line;
    std::getline(in, line);
    header_ = split(line);
    for (std::size_t i = 0; i < header_.size(); ++i) index_[header_[i]] = i;
    while (std::getline(in, line)) {
      if (!line.empty()) rows_.push_back(split(line));
    }
  }

  std::size_t size() const { return rows_.size(); }
  bool has(const std::string& column) const { return index_.count(column) != 0; }
  const std::string& text(std::size_t row, const std::string& column) const {
    return rows_.at(row).at(index_.at(column));
  }
  double num(std::size_t row, const std::string& column) const {
    return std::stod(text(row, column));
  }
  std::vector<double> column(const std::string& name) const {
    std::vector<double> out;
    out.reserve(rows_.size());
    for (std::size_t r = 0; r < rows_.size(); ++r) out.push_back(num(r, name));
    return out;
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  }

  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace orbit::test
