// Equivalent rigid-blade rotor of a 3D blade case and its trim Jacobian (trim_jacobian.hpp).
#include "trim_jacobian.hpp"
#include "piecewise_linear.hpp"

#include <algorithm>
#include <cmath>

#include "rotor3d/core/error.hpp"
#include "rotor3d/solver/mode_labels.hpp"
#include "rotor3d/solver/modal_analysis.hpp"

namespace rotor3d {

double rotatingFlapFrequency(const RotorCase& rc, const Eigen::VectorXd& u) {
    ModalOptions mo;
    mo.modes = 4;
    const ModalResult modes = solveModes(*rc.system, mo, u, rc.frame, true);
    const std::vector<std::string> labels = labelModes(rc.model.mesh, modes.shape);
    const double rev_hz = rc.frame.omega / (2.0 * M_PI);
    for (std::size_t k = 0; k < labels.size(); ++k)
        if (labels[k] == "flap1") return modes.frequency_hz[k] / rev_hz;
    throw AnalysisError("trim: jacobian = \"rigid_blade\" needs the rotating flap1 mode, not among the lowest 4 modes");
}

EquivalentRigidRotor equivalentRigidRotor(const CaseFile& c, const RotorCase& rc, double flap_frequency_per_rev) {
    if (!rc.airloads) throw InputError(c.path.string() + ": trim with jacobian = \"rigid_blade\" needs [aero]");
    const FlightCondition& f = rc.airloads->flight();
    // The aerodynamic stations of the undeformed blade: radius, width, chord.
    std::vector<StationLoad> stations;
    Eigen::VectorXd scratch = Eigen::VectorXd::Zero(rc.system->zeroState().size());
    const Eigen::VectorXd zero = rc.system->zeroState();
    rc.airloads->nodalForces(0.0, zero, zero, InducedInflow{}, scratch, &stations);
    if (stations.empty()) throw AnalysisError("trim: the blade has no aerodynamic stations");
    const double R = f.radius;
    // Thrust-weighted (r^2) chord and twist line (least squares with the same weight) over the stations.
    double w_sum = 0, chord = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const StationLoad& s : stations) {
        const double x = s.radius / R, w = x * x * s.width;
        const double twist = c.aero.twist_deg.empty() ? 0.0 : interpolateClamped(c.aero.r_over_R, c.aero.twist_deg, x) * M_PI / 180.0;
        w_sum += w;
        chord += w * s.chord;
        sx += w * x;
        sy += w * twist;
        sxx += w * x * x;
        sxy += w * x * twist;
    }
    EquivalentRigidRotor eq;
    const double det = w_sum * sxx - sx * sx;
    const double slope = std::abs(det) > 0 ? (w_sum * sxy - sx * sy) / det : 0.0;
    eq.twist_at_axis = (sy - slope * sx) / w_sum;
    eq.flap_frequency = flap_frequency_per_rev;

    aero::RigidBladeRotor& r = eq.rotor;
    r.blade_count = f.blades;
    r.radius = R;
    r.chord = chord / w_sum;
    r.root_cutout = std::max(0.0, stations.front().radius - 0.5 * stations.front().width);
    r.hinge_offset = 0.0;
    const MassProperties mp = massProperties(rc.model.mesh, rc.model.element_density, rc.model.hub_axis_x);
    r.flap_inertia = mp.flap_inertia;
    r.flap_first_moment = 0.0;
    r.flap_spring = r.flap_inertia * f.omega * f.omega * std::max(0.0, flap_frequency_per_rev * flap_frequency_per_rev - 1.0);
    r.twist = slope;
    r.clockwise = c.rotor.direction == "cw";
    const AirfoilModel* airfoils = rc.airfoils.get();
    r.polar = [airfoils, R](double alpha, double mach, double radius) {
        const aero::SectionCoefficientValues v = airfoils->coefficients(radius / R, alpha, mach);
        return aero::LiftDrag{v.cl, v.cd};
    };
    // The lift slope sets the model's Lock number and Newton start only (the polar gives the loads).
    const double mach75 = 0.75 * f.omega * R / f.speed_of_sound, a4 = 4.0 * M_PI / 180.0;
    const double slope_table = (airfoils->coefficients(0.75, a4, mach75).cl - airfoils->coefficients(0.75, 0.0, mach75).cl) / a4;
    if (slope_table > 0.5) r.lift_slope = slope_table;

    eq.condition.rotor_speed_rpm = f.omega * 30.0 / M_PI;
    eq.condition.density = f.density;
    eq.condition.speed_of_sound = f.speed_of_sound;
    eq.condition.advance_ratio = f.advanceRatio();
    eq.condition.freestream_inflow_ratio = f.freestreamInflow();
    eq.options.inflow = c.flight.inflow == "drees" ? aero::RigidInflow::drees : aero::RigidInflow::glauert;
    return eq;
}

RigidTrimEstimate rigidTrimEstimate(const EquivalentRigidRotor& eq, double wanted, bool lift, double alpha_s, bool tunnel,
                                    double perturbation) {
    const double R = eq.rotor.radius;
    const double omega_r = eq.condition.rotor_speed_rpm * M_PI / 30.0 * R;
    const double norm = eq.condition.density * M_PI * R * R * omega_r * omega_r;
    // The 3D trim's residual of a rigid solution (trim.cpp): hub axes x downstream, y = z x x (right),
    // M_x = -(roll moment, right side down), M_y = pitch moment (nose up).
    auto residual = [&](const aero::RigidRotorSolution& s) {
        const double force = lift ? std::cos(alpha_s) * s.thrust + std::sin(alpha_s) * s.h_force : s.thrust;
        if (tunnel) return Eigen::Vector3d((force - wanted) / wanted, s.flapping.cosine, s.flapping.sine);
        return Eigen::Vector3d((force - wanted) / wanted, -s.roll_moment / (wanted * R), s.pitch_moment / (wanted * R));
    };
    aero::RigidTrimTarget target;
    target.kind = tunnel ? aero::RigidTrimKind::flapping : aero::RigidTrimKind::hub_moments;
    target.thrust_coefficient = wanted / norm / (lift ? std::cos(alpha_s) : 1.0);
    const aero::RigidTrimResult trim = aero::trimRigidRotor(eq.rotor, eq.condition, target, eq.options);
    RigidTrimEstimate out;
    out.converged = trim.converged;
    const aero::PitchControls& u = trim.solution.controls;
    out.controls = Eigen::Vector3d(u.collective - eq.twist_at_axis, u.cosine_cyclic, u.sine_cyclic);
    for (int j = 0; j < 3; ++j) {
        aero::PitchControls p = u, m = u;
        double* pp[] = {&p.collective, &p.cosine_cyclic, &p.sine_cyclic};
        double* mm[] = {&m.collective, &m.cosine_cyclic, &m.sine_cyclic};
        *pp[j] += perturbation;
        *mm[j] -= perturbation;
        const auto sp = aero::solveRigidRotor(eq.rotor, eq.condition, p, eq.options, &trim.solution);
        const auto sm = aero::solveRigidRotor(eq.rotor, eq.condition, m, eq.options, &trim.solution);
        out.jacobian.col(j) = (residual(sp) - residual(sm)) / (2.0 * perturbation);
    }
    return out;
}

}  // namespace rotor3d
