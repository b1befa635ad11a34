#pragma once
// Measured datasets: rows of (operating point, measured outputs with their uncertainty).
// The CSV format is documented in docs/datasets.md; read_dataset_csv() reports errors with the
// file, line and column.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "furrow/loop/outputs.h"

namespace furrow::loop {

// One operating point, SI units and degrees as named.
struct PointSpec {
  std::string tool;  // "disc", "hoe/<preset>", "blade", "vane", ...
  std::string soil;  // soil preset name; empty = the simulator's default for the tool
  double gang_deg = 0;
  double tilt_deg = 0;
  double depth_m = 0;
  double speed_m_s = 0;
};

// One measured value and what the source says about its scatter.
struct Measurement {
  double value = 0;
  std::optional<double> sd;              // scatter of single measurements
  std::optional<double> standard_error;  // uncertainty of the value itself
  std::optional<int> count;              // replicates behind the value
  std::string note;
};

// A measured row. A row may be the mean over several operating points (the study reports the
// disc's soil-bin forces only as the mean over three tilt angles): the model value for such a
// row is the mean of the simulated sub-points.
struct DatasetRow {
  std::string id;
  std::vector<PointSpec> points;  // >= 1; the measurement is the mean over these
  std::array<std::optional<Measurement>, kOutputCount> measured{};
  int line = 0;  // first CSV line of the row (for messages)
};

struct Dataset {
  std::string name;
  std::vector<std::string> comments;  // the '#' lines of the file, in order
  std::vector<DatasetRow> rows;
  std::size_t observation_count() const;
};

// Error in a dataset file: the message names the source, line and column.
class DatasetError : public std::runtime_error {
 public:
  DatasetError(std::string source, int line, std::string column, const std::string& what);
  const std::string& source() const { return source_; }
  int line() const { return line_; }
  const std::string& column() const { return column_; }

 private:
  std::string source_;
  int line_;
  std::string column_;
};

// Parse a dataset CSV. `source` names the input in error messages (usually the file name).
Dataset read_dataset_csv(std::istream& in, const std::string& source, const std::string& name);
Dataset read_dataset_file(const std::string& path);

// The standard uncertainty of a measured value: the standard error if given, else sd/sqrt(count),
// else sd (a single measurement); empty if the row gives none (the loop then applies its stated
// default relative uncertainty).
std::optional<double> measurement_uncertainty(const Measurement& m);

}  // namespace furrow::loop
