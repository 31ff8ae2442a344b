// `stability` with fixed-frame states: the N-blade rotor coupled to a hub body on a gimbal ([body] kind =
// "gimbal", shaft-free) and/or to the Pitt-Peters dynamic inflow ([stability] dynamic_inflow = true)
// (solver/rotor_system). Hover with N >= 3: multiblade eigen-analysis; otherwise Floquet over 1/N rev.
#include "stability_rotor_system.hpp"

#include "stability_common.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>

#include "rotating.hpp"
#include "rotor3d/aero/inflow.hpp"
#include "rotor3d/core/error.hpp"
#include "rotor3d/io/atomic_file.hpp"
#include "rotor3d/solver/mode_labels.hpp"
#include "rotor3d/solver/rotor_system.hpp"

namespace rotor3d {
namespace {

// `models`: the blades' linearizations (one: identical blades).
GimbalBody gimbalFromCase(const CaseFile& c, const std::vector<BladeLinearization>& models, int blades) {
    GimbalBody g;
    g.enabled = true;
    g.pivot_height = c.body.pivot_height_m;
    g.inertia = c.body.inertia_kgm2;
    double rotor = 0.0;
    for (int b = 0; b < blades; ++b) rotor += rotorTiltInertia(models[models.size() == 1 ? 0 : b].inertia, 1);
    for (int k = 0; k < 2; ++k) {
        if (c.body.frequency_hz[k] > 0.0) {
            gimbalAxisFromFrequency(g, k, c.body.frequency_hz[k], c.body.damping_ratio[k], rotor);
        } else {
            const double I = g.inertia[k] + rotor;
            g.stiffness[k] = c.body.stiffness[k];
            g.damping[k] = 2.0 * c.body.damping_ratio[k] * std::sqrt(g.stiffness[k] * I);
        }
    }
    return g;
}

}  // namespace

// [stability] blade_frequency_scale / blade_damping_ratio: blade b's modes named in mistuned_modes get their
// frequency times s_b (stiffness s_b^2 omega^2) and a structural damping 2 zeta_b s_b omega added (modal, on the
// tuned rotating basis). Returns what was applied (null: identical blades).
static nlohmann::json addBladeMistuning(const CaseFile& c, const std::vector<std::string>& labels, int blades, RotorSystemInput& in) {
    const StabilitySection& st = c.stability;
    if (st.blade_frequency_scale.empty() && st.blade_damping_ratio.empty()) return nullptr;
    for (const auto& [key, values] : {std::pair{"blade_frequency_scale", &st.blade_frequency_scale},
                                      std::pair{"blade_damping_ratio", &st.blade_damping_ratio}})
        if (!values->empty() && static_cast<int>(values->size()) != blades)
            throw InputError(fmt::format("{}: key 'stability.{}': {} values for {} blades; accepted: one value per blade ([aero] blades)",
                                         c.path.string(), key, values->size(), blades));
    std::vector<int> selected;
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (st.mistuned_modes.empty() || std::find(st.mistuned_modes.begin(), st.mistuned_modes.end(), labels[i]) != st.mistuned_modes.end())
            selected.push_back(static_cast<int>(i));
    for (const std::string& name : st.mistuned_modes)
        if (std::find(labels.begin(), labels.end(), name) == labels.end()) {
            std::string known;
            for (const auto& l : labels) known += (known.empty() ? "" : ", ") + l;
            throw InputError(fmt::format("{}: key 'stability.mistuned_modes': no mode \"{}\" in the rotating basis; accepted: {}",
                                         c.path.string(), name, known));
        }
    const Eigen::Index m = in.blade_stiffness.rows();
    for (int b = 0; b < blades; ++b) {
        const double scale = st.blade_frequency_scale.empty() ? 1.0 : st.blade_frequency_scale[b];
        const double zeta = st.blade_damping_ratio.empty() ? 0.0 : st.blade_damping_ratio[b];
        Eigen::MatrixXd dk = Eigen::MatrixXd::Zero(m, m), dc = Eigen::MatrixXd::Zero(m, m);
        for (int i : selected) {
            const double k = in.blade_stiffness(i, i), omega = std::sqrt(std::max(k, 0.0));
            dk(i, i) = (scale * scale - 1.0) * k;
            dc(i, i) = 2.0 * zeta * scale * omega;
        }
        in.stiffness_change.push_back(dk);
        in.damping_change.push_back(dc);
    }
    nlohmann::json modes = nlohmann::json::array();
    for (int i : selected) modes.push_back(labels[i]);
    return {{"frequency_scale", st.blade_frequency_scale}, {"damping_ratio", st.blade_damping_ratio}, {"modes", modes}};
}

namespace {

// One blade's linearization about its marched periodic (or steady) response.
struct LinearizedBlade {
    BladeLinearization terms;
    ModalResult basis;
    std::vector<std::string> labels;
    MarchedResponse marched;
    InducedInflow inflow;
    double first_azimuth = 0.0;  // of the forward-flight samples
    double seconds = 0.0;        // the linearization after the march
};

// Puts `basis` (solved with a few more modes than the reference) into the reference blade's mode order and signs: the
// multiblade coordinates combine the blades' i-th coordinates. Modes are paired by the correlation of their section
// motions (modeSignature; |cos|, a mesh-independent MAC), best pairs first, at least 0.8 (labels can swap between
// coupled flap-lag modes of blades that differ); the sign makes the signatures' dot product positive. AnalysisError if
// a reference mode has no counterpart.
void alignToReference(const Mesh& mesh, ModalResult& basis, std::vector<std::string>& labels, const LinearizedBlade& reference,
                      const Mesh& reference_mesh, const std::string& blade_name) {
    const std::size_t n_ref = reference.labels.size(), n = basis.shape.size();
    std::vector<Eigen::VectorXd> mine, theirs;
    for (const auto& shape : basis.shape) mine.push_back(modeSignature(mesh, shape));
    for (const auto& shape : reference.basis.shape) theirs.push_back(modeSignature(reference_mesh, shape));
    Eigen::MatrixXd correlation(n_ref, n);
    for (std::size_t i = 0; i < n_ref; ++i)
        for (std::size_t j = 0; j < n; ++j)
            correlation(i, j) = std::abs(theirs[i].dot(mine[j])) / std::max(theirs[i].norm() * mine[j].norm(), 1e-300);
    std::vector<int> pick(n_ref, -1);
    Eigen::MatrixXd open = correlation;
    for (std::size_t k = 0; k < n_ref; ++k) {
        Eigen::Index i = 0, j = 0;
        if (open.maxCoeff(&i, &j) < 0.8) break;
        pick[i] = static_cast<int>(j);
        open.row(i).setConstant(-1.0);
        open.col(j).setConstant(-1.0);
    }
    for (std::size_t i = 0; i < n_ref; ++i)
        if (pick[i] < 0) {
            std::string have;
            for (std::size_t j = 0; j < n; ++j) have += fmt::format("{}{} {:.1f} Hz", j ? ", " : "", labels[j], basis.frequency_hz[j]);
            throw AnalysisError(fmt::format("stability: {}'s rotating modes ({}) have no counterpart of the reference blade's {} at {:.1f} Hz "
                                            "(best section-motion correlation {:.2f} < 0.8); bring the blade's properties closer to the "
                                            "case's or change [modal] modes",
                                            blade_name, have, reference.labels[i], reference.basis.frequency_hz[i], correlation.row(i).maxCoeff()));
        }
    ModalResult aligned;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n_ref; ++i) {
        const int j = pick[i];
        const double sign = mine[j].dot(theirs[i]) < 0.0 ? -1.0 : 1.0;
        aligned.frequency_hz.push_back(basis.frequency_hz[j]);
        aligned.shape.push_back(sign * basis.shape[j]);
        if (static_cast<std::size_t>(j) < basis.reduced_shape.size()) aligned.reduced_shape.push_back(sign * basis.reduced_shape[j]);
        if (static_cast<std::size_t>(j) < basis.damping_ratio.size()) aligned.damping_ratio.push_back(basis.damping_ratio[j]);
        names.push_back(labels[j]);
    }
    aligned.operator_solves = basis.operator_solves;
    basis = std::move(aligned);
    labels = std::move(names);
}

// Marches the blade's case to its periodic response and linearizes it there (rotor_system.hpp): modal matrices,
// aerodynamic derivatives and blade-body inertia, about every azimuth sample in forward flight.
LinearizedBlade linearizeBlade(RunContext& ctx, RotorCase& rc, const RotorControls& controls, bool forward, bool body,
                               const std::string& message, const LinearizedBlade* reference = nullptr,
                               const Mesh* reference_mesh = nullptr, const std::string& blade_name = "") {
    const CaseFile& c = ctx.case_file;
    RotorSimulation& sim = *rc.simulation;
    LinearizedBlade out;
    out.marched = marchToPeriodicResponse(ctx, rc, controls, forward, message);
    const auto t0 = std::chrono::steady_clock::now();
    ModalOptions mo;
    mo.modes = c.modal.modes + (reference ? 4 : 0);  // candidates for the reference's modes
    mo.shift_hz = c.modal.shift_hz;
    const Eigen::VectorXd u_ref = sim.state().u;
    out.basis = solveModes(*rc.system, mo, u_ref, rc.frame, true);
    out.labels = labelModes(rc.model.mesh, out.basis.shape);
    if (reference) alignToReference(rc.model.mesh, out.basis, out.labels, *reference, *reference_mesh, blade_name);
    const ModalResult& basis = out.basis;
    const double h = c.body.pivot_height_m;
    BladeLinearization& in = out.terms;
    const ModalMatrices s = structuralModalMatrices(*rc.system, rc.frame, u_ref, basis);
    in.stiffness = s.stiffness;
    in.damping = s.damping;
    out.inflow = sim.inflow();
    const InducedInflow& steady_inflow = out.inflow;
    if (forward) {
        // Structure, aerodynamics and blade-body inertia about each azimuth's state, in the basis transported there.
        const std::vector<AzimuthState> states = std::move(out.marched.azimuths);
        const std::vector<StructuralSample> structure = periodicStructuralSamples(*rc.system, rc.frame, basis, u_ref, states);
        const int n_states = static_cast<int>(states.size());
        in.aero.resize(n_states);
        in.structure.resize(n_states);
        if (body) in.inertia_samples.resize(n_states);
#pragma omp parallel for schedule(dynamic, 1)
        for (int j = 0; j < n_states; ++j) {
            const StructuralSample& ss = structure[j];
            in.aero[j] = bladeAeroDerivatives(*rc.system, rc.frame, *rc.airloads, steady_inflow, states[j].u, states[j].v, ss.basis,
                                              states[j].azimuth, h, body, &ss.shape_rate);
            in.structure[j].resize(ss.mass.rows(), 3 * ss.mass.cols());
            in.structure[j] << ss.mass, ss.damping, ss.stiffness;
            if (body) in.inertia_samples[j] = bladeBodyInertia(*rc.system, rc.frame, states[j].u, ss.basis, h, &ss.shape_rate, &states[j].v);
        }
        out.first_azimuth = states.front().azimuth;
    } else {
        // Hover: the blade-frame derivatives are constant, but the hub-frame loads and the cyclic inflow
        // states enter with cos psi, sin psi (products up to the 2nd harmonic): 12 azimuths resolve them exactly.
        const int samples = 12;
        in.aero.resize(samples);
        const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(u_ref.size());
#pragma omp parallel for schedule(dynamic, 1)
        for (int j = 0; j < samples; ++j)
            in.aero[j] = bladeAeroDerivatives(*rc.system, rc.frame, *rc.airloads, steady_inflow, u_ref, v0, basis, 2.0 * M_PI * j / samples,
                                              h, false);
    }
    if (body) in.inertia = bladeBodyInertia(*rc.system, rc.frame, u_ref, basis, h);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace

int runRotorSystemStability(RunContext& ctx, RotorCase& rc) {
    using clock = std::chrono::steady_clock;
    const CaseFile& c = ctx.case_file;
    const TransientSection& t = c.transient;
    const bool body = c.body.kind == "gimbal", inflow_states = c.stability.dynamic_inflow;
    if (inflow_states && c.flight.inflow == "none")
        throw InputError(c.path.string() + ": key 'stability.dynamic_inflow': the Pitt-Peters perturbation states need a steady inflow; "
                                           "set [flight] inflow to uniform, drees or pitt_peters");
    const double mu = rc.airloads->flight().advanceRatio();
    const bool forward = mu > 0.0;
    const double deg = M_PI / 180.0;
    RotorControls controls{t.collective_deg * deg, forward ? t.cyclic_cos_deg * deg : 0.0, forward ? t.cyclic_sin_deg * deg : 0.0};
    requirePitchJoint(c, rc, controls);
    const bool own_blades = !c.blade_overlays.empty();
    const LinearizedBlade reference = linearizeBlade(
        ctx, rc, controls, forward, body,
        fmt::format("stability (rotor system{}{}{}): periodic response by time marching (mu {:.3f}, {} free DOFs)", body ? ", gimbal body" : "",
                    inflow_states ? ", dynamic inflow" : "", own_blades ? ", the case's own blade" : "", mu, rc.system->dofs().equations()));
    const RevolutionSummary& last = reference.marched.last;
    const int revs = reference.marched.revolutions;
    const ModalResult& basis = reference.basis;
    const std::vector<std::string>& labels = reference.labels;
    const int blades = rc.airloads->flight().blades;
    const double h = c.body.pivot_height_m;
    double linearization_seconds = reference.seconds;

    RotorSystemInput in;
    in.blades = blades;
    in.omega = rc.frame.omega;
    in.blade_stiffness = reference.terms.stiffness;
    in.blade_damping = reference.terms.damping;
    in.aero = reference.terms.aero;
    in.structure = reference.terms.structure;
    in.inertia_samples = reference.terms.inertia_samples;
    in.inertia = reference.terms.inertia;
    in.first_azimuth = reference.first_azimuth;
    const InducedInflow& steady_inflow = reference.inflow;
    // Blades with their own model ([[blade]] overlays): each distinct overlay marched and linearized on its own (the
    // inflow follows that blade's own thrust, as in a rotor of N such blades), in the reference blade's mode order.
    nlohmann::json own_json = nlohmann::json::array();
    if (own_blades) {
        std::vector<std::pair<std::filesystem::path, int>> done;  // overlay -> own_blades index of its first blade
        for (int b = 0; b < blades; ++b) {
            const std::filesystem::path& overlay = c.blade_overlays[b];
            const auto same = std::find_if(done.begin(), done.end(), [&](const auto& d) { return d.first == overlay; });
            nlohmann::json bj = {{"blade", b}, {"overlay", overlay.empty() ? std::string() : overlay.string()}};
            if (overlay.empty()) {
                in.own_blades.push_back(reference.terms);
                bj["thrust_n"] = last.thrust;
            } else if (same != done.end()) {
                in.own_blades.push_back(in.own_blades[same->second]);
                bj["thrust_n"] = own_json[same->second]["thrust_n"];
                bj["structural_modes"] = own_json[same->second]["structural_modes"];
            } else {
                RunContext blade_ctx{ctx.options, readBladeCase(c, b), ctx.start};
                RotorCase brc = makeRotorCase(blade_ctx, true);
                requirePitchJoint(blade_ctx.case_file, brc, controls);
                const std::string name = fmt::format("blade {} ({})", b, overlay.filename().string());
                const LinearizedBlade lb = linearizeBlade(blade_ctx, brc, controls, forward, body,
                                                          fmt::format("stability: {}: periodic response by time marching ({} free DOFs)", name,
                                                                      brc.system->dofs().equations()),
                                                          &reference, &rc.model.mesh, name);
                if (std::abs(lb.first_azimuth - reference.first_azimuth) > 1e-9 || lb.terms.aero.size() != reference.terms.aero.size())
                    throw AnalysisError(fmt::format("stability: {}'s periodic response is sampled at other azimuths than the reference "
                                                    "blade's (a step cut in its march); the rotor system needs one azimuth grid", name));
                in.own_blades.push_back(lb.terms);
                linearization_seconds += lb.seconds;
                bj["thrust_n"] = lb.marched.last.thrust;
                nlohmann::json modes = nlohmann::json::array();
                for (std::size_t k = 0; k < lb.basis.frequency_hz.size(); ++k)
                    modes.push_back({{"frequency_hz", lb.basis.frequency_hz[k]}, {"label", lb.labels[k]}});
                bj["structural_modes"] = modes;
                ctx.progress(fmt::format("stability: {}: thrust {:.4g} N (reference blade {:.4g} N)", name, lb.marched.last.thrust, last.thrust));
            }
            if (overlay.empty() || same == done.end()) done.emplace_back(overlay, b);
            own_json.push_back(bj);
        }
    }
    if (body) in.body = gimbalFromCase(c, own_blades ? in.own_blades : std::vector<BladeLinearization>{reference.terms}, blades);
    const double lambda0 = steady_inflow.state[0];
    if (inflow_states) {
        in.dynamic_inflow = true;
        const aero::PittPetersInflow pp;
        in.inflow_mass = pp.massMatrix();
        in.inflow_matrix = pp.perturbationMatrix(mu, rc.airloads->flight().freestreamInflow(), lambda0);
    }
    const nlohmann::json mistuning = addBladeMistuning(c, labels, blades, in);
    const RotorSystem sys(in);
    const bool multiblade = !forward && blades >= 3 && c.stability.hover_method != "floquet" && sys.identicalBlades();
    if (c.stability.hover_method == "multiblade" && !multiblade)
        throw InputError(c.path.string() + ": key 'stability.hover_method': \"multiblade\" needs hover, at least 3 blades and "
                                           "identical blades (no blade_frequency_scale / blade_damping_ratio, no [[blade]] overlays)");
    ctx.progress(fmt::format("stability: {} of the rotor system ({} blades x {} modes{}{}{}, {} states)",
                             multiblade ? "multiblade eigen-analysis"
                                        : sys.identicalBlades() ? fmt::format("Floquet analysis over 1/{} rev", blades)
                                                                : std::string("Floquet analysis over 1 rev"),
                             blades, basis.shape.size(), body ? " + gimbal" : "", inflow_states ? " + inflow" : "",
                             sys.identicalBlades() ? "" : ", dissimilar blades", sys.states()));
    FloquetOptions fo;
    fo.tolerance = c.stability.floquet_tolerance;
    fo.integrator = c.stability.floquet_integrator == "rk4" ? FloquetIntegrator::rk4 : FloquetIntegrator::magnus4;
    const RotorSystemResult r = multiblade ? multibladeEigenModes(sys, labels) : floquetRotorModes(sys, labels, fo);

    // The same linearization without the body (shaft-fixed): an apples-to-apples comparison.
    RotorSystemResult fixed_reference;
    const bool with_reference = body && c.stability.shaft_fixed_reference;
    if (with_reference) {
        RotorSystemInput fixed_input = in;
        fixed_input.body.enabled = false;
        const RotorSystem fixed_sys(fixed_input);
        fixed_reference = multiblade ? multibladeEigenModes(fixed_sys, labels) : floquetRotorModes(fixed_sys, labels, fo);
    }
    auto modeJson = [&](const RotorSystemMode& m) {
        const bool blade_mode = m.kind == "blade";
        const double f = blade_mode ? m.rotating_hz : m.fixed_hz;
        const double z = blade_mode ? m.rotating_damping_ratio : m.fixed_damping_ratio;
        return nlohmann::json{{"frequency_hz", f},
                              {"per_rev", f / (c.rotor.rpm / 60.0)},
                              {"damping_ratio", z},
                              {"label", m.label},
                              {"kind", m.kind},
                              {"coordinate", m.coordinate},
                              {"decay_rate_per_s", m.decay_rate},
                              {"rotating_frame", {{"frequency_hz", m.rotating_hz}, {"damping_ratio", m.rotating_damping_ratio}}},
                              {"fixed_frame_mode", {{"frequency_hz", m.fixed_hz}, {"damping_ratio", m.fixed_damping_ratio}}},
                              {"body_fraction", m.body_fraction},
                              {"inflow_fraction", m.inflow_fraction},
                              {"harmonic", m.harmonic},
                              {"blade", m.blade},
                              {"blade_share", m.blade_share}};
    };

    nlohmann::json summary = summaryBase(ctx, rc.model, rc.system->dofs().equations());
    nlohmann::json list = nlohmann::json::array(), structural = nlohmann::json::array();
    std::string md = fmt::format("# {} — rotor-system stability ({})\n\n{} blades, {} rpm, mu {:.4f}, controls {} / {} / {} deg, "
                                 "C_T/sigma {:.4f}; body: {}; dynamic inflow: {}; {} states.\n\n"
                                 "Blade modes: frequency and damping in the rotating frame; body and inflow modes: fixed frame.\n\n"
                                 "| mode | kind | coordinate | frequency (Hz) | damping ratio | fixed frame (Hz) | damping ratio | body share |\n"
                                 "|---|---|---|---|---|---|---|---|\n",
                                 c.title.empty() ? c.name : c.title, r.method, blades, c.rotor.rpm, mu, t.collective_deg,
                                 controls.cosine / deg, controls.sine / deg, last.thrust / rc.thrust_normalization / rc.solidity,
                                 body ? "gimbal (shaft-free)" : "fixed (shaft-fixed)", inflow_states ? "Pitt-Peters" : "frozen", r.states);
    for (const auto& m : r.modes) {
        const bool blade_mode = m.kind == "blade";
        const double f = blade_mode ? m.rotating_hz : m.fixed_hz;
        const double z = blade_mode ? m.rotating_damping_ratio : m.fixed_damping_ratio;
        list.push_back(modeJson(m));
        // Dissimilar blades: where the mode lives.
        const std::string where = m.blade >= 0 && m.kind == "blade" ? fmt::format(" (blade {}, {:.0f} %)", m.blade, 100.0 * m.blade_share) : "";
        md += fmt::format("| {} | {} | {}{} | {:.4f} | {:.5f} | {:.4f} | {:.5f} | {:.3f} |\n", m.label, m.kind, m.coordinate, where, f, z,
                          m.fixed_hz, m.fixed_damping_ratio, m.body_fraction);
        ctx.progress(fmt::format("  {:10s} {:12s} {:10.4f} Hz  damping ratio {:.5f}  (fixed frame {:.4f} Hz, {:.5f}){}", m.label,
                                 m.coordinate, f, z, m.fixed_hz, m.fixed_damping_ratio, where));
    }
    for (std::size_t k = 0; k < basis.frequency_hz.size(); ++k)
        structural.push_back({{"frequency_hz", basis.frequency_hz[k]}, {"label", labels[k]}});
    summary["analysis"] = r.method;
    summary["advance_ratio"] = mu;
    summary["modes"] = list;
    summary["structural_modes"] = structural;
    summary["revolutions"] = revs;
    summary["ct_over_sigma"] = last.thrust / rc.thrust_normalization / rc.solidity;
    summary["thrust_n"] = last.thrust;
    summary["inflow_state"] = {steady_inflow.state[0], steady_inflow.state[1], steady_inflow.state[2]};
    nlohmann::json rs = {{"blades", blades},
                         {"modes_per_blade", basis.shape.size()},
                         {"states", r.states},
                         {"method", r.method},
                         {"dynamic_inflow", inflow_states},
                         {"body", body ? "gimbal" : "fixed"},
                         {"azimuths", in.aero.size()},
                         {"linearization_seconds", linearization_seconds},
                         {"analysis_seconds", r.seconds}};
    if (r.method == "floquet") {
        rs["rk4_steps"] = r.rk4_steps;  // the integrator's steps (name kept for old readers)
        rs["integrator"] = c.stability.floquet_integrator;
        rs["steps"] = r.rk4_steps;
        rs["step_change"] = r.step_change;
        rs["integrated_revolutions"] = r.integrated_revolutions;
        rs["liouville_error"] = r.max_multiplier_product_error;
    }
    if (body) {
        rs["gimbal"] = {{"pivot_height_m", h},
                        {"body_inertia_kgm2", {in.body.inertia[0], in.body.inertia[1]}},
                        {"rotor_tilt_inertia_kgm2", sys.tiltInertia(0) - in.body.inertia[0]},
                        {"rotor_polar_inertia_kgm2", blades * in.inertia.J(2, 2)},
                        {"stiffness_nm_per_rad", {in.body.stiffness[0], in.body.stiffness[1]}},
                        {"damping_nms_per_rad", {in.body.damping[0], in.body.damping[1]}},
                        {"blade_mass_kg", in.inertia.mass}};
    }
    if (!mistuning.is_null()) rs["dissimilar_blades"] = mistuning;
    if (own_blades) rs["own_blades"] = own_json;
    summary["rotor_system"] = rs;
    if (with_reference) {
        nlohmann::json ref = nlohmann::json::array();
        md += "\n## Shaft-fixed reference (the same linearization without the body)\n\n| mode | coordinate | frequency (Hz) | damping ratio |\n|---|---|---|---|\n";
        for (const auto& m : fixed_reference.modes) {
            ref.push_back(modeJson(m));
            md += fmt::format("| {} | {} | {:.4f} | {:.5f} |\n", m.label, m.coordinate, m.kind == "blade" ? m.rotating_hz : m.fixed_hz,
                              m.kind == "blade" ? m.rotating_damping_ratio : m.fixed_damping_ratio);
        }
        summary["shaft_fixed_modes"] = ref;
    }
    writeTextAtomically(ctx.options.out_dir / "report.md", md);
    summary["files"] = {"report.md"};
    writeSummary(ctx, summary);
    return 0;
}

}  // namespace rotor3d
