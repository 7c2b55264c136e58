#pragma once
/// The EvaluationReport as text: JSON for machines (schema in
/// docs/evaluation.md "Report"), Markdown for people and papers, and a short
/// plain summary for the terminal. Strings only; the tool writes them.
#include <string>

#include "tools/eval/evaluation_report.h"

namespace skidvio {

/// Pretty-printed JSON, absent parts as null; doubles in round-trip precision.
std::string evaluationReportJson(const EvaluationReport& report);

/// Markdown with one table per metric.
std::string evaluationReportMarkdown(const EvaluationReport& report);

/// A few lines for the terminal: the headline number of each metric.
std::string evaluationReportSummary(const EvaluationReport& report);

}  // namespace skidvio
