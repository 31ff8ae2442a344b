// Rigid-blade lifting line coupled with the free wake (Gamma -> wake -> inflow -> section lift ->
// Gamma), rotor performance from it, and Landgrebe's prescribed hover wake for comparison.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "rotor3d/aero/free_wake.hpp"
#include "rotor3d/core/error.hpp"

namespace rotor3d::aero {

namespace {

constexpr double kPi = std::numbers::pi;

struct SectionResult {
    double circulation = 0;          // m^2/s
    double thrust_per_span = 0;      // N/m along +z
    double torque_per_span = 0;      // N m/m
    double induced_power_per_span = 0;  // W/m
};

// Blade-element section of a rigid blade (no flapping) in the free-wake inflow: the relative air
// velocity w = V_inf + v_induced - Omega r t (t the direction of blade motion), U_T = -w.t,
// U_P = -w.z, phi = atan2(U_P, U_T), alpha = theta - phi; Kutta-Joukowski Gamma = c U cl / 2.
SectionResult section(const FreeWake& wake, const FreeWakeBlade& blade, const PitchControls& controls,
                      const RigidFreeWakeOptions& options, int rotor, int blade_index, int step, int panel,
                      const Eigen::Vector3d& induced) {
    const FreeWakeRotor& r = wake.rotors()[rotor];
    const double psi = wake.bladeAzimuth(rotor, blade_index, step);
    const double side = r.clockwise ? -1.0 : 1.0;
    const Eigen::Vector3d motion(-std::sin(psi), side * std::cos(psi), 0.0);
    const double radius = 0.5 * (r.panel_edges[panel] + r.panel_edges[panel + 1]);
    const Eigen::Vector3d air = wake.flight().freestream + induced - r.rotational_speed * radius * motion;
    const double tangential = -air.dot(motion);
    const double perpendicular = -air.z();
    const double speed = std::hypot(tangential, perpendicular);
    const double inflow_angle = std::atan2(perpendicular, tangential);
    // Pitch psi is the blade azimuth in the rotor's own sense (rigid_blade_rotor.hpp convention).
    const double pitch = controls.collective + blade.twist[panel] + controls.cosine_cyclic * std::cos(psi) +
                         controls.sine_cyclic * std::sin(psi);
    const LiftDrag coefficients = blade.polar(pitch - inflow_angle, speed / options.speed_of_sound, radius);
    const double q_c = 0.5 * wake.flight().density * speed * speed * blade.chord[panel];
    const double lift = q_c * coefficients.cl, drag = q_c * coefficients.cd;
    SectionResult s;
    s.circulation = 0.5 * blade.chord[panel] * speed * coefficients.cl;
    s.thrust_per_span = lift * std::cos(inflow_angle) - drag * std::sin(inflow_angle);
    s.torque_per_span = radius * (lift * std::sin(inflow_angle) + drag * std::cos(inflow_angle));
    s.induced_power_per_span = r.rotational_speed * radius * lift * std::sin(inflow_angle);
    return s;
}

using InflowField = std::vector<std::vector<BladeInflowHistory>>;

// Uniform induced velocity -lambda Omega R z of each rotor, as an inflow field (the start).
InflowField uniformInflow(const FreeWake& wake, const std::vector<double>& lambda) {
    InflowField field(wake.rotors().size());
    for (std::size_t q = 0; q < field.size(); ++q) {
        const FreeWakeRotor& r = wake.rotors()[q];
        const std::size_t panels = r.panel_edges.size() - 1;
        field[q].resize(r.blade_count);
        for (auto& blade : field[q]) {
            blade.induced_velocity.assign(wake.azimuthSteps(),
                                          std::vector<Eigen::Vector3d>(panels, {0, 0, -lambda[q] * r.rotational_speed * r.radius}));
            blade.inflow_ratio.assign(wake.azimuthSteps(), std::vector<double>(panels, lambda[q]));
        }
    }
    return field;
}

std::vector<RotorCirculationHistory> sectionCirculation(const FreeWake& wake, const std::vector<FreeWakeBlade>& blades,
                                                        const std::vector<PitchControls>& controls,
                                                        const RigidFreeWakeOptions& options, const InflowField& inflow) {
    std::vector<RotorCirculationHistory> result(wake.rotors().size());
    for (std::size_t q = 0; q < result.size(); ++q) {
        const FreeWakeRotor& r = wake.rotors()[q];
        result[q].resize(r.blade_count);
        for (int b = 0; b < r.blade_count; ++b) {
            auto& rows = result[q][b].circulation;
            rows.assign(wake.azimuthSteps(), std::vector<double>(r.panel_edges.size() - 1, 0.0));
            for (int k = 0; k < wake.azimuthSteps(); ++k)
                for (std::size_t j = 0; j < rows[k].size(); ++j)
                    rows[k][j] = section(wake, blades[q], controls[q], options, int(q), b, k, int(j),
                                         inflow[q][b].induced_velocity[k][j]).circulation;
        }
    }
    return result;
}

double rotorThrust(const FreeWake& wake, const std::vector<FreeWakeBlade>& blades, const std::vector<PitchControls>& controls,
                   const RigidFreeWakeOptions& options, const InflowField& inflow, int q) {
    const FreeWakeRotor& r = wake.rotors()[q];
    double thrust = 0;
    for (int b = 0; b < r.blade_count; ++b)
        for (int k = 0; k < wake.azimuthSteps(); ++k)
            for (std::size_t j = 0; j + 1 < r.panel_edges.size(); ++j)
                thrust += section(wake, blades[q], controls[q], options, q, b, k, int(j), inflow[q][b].induced_velocity[k][j])
                              .thrust_per_span *
                          (r.panel_edges[j + 1] - r.panel_edges[j]);
    return thrust / wake.azimuthSteps();
}

FreeWakeRotorPerformance performance(const FreeWake& wake, const std::vector<FreeWakeBlade>& blades,
                                     const std::vector<PitchControls>& controls, const RigidFreeWakeOptions& options,
                                     const InflowField& inflow, int q) {
    const FreeWakeRotor& r = wake.rotors()[q];
    const std::size_t panels = r.panel_edges.size() - 1;
    FreeWakeRotorPerformance p;
    p.radius.resize(panels);
    p.mean_circulation.assign(panels, 0.0);
    p.mean_inflow.assign(panels, 0.0);
    p.mean_thrust_per_span.assign(panels, 0.0);
    const double samples = double(r.blade_count) * wake.azimuthSteps();
    double blade_area = 0, inflow_moment = 0, weight = 0;
    for (std::size_t j = 0; j < panels; ++j) {
        const double width = r.panel_edges[j + 1] - r.panel_edges[j];
        p.radius[j] = 0.5 * (r.panel_edges[j] + r.panel_edges[j + 1]);
        blade_area += blades[q].chord[j] * width;
        for (int b = 0; b < r.blade_count; ++b)
            for (int k = 0; k < wake.azimuthSteps(); ++k) {
                const SectionResult s =
                    section(wake, blades[q], controls[q], options, q, b, k, int(j), inflow[q][b].induced_velocity[k][j]);
                p.thrust += s.thrust_per_span * width;
                p.torque += s.torque_per_span * width;
                p.induced_power += s.induced_power_per_span * width;
                p.mean_circulation[j] += s.circulation / samples;
                p.mean_inflow[j] += inflow[q][b].inflow_ratio[k][j] / samples;
                p.mean_thrust_per_span[j] += s.thrust_per_span / wake.azimuthSteps();
            }
        inflow_moment += p.mean_inflow[j] * p.radius[j] * width;
        weight += p.radius[j] * width;
    }
    p.thrust /= wake.azimuthSteps();
    p.torque /= wake.azimuthSteps();
    p.induced_power /= wake.azimuthSteps();
    p.power = p.torque * r.rotational_speed;
    const double tip_speed = r.rotational_speed * r.radius;
    const double area = kPi * r.radius * r.radius;
    const double rho = wake.flight().density;
    p.thrust_coefficient = p.thrust / (rho * area * tip_speed * tip_speed);
    p.power_coefficient = p.power / (rho * area * std::pow(tip_speed, 3));
    p.induced_power_coefficient = p.induced_power / (rho * area * std::pow(tip_speed, 3));
    p.solidity = r.blade_count * blade_area / area;
    p.blade_loading = p.thrust_coefficient / p.solidity;
    if (p.thrust_coefficient > 0) {
        const double ideal = std::pow(p.thrust_coefficient, 1.5) / std::sqrt(2.0);
        p.figure_of_merit = ideal / p.power_coefficient;
        p.induced_power_factor = p.induced_power_coefficient / ideal;
    }
    p.mean_inflow_ratio = inflow_moment / weight;
    return p;
}

}  // namespace

RigidFreeWakeResult solveRigidFreeWake(FreeWake& wake, const std::vector<FreeWakeBlade>& blades,
                                       const std::vector<PitchControls>& controls, const RigidFreeWakeOptions& options) {
    const std::size_t rotor_count = wake.rotors().size();
    if (blades.size() != rotor_count || controls.size() != rotor_count)
        throw InputError(fmt::format("free wake coupling: one blade and one set of controls per rotor ({}) are needed", rotor_count));
    for (std::size_t q = 0; q < rotor_count; ++q) {
        const std::size_t panels = wake.rotors()[q].panel_edges.size() - 1;
        if (blades[q].chord.size() != panels || blades[q].twist.size() != panels || !blades[q].polar)
            throw InputError(fmt::format("free wake coupling: rotor {} needs {} chords, {} twists and a polar", q, panels, panels));
    }
    if (!(options.circulation_relaxation > 0 && options.circulation_relaxation <= 1))
        throw InputError("free wake coupling: circulation_relaxation must be in (0, 1]");

    if (!wake.hasCirculation()) {
        // Start: uniform momentum inflow of each rotor's own thrust (fixed-point on lambda_i).
        std::vector<double> lambda(rotor_count, 0.05);
        for (int pass = 0; pass < 30; ++pass) {
            const InflowField field = uniformInflow(wake, lambda);
            for (std::size_t q = 0; q < rotor_count; ++q) {
                const FreeWakeRotor& r = wake.rotors()[q];
                const double tip_speed = r.rotational_speed * r.radius;
                const double ct = rotorThrust(wake, blades, controls, options, field, int(q)) /
                                  (wake.flight().density * kPi * r.radius * r.radius * tip_speed * tip_speed);
                const double mu = std::hypot(wake.flight().freestream.x(), wake.flight().freestream.y()) / tip_speed;
                const double lambda_f = -wake.flight().freestream.z() / tip_speed;
                double target = std::sqrt(std::max(ct, 0.0) / 2);
                try {
                    if (ct > 0) target = glauertInflow(ct, mu, lambda_f).induced;
                } catch (const AnalysisError&) {
                }
                lambda[q] = 0.5 * (lambda[q] + target);
            }
        }
        wake.setCirculation(sectionCirculation(wake, blades, controls, options, uniformInflow(wake, lambda)));
        wake.initializeGeometry();
    }

    RigidFreeWakeResult result;
    std::vector<RotorCirculationHistory> gamma = wake.circulation();
    const double w = options.circulation_relaxation;
    const bool trace = std::getenv("ROTOR3D_TRACE_WAKE") != nullptr;  // developer hook: per-iteration changes
    for (int it = 1; it <= options.max_iterations; ++it) {
        const InflowField inflow = wake.bladeInflow();
        const std::vector<RotorCirculationHistory> target = sectionCirculation(wake, blades, controls, options, inflow);
        double largest = 0, change = 0;
        std::size_t where_k = 0, where_j = 0;
        for (std::size_t q = 0; q < rotor_count; ++q)
            for (std::size_t b = 0; b < gamma[q].size(); ++b)
                for (std::size_t k = 0; k < gamma[q][b].circulation.size(); ++k)
                    for (std::size_t j = 0; j < gamma[q][b].circulation[k].size(); ++j) {
                        double& g = gamma[q][b].circulation[k][j];
                        const double t = target[q][b].circulation[k][j];
                        largest = std::max(largest, std::abs(t));
                        if (std::abs(t - g) > change) change = std::abs(t - g), where_k = k, where_j = j;
                        g += w * (t - g);
                    }
        wake.setCirculation(gamma);
        result.circulation_change = largest > 0 ? change / largest : 0.0;
        result.wake_change = wake.iterate();
        result.iterations = it;
        if (trace) std::fprintf(stderr, "wake coupling %d: wake change %.3e R, circulation change %.3e\n", it, result.wake_change, result.circulation_change);
        if (trace) std::fprintf(stderr, "   largest at azimuth step %zu, panel %zu\n", where_k, where_j);
        if (it >= options.min_iterations && result.wake_change < options.tolerance &&
            result.circulation_change < options.tolerance) {
            result.converged = true;
            break;
        }
    }
    const InflowField inflow = wake.bladeInflow();
    for (std::size_t q = 0; q < rotor_count; ++q)
        result.rotors.push_back(performance(wake, blades, controls, options, inflow, int(q)));
    return result;
}

double LandgrebeWake::radius(double wake_age) const {
    const double lambda = 0.145 + 27 * thrust_coefficient;
    return 0.78 + 0.22 * std::exp(-lambda * wake_age);
}

double LandgrebeWake::axial(double wake_age) const {
    const double k1 = -0.25 * (thrust_coefficient / solidity + 0.001 * twist_deg);
    const double k2 = -(1.41 + 0.0141 * twist_deg) * std::sqrt(thrust_coefficient / 2);
    const double first_passage = 2 * kPi / blade_count;
    return wake_age <= first_passage ? k1 * wake_age : k1 * first_passage + k2 * (wake_age - first_passage);
}

}  // namespace rotor3d::aero
