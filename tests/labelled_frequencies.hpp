#pragma once
// Frequencies by mode label of a case's blade at a rotor speed (rotating: modes about the centrifugal state), for
// the tests that compare a case's modes with a table (seed 000 Table 2) or with another case's.
#include <map>
#include <string>

#include "commands/rotating.hpp"
#include "rotor3d/io/case_file.hpp"
#include "rotor3d/io/model.hpp"

namespace rotor3d::testing {

inline std::map<std::string, double> labelledFrequencies(const CaseFile& c, double rpm) {
    const Model model = buildModel(c);
    const auto system = makeStructuralSystem(model);
    const LabelledModes m = modesAt(c, model, *system, rpm, nullptr, true);
    std::map<std::string, double> f;
    for (std::size_t k = 0; k < m.labels.size(); ++k) f[m.labels[k]] = m.modes.frequency_hz[k];
    return f;
}

}  // namespace rotor3d::testing
