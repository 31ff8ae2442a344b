#include "rotor_setup.hpp"

#include <cstdlib>
#include <fmt/core.h>

#include "piecewise_linear.hpp"
#include "rotating.hpp"
#include "wake_settings.hpp"
#include "rotor3d/core/error.hpp"
#include "rotor3d/io/atomic_file.hpp"
#include "rotor3d/solver/static_analysis.hpp"

namespace rotor3d {

namespace {
double planformTwistDeg(const CaseFile& c, double r_over_R) { return interpolateClamped(c.aero.r_over_R, c.aero.twist_deg, r_over_R); }

// The time-domain airloads take each station's pitch from the mesh; [aero] twist_deg only feeds the rigid-blade
// estimates. A box mesh without the segments' twist under a twisted planform silently flies an untwisted blade:
// warn when most stations' mesh pitch differs from the planform's by more than a degree.
void warnTwistMismatch(const RunContext& ctx, const BladeAirloads& airloads, double radius) {
    const std::size_t n = airloads.stationCount();
    std::size_t off = 0;
    double worst_r = 0.0, worst_mesh = 0.0, worst_twist = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = airloads.stationRadius(i) / radius, mesh_deg = airloads.stationPitch(i) * 180.0 / M_PI;
        const double twist_deg = planformTwistDeg(ctx.case_file, r);
        if (std::abs(mesh_deg - twist_deg) > 1.0) ++off;
        if (std::abs(mesh_deg - twist_deg) >= std::abs(worst_mesh - worst_twist)) worst_r = r, worst_mesh = mesh_deg, worst_twist = twist_deg;
    }
    if (2 * off <= n) return;  // printed with --quiet too: it changes what the results mean
    fmt::print(stderr,
               "rotor3d: warning: {}: the mesh's pitch differs from [aero] twist_deg by more than 1 deg at {} of {} "
               "stations (at r/R = {:.3f}: mesh {:.2f} deg, twist_deg {:.2f} deg). The airloads use the mesh's pitch "
               "plus the joint command; twist_deg is used only by the rigid-blade estimates. Twist the mesh "
               "([[mesh.segment]] twist_deg) or make twist_deg match it.\n",
               ctx.case_file.path.string(), off, n, worst_r, worst_mesh, worst_twist);
}
}  // namespace

RotorCase makeRotorCase(const RunContext& ctx, bool aero, const JointPulse& pulse) {
    const CaseFile& c = ctx.case_file;
    if (!(c.rotor.rpm > 0)) throw InputError(c.path.string() + ": key 'rotor.rpm': " + ctx.options.command + " needs rpm > 0");
    if (aero && !c.aero.given)
        throw InputError(c.path.string() + ": " + ctx.options.command +
                         " needs an [aero] table (or [transient] aero = false for a structural transient)");
    if (!c.blade_overlays.empty() && ctx.options.command != "stability")
        fmt::print(stderr, "rotor3d: warning: {}: {} models identical blades (the case's own); the [[blade]] overlays are used by "
                           "`stability` only\n", c.path.string(), ctx.options.command);
    RotorCase rc;
    rc.model = buildModel(c);
    requireValidJacobians(rc.model.mesh);
    rc.system = makeStructuralSystem(rc.model);
    rc.frame = rotatingFrame(rc.model, c.rotor.rpm);
    double tip_x = 0.0;
    for (const auto& x : rc.model.mesh.nodes) tip_x = std::max(tip_x, x.x());
    rc.radius = rotorRadius(c, tip_x - rc.model.hub_axis_x);
    if (aero) {
        rc.airfoils = std::make_unique<AirfoilModel>(c);
        FlightCondition f;
        f.omega = rc.frame.omega;
        f.radius = rc.radius;
        f.blades = c.aero.blades;
        f.density = c.aero.density;
        f.speed_of_sound = c.aero.speed_of_sound;
        f.shaft_tilt = c.flight.shaft_tilt_deg * M_PI / 180.0;
        f.forward_speed = c.flight.advance_ratio ? *c.flight.advance_ratio * f.omega * f.radius / std::cos(f.shaft_tilt)
                                                 : c.flight.forward_speed;
        f.climb_velocity = c.flight.climb_velocity;
        const double root = c.aero.r_over_R.empty() ? 0.0 : c.aero.r_over_R.front();
        const AirfoilModel* airfoils = rc.airfoils.get();
        rc.airloads = std::make_unique<BladeAirloads>(
            rc.model.mesh, rc.frame, f,
            [airfoils](double r, double alpha, double mach) { return airfoils->coefficients(r, alpha, mach); }, root);
        rc.airloads->setUnsteadyModel(parseUnsteadyAirloads(c.flight.unsteady));  // [flight] unsteady
        rc.airloads->setApparentMass(c.flight.apparent_mass);  // [flight] apparent_mass
        rc.solidity = rc.airloads->solidity();
        warnTwistMismatch(ctx, *rc.airloads, f.radius);
        rc.thrust_normalization = f.density * M_PI * f.radius * f.radius * std::pow(f.omega * f.radius, 2);
    }
    const TransientSection& t = c.transient;
    TransientOptions to;
    to.rho_inf = t.rho_inf;
    to.max_iterations = t.max_iterations;
    to.tolerance = t.tolerance;
    to.modified_newton = t.modified_newton;
    to.anderson_depth = t.anderson_depth;
    to.rayleigh_mass = t.rayleigh_mass;
    to.rayleigh_stiffness = t.rayleigh_stiffness;
    to.staggered_load = t.coupling == "staggered";
    if (t.periodic_solver == "delayed_feedback") to.delayed_damping = t.feedback_gain * rc.frame.omega;
    RotorSimulationOptions so;
    so.azimuth_step = t.azimuth_step_deg * M_PI / 180.0;
    so.inflow = parseInflowModel(c.flight.inflow);
    so.wake = freeWakeSettings(c.wake);
    so.wake_relaxation = c.wake.circulation_relaxation;
    so.tip_loss = c.aero.tip_loss;
    so.aero = aero;
    so.periodic_tolerance = t.periodic_tolerance;
    so.extrapolation_depth = t.periodic_solver == "extrapolation" ? t.extrapolation_revolutions : 0;
    so.slow_modes = t.periodic_solver == "slow_modes" ? t.slow_modes : 0;
    // Measured on the Mars trim (docs/benchmarks.md, session 9): the slow-mode extrapolation of the structure
    // diverges with the marched free wake (the wake's own slow dynamics are not in the revolution map it fits).
    if (so.slow_modes > 0 && c.flight.inflow == "free_wake")
        fmt::print(stderr, "rotor3d: warning: {}: [transient] periodic_solver = \"slow_modes\" with [flight] inflow = \"free_wake\" "
                           "diverged on the Mars trim; \"delayed_feedback\" converged\n", c.path.string());
    so.pulse_dof = pulse.dof;
    so.pulse_amplitude = pulse.amplitude;
    so.pulse_start = pulse.start;
    so.pulse_duration = pulse.duration;
    if (!ctx.options.quiet) so.progress = [&ctx](const std::string& line) { ctx.progress(line); };
    rc.simulation = std::make_unique<RotorSimulation>(*rc.system, rc.frame, rc.airloads.get(), to, so,
                                                      rc.model.mesh.tip_nodes, rc.model.mesh.root_nodes);
    return rc;
}

// Rough C_T for the inflow start: blade-element/momentum with lift slope 5.7 at the 3/4-radius pitch
// (Leishman 2006 eq. 3.60: C_T = sigma a / 2 (theta_75 / 3 - lambda / 2)), iterated on lambda.
double rotorThrustGuess(const CaseFile& c, double solidity, double collective) {
    const double theta = collective + planformTwistDeg(c, 0.75) * M_PI / 180.0, a = 5.7;
    double ct = 0.0;
    for (int it = 0; it < 50; ++it) ct = std::max(0.0, solidity * a / 2.0 * (theta / 3.0 - 0.5 * std::sqrt(ct / 2.0)));
    return ct;
}

namespace {
StaticResult centrifugalState(const RunContext& ctx, const Model& model, const StructuralSystem& system,
                              const RotatingFrame& frame, double pitch, const Eigen::VectorXd* warm,
                              const Eigen::VectorXd* dead_force = nullptr) {
    StaticLoads loads;
    loads.rotation = frame;
    if (dead_force) loads.dead_force = *dead_force;
    if (model.joint) {
        loads.prescribed = system.zeroState();
        for (int k = 0; k < 6; ++k)
            if (model.joint->dofs[k].commanded)
                loads.prescribed[system.dofs().jointDof(k)] = k == kJointPitch ? pitch : model.joint->dofs[k].command();
    }
    StaticOptions opt;
    opt.load_steps = warm ? 1 : ctx.case_file.statics.load_steps;
    opt.quiet = true;
    return solveStatic(system, loads, opt, warm);
}
}  // namespace

Eigen::VectorXd rotorStartState(const RunContext& ctx, const RotorCase& rc, double pitch) {
    const Eigen::VectorXd* warm = nullptr;
    Eigen::VectorXd locked_state;
    if (const auto locked = withFreeJointsLocked(rc.model)) {
        // Solve with the free joint coordinates locked first, then release them from that state.
        const auto system = makeStructuralSystem(*locked);
        const StaticResult r = centrifugalState(ctx, *locked, *system, rc.frame, pitch, nullptr);
        if (!r.converged) throw AnalysisError("centrifugal start state (joint locked): " + r.failure);
        locked_state = r.displacement;
        warm = &locked_state;
    }
    const StaticResult r = centrifugalState(ctx, rc.model, *rc.system, rc.frame, pitch, warm);
    if (!r.converged) throw AnalysisError("centrifugal start state: " + r.failure);
    return r.displacement;
}

std::optional<HoverStart> hoverAeroelasticStart(const RunContext& ctx, RotorCase& rc, double pitch, double initial_ct,
                                                const Eigen::VectorXd& centrifugal_state) {
    if (!rc.airloads) return std::nullopt;
    const int blades = rc.airloads->flight().blades;
    RotorSimulation& sim = *rc.simulation;
    HoverStart h{centrifugal_state, initial_ct, 0};
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(h.state.size());
    constexpr int kMaxPasses = 80;
    constexpr double kTolerance = 1e-7;  // relative change of the state
    static const bool trace = std::getenv("ROTOR3D_TRACE_HOVER_START") != nullptr;  // developer hook
    // A warm-started static solve applies its loads at once: where the full airloads are too large a step for
    // Newton (a soft root: pitch link, flexbeam), a pass applies a fraction of them, halved on failure and
    // doubled on success (the fixed point only needs the last pass at the full load).
    double fraction = 1.0;
    for (int pass = 1; pass <= kMaxPasses; ++pass) {
        sim.start(h.state, h.thrust_coefficient);  // sets the inflow of this C_T
        Eigen::VectorXd force = Eigen::VectorXd::Zero(h.state.size());
        std::vector<StationLoad> stations;
        rc.airloads->nodalForces(0.0, h.state, v, sim.inflow(), force, &stations);
        const double ct = blades * rc.airloads->resultant(0.0, stations).thrust / rc.thrust_normalization;
        force *= fraction;
        const StaticResult r = centrifugalState(ctx, rc.model, *rc.system, rc.frame, pitch, &h.state, &force);
        if (!r.converged) {
            if (trace) std::fprintf(stderr, "hover start pass %d: static solve failed at load fraction %.4f\n", pass, fraction);
            fraction *= 0.5;
            if (fraction < 1.0 / 256) return std::nullopt;
            continue;
        }
        const double change = (r.displacement - h.state).norm() / std::max(r.displacement.norm(), 1e-30);
        const double ct_change = std::abs(ct - h.thrust_coefficient);
        if (trace)
            std::fprintf(stderr, "hover start pass %d: load fraction %.4f, state change %.3e, C_T %.6f -> %.6f\n", pass, fraction,
                         change, h.thrust_coefficient, ct);
        // Under-relaxed: the airloads stiffen or soften the pitch (their moment about the elastic axis) and the
        // inflow lowers the lift; 0.7 keeps a soft root (a pitch link) from overshooting.
        constexpr double w = 0.7;
        h.state += w * (r.displacement - h.state);
        h.thrust_coefficient += w * (ct - h.thrust_coefficient);
        h.iterations = pass;
        if (fraction == 1.0 && change < kTolerance && ct_change < kTolerance * std::max(std::abs(ct), 1e-3)) return h;
        fraction = std::min(1.0, 2.0 * fraction);
    }
    return std::nullopt;
}

namespace {
const char* kAzimuthPlot = R"PY(# azimuth.png from azimuth.csv (re-run: /usr/bin/python3 azimuth_plot.py)
import csv, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "azimuth.csv"))))
last = max(int(r["revolution"]) for r in rows)
sel = [r for r in rows if int(r["revolution"]) == last]
psi = [float(r["azimuth_deg"]) for r in sel]
fig, ax = plt.subplots(2, 2, figsize=(11, 7), dpi=100)
for key, lab in (("root_fx_n", "Fx"), ("root_fy_n", "Fy"), ("root_fz_n", "Fz")):
    ax[0][0].plot(psi, [float(r[key]) for r in sel], label=lab)
ax[0][0].set_ylabel("root force on blade, blade frame (N)"); ax[0][0].legend()
for key, lab in (("root_mx_nm", "Mx (torsion)"), ("root_my_nm", "My (flap)"), ("root_mz_nm", "Mz (lag)")):
    ax[0][1].plot(psi, [float(r[key]) for r in sel], label=lab)
ax[0][1].set_ylabel("root moment on blade (N m)"); ax[0][1].legend()
for key, lab in (("tip_uy_m", "tip lag uy"), ("tip_uz_m", "tip flap uz")):
    ax[1][0].plot(psi, [1e3 * float(r[key]) for r in sel], label=lab)
ax[1][0].set_ylabel("tip displacement (mm)"); ax[1][0].legend()
t = [float(r["time_rev"]) for r in rows]
ax[1][1].plot(t, [1e3 * float(r["tip_uz_m"]) for r in rows], label="tip flap")
ax[1][1].plot(t, [1e3 * float(r["tip_uy_m"]) for r in rows], label="tip lag")
ax[1][1].set_xlabel("time (revolutions)"); ax[1][1].set_ylabel("tip displacement (mm), all revolutions"); ax[1][1].legend()
for a in (ax[0][0], ax[0][1], ax[1][0]):
    a.set_xlabel("azimuth (deg)"); a.grid(alpha=0.3)
ax[1][1].grid(alpha=0.3)
fig.suptitle("last revolution (%d) and the whole run" % last)
fig.tight_layout()
fig.savefig(os.path.join(here, "azimuth.tmp.png")); os.replace(os.path.join(here, "azimuth.tmp.png"), os.path.join(here, "azimuth.png"))
)PY";
}  // namespace

nlohmann::json writeAzimuthOutputs(const RunContext& ctx, const std::vector<RevolutionSummary>& revs, nlohmann::json& files) {
    std::string csv = "revolution,time_rev,azimuth_deg,root_fx_n,root_fy_n,root_fz_n,root_mx_nm,root_my_nm,root_mz_nm,"
                      "hub_fx_n,hub_fy_n,hub_fz_n,hub_mx_nm,hub_my_nm,hub_mz_nm,tip_ux_m,tip_uy_m,tip_uz_m,aero_thrust_n,newton_iterations\n";
    double time = 0.0;
    for (const auto& rev : revs) {
        const double dt = rev.samples.empty() ? 0.0 : 1.0 / rev.samples.size();
        for (const auto& s : rev.samples) {
            time += dt;
            csv += fmt::format("{},{:.6g},{:.4f}", rev.revolution, time, s.azimuth * 180 / M_PI);
            for (int i = 0; i < 6; ++i) csv += fmt::format(",{:.8g}", s.root_load_blade[i]);
            for (int i = 0; i < 6; ++i) csv += fmt::format(",{:.8g}", s.hub_load[i]);
            csv += fmt::format(",{:.8g},{:.8g},{:.8g},{:.8g},{}\n", s.tip.x(), s.tip.y(), s.tip.z(), s.aero_thrust, s.iterations);
        }
    }
    writeTextAtomically(ctx.options.out_dir / "azimuth.csv", csv);
    files.push_back("azimuth.csv");
    // Harmonics of the last revolution: c_n, s_n of x(psi) = c0 + sum c_n cos n psi + s_n sin n psi.
    nlohmann::json harmonics = nlohmann::json::object();
    std::string hcsv = "quantity,harmonic,cos,sin,amplitude\n";
    if (!revs.empty() && !revs.back().samples.empty()) {
        const auto& S = revs.back().samples;
        const char* names[9] = {"root_fx_n", "root_fy_n", "root_fz_n", "root_mx_nm", "root_my_nm", "root_mz_nm",
                                "tip_ux_m", "tip_uy_m", "tip_uz_m"};
        for (int q = 0; q < 9; ++q) {
            nlohmann::json list = nlohmann::json::array();
            for (int n = 0; n <= 4; ++n) {
                double cs = 0, sn = 0;
                for (const auto& s : S) {
                    const double x = q < 6 ? s.root_load_blade[q] : s.tip[q - 6];
                    cs += x * std::cos(n * s.azimuth);
                    sn += x * std::sin(n * s.azimuth);
                }
                const double w = (n == 0 ? 1.0 : 2.0) / S.size();
                cs *= w;
                sn *= w;
                list.push_back({{"harmonic", n}, {"cos", cs}, {"sin", sn}, {"amplitude", std::hypot(cs, sn)}});
                hcsv += fmt::format("{},{},{:.8g},{:.8g},{:.8g}\n", names[q], n, cs, sn, std::hypot(cs, sn));
            }
            harmonics[names[q]] = list;
        }
    }
    writeTextAtomically(ctx.options.out_dir / "harmonics.csv", hcsv);
    files.push_back("harmonics.csv");
    writeTextAtomically(ctx.options.out_dir / "azimuth_plot.py", kAzimuthPlot);
    const std::string command = "/usr/bin/python3 " + (ctx.options.out_dir / "azimuth_plot.py").string() + " >/dev/null 2>&1";
    if (std::system(command.c_str()) == 0) files.push_back("azimuth.png");
    else if (!ctx.options.quiet) fmt::print(stderr, "rotor3d: warning: azimuth.png not written (needs python3 with matplotlib)\n");
    return harmonics;
}

}  // namespace rotor3d
