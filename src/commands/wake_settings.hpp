#pragma once
// The [wake] case table as the free-wake model's settings (hover command and the time-domain rotor).
#include "rotor3d/aero/free_wake.hpp"
#include "rotor3d/io/case_file.hpp"

namespace rotor3d {

inline aero::FreeWakeSettings freeWakeSettings(const WakeSection& w) {
    aero::FreeWakeSettings settings;
    settings.solution = w.solution == "time_marching" ? aero::WakeSolution::time_marching : aero::WakeSolution::relaxation;
    settings.azimuth_step_deg = w.azimuth_step_deg;
    settings.turns = w.turns;
    settings.far_wake_turns = w.far_wake_turns;
    settings.tip_vortex_fraction = w.tip_vortex_fraction;
    settings.release_radius_ratio = w.release_radius_ratio;
    settings.root_vortex = w.root_vortex;
    settings.initial_core_radius_over_chord = w.core_radius_over_chord;
    settings.core_chord = w.core_chord;
    settings.core_growth = w.core_growth;
    settings.lamb_oseen_constant = w.lamb_oseen_constant;
    settings.turbulent_viscosity_ratio = w.turbulent_viscosity_ratio;
    settings.relaxation = w.relaxation;
    settings.predictor_corrector = w.predictor_corrector;
    settings.tolerance = w.tolerance;
    settings.max_iterations = w.max_iterations;
    return settings;
}

}  // namespace rotor3d
