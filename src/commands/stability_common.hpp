#pragma once
// The part of `stability` shared by the isolated-blade and rotor-system analyses: the pitch-control check and
// the march to the periodic (forward flight) or steady (hover) response, recording the last revolution's states.
#include <string>
#include <vector>

#include "rotor_setup.hpp"
#include "rotor3d/solver/aeroelastic_linearization.hpp"

namespace rotor3d {

// Pitch controls need a pitch joint: InputError naming transient.collective_deg otherwise.
void requirePitchJoint(const CaseFile& c, const RotorCase& rc, const RotorControls& controls);

struct MarchedResponse {
    RevolutionSummary last;              // the last marched revolution
    int revolutions = 0;                 // revolutions marched
    std::vector<AzimuthState> azimuths;  // with record_azimuths: the last revolution's states, by azimuth
    int static_start_passes = 0;         // hover: passes of the static aeroelastic start (0: centrifugal start)
};

// Sets the controls, starts from the static state, prints `message` and marches to the periodic response
// (2 to max(2, ceil(transient.revolutions)) revolutions). With `record_azimuths` the states of the last
// revolution are kept (AnalysisError if fewer than one revolution of steps was marched).
MarchedResponse marchToPeriodicResponse(RunContext& ctx, RotorCase& rc, const RotorControls& controls, bool record_azimuths,
                                        const std::string& message);

}  // namespace rotor3d
