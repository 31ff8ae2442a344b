// Free-wake inflow of the time-domain rotor (Kutta-Joukowski circulation -> relaxed free wake -> inflow table).
#include "rotor3d/solver/rotor_wake_inflow.hpp"

#include <algorithm>
#include <cmath>

#include "rotor3d/core/error.hpp"

namespace rotor3d {

RotorWakeInflow::RotorWakeInflow(const FlightCondition& flight, aero::FreeWakeSettings settings, int steps_per_revolution,
                                 double relaxation)
    : flight_(flight), settings_(settings), steps_(steps_per_revolution), relaxation_(relaxation) {
    // One azimuth grid for the blade and its wake.
    settings_.azimuth_step_deg = 360.0 / steps_;
    settings_.use_symmetry = false;  // the elastic blade's circulation varies with azimuth
    settings_.solution = aero::WakeSolution::time_marching;  // advanced one revolution per revolution of the blade
    settings_.validate();
    circulation_.assign(steps_, {});
    recorded_.assign(steps_, 0);
}

RotorWakeInflow::~RotorWakeInflow() = default;

void RotorWakeInflow::record(double psi, const std::vector<StationLoad>& stations) {
    if (stations.empty()) return;
    if (radius_.empty()) {
        for (const StationLoad& s : stations) {
            radius_.push_back(s.radius);
            width_.push_back(s.width);
        }
        // The vortex's chord (FreeWakeSettings::core_chord): the mean chord (area / span of the stations), or the tip's.
        double area = 0.0, span = 0.0;
        for (const StationLoad& s : stations) area += s.chord * s.width, span += s.width;
        tip_chord_ = settings_.core_chord == "tip" ? stations.back().chord : area / span;
    }
    const int k = static_cast<int>(std::lround(psi / (2.0 * M_PI) * steps_)) % steps_;
    std::vector<double>& gamma = circulation_[(k + steps_) % steps_];
    gamma.resize(stations.size());
    for (std::size_t j = 0; j < stations.size(); ++j) {
        const StationLoad& s = stations[j];
        gamma[j] = 0.5 * s.chord * s.mach * flight_.speed_of_sound * s.cl;  // Kutta-Joukowski
    }
    recorded_[(k + steps_) % steps_] = 1;
}

bool RotorWakeInflow::update(InducedInflow& inflow) {
    if (std::find(recorded_.begin(), recorded_.end(), 0) != recorded_.end()) return false;
    const int n = static_cast<int>(radius_.size());
    if (!wake_) {
        aero::FreeWakeRotor rotor;
        rotor.blade_count = flight_.blades;
        rotor.radius = flight_.radius;
        rotor.rotational_speed = flight_.omega;
        // Panel edges half way between the stations and at the end stations: the wake covers the blade's
        // span exactly and the tip vortex leaves the real tip (the end stations carry half a strip).
        rotor.panel_edges.resize(n + 1);
        rotor.panel_edges[0] = radius_[0];
        for (int j = 1; j < n; ++j) rotor.panel_edges[j] = 0.5 * (radius_[j - 1] + radius_[j]);
        rotor.panel_edges[n] = radius_[n - 1];
        rotor.tip_chord = tip_chord_;
        aero::FreeWakeFlight air;
        air.freestream = aero::freestreamVelocity(flight_.omega * flight_.radius, flight_.advanceRatio(), flight_.shaft_tilt,
                                                  flight_.climb_velocity / (flight_.omega * flight_.radius));
        air.density = flight_.density;
        wake_ = std::make_unique<aero::FreeWake>(std::vector<aero::FreeWakeRotor>{rotor}, air, settings_);
    }
    // Blade b at step k is at azimuth psi_k + 2 pi b / N: the reference blade's state a fraction of a
    // revolution later (identical blades in periodic response).
    aero::RotorCirculationHistory blades(flight_.blades);
    for (int b = 0; b < flight_.blades; ++b) {
        blades[b].circulation.resize(steps_);
        const int shift = static_cast<int>(std::lround(static_cast<double>(b) * steps_ / flight_.blades));
        for (int k = 0; k < steps_; ++k) blades[b].circulation[k] = circulation_[(k + shift) % steps_];
    }
    const bool first = !wake_->hasCirculation();
    wake_->setCirculation({blades});
    if (first) wake_->initializeGeometry();
    report_ = {};
    report_.change = wake_->marchRevolution();
    report_.iterations = 1;
    const auto history = wake_->bladeInflow();
    const aero::BladeInflowHistory& h = history[0][0];
    // The wake's inflow at the panel midpoints, under-relaxed between revolutions (the loose coupling's
    // counterpart of the rigid solver's circulation relaxation: the inflow of a revolution responds to the
    // circulation of the one before, an iteration that overshoots without it).
    const std::vector<double>& edges = wake_->rotors()[0].panel_edges;
    const bool had_table = inflow.table_steps == steps_ && inflow.table.size() == static_cast<std::size_t>(steps_) * n;
    inflow.table_r.resize(n);
    for (int j = 0; j < n; ++j) inflow.table_r[j] = 0.5 * (edges[j] + edges[j + 1]) / flight_.radius;
    inflow.table.resize(static_cast<std::size_t>(steps_) * n);
    const double w = had_table ? relaxation_ : 1.0;
    for (int k = 0; k < steps_; ++k)
        for (int j = 0; j < n; ++j) {
            double& x = inflow.table[static_cast<std::size_t>(k) * n + j];
            x = had_table ? x + w * (h.inflow_ratio[k][j] - x) : h.inflow_ratio[k][j];
        }
    inflow.table_steps = steps_;
    inflow.state.setZero();
    inflow.tip_loss_radius = 1.0;
    return true;
}

}  // namespace rotor3d
