#pragma once
// A finished study's analysis, stored as Study.analysis_json (format in docs/service.md).
// Each study kind has its own section; sweeps get trend fits, comparisons rankings,
// calibrations a torque-modulus line, validations the errors per row and output
// (server/analysis_validation.cpp); a loop study's section is the loop orchestration's report
// (server/loop_orchestrator.cpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/study_service.pb.h"

namespace furrow::server {

std::string analyse(const furrow::v1::StudySpec& spec, const std::vector<furrow::v1::Run>& runs,
                    const furrow::v1::Dataset* dataset);

// The validation section: per dataset row and measured output, and per output (see the file's
// comment for the conventions).
nlohmann::json validation_section(const furrow::v1::StudySpec& spec,
                                  const std::vector<furrow::v1::Run>& runs,
                                  const furrow::v1::Dataset* dataset);

// Least-squares polynomial fit y = c0 + c1 x (+ c2 x^2); empty when underdetermined.
struct PolyFit {
  std::vector<double> coefficients;  // c0, c1[, c2]
  double r2 = 0;
  double residual_sd = 0;
  int n = 0;
};
PolyFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree);

// The outputs a summary carries, by name, for fits and rankings.
std::vector<std::pair<std::string, double>> summary_outputs(const furrow::v1::RunSummary& summary);

}  // namespace furrow::server
