#pragma once
// Shared set-up of the time-domain commands (`transient`, `trim`): model, rotating frame, blade
// airloads from [aero] and [flight], the rotor simulation, and the azimuth-history outputs.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "rotor3d/io/airfoil_model.hpp"
#include "rotor3d/solver/rotor_simulation.hpp"

namespace rotor3d {

struct RotorCase {
    Model model;
    std::unique_ptr<StructuralSystem> system;
    RotatingFrame frame;
    std::unique_ptr<AirfoilModel> airfoils;
    std::unique_ptr<BladeAirloads> airloads;  // null without aerodynamics
    std::unique_ptr<RotorSimulation> simulation;
    double radius = 0.0;
    double solidity = 0.0;
    double thrust_normalization = 0.0;  // rho pi R^2 (Omega R)^2 (0 without aero)
};

// Pulse on a joint coordinate (index 0-5), 1 - cos shape, from t0 for a duration (s).
struct JointPulse {
    int dof = -1;
    double amplitude = 0.0, start = 0.0, duration = 0.0;
};

// `aero`: build the airloads from [aero]/[flight] (needs [aero]).
RotorCase makeRotorCase(const RunContext& ctx, bool aero, const JointPulse& pulse = {});
// Static centrifugal solution with the pitch joint at `pitch` (rad): the start of the time marching.
Eigen::VectorXd rotorStartState(const RunContext& ctx, const RotorCase& rc, double pitch);

// Hover (and axial flight): the steady rotating-frame state with the airloads, v = 0 — the fixed point of
// u -> airloads(u, inflow(C_T)) -> static solve with them as dead loads (warm-started), under-relaxed.
// A march started there is steady from its first step (no start transient to settle). nullopt: the static
// solve failed or the iteration did not converge in 40 passes (the caller falls back to the centrifugal start).
struct HoverStart {
    Eigen::VectorXd state;
    double thrust_coefficient = 0.0;
    int iterations = 0;
};
// `centrifugal_state`: rotorStartState at the same pitch (the first pass's warm start).
std::optional<HoverStart> hoverAeroelasticStart(const RunContext& ctx, RotorCase& rc, double pitch, double initial_ct,
                                                const Eigen::VectorXd& centrifugal_state);

// Rough C_T at a collective (rad) to start the inflow: blade-element/momentum at the 3/4-radius pitch.
double rotorThrustGuess(const CaseFile& c, double solidity, double collective);

// Writes DIR/azimuth.csv, DIR/harmonics.csv (0-4/rev of root loads and tip deflections over the last
// revolution), DIR/azimuth.png (via python3), and returns the harmonics as JSON.
nlohmann::json writeAzimuthOutputs(const RunContext& ctx, const std::vector<RevolutionSummary>& revolutions,
                                   nlohmann::json& files);

// `trim` of a case with a [coaxial] table (coaxial_trim.cpp).
int runCoaxialTrim(RunContext& ctx);

}  // namespace rotor3d
