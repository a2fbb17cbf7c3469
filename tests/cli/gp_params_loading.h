#pragma once
/// @file
/// The GP parameters a planar or KUKA scenario document holding only its kind gets, with overrides: how the
/// gp.* key tests read what a key set.

#include <string>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn::testing {

/// The GP parameters of "scenario: planar" with `overrides` ("key=value").
inline GaussianProcessErrorModel::Params PlanarGp(const std::vector<std::string>& overrides) {
  return LoadPlanar("scenario: planar\n", "test.yaml", overrides).base.gp;
}

/// The GP parameters of "scenario: kuka" with `overrides` ("key=value").
inline GaussianProcessErrorModel::Params KukaGp(const std::vector<std::string>& overrides) {
  return LoadKukaScenarioFile(ReadScenarioDocument("scenario: kuka\n", "k.yaml", overrides), "k.yaml").base.gp;
}

}  // namespace idlearn::testing
