// Blade-element airloads on the 3D mesh: rigid-fit section kinematics (Kabsch 1976), quasi-steady
// thin-airfoil angle of attack at 3/4 chord (Leishman 2006, sec. 8.8), C81 coefficients.
#include "rotor3d/solver/blade_airloads.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "rotor3d/core/error.hpp"

namespace rotor3d {

BladeAirloads::BladeAirloads(const Mesh& mesh, const RotatingFrame& frame, FlightCondition flight,
                             SectionCoefficientFn coefficients, double root_over_R)
    : mesh_(mesh), frame_(frame), flight_(flight), coefficients_(std::move(coefficients)) {
    if (!(flight_.radius > 0.0)) throw InputError("aero: rotor radius must be positive");
    const Eigen::Vector3d& a = frame_.axis;
    // Node planes of constant X (element nodes only: rigid-body mass points carry no air load).
    std::vector<char> in_element(mesh.nodeCount(), 0);
    for (const auto& el : mesh.elements)
        for (int n : el) in_element[n] = 1;
    std::vector<int> order;
    for (std::size_t n = 0; n < mesh.nodeCount(); ++n)
        if (in_element[n]) order.push_back(static_cast<int>(n));
    std::sort(order.begin(), order.end(), [&](int p, int q) { return mesh.nodes[p].x() < mesh.nodes[q].x(); });
    if (order.empty()) throw InputError("aero: the mesh has no elements");
    const double span = mesh.nodes[order.back()].x() - mesh.nodes[order.front()].x();
    const double tol = 1e-7 * std::max(span, 1e-9);
    std::vector<std::vector<int>> planes;
    if (!mesh.node_station.empty()) {
        // Node planes given by the mesh (swept box segments: the stations are not X = const), root to tip.
        for (int n : order) {
            if (static_cast<std::size_t>(n) >= mesh.node_station.size() || mesh.node_station[n] < 0) continue;
            const std::size_t k = static_cast<std::size_t>(mesh.node_station[n]);
            if (planes.size() <= k) planes.resize(k + 1);
            planes[k].push_back(n);
        }
    } else {
        for (int n : order) {
            if (planes.empty() || mesh.nodes[n].x() - mesh.nodes[planes.back().front()].x() > tol) planes.emplace_back();
            planes.back().push_back(n);
        }
    }
    for (auto& nodes : planes) {
        if (nodes.size() < 3) continue;
        Station s;
        s.nodes = nodes;
        s.centroid0.setZero();
        for (int n : nodes) s.centroid0 += mesh.nodes[n];
        s.centroid0 /= static_cast<double>(nodes.size());
        const Eigen::Vector3d rel = s.centroid0 - frame_.point;
        s.radius = (rel - rel.dot(a) * a).norm();
        if (s.radius < root_over_R * flight_.radius - 1e-12 || s.radius > flight_.radius * (1.0 + 1e-9)) continue;
        // Chord line: the direction of largest extent of the section in the Y-Z plane.
        Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
        for (int n : nodes) {
            const Eigen::Vector2d d = (mesh.nodes[n] - s.centroid0).tail<2>();
            cov += d * d.transpose();
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
        Eigen::Vector2d dir = es.eigenvectors().col(1);
        if (dir.x() < 0) dir = -dir;
        s.chord0 = Eigen::Vector3d(0.0, dir.x(), dir.y());
        s.normal0 = Eigen::Vector3d::UnitX().cross(s.chord0);
        double smin = 1e300, smax = -1e300;
        for (int n : nodes) {
            const double t = (mesh.nodes[n] - s.centroid0).dot(s.chord0);
            smin = std::min(smin, t);
            smax = std::max(smax, t);
        }
        s.chord = smax - smin;
        s.quarter_chord_offset = smax - 0.25 * s.chord;
        stations_.push_back(std::move(s));
    }
    if (stations_.size() < 2) throw InputError("aero: fewer than two node planes of the mesh lie within the aerodynamic span");
    // Trapezoidal widths.
    const std::size_t m = stations_.size();
    for (std::size_t i = 0; i < m; ++i) {
        const double lo = i == 0 ? stations_[0].radius : 0.5 * (stations_[i - 1].radius + stations_[i].radius);
        const double hi = i + 1 == m ? stations_[m - 1].radius : 0.5 * (stations_[i].radius + stations_[i + 1].radius);
        stations_[i].width = hi - lo;
        solidity_ += stations_[i].chord * stations_[i].width;
    }
    solidity_ *= flight_.blades / (M_PI * flight_.radius * flight_.radius);
}

double BladeAirloads::stationPitch(std::size_t station) const {
    const Eigen::Vector3d& t = stations_.at(station).chord0;  // toward the leading edge: nose up is +Z
    return std::atan2(t.z(), t.y());
}

std::vector<std::pair<int, Eigen::Matrix3d>> BladeAirloads::iterationDamping() const {
    std::vector<std::pair<int, Eigen::Matrix3d>> blocks;
    for (const Station& s : stations_) {
        const double c = 0.5 * flight_.density * s.chord * s.width * 2.0 * M_PI * flight_.omega * s.radius;
        const Eigen::Matrix3d block = (c / s.nodes.size()) * s.normal0 * s.normal0.transpose();
        for (int n : s.nodes) blocks.emplace_back(n, block);
    }
    return blocks;
}

Eigen::Matrix3d hubAxes(const RotatingFrame& frame, double psi) {
    const Eigen::Vector3d& a = frame.axis;
    const Eigen::Vector3d radial = (Eigen::Vector3d::UnitX() - a.x() * a).normalized(), tangential = a.cross(radial);
    Eigen::Matrix3d H;
    H.col(0) = std::cos(psi) * radial - std::sin(psi) * tangential;  // downstream
    H.col(1) = std::sin(psi) * radial + std::cos(psi) * tangential;  // advancing side
    H.col(2) = a;
    return H;
}

StationKinematics BladeAirloads::stationKinematics(std::size_t k, const Eigen::VectorXd& u,
                                                  const Eigen::VectorXd& v) const {
    const Station& s = stations_.at(k);
    const double n_inv = 1.0 / static_cast<double>(s.nodes.size());
    StationKinematics kin;
    Eigen::Vector3d& c = kin.centroid;
    Eigen::Vector3d& vbar = kin.velocity;
    for (int n : s.nodes) {
        c += mesh_.nodes[n] + u.segment<3>(3 * n);
        vbar += v.segment<3>(3 * n);
    }
    c *= n_inv;
    vbar *= n_inv;
    // Best rigid rotation of the plane (Kabsch) and the angular velocity by least squares.
    Eigen::Matrix3d Hk = Eigen::Matrix3d::Zero(), A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int n : s.nodes) {
        const Eigen::Vector3d d0 = mesh_.nodes[n] - s.centroid0;
        const Eigen::Vector3d d = mesh_.nodes[n] + u.segment<3>(3 * n) - c;
        Hk += d0 * d.transpose();
        A += d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
        b += d.cross(v.segment<3>(3 * n) - vbar);
    }
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(Hk, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    kin.rotation = svd.matrixV() * D * svd.matrixU().transpose();
    kin.angular_velocity = A.ldlt().solve(b);
    return kin;
}

BladeAirloads::SectionFlow BladeAirloads::sectionFlow(std::size_t k, double psi, const Eigen::VectorXd& u,
                                                      const Eigen::VectorXd& v, const InducedInflow& inflow) const {
    const Station& s = stations_[k];
    const FlightCondition& f = flight_;
    const Eigen::Matrix3d H = hubAxes(psi);
    const Eigen::Vector3d freestream = f.forward_speed * (std::cos(f.shaft_tilt) * H.col(0) - std::sin(f.shaft_tilt) * H.col(2))
                                       - f.climb_velocity * H.col(2);
    const Eigen::Vector3d spin = f.omega * frame_.axis;
    SectionFlow flow;
    flow.kinematics = stationKinematics(k, u, v);
    const StationKinematics& kin = flow.kinematics;
    const Eigen::Vector3d& c = kin.centroid;
    const Eigen::Vector3d t = kin.rotation * s.chord0, nrm = kin.rotation * s.normal0, e = kin.rotation * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d p_qc = c + s.quarter_chord_offset * t;
    const Eigen::Vector3d p_tq = p_qc - 0.5 * s.chord * t;  // 3/4 chord
    flow.r_over_R = s.radius / f.radius;
    flow.inflow = inflow.at(flow.r_over_R, psi);
    const double tip_speed = f.omega * f.radius;
    const Eigen::Vector3d air = freestream - flow.inflow * tip_speed * H.col(2);
    const Eigen::Vector3d W = air - spin.cross(p_tq - frame_.point) - (kin.velocity + kin.angular_velocity.cross(p_tq - c));
    flow.relative_air = W - W.dot(e) * e;  // independence principle: the spanwise flow is ignored
    flow.speed = flow.relative_air.norm();
    flow.alpha = flow.speed > 1e-9 ? std::atan2(flow.relative_air.dot(nrm), -flow.relative_air.dot(t)) : 0.0;
    flow.chord_dir = t;
    flow.span_dir = e;
    flow.quarter_chord = p_qc;
    return flow;
}

namespace {
// One station's coefficient function as a SectionCoefficients (no allocation: holds a reference).
class StationCoefficients final : public aero::SectionCoefficients {
public:
    StationCoefficients(const SectionCoefficientFn& fn, double r_over_R) : fn_(fn), r_over_R_(r_over_R) {}
    aero::SectionCoefficientValues coefficients(double alpha_rad, double mach) const override {
        return fn_(r_over_R_, alpha_rad, mach);
    }

private:
    const SectionCoefficientFn& fn_;
    double r_over_R_;
};
}  // namespace

UnsteadyAirloads parseUnsteadyAirloads(const std::string& name) {
    if (name == "quasi_steady") return UnsteadyAirloads::quasi_steady;
    if (name == "wagner") return UnsteadyAirloads::wagner;
    if (name == "dynamic_stall") return UnsteadyAirloads::dynamic_stall;
    throw InputError("unsteady airloads '" + name + "': accepted are quasi_steady, wagner, dynamic_stall");
}

void BladeAirloads::setUnsteadyModel(UnsteadyAirloads model, const aero::DynamicStallParameters& stall) {
    unsteady_ = model;
    stall_parameters_.clear();
    committed_.assign(stations_.size(), aero::DynamicStallState{});
    has_commit_ = false;
    if (model == UnsteadyAirloads::quasi_steady) return;
    for (const Station& s : stations_) {
        const StationCoefficients table(coefficients_, s.radius / flight_.radius);
        const double mach = flight_.omega * s.radius / flight_.speed_of_sound;
        aero::DynamicStallParameters p = aero::dynamicStallParametersFromTable(table, mach, stall);
        if (!(p.lift_slope_per_rad > 0.0))
            throw InputError("aero: unsteady airloads need a positive lift slope of the airfoil table at r/R = " +
                             std::to_string(s.radius / flight_.radius));
        stall_parameters_.push_back(p);
    }
}

aero::SectionCoefficientValues BladeAirloads::unsteadyCoefficients(std::size_t k, const SectionFlow& flow, double mach,
                                                                   const aero::SectionCoefficientValues& cv,
                                                                   const aero::DynamicStallState& start, double time_step,
                                                                   aero::DynamicStallState& end, StationLoad& load) const {
    const aero::DynamicStallParameters& p = stall_parameters_[k];
    const double chord = stations_[k].chord;
    if (unsteady_ == UnsteadyAirloads::wagner) {
        // The section model's Wagner increment on the table value (section_airloads.hpp).
        end = start;
        end.wagner = aero::advanceWagnerState(start.wagner, flow.alpha, flow.speed, time_step, chord);
        end.started = true;
        const double deficiency = end.wagner.deficiency_rad[0] + end.wagner.deficiency_rad[1];
        load.effective_alpha = flow.alpha - deficiency;
        return {cv.cl - p.lift_slope_per_rad * deficiency, cv.cd, cv.cm};
    }
    const StationCoefficients table(coefficients_, flow.r_over_R);
    const aero::DynamicStallCoefficients ds =
        aero::dynamicStallCoefficients(table, flow.alpha, flow.speed, chord, mach, p, start, time_step, end);
    load.effective_alpha = ds.effective_alpha_rad;
    load.separation = ds.separation;
    load.vortex_lift = ds.vortex_lift;
    return {ds.cl, ds.cd, ds.cm};
}

void BladeAirloads::commitStep(double psi, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                               const InducedInflow& inflow, double dt) const {
    if (unsteady_ == UnsteadyAirloads::quasi_steady) return;
    const bool restart = !has_commit_ || psi < committed_psi_ || !(dt >= 0.0);
    for (std::size_t k = 0; k < stations_.size(); ++k) {
        const SectionFlow flow = sectionFlow(k, psi, u, v, inflow);
        if (flow.speed <= 1e-9) {
            committed_[k] = aero::DynamicStallState{};
            continue;
        }
        const double mach = flow.speed / flight_.speed_of_sound;
        const aero::SectionCoefficientValues cv = coefficients_(flow.r_over_R, flow.alpha, mach);
        StationLoad scratch;
        aero::DynamicStallState end;
        const aero::DynamicStallState start = restart ? aero::DynamicStallState{} : committed_[k];
        unsteadyCoefficients(k, flow, mach, cv, start, restart ? 0.0 : dt, end, scratch);
        committed_[k] = end;
    }
    committed_psi_ = psi;
    has_commit_ = true;
}

void BladeAirloads::restoreUnsteadyMemory(const UnsteadyMemory& memory) const {
    if (memory.valid && memory.stations.size() != stations_.size())
        throw AnalysisError("unsteady airloads: the saved states are for another blade model (station count)");
    if (memory.valid) committed_ = memory.stations;
    else committed_.assign(stations_.size(), aero::DynamicStallState{});
    committed_psi_ = memory.psi;
    has_commit_ = memory.valid;
}

void BladeAirloads::nodalForces(double psi, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                                const InducedInflow& inflow, Eigen::VectorXd& force,
                                std::vector<StationLoad>* out, const Eigen::VectorXd* a) const {
    const FlightCondition& f = flight_;
    // Unsteady: integrate from the committed states over the time since the commit.
    const bool from_commit = unsteady_ != UnsteadyAirloads::quasi_steady && has_commit_ && psi >= committed_psi_;
    const double time_step = from_commit ? (psi - committed_psi_) / f.omega : 0.0;
    if (out) out->resize(stations_.size());
    for (std::size_t k = 0; k < stations_.size(); ++k) {
        const Station& s = stations_[k];
        const double n_inv = 1.0 / static_cast<double>(s.nodes.size());
        const SectionFlow flow = sectionFlow(k, psi, u, v, inflow);
        const Eigen::Vector3d& c = flow.kinematics.centroid;
        const Eigen::Vector3d& e = flow.span_dir;
        const double speed = flow.speed;
        StationLoad load;
        load.radius = s.radius;
        load.width = s.width;
        load.chord = s.chord;
        load.centroid = c;
        load.quarter_chord = flow.quarter_chord;
        load.inflow = flow.inflow;
        if (speed > 1e-9) {
            load.alpha = flow.alpha;
            load.effective_alpha = flow.alpha;
            load.mach = speed / f.speed_of_sound;
            aero::SectionCoefficientValues cv = coefficients_(flow.r_over_R, load.alpha, load.mach);
            if (unsteady_ != UnsteadyAirloads::quasi_steady) {
                aero::DynamicStallState trial;
                const aero::DynamicStallState start = from_commit ? committed_[k] : aero::DynamicStallState{};
                cv = unsteadyCoefficients(k, flow, load.mach, cv, start, time_step, trial, load);
            }
            load.cl = flow.r_over_R > inflow.tip_loss_radius ? 0.0 : cv.cl;
            load.cd = cv.cd;
            load.cm = cv.cm;
            const double qc = 0.5 * f.density * speed * speed * s.chord * s.width;
            const Eigen::Vector3d drag_dir = flow.relative_air / speed, lift_dir = drag_dir.cross(e);
            load.force = qc * (load.cl * lift_dir + load.cd * drag_dir);
            load.moment = qc * s.chord * load.cm * e + (flow.quarter_chord - c).cross(load.force);
        }
        if (apparent_mass_ && a) {
            // Apparent mass (setApparentMass): accelerations of the rotating frame's elastic motion; the steady
            // rotation carries no non-circulatory load. A normal force F at chord position x (toward the LE from
            // the centroid) has the moment x F e about the centroid (t x n = e).
            const StationKinematics acc = stationKinematics(k, u, *a);  // the rigid fit is linear in the field
            const Eigen::Vector3d& t = flow.chord_dir;
            const Eigen::Vector3d nrm = e.cross(t);
            const double b = 0.5 * s.chord, ma = M_PI * f.density * b * b * s.width;
            const double x_qc = (flow.quarter_chord - c).dot(t), x_mid = x_qc - 0.25 * s.chord, x_tq = x_qc - 0.5 * s.chord;
            const double pitch_rate = flow.kinematics.angular_velocity.dot(e), pitch_acceleration = acc.angular_velocity.dot(e);
            const double U = -flow.relative_air.dot(t);  // chordwise air speed, leading to trailing edge
            const double acceleration_lift = -ma * (acc.velocity.dot(nrm) + pitch_acceleration * x_mid);
            const double rate_lift = ma * U * pitch_rate;
            const double x_rate = U >= 0.0 ? x_tq : x_mid + 0.5 * b;  // reversed flow: the downstream 3/4 chord
            load.force += (acceleration_lift + rate_lift) * nrm;
            load.moment += (acceleration_lift * x_mid + rate_lift * x_rate - ma * b * b * pitch_acceleration / 8.0) * e;
        }
        // Spread: the force equally, the moment M as the rigid-rotation pattern w x d_i about the centroid
        // with A w = M, A = sum (|d|^2 I - d d^T): the forces sum to F and their moment about the
        // centroid is M exactly, also when the deformed node plane is not normal to e (lever arms with
        // a spanwise part; the in-plane arms alone lost that part, found by
        // test_blade_airloads_interface). For a plane normal to e it is (M.e / sum |d|^2) e x d as before.
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        for (int n : s.nodes) {
            const Eigen::Vector3d d = mesh_.nodes[n] + u.segment<3>(3 * n) - c;
            A += d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
        }
        const Eigen::Vector3d w = A.ldlt().solve(load.moment);
        for (int n : s.nodes) {
            const Eigen::Vector3d d = mesh_.nodes[n] + u.segment<3>(3 * n) - c;
            force.segment<3>(3 * n) += n_inv * load.force + w.cross(d);
        }
        if (out) (*out)[k] = load;
    }
}

BladeAeroResultant BladeAirloads::resultant(double psi, const std::vector<StationLoad>& stations) const {
    const Eigen::Matrix3d H = hubAxes(psi);
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    for (const StationLoad& s : stations) {
        F += s.force;
        M += (s.centroid - frame_.point).cross(s.force) + s.moment;
    }
    BladeAeroResultant r;
    r.hub_force = H.transpose() * F;
    r.hub_moment = H.transpose() * M;
    r.thrust = r.hub_force.z();
    r.torque = -r.hub_moment.z();
    return r;
}

double InducedInflow::tableAt(double r, double psi) const {
    const int n = static_cast<int>(table_r.size());
    if (table_steps <= 0 || n == 0) return 0.0;
    double k = std::fmod(psi / (2.0 * M_PI), 1.0) * table_steps;
    if (k < 0) k += table_steps;
    const int k0 = std::min(static_cast<int>(k), table_steps - 1), k1 = (k0 + 1) % table_steps;
    const double wk = k - k0;
    // Radius: linear between the table radii, constant beyond the ends.
    int j = 0;
    while (j + 2 < n && table_r[j + 1] < r) ++j;
    double wr = 0.0;
    int j1 = j;
    if (n > 1) {
        j1 = j + 1;
        wr = std::clamp((r - table_r[j]) / (table_r[j1] - table_r[j]), 0.0, 1.0);
    }
    auto value = [&](int step, int station) { return table[static_cast<std::size_t>(step) * n + station]; };
    const double a = (1 - wr) * value(k0, j) + wr * value(k0, j1), b = (1 - wr) * value(k1, j) + wr * value(k1, j1);
    return (1 - wk) * a + wk * b;
}

}  // namespace rotor3d
