// The restock CLI's verbs. Each registers its options on the app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>

namespace restock {

void AddRenderVerb(CLI::App& app);
void AddAssetsVerb(CLI::App& app);
void AddRecognizeVerb(CLI::App& app);
void AddPlanVerb(CLI::App& app);
void AddRunVerb(CLI::App& app);
void AddBenchVerb(CLI::App& app);
void AddBatchVerb(CLI::App& app);
void AddProbeVerb(CLI::App& app);
void AddRegressVerb(CLI::App& app);
void AddReportVerb(CLI::App& app);
void AddServeVerb(CLI::App& app);

}  // namespace restock
