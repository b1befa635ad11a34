#pragma once
// Measured datasets have one reader: the documented CSV format of docs/datasets.md
// (furrow::loop::read_dataset_csv). The CLI reads a file with it and sends the contract's
// message (furrow.v1.Dataset); the server gives the loop the same rows back. This file is the one
// place the two shapes are converted, and says which operating points a row stands for.
#include <string>
#include <vector>

#include "furrow/loop/dataset.h"
#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// The operating points a row's measurements stand for: mean_over when given (the row is the mean
// of their simulations), else the row's point.
std::vector<furrow::v1::OperatingPoint> row_points(const furrow::v1::DatasetRow& row);

// The runs that simulate a dataset once (a validation study): one per point of every row, rows in
// order, a mean row's points one after another. The run's index in a study is its position here.
struct RowPoint {
  int row = 0;
  int point = 0;  // index into row_points(row)
};
std::vector<RowPoint> dataset_runs(const furrow::v1::Dataset& dataset);

// A CSV file in the documented format as the contract's message: name = the file's stem, the
// file's comment lines kept. Throws furrow::loop::DatasetError naming the file, line and column.
furrow::v1::Dataset read_dataset_file(const std::string& path);
furrow::v1::Dataset to_proto(const furrow::loop::Dataset& dataset);

// The contract's dataset as the loop's: a row's soil falls back to the dataset's, unnamed rows
// are called rowN, a zero sd, standard_error or count is "not given" (proto3). Throws InvalidSpec (dataset.rows[i].measurements[j].output) for an output
// the loop does not know.
furrow::loop::Dataset to_loop(const furrow::v1::Dataset& dataset);

// The soil a run of a dataset row gets: the study's when it names one, else the dataset's with
// the row's preset (row_soil, "" = none) in place of the dataset's.
furrow::v1::Soil run_soil(const furrow::v1::StudySpec& study, const furrow::v1::Dataset& dataset,
                          const std::string& row_soil);

// The loop's tool names ("hoe/<preset>") and the contract's (the preset name alone).
std::string loop_tool_name(const std::string& contract_tool);
std::string contract_tool_name(const std::string& loop_tool);

}  // namespace furrow::spec
