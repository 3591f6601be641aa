// Text and JSON reports of `lipcart eval` (held-out model evaluation and the oracle).
#pragma once

#include <string>

#include "lipcart/evaluation.h"
#include "lipcart/oracle.h"

namespace lipcart::cli {

struct ReportContext {
  std::string model_path;  // empty for the oracle
  std::string corpus;
  std::string split;
  double rate_hz = 0;
  std::string vertical_axis;  // "x", "y" or "z"
  bool per_utterance = false;
};

void PrintModelText(const ModelEvaluation& e, const ReportContext& c);
std::string ModelJson(const ModelEvaluation& e, const ReportContext& c);

void PrintOracleText(const OracleReport& r, const OracleOptions& o, const ReportContext& c);
std::string OracleJson(const OracleReport& r, const OracleOptions& o, const ReportContext& c);

}  // namespace lipcart::cli
