// Shared march of the `stability` command (stability_common.hpp).
#include "stability_common.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "rotor3d/core/error.hpp"

namespace rotor3d {

void requirePitchJoint(const CaseFile& c, const RotorCase& rc, const RotorControls& controls) {
    if ((controls.collective != 0 || controls.cosine != 0 || controls.sine != 0) && !rc.model.joint)
        throw InputError(c.path.string() + ": key 'transient.collective_deg': pitch controls need [root] kind = \"joint\"");
}

MarchedResponse marchToPeriodicResponse(RunContext& ctx, RotorCase& rc, const RotorControls& controls, bool record_azimuths,
                                        const std::string& message) {
    const CaseFile& c = ctx.case_file;
    RotorSimulation& sim = *rc.simulation;
    const int per_rev = sim.stepsPerRevolution();
    std::vector<AzimuthState> ring(record_azimuths ? per_rev : 0);
    long long recorded = 0;
    if (record_azimuths)
        sim.setStepObserver([&](const AzimuthSample& sample, const DynamicState& state) {
            AzimuthState& slot = ring[recorded++ % per_rev];
            slot.azimuth = sample.azimuth;
            slot.u = state.u;
            slot.v = state.v;
        });
    sim.setControls(controls);
    const double pitch = controls.collective + controls.cosine, ct_guess = rotorThrustGuess(c, rc.solidity, controls.collective);
    // Hover: start at the static aeroelastic equilibrium (the march then has no start transient to settle).
    const bool steady = c.stability.hover_start == "static" && rc.airloads && rc.airloads->flight().advanceRatio() == 0.0 &&
                        controls.cosine == 0.0 && controls.sine == 0.0;
    const Eigen::VectorXd centrifugal = rotorStartState(ctx, rc, pitch);
    const std::optional<HoverStart> hover = steady ? hoverAeroelasticStart(ctx, rc, pitch, ct_guess, centrifugal) : std::nullopt;
    if (hover) {
        ctx.progress(fmt::format("stability: static aeroelastic hover start in {} passes (C_T {:.5f})", hover->iterations, hover->thrust_coefficient));
        sim.start(hover->state, hover->thrust_coefficient);
    } else {
        if (steady) ctx.progress("stability: the static aeroelastic hover start did not converge; starting from the centrifugal state");
        sim.start(centrifugal, ct_guess);
    }
    ctx.progress(message);
    MarchedResponse out;
    out.static_start_passes = hover ? hover->iterations : 0;
    out.last = sim.runToPeriodic(2, std::max(2, static_cast<int>(std::ceil(c.transient.revolutions))), &out.revolutions);
    if (record_azimuths) {
        sim.setStepObserver(nullptr);
        if (recorded < per_rev) throw AnalysisError("stability: fewer azimuth steps than one revolution were marched");
        out.azimuths = std::move(ring);
        std::sort(out.azimuths.begin(), out.azimuths.end(), [](const AzimuthState& a, const AzimuthState& b) { return a.azimuth < b.azimuth; });
    }
    return out;
}

}  // namespace rotor3d
