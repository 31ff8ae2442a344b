// `stability`: hover aeroelastic eigen-analysis about the steady (time-marched) state: frequencies and
// damping ratios of the coupled blade modes with quasi-steady aerodynamics (constant coefficients);
// in forward flight, Floquet analysis of the periodic system linearized about the marched periodic response.
#include <fmt/core.h>

#include "rotating.hpp"
#include "rotor_setup.hpp"
#include "stability_common.hpp"
#include "stability_rotor_system.hpp"
#include "rotor3d/core/error.hpp"
#include "rotor3d/io/atomic_file.hpp"
#include "rotor3d/solver/aeroelastic_linearization.hpp"
#include "rotor3d/solver/mode_labels.hpp"

namespace rotor3d {
namespace {

// Forward flight: march to the periodic response keeping the last revolution's states, take the rotating
// modes about the azimuth-0 state, linearize the structure (basis transported to each state,
// solver/periodic_structure) and the airloads about the state at every azimuth step and run the Floquet
// analysis of the periodic modal system (solver/aeroelastic_linearization).
int runForwardFlightStability(RunContext& ctx, RotorCase& rc) {
    const CaseFile& c = ctx.case_file;
    const TransientSection& t = c.transient;
    const double deg = M_PI / 180.0;
    RotorControls controls{t.collective_deg * deg, t.cyclic_cos_deg * deg, t.cyclic_sin_deg * deg};
    requirePitchJoint(c, rc, controls);
    RotorSimulation& sim = *rc.simulation;
    const double mu = rc.airloads->flight().advanceRatio();
    MarchedResponse marched = marchToPeriodicResponse(
        ctx, rc, controls, true,
        fmt::format("stability: periodic forward-flight response by time marching (mu {:.3f}, {} free DOFs, controls {} / {} / {} deg)", mu,
                    rc.system->dofs().equations(), t.collective_deg, t.cyclic_cos_deg, t.cyclic_sin_deg));
    const RevolutionSummary& last = marched.last;
    const int revs = marched.revolutions;
    const std::vector<AzimuthState> states = std::move(marched.azimuths);
    ModalOptions mo;
    mo.modes = c.modal.modes;
    mo.shift_hz = c.modal.shift_hz;
    // The basis about the azimuth-0 state (the end of the marched revolution), as in hover.
    const Eigen::VectorXd u_ref = sim.state().u;
    const ModalResult basis = solveModes(*rc.system, mo, u_ref, rc.frame, true);
    const std::vector<std::string> labels = labelModes(rc.model.mesh, basis.shape);
    const int blades = rc.airloads->flight().blades;
    ctx.progress(fmt::format("stability: Floquet analysis, {} modes x {} azimuths{}", basis.shape.size(), states.size(),
                             blades > 1 ? fmt::format(", {}-blade rotor system over 1/{} rev", blades, blades) : std::string()));
    FloquetOptions fo;
    fo.tolerance = c.stability.floquet_tolerance;
    fo.integrator = c.stability.floquet_integrator == "rk4" ? FloquetIntegrator::rk4 : FloquetIntegrator::magnus4;
    const FloquetAeroelasticResult fl =
        forwardFlightAeroelasticModes(*rc.system, rc.frame, *rc.airloads, sim.inflow(), states, basis, labels, blades, fo, &u_ref);

    nlohmann::json s = summaryBase(ctx, rc.model, rc.system->dofs().equations());
    const double rev_hz = c.rotor.rpm / 60.0;
    nlohmann::json list = nlohmann::json::array(), structural = nlohmann::json::array();
    std::string md = fmt::format("# {} — forward-flight aeroelastic stability (Floquet)\n\n{} rpm, mu {:.4f}, controls {} / {} / {} deg "
                                 "(collective / cos / sin), C_T/sigma {:.4f}, periodic response after {} revolutions; {} azimuths, "
                                 "{} {} steps over {} rev ({} states).\n\nRotating frame; fixed frame = the cyclic (multiblade) "
                                 "coordinates of N identical blades.\n\n| mode | frequency (Hz) | per rev | damping ratio | regressing (Hz) "
                                 "| damping ratio | progressing (Hz) | damping ratio |\n|---|---|---|---|---|---|---|---|\n",
                                 c.title.empty() ? c.name : c.title, c.rotor.rpm, mu, t.collective_deg, t.cyclic_cos_deg, t.cyclic_sin_deg,
                                 last.thrust / rc.thrust_normalization / rc.solidity, revs, states.size(), fl.rk4_steps, c.stability.floquet_integrator,
                                 fl.integrated_revolutions, fl.rotor_states);
    for (const auto& m : fl.modes) {
        list.push_back({{"frequency_hz", m.frequency_hz},
                        {"per_rev", m.frequency_hz / rev_hz},
                        {"damping_ratio", m.damping_ratio},
                        {"label", m.label},
                        {"decay_rate_per_s", m.decay_rate},
                        {"harmonic", m.harmonic},
                        {"dominant_harmonic_fraction", m.dominant_fraction},
                        {"multiblade_copies", m.multiblade_copies},
                        {"fixed_frame",
                         {{"collective_hz", m.frequency_hz},
                          {"regressing_hz", m.regressing_hz},
                          {"regressing_damping_ratio", m.regressing_damping_ratio},
                          {"progressing_hz", m.progressing_hz},
                          {"progressing_damping_ratio", m.progressing_damping_ratio}}}});
        md += fmt::format("| {} | {:.4f} | {:.4f} | {:.5f} | {:.4f} | {:.5f} | {:.4f} | {:.5f} |\n", m.label, m.frequency_hz,
                          m.frequency_hz / rev_hz, m.damping_ratio, m.regressing_hz, m.regressing_damping_ratio, m.progressing_hz,
                          m.progressing_damping_ratio);
        ctx.progress(fmt::format("  {:8s} {:10.4f} Hz  {:7.4f}/rev  damping ratio {:.5f}", m.label, m.frequency_hz,
                                 m.frequency_hz / rev_hz, m.damping_ratio));
    }
    for (std::size_t k = 0; k < basis.frequency_hz.size(); ++k)
        structural.push_back({{"frequency_hz", basis.frequency_hz[k]}, {"label", labels[k]}});
    s["analysis"] = "floquet";
    s["advance_ratio"] = mu;
    s["modes"] = list;
    s["structural_modes"] = structural;
    s["revolutions"] = revs;
    s["ct_over_sigma"] = last.thrust / rc.thrust_normalization / rc.solidity;
    s["thrust_n"] = last.thrust;
    s["floquet"] = {{"azimuths", states.size()},
                    {"rk4_steps", fl.rk4_steps},  // the integrator's steps (name kept for old readers)
                    {"integrator", c.stability.floquet_integrator},
                    {"steps", fl.rk4_steps},
                    {"step_change", fl.step_change},
                    {"states", fl.rotor_states},
                    {"blades_in_system", fl.integrated_revolutions < 1.0 ? blades : 1},
                    {"integrated_revolutions", fl.integrated_revolutions},
                    {"linearization_seconds", fl.linearization_seconds},
                    {"floquet_seconds", fl.floquet_seconds}};
    writeTextAtomically(ctx.options.out_dir / "report.md", md);
    s["files"] = {"report.md"};
    writeSummary(ctx, s);
    return 0;
}

}  // namespace

int runStability(RunContext& ctx) {
    const CaseFile& c = ctx.case_file;
    RotorCase rc = makeRotorCase(ctx, true);
    // Fixed-frame states (shaft-free gimbal body, dynamic inflow): the coupled rotor system.
    if (c.body.kind == "gimbal" || c.stability.dynamic_inflow || !c.stability.blade_frequency_scale.empty() ||
        !c.stability.blade_damping_ratio.empty() || !c.blade_overlays.empty())
        return runRotorSystemStability(ctx, rc);
    if (rc.airloads->flight().advanceRatio() > 0.0) return runForwardFlightStability(ctx, rc);
    const TransientSection& t = c.transient;
    RotorControls controls{t.collective_deg * M_PI / 180, 0.0, 0.0};
    requirePitchJoint(c, rc, controls);
    RotorSimulation& sim = *rc.simulation;
    const MarchedResponse marched = marchToPeriodicResponse(
        ctx, rc, controls, false,
        fmt::format("stability: steady hover state by time marching ({} free DOFs, collective {} deg)", rc.system->dofs().equations(),
                    t.collective_deg));
    const RevolutionSummary& last = marched.last;
    const int revs = marched.revolutions;
    ModalOptions mo;
    mo.modes = c.modal.modes;
    mo.shift_hz = c.modal.shift_hz;
    const ModalResult basis = solveModes(*rc.system, mo, sim.state().u, rc.frame, true);
    const std::vector<std::string> labels = labelModes(rc.model.mesh, basis.shape);
    const auto modes = hoverAeroelasticModes(*rc.system, rc.frame, *rc.airloads, sim.inflow(), sim.state().u, basis, labels);

    nlohmann::json s = summaryBase(ctx, rc.model, rc.system->dofs().equations());
    const double rev_hz = c.rotor.rpm / 60.0;
    nlohmann::json list = nlohmann::json::array(), structural = nlohmann::json::array();
    std::string md = fmt::format("# {} — hover aeroelastic stability\n\n{} rpm, collective {} deg, C_T/sigma {:.4f}, steady state after {} "
                                 "revolutions.\n\n| mode | frequency (Hz) | per rev | damping ratio |\n|---|---|---|---|\n",
                                 c.title.empty() ? c.name : c.title, c.rotor.rpm, t.collective_deg,
                                 last.thrust / rc.thrust_normalization / rc.solidity, revs);
    for (const auto& m : modes) {
        list.push_back({{"frequency_hz", m.frequency_hz}, {"per_rev", m.frequency_hz / rev_hz}, {"damping_ratio", m.damping_ratio},
                        {"label", m.label}});
        md += fmt::format("| {} | {:.4f} | {:.4f} | {:.5f} |\n", m.label, m.frequency_hz, m.frequency_hz / rev_hz, m.damping_ratio);
        ctx.progress(fmt::format("  {:8s} {:10.4f} Hz  {:7.4f}/rev  damping ratio {:.5f}", m.label, m.frequency_hz,
                                 m.frequency_hz / rev_hz, m.damping_ratio));
    }
    for (std::size_t k = 0; k < basis.frequency_hz.size(); ++k)
        structural.push_back({{"frequency_hz", basis.frequency_hz[k]}, {"label", labels[k]}});
    s["modes"] = list;
    s["structural_modes"] = structural;
    s["revolutions"] = revs;
    s["hover_start"] = {{"kind", marched.static_start_passes > 0 ? "static" : "centrifugal"}, {"passes", marched.static_start_passes}};
    s["ct_over_sigma"] = last.thrust / rc.thrust_normalization / rc.solidity;
    s["thrust_n"] = last.thrust;
    writeTextAtomically(ctx.options.out_dir / "report.md", md);
    s["files"] = {"report.md"};
    writeSummary(ctx, s);
    return 0;
}

}  // namespace rotor3d
