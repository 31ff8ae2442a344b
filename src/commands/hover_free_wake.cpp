// `hover` with [aero] inflow = "free_wake": rigid-blade lifting line in a free-vortex wake
// (aero/free_wake.hpp) over the collective sweep, single or coaxial ([coaxial] spacing_over_radius,
// the lower rotor turning the other way at the same collective). Writes hover.csv and hover.png like
// the BEMT sweep, and at the collective of maximum figure of merit the tip-vortex geometry:
// wake_tip_vortex.vtp (ParaView) and wake_geometry.csv/.png (contraction and descent versus wake
// age, with Landgrebe's prescribed-wake fits). Called by runHover (hover.cpp).
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "commands.hpp"
#include "piecewise_linear.hpp"
#include "wake_settings.hpp"
#include "rotor3d/aero/free_wake.hpp"
#include "rotor3d/core/error.hpp"
#include "rotor3d/io/airfoil_model.hpp"
#include "rotor3d/io/atomic_file.hpp"

namespace rotor3d {

namespace {

constexpr double kPi = std::numbers::pi;

const char* kWakePlotScript = R"PY(# wake_geometry.png from wake_geometry.csv (re-run: /usr/bin/python3 wake_plot.py)
import csv, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "wake_geometry.csv"))))
age = [float(r["age_deg"]) for r in rows]
fig, ax = plt.subplots(1, 2, figsize=(10, 4), dpi=110)
ax[0].plot(age, [float(r["r_over_R"]) for r in rows], "-", label="free wake")
ax[0].plot(age, [float(r["landgrebe_r_over_R"]) for r in rows], "--", label="Landgrebe (1972)")
ax[0].set_xlabel("wake age (deg)"); ax[0].set_ylabel("tip vortex radius r/R"); ax[0].grid(alpha=0.3); ax[0].legend()
ax[1].plot(age, [float(r["z_over_R"]) for r in rows], "-", label="free wake")
ax[1].plot(age, [float(r["landgrebe_z_over_R"]) for r in rows], "--", label="Landgrebe (1972)")
ax[1].set_xlabel("wake age (deg)"); ax[1].set_ylabel("tip vortex axial position z/R"); ax[1].grid(alpha=0.3); ax[1].legend()
fig.suptitle(open(os.path.join(here, "wake_title.txt")).read())
fig.tight_layout(); fig.savefig(os.path.join(here, "wake_geometry.png"))
)PY";

}  // namespace

nlohmann::json hoverFreeWake(RunContext& ctx, const Model& model) {
    const CaseFile& c = ctx.case_file;
    const double span = c.mesh.kind == "box" ? c.mesh.box.size.x() : 0.0;
    const double R = c.aero.radius.value_or(c.rotor.hub_radius + span);
    if (!(R > 0)) throw InputError(c.path.string() + ": key 'aero.radius' is needed (no blade mesh to take it from)");
    const WakeSection& w = c.wake;
    const double omega = c.rotor.rpm * 2 * kPi / 60;

    // Lifting-line panels from the first planform station to the tip, clustered at the tip.
    const double root = c.aero.r_over_R.front() * R;
    std::vector<double> edges;
    for (int i = 0; i <= w.panels; ++i) edges.push_back(root + (R - root) * std::sin(0.5 * kPi * i / w.panels));
    aero::FreeWakeBlade blade;
    for (int j = 0; j < w.panels; ++j) {
        const double r_over_R = 0.5 * (edges[j] + edges[j + 1]) / R;
        blade.chord.push_back(interpolateClamped(c.aero.r_over_R, c.aero.chord_over_R, r_over_R) * R);
        blade.twist.push_back(interpolateClamped(c.aero.r_over_R, c.aero.twist_deg, r_over_R) * kPi / 180);
    }
    const AirfoilModel airfoils(c);
    blade.polar = [&](double alpha, double mach, double radius) {
        const auto v = airfoils.coefficients(radius / R, alpha, mach);
        return aero::LiftDrag{v.cl, v.cd};
    };

    aero::FreeWakeRotor upper;
    upper.blade_count = c.aero.blades;
    upper.radius = R;
    upper.rotational_speed = omega;
    upper.panel_edges = edges;
    // The vortex's chord ([wake] core_chord): the mean chord (area / span of the lifting-line panels) or the tip's.
    double area = 0.0;
    for (int j = 0; j < w.panels; ++j) area += blade.chord[j] * (edges[j + 1] - edges[j]);
    upper.tip_chord = w.core_chord == "tip" ? interpolateClamped(c.aero.r_over_R, c.aero.chord_over_R, 1.0) * R : area / (edges.back() - edges.front());
    std::vector<aero::FreeWakeRotor> rotors{upper};
    if (c.coaxial.given) {
        aero::FreeWakeRotor lower = upper;
        lower.clockwise = true;
        lower.hub_position = Eigen::Vector3d(0, 0, -c.coaxial.spacing_over_radius * R);
        rotors.push_back(lower);
    }
    const aero::FreeWakeSettings settings = freeWakeSettings(w);
    aero::FreeWakeFlight flight;
    flight.freestream = Eigen::Vector3d(0, 0, -c.hover.climb_velocity);
    flight.density = c.aero.density;
    flight.dynamic_viscosity = w.dynamic_viscosity;
    aero::FreeWake wake(rotors, flight, settings);
    aero::RigidFreeWakeOptions options;
    options.speed_of_sound = c.aero.speed_of_sound;
    options.circulation_relaxation = w.circulation_relaxation;
    options.tolerance = w.tolerance;
    options.max_iterations = w.max_iterations;

    ctx.progress(fmt::format("hover (free wake): R = {:.4g} m, {} rotor(s) x {} blades, {} rpm, {} + {} wake turns at {} deg",
                             R, rotors.size(), upper.blade_count, c.rotor.rpm, w.turns, w.far_wake_turns, w.azimuth_step_deg));
    nlohmann::json sweep = nlohmann::json::array();
    std::string csv = "collective_deg,thrust_n,power_w,ct,ct_over_sigma,cp,figure_of_merit,induced_power_factor,"
                      "mean_inflow_ratio,iterations,converged\n";
    double best_fm = 0, best_loading = 0, best_collective = 0;
    bool all_converged = true;
    const auto& h = c.hover;
    for (double col = h.collective_start_deg; col <= h.collective_stop_deg + 1e-9; col += h.collective_step_deg) {
        const aero::PitchControls controls{col * kPi / 180, 0, 0};
        const aero::RigidFreeWakeResult result = aero::solveRigidFreeWake(
            wake, std::vector<aero::FreeWakeBlade>(rotors.size(), blade),
            std::vector<aero::PitchControls>(rotors.size(), controls), options);
        // The whole system: thrust and power of all rotors on the disk area of one (seed 002 Fig. 9
        // quotes the coaxial C_T and FM on the total thrust and power).
        double thrust = 0, power = 0, induced = 0;
        for (const auto& p : result.rotors) thrust += p.thrust, power += p.power, induced += p.induced_power;
        const double area = kPi * R * R * rotors.size(), tip_speed = omega * R;
        const double ct = thrust / (c.aero.density * area * tip_speed * tip_speed);
        const double cp = power / (c.aero.density * area * std::pow(tip_speed, 3));
        const double cpi = induced / (c.aero.density * area * std::pow(tip_speed, 3));
        const double sigma = result.rotors[0].solidity;
        const double fm = ct > 0 ? std::pow(ct, 1.5) / (std::sqrt(2.0) * cp) : 0.0;
        const double kappa = ct > 0 ? cpi / (std::pow(ct, 1.5) / std::sqrt(2.0)) : 0.0;
        const double lambda = result.rotors[0].mean_inflow_ratio;
        all_converged = all_converged && result.converged;
        sweep.push_back({{"collective_deg", col}, {"thrust_n", thrust}, {"power_w", power}, {"ct", ct},
                         {"ct_over_sigma", ct / sigma}, {"cp", cp}, {"figure_of_merit", fm},
                         {"induced_power_factor", kappa}, {"iterations", result.iterations}, {"converged", result.converged}});
        csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", col, thrust, power, ct,
                           ct / sigma, cp, fm, kappa, lambda, result.iterations, result.converged ? 1 : 0);
        ctx.progress(fmt::format("  collective {:5.1f} deg: T = {:8.4f} N, P = {:8.3f} W, CT/sigma = {:.4f}, FM = {:.4f}, "
                                 "{} iterations{}", col, thrust, power, ct / sigma, fm, result.iterations,
                                 result.converged ? "" : " (NOT converged)"));
        if (fm > best_fm) {
            best_fm = fm, best_loading = ct / sigma, best_collective = col;
            std::filesystem::create_directories(ctx.options.out_dir);  // the first file of the run
            wake.writeVtp(ctx.options.out_dir / "wake_tip_vortex.vtp", 0);
            const aero::LandgrebeWake landgrebe{result.rotors[0].thrust_coefficient, sigma,
                                                c.aero.twist_deg.back() - c.aero.twist_deg.front(), upper.blade_count};
            std::string geometry = "age_deg,r_over_R,z_over_R,landgrebe_r_over_R,landgrebe_z_over_R\n";
            const int line = wake.tipLine(0, 0);
            for (int m = 0; m < wake.markerCount(); ++m) {
                const Eigen::Vector3d& x = wake.marker(line, 0, m);
                const double age = m * wake.azimuthStep();
                geometry += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", age * 180 / kPi, std::hypot(x.x(), x.y()) / R,
                                        x.z() / R, landgrebe.radius(age), landgrebe.axial(age));
            }
            writeTextAtomically(ctx.options.out_dir / "wake_geometry.csv", geometry);
            writeTextAtomically(ctx.options.out_dir / "wake_title.txt",
                                fmt::format("{}: upper tip vortex, collective {:.1f} deg, C_T/sigma {:.3f}", c.title, col,
                                            result.rotors[0].blade_loading));
        }
    }
    writeTextAtomically(ctx.options.out_dir / "hover.csv", csv);
    writeTextAtomically(ctx.options.out_dir / "hover_title.txt",
                        c.title + (rotors.size() > 1 ? " (coaxial free wake, rigid blades)" : " (free wake, rigid blades)"));
    writeTextAtomically(ctx.options.out_dir / "wake_plot.py", kWakePlotScript);
    const bool wake_plotted =
        std::system(("/usr/bin/python3 " + (ctx.options.out_dir / "wake_plot.py").string() + " >/dev/null 2>&1").c_str()) == 0;
    nlohmann::json s = summaryBase(ctx, model, 0);
    s["sweep"] = sweep;
    s["max_figure_of_merit"] = {{"value", best_fm}, {"ct_over_sigma", best_loading}, {"collective_deg", best_collective}};
    s["method"] = rotors.size() > 1 ? "coaxial free-vortex wake, rigid-blade lifting line" : "free-vortex wake, rigid-blade lifting line";
    s["all_converged"] = all_converged;
    s["files"] = {"hover.csv", "wake_geometry.csv", "wake_tip_vortex.vtp"};
    if (wake_plotted) s["files"].push_back("wake_geometry.png");
    return s;  // hover.cpp adds hover.png (same hover.csv columns as BEMT) and writes the summary
}

}  // namespace rotor3d
