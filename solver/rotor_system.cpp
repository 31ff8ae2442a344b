// The coupled rotor system (blades + gimbal body + Pitt-Peters inflow): its periodic first-order matrix,
// multiblade eigen-analysis in hover and Floquet analysis over 1/N rev (see rotor_system.hpp).
#include "rotor3d/solver/rotor_system.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "rotor3d/core/error.hpp"
#include "rotor3d/solver/multiblade.hpp"

namespace rotor3d {
namespace {

// The rotating hub axes in blade coordinates (columns: radial, tangential, rotation axis; hubAxes at psi = 0):
// with precone the blade frame is tilted against them. The coupling is derived in these axes.
Eigen::Matrix3d rotatingHubAxes(const RotatingFrame& frame) {
    const Eigen::Vector3d& a = frame.axis;
    const Eigen::Vector3d radial = (Eigen::Vector3d::UnitX() - a.x() * a).normalized();
    Eigen::Matrix3d Q;
    Q << radial, a.cross(radial), a;
    return Q;
}

// Nodal positions from the pivot, N x 3 (blade coordinates): x + u - axis point + h axis.
Eigen::MatrixXd pivotPositions(const StructuralSystem& system, const RotatingFrame& frame, const Eigen::VectorXd& u, double h) {
    const Mesh& mesh = system.mesh();
    const auto n = static_cast<Eigen::Index>(mesh.nodeCount());
    Eigen::MatrixXd P(n, 3);
    for (Eigen::Index a = 0; a < n; ++a) {
        const Eigen::Vector3d x = mesh.nodes[a] + u.segment<3>(3 * a) - frame.point + h * frame.axis;
        P.row(a) = x.transpose();
    }
    return P;
}

// Node-major 3N vector <-> N x 3 matrix.
Eigen::MatrixXd asNodeMatrix(const Eigen::VectorXd& v, Eigen::Index nodes) {
    Eigen::MatrixXd X(nodes, 3);
    for (Eigen::Index a = 0; a < nodes; ++a) X.row(a) = v.segment<3>(3 * a).transpose();
    return X;
}

Eigen::Matrix2d bladeFromFixed(double psi) {  // R_b: fixed (hub) x, y components -> blade x, y
    const double c = std::cos(psi), s = std::sin(psi);
    Eigen::Matrix2d R;
    R << c, s, -s, c;
    return R;
}
Eigen::Matrix2d bladeFromFixedDerivative(double psi) {  // d R_b / d psi
    const double c = std::cos(psi), s = std::sin(psi);
    Eigen::Matrix2d R;
    R << -s, c, -c, -s;
    return R;
}

PeriodicMatrixInterpolant makeAeroInterpolant(const std::vector<Eigen::MatrixXd>& aero, double period) {
    if (aero.empty()) return PeriodicMatrixInterpolant({Eigen::MatrixXd::Zero(1, 1)}, period);
    return PeriodicMatrixInterpolant(aero, period);
}

// The packed structural samples [M C K A B F; J] ((m + 3) x (3 m + 6)) of one blade; none: a placeholder.
PeriodicMatrixInterpolant makeStructureInterpolant(const BladeLinearization& blade, Eigen::Index m, bool body, double period) {
    if (blade.structure.empty()) return PeriodicMatrixInterpolant({Eigen::MatrixXd::Zero(1, 1)}, period);
    if (blade.structure.size() != blade.aero.size())
        throw InputError("rotor system: one structural sample per aerodynamic sample is required");
    if (body && blade.inertia_samples.size() != blade.structure.size())
        throw InputError("rotor system: one blade-body inertia per structural sample is required");
    std::vector<Eigen::MatrixXd> packed;
    for (std::size_t j = 0; j < blade.structure.size(); ++j) {
        if (blade.structure[j].rows() != m || blade.structure[j].cols() != 3 * m)
            throw InputError("rotor system: a structural sample must be m x 3m ([M C K])");
        Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m + 3, 3 * m + 6);
        P.topLeftCorner(m, 3 * m) = blade.structure[j];
        if (body) {
            const BladeBodyInertia& I = blade.inertia_samples[j];
            P.block(0, 3 * m, m, 2) = I.A;
            P.block(0, 3 * m + 2, m, 2) = I.B;
            if (I.F.size()) P.block(0, 3 * m + 4, m, 2) = I.F;
            P.block(m, 0, 3, 3) = I.J;
        }
        packed.push_back(std::move(P));
    }
    return PeriodicMatrixInterpolant(packed, period);
}

// The reference blade's fields of the input as one blade's linearization.
BladeLinearization referenceBlade(const RotorSystemInput& in) {
    return {in.blade_stiffness, in.blade_damping, in.structure, in.inertia_samples, in.inertia, in.aero};
}

}  // namespace

BladeBodyInertia bladeBodyInertia(const StructuralSystem& system, const RotatingFrame& frame, const Eigen::VectorXd& u0,
                                  const ModalResult& basis, double h, const std::vector<Eigen::VectorXd>* shape_rate,
                                  const Eigen::VectorXd* velocity) {
    const Eigen::Matrix3d Q = rotatingHubAxes(frame);
    const int m = static_cast<int>(basis.shape.size());
    const auto nodes = static_cast<Eigen::Index>(system.mesh().nodeCount());
    const Eigen::SparseMatrix<double> M = system.nodalMassMatrix();
    const Eigen::MatrixXd P = pivotPositions(system, frame, u0, h) * Q;  // rho0 in the rotating hub axes
    const Eigen::MatrixXd MP = M * P;                                 // M rho0 (each component)
    BladeBodyInertia b;
    b.A.setZero(m, 2);
    b.B.setZero(m, 2);
    // Mass, first and second moments: int rho_m rho0_k rho0_l = P_k^T M P_l.
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nodes);
    b.mass = ones.dot(M * ones);
    const Eigen::Matrix3d S = P.transpose() * MP;
    b.J = S.trace() * Eigen::Matrix3d::Identity() - S;
    for (int i = 0; i < m; ++i) {
        const Eigen::MatrixXd Phi = asNodeMatrix(basis.shape[i].head(3 * nodes), nodes) * Q;
        // Phi^T M F for a field F = C rho0: sum_kl C_kl (Phi_k^T M rho0_l) = sum_kl C_kl G(k, l).
        const Eigen::Matrix3d G = Phi.transpose() * MP;
        // e_x x rho0 = (0, -rho_z, rho_y), e_y x rho0 = (rho_z, 0, -rho_x).
        b.A(i, 0) = -G(1, 2) + G(2, 1);
        b.A(i, 1) = G(0, 2) - G(2, 0);
        // e_z rho0_k + e_k rho0_z.
        b.B(i, 0) = G(2, 0) + G(0, 2);
        b.B(i, 1) = G(2, 1) + G(1, 2);
    }
    if (shape_rate && velocity) {
        // F_ik = Phi_i'^T M (e_k x rho0) - Phi_i^T M (e_k x x0').
        b.F.setZero(m, 2);
        const Eigen::MatrixXd MV = M * (asNodeMatrix(velocity->head(3 * nodes), nodes) * Q);
        for (int i = 0; i < m; ++i) {
            const Eigen::MatrixXd Phi = asNodeMatrix(basis.shape[i].head(3 * nodes), nodes) * Q;
            const Eigen::MatrixXd Rate = asNodeMatrix((*shape_rate)[i].head(3 * nodes), nodes) * Q;
            const Eigen::Matrix3d Gr = Rate.transpose() * MP, Gv = Phi.transpose() * MV;
            b.F(i, 0) = (-Gr(1, 2) + Gr(2, 1)) - (-Gv(1, 2) + Gv(2, 1));
            b.F(i, 1) = (Gr(0, 2) - Gr(2, 0)) - (Gv(0, 2) - Gv(2, 0));
        }
    }
    return b;
}

double rotorTiltInertia(const BladeBodyInertia& blade, int blades) { return 0.5 * blades * (blade.J(0, 0) + blade.J(1, 1)); }

void gimbalAxisFromFrequency(GimbalBody& body, int axis, double frequency_hz, double damping_ratio, double rotor_inertia) {
    const double I = body.inertia[axis] + rotor_inertia, w = 2.0 * M_PI * frequency_hz;
    body.stiffness[axis] = w * w * I;
    body.damping[axis] = 2.0 * damping_ratio * std::sqrt(body.stiffness[axis] * I);
}

Eigen::MatrixXd bladeAeroDerivatives(const StructuralSystem& system, const RotatingFrame& frame, const BladeAirloads& airloads,
                                     const InducedInflow& inflow, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                                     const ModalResult& basis, double psi, double h, bool tilt, const std::vector<Eigen::VectorXd>* shape_rate) {
    const int m = static_cast<int>(basis.shape.size());
    const Index nd = system.dofs().node_dofs;
    const auto nodes = static_cast<Eigen::Index>(system.mesh().nodeCount());
    const Eigen::Matrix3d Q = rotatingHubAxes(frame);
    const FlightCondition& flight = airloads.flight();
    const double norm = flight.density * M_PI * std::pow(flight.radius, 2) * std::pow(flight.omega * flight.radius, 2);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(m + 5, 2 * m + 6);
    Eigen::VectorXd f(u0.size());
    std::vector<StationLoad> stations;
    // Outputs at a state: Q (m), pivot moments (2), rotor loads (3).
    auto outputs = [&](const BladeAirloads& air, const Eigen::VectorXd& u, const Eigen::VectorXd& v, const InducedInflow& in) {
        f.setZero();
        stations.clear();
        air.nodalForces(psi, u, v, in, f, &stations);
        Eigen::VectorXd out(m + 5);
        for (int i = 0; i < m; ++i) out[i] = basis.shape[i].head(nd).dot(f.head(nd));
        const Eigen::MatrixXd P = pivotPositions(system, frame, u, h);
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (Eigen::Index a = 0; a < nodes; ++a) moment += Eigen::Vector3d(P.row(a).transpose()).cross(Eigen::Vector3d(f.segment<3>(3 * a)));
        out.segment<2>(m) = (Q.transpose() * moment).head<2>();  // rotating hub axes
        const BladeAeroResultant r = air.resultant(psi, stations);
        out[m + 2] = r.thrust / norm;
        out[m + 3] = r.hub_moment.x() / (norm * flight.radius);
        out[m + 4] = -r.hub_moment.y() / (norm * flight.radius);
        return out;
    };
    const double scale = 1e-4 * flight.radius;  // peak displacement step
    for (int j = 0; j < m; ++j) {
        const Eigen::VectorXd& phi = basis.shape[j];
        const double eps = scale / std::max(phi.head(nd).cwiseAbs().maxCoeff(), 1e-300), eps_v = eps * frame.omega;
        const Eigen::VectorXd dv = shape_rate ? Eigen::VectorXd(eps * (*shape_rate)[j]) : Eigen::VectorXd::Zero(v0.size());
        Y.col(j) = (outputs(airloads, u0 + eps * phi, v0 + dv, inflow) - outputs(airloads, u0 - eps * phi, v0 - dv, inflow)) / (2 * eps);
        Y.col(m + j) = (outputs(airloads, u0, v0 + eps_v * phi, inflow) - outputs(airloads, u0, v0 - eps_v * phi, inflow)) / (2 * eps_v);
    }
    // Hub angular velocity w (blade x, y): the rigid velocity field w x rho0 on every node.
    const Eigen::MatrixXd P0 = pivotPositions(system, frame, u0, h);
    const double reach = std::max(P0.rowwise().norm().maxCoeff(), 1e-9);
    for (int k = 0; k < 2; ++k) {
        Eigen::VectorXd field = Eigen::VectorXd::Zero(u0.size());
        for (Eigen::Index a = 0; a < nodes; ++a) field.segment<3>(3 * a) = Eigen::Vector3d(Q.col(k)).cross(Eigen::Vector3d(P0.row(a).transpose()));
        const double eps_w = scale * frame.omega / reach;
        Y.col(2 * m + k) = (outputs(airloads, u0, v0 + eps_w * field, inflow) - outputs(airloads, u0, v0 - eps_w * field, inflow)) / (2 * eps_w);
    }
    // Inflow states.
    for (int k = 0; k < 3; ++k) {
        const double eps_l = 1e-5;
        InducedInflow plus = inflow, minus = inflow;
        plus.state[k] += eps_l;
        minus.state[k] -= eps_l;
        Y.col(2 * m + 2 + k) = (outputs(airloads, u0, v0, plus) - outputs(airloads, u0, v0, minus)) / (2 * eps_l);
    }
    // Body pitch alpha_y (about the advancing-side axis, shaft top downstream): the freestream reaches the
    // tilted disk at shaft angle alpha_s - alpha_y.
    if (tilt) {
        const double eps_t = 1e-5;
        BladeAirloads plus = airloads, minus = airloads;
        FlightCondition fp = flight, fm = flight;
        fp.shaft_tilt -= eps_t;
        fm.shaft_tilt += eps_t;
        plus.setFlight(fp);
        minus.setFlight(fm);
        Y.col(2 * m + 5) = (outputs(plus, u0, v0, inflow) - outputs(minus, u0, v0, inflow)) / (2 * eps_t);
    }
    return Y;
}

RotorSystem::RotorSystem(RotorSystemInput in) : input_(std::move(in)) {
    const RotorSystemInput& i = input_;
    if (i.blades < 1) throw InputError("rotor system: at least one blade");
    if (!(i.omega > 0.0)) throw InputError("rotor system: the rotor speed must be positive");
    if (!i.own_blades.empty() && static_cast<int>(i.own_blades.size()) != i.blades)
        throw InputError("rotor system: blades with their own model need one linearization per blade");
    const std::vector<BladeLinearization> models = i.own_blades.empty() ? std::vector<BladeLinearization>{referenceBlade(i)} : i.own_blades;
    const BladeLinearization& first = models.front();
    m_ = static_cast<int>(first.stiffness.rows());
    body_ = i.body.enabled ? 2 : 0;
    inflow_ = i.dynamic_inflow ? 3 : 0;
    second_order_ = i.blades * m_ + body_;
    has_aero_ = !first.aero.empty();
    has_structure_ = !first.structure.empty();
    for (const BladeLinearization& b : models) {
        if (m_ < 1 || b.stiffness.rows() != m_ || b.stiffness.cols() != m_ || b.damping.rows() != m_ || b.damping.cols() != m_)
            throw InputError("rotor system: the blade's modal matrices must be square and of one size");
        if (b.aero.empty() == has_aero_ || b.structure.empty() == has_structure_ ||
            (has_aero_ && b.aero.size() != first.aero.size()))
            throw InputError("rotor system: every blade needs the same aerodynamic and structural samples");
        if (has_aero_ && (b.aero.front().rows() != m_ + 5 || b.aero.front().cols() != 2 * m_ + 6))
            throw InputError("rotor system: the aerodynamic samples must be (m + 5) x (2 m + 6)");
        if (body_ && (b.inertia.A.rows() != m_ || b.inertia.B.rows() != m_))
            throw InputError("rotor system: the blade-body inertia must have one row per mode");
        terms_.push_back({b.stiffness, b.damping, b.inertia, makeAeroInterpolant(b.aero, period()),
                          makeStructureInterpolant(b, m_, body_ > 0, period())});
    }
    for (int b = 0; b < i.blades; ++b) blade_terms_.push_back(i.own_blades.empty() ? 0 : b);
    dissimilar_ = !i.own_blades.empty();
    for (const auto* changes : {&i.stiffness_change, &i.damping_change}) {
        if (changes->empty()) continue;
        if (static_cast<int>(changes->size()) != i.blades)
            throw InputError("rotor system: the dissimilar-blade changes need one matrix per blade");
        for (const Eigen::MatrixXd& c : *changes) {
            if (c.rows() != m_ || c.cols() != m_) throw InputError("rotor system: a blade's change must be m x m");
            dissimilar_ = dissimilar_ || c.cwiseAbs().maxCoeff() > 0.0;
        }
    }
    if (i.dynamic_inflow && !has_aero_) throw InputError("rotor system: dynamic inflow needs the aerodynamic derivatives");
    if (body_) {
        for (int k = 0; k < 2; ++k) {
            const double I = tiltInertia(k);
            if (!(I > 0.0)) throw InputError("rotor system: the body and rotor inertia about each gimbal axis must be positive");
            // abar^2 = I alpha^2 / N: the body's kinetic energy per blade, comparable with one blade's modal
            // coordinates in the Floquet identification (blade 0's rows).
            scale_[k] = std::sqrt(I / i.blades);
        }
    }
}

double RotorSystem::tiltInertia(int axis) const {
    double rotor = 0.0;
    for (int b = 0; b < input_.blades; ++b) rotor += rotorTiltInertia(terms_[blade_terms_[b]].inertia, 1);
    return input_.body.inertia[axis] + rotor;
}

void RotorSystem::evaluate(double t, Eigen::MatrixXd& Aout) const {
    const RotorSystemInput& in = input_;
    const int N = in.blades, m = m_, n2 = second_order_, nb = N * m;
    const double Omega = in.omega;
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n2, n2), D = Eigen::MatrixXd::Zero(n2, n2), K = Eigen::MatrixXd::Zero(n2, n2);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n2, inflow_);   // coefficient of lambda on the left-hand side
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(inflow_, 2 * n2 + inflow_);  // lambda' rows
    if (body_) M.block(nb, nb, 2, 2).setZero();  // the body inertia is added below
    Eigen::MatrixXd Y, S, Sd;
    double polar = 0.0;  // sum over the blades of J_zz: Omega polar alpha_x' alpha_y (see below)
    const Eigen::Matrix3d Minv = in.inflow_mass.inverse();
    const bool tilt = has_aero_ && body_;
    for (int b = 0; b < N; ++b) {
        const double psi = Omega * t + 2.0 * M_PI * b / N;
        const int r = b * m;
        const BladeTerms& blade = terms_[blade_terms_[b]];
        if (has_structure_) {
            // The blade about its own azimuth's periodic state (moving basis): [M C K A B F; J] and its rate.
            blade.structure.evaluate((psi - in.first_azimuth) / Omega, S);
            if (body_) blade.structure.derivative((psi - in.first_azimuth) / Omega, Sd);
            M.block(r, r, m, m) = S.block(0, 0, m, m);
            D.block(r, r, m, m) += S.block(0, m, m, m);
            K.block(r, r, m, m) += S.block(0, 2 * m, m, m);
        } else {
            D.block(r, r, m, m) += blade.damping;
            K.block(r, r, m, m) += blade.stiffness;
        }
        if (!in.damping_change.empty()) D.block(r, r, m, m) += in.damping_change[b];
        if (!in.stiffness_change.empty()) K.block(r, r, m, m) += in.stiffness_change[b];
        const Eigen::Matrix2d R = bladeFromFixed(psi), dR = Omega * bladeFromFixedDerivative(psi);
        if (has_aero_) {
            blade.aero.evaluate((psi - in.first_azimuth) / Omega, Y);
            // Q = Yq q + Yqd q' + Yw w + Yl lambda + Yt alpha_y: to the left-hand side with a minus.
            K.block(r, r, m, m) -= Y.block(0, 0, m, m);
            D.block(r, r, m, m) -= Y.block(0, m, m, m);
            if (inflow_) F.block(r, 0, m, 3) -= Y.block(0, 2 * m + 2, m, 3);
            if (body_) {
                D.block(r, nb, m, 2) -= Y.block(0, 2 * m, m, 2) * R;
                if (tilt) K.block(r, nb + 1, m, 1) -= Y.block(0, 2 * m + 5, m, 1);
                // Body: generalized force R^T P.
                const Eigen::MatrixXd RT = R.transpose();
                K.block(nb, r, 2, m) -= RT * Y.block(m, 0, 2, m);
                D.block(nb, r, 2, m) -= RT * Y.block(m, m, 2, m);
                D.block(nb, nb, 2, 2) -= RT * Y.block(m, 2 * m, 2, 2) * R;
                if (tilt) K.block(nb, nb + 1, 2, 1) -= RT * Y.block(m, 2 * m + 5, 2, 1);
                if (inflow_) F.block(nb, 0, 2, 3) -= RT * Y.block(m, 2 * m + 2, 2, 3);
            }
            if (inflow_) {
                // lambda' = Omega (A_pp lambda + M^-1 sum_b L_b).
                const Eigen::MatrixXd G = Omega * Minv * Y.block(m + 2, 0, 3, 2 * m + 6);
                E.block(0, r, 3, m) += G.leftCols(m);
                E.block(0, n2 + r, 3, m) += G.middleCols(m, m);
                E.block(0, 2 * n2, 3, 3) += G.middleCols(2 * m + 2, 3);
                if (body_) {
                    E.block(0, n2 + nb, 3, 2) += G.middleCols(2 * m, 2) * R;
                    if (tilt) E.block(0, nb + 1, 3, 1) += G.col(2 * m + 5);
                }
            }
        }
        if (body_ && !has_structure_) {
            const BladeBodyInertia& I = blade.inertia;
            const Eigen::MatrixXd AR = I.A * R, BR = I.B * R;
            M.block(r, nb, m, 2) += AR;
            M.block(nb, r, 2, m) += AR.transpose();
            D.block(r, nb, m, 2) += I.A * dR + Omega * BR;
            D.block(nb, r, 2, m) += (I.A * dR).transpose() - Omega * BR.transpose();
            K.block(nb, r, 2, m) += -Omega * (I.B * dR).transpose();
            const Eigen::Matrix2d J = I.J.topLeftCorner<2, 2>();
            M.block(nb, nb, 2, 2) += R.transpose() * J * R;
            D.block(nb, nb, 2, 2) += dR.transpose() * J * R + R.transpose() * J * dR;
            polar += I.J(2, 2);
        } else if (body_) {
            // Time-varying A, B, J and the moving-state coupling F (T_qa = q'^T A w + q^T F w - Omega q^T B w + 1/2 w^T J w,
            // w = R alpha'): Lagrange's equations with the rates A', B', F', J' of the interpolated samples.
            const Eigen::MatrixXd A = S.block(0, 3 * m, m, 2), B = S.block(0, 3 * m + 2, m, 2), Fq = S.block(0, 3 * m + 4, m, 2);
            const Eigen::MatrixXd Ad = Sd.block(0, 3 * m, m, 2), Bd = Sd.block(0, 3 * m + 2, m, 2), Fd = Sd.block(0, 3 * m + 4, m, 2);
            const Eigen::Matrix2d J = S.block(m, 0, 2, 2), Jd = Sd.block(m, 0, 2, 2);
            const Eigen::MatrixXd RT = R.transpose(), dRT = dR.transpose();
            M.block(r, nb, m, 2) += A * R;
            M.block(nb, r, 2, m) += RT * A.transpose();
            D.block(r, nb, m, 2) += A * dR + (Ad - Fq + Omega * B) * R;
            D.block(nb, r, 2, m) += dRT * A.transpose() + RT * (Ad + Fq - Omega * B).transpose();
            K.block(nb, r, 2, m) += dRT * (Fq - Omega * B).transpose() + RT * (Fd - Omega * Bd).transpose();
            M.block(nb, nb, 2, 2) += RT * J * R;
            D.block(nb, nb, 2, 2) += dRT * J * R + RT * J * dR + RT * Jd * R;
            polar += S(m + 2, 2);
        }
    }
    if (body_) {
        const GimbalBody& g = in.body;
        // Omega J_zz (summed over the blades): roll equation + H alpha_y', pitch - H alpha_x'
        M.block(nb, nb, 2, 2) += g.inertia.asDiagonal();
        K.block(nb, nb, 2, 2) += g.stiffness.asDiagonal();
        D.block(nb, nb, 2, 2) += g.damping.asDiagonal();
        D(nb, nb + 1) += Omega * polar;
        D(nb + 1, nb) -= Omega * polar;
        // Scaled body coordinates alpha = abar / s: T X T for the matrices, rows of F, columns of E.
        for (int k = 0; k < 2; ++k) {
            const double w = 1.0 / scale_[k];
            M.row(nb + k) *= w;
            M.col(nb + k) *= w;
            D.row(nb + k) *= w;
            D.col(nb + k) *= w;
            K.row(nb + k) *= w;
            K.col(nb + k) *= w;
            if (inflow_) {
                F.row(nb + k) *= w;
                E.col(nb + k) *= w;
                E.col(n2 + nb + k) *= w;
            }
        }
    }
    if (inflow_) E.block(0, 2 * n2, 3, 3) += Omega * in.inflow_matrix;
    const Eigen::LDLT<Eigen::MatrixXd> Ml(M);
    Aout.setZero(states(), states());
    Aout.block(0, n2, n2, n2).setIdentity();
    Aout.block(n2, 0, n2, n2) = -Ml.solve(K);
    Aout.block(n2, n2, n2, n2) = -Ml.solve(D);
    if (inflow_) {
        Aout.block(n2, 2 * n2, n2, 3) = -Ml.solve(F);
        Aout.bottomRows(3) = E;
    }
}

std::vector<int> RotorSystem::bladeShift() const {
    const int N = input_.blades, m = m_, n2 = second_order_;
    std::vector<int> shift(states());
    for (int i = 0; i < states(); ++i) shift[i] = i;
    for (int half = 0; half < 2; ++half)
        for (int b = 0; b < N; ++b)
            for (int i = 0; i < m; ++i) shift[half * n2 + b * m + i] = half * n2 + ((b + 1) % N) * m + i;
    return shift;
}

Eigen::MatrixXd RotorSystem::multibladeTransform(double psi) const {
    const int N = input_.blades, m = m_, n2 = second_order_;
    Eigen::MatrixXd T = Eigen::MatrixXd::Identity(states(), states());
    const Eigen::MatrixXd Li = inverseMultibladeMatrix(N, psi);
    for (int half = 0; half < 2; ++half) {
        Eigen::Block<Eigen::MatrixXd> blk = T.block(half * n2, half * n2, N * m, N * m);
        blk.setZero();
        // blade b rows b*m.., coordinate c columns c*m..
        for (int b = 0; b < N; ++b)
            for (int c = 0; c < N; ++c) blk.block(b * m, c * m, m, m) = Li(b, c) * Eigen::MatrixXd::Identity(m, m);
    }
    return T;
}

Eigen::MatrixXd RotorSystem::multibladeTransformDerivative(double psi) const {
    const int N = input_.blades, m = m_, n2 = second_order_;
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(states(), states());
    const Eigen::MatrixXd Ld = inverseMultibladeDerivative(N, psi);
    for (int half = 0; half < 2; ++half)
        for (int b = 0; b < N; ++b)
            for (int c = 0; c < N; ++c) T.block(half * n2 + b * m, half * n2 + c * m, m, m) = Ld(b, c) * Eigen::MatrixXd::Identity(m, m);
    return T;
}

namespace {

// Classifies an eigenvector from its multiblade displacement coordinates Qcoord (N x m, coordinate-major
// rows), the scaled body part and the inflow share. `forward` / `backward`: whirl energies of cyclic 1.
struct Shares {
    double blade = 0.0, body = 0.0;
    int coordinate = 0, basis = 0, body_axis = 0;
    double forward = 0.0, backward = 0.0;
};
Shares shares(const Eigen::MatrixXcd& Q, const Eigen::Vector2cd& body, int N) {
    Shares s;
    const std::vector<int> harmonic = multibladeHarmonics(N);
    double best = -1.0;
    for (int c = 0; c < N; ++c) {
        // Energy weight of a coordinate: N for collective/differential, N/2 for each cyclic component.
        const double w = (harmonic[c] == 0 || 2 * harmonic[c] == N) ? N : 0.5 * N;
        for (int i = 0; i < Q.cols(); ++i) {
            const double e = w * std::norm(Q(c, i));
            s.blade += e;
            if (e > best) {
                best = e;
                s.coordinate = c;
                s.basis = i;
            }
        }
    }
    s.body = N * body.squaredNorm();  // abar_k^2 = I_k alpha_k^2 / N
    s.body_axis = std::norm(body[1]) > std::norm(body[0]) ? 1 : 0;
    // Whirl of the dominant cyclic harmonic: forward ~ |Qc + i Qs|^2, backward ~ |Qc - i Qs|^2.
    const int n = harmonic[s.coordinate];
    if (n > 0 && 2 * n != N) {
        const int cc = 2 * n - 1, cs = 2 * n;
        const std::complex<double> I(0.0, 1.0);
        for (int i = 0; i < Q.cols(); ++i) {
            s.forward += std::norm(Q(cc, i) + I * Q(cs, i));
            s.backward += std::norm(Q(cc, i) - I * Q(cs, i));
        }
    }
    return s;
}

std::string coordinateName(int c, int N, const Shares& s, bool regressing) {
    const std::vector<int> harmonic = multibladeHarmonics(N);
    const int n = harmonic[c];
    if (n == 0) return "collective";
    if (2 * n == N) return "differential";
    const std::string sense = regressing ? "regressing" : "progressing";
    return n == 1 ? sense : "cyclic" + std::to_string(n) + "_" + sense;
}

void sortModes(std::vector<RotorSystemMode>& modes) {
    std::sort(modes.begin(), modes.end(), [](const RotorSystemMode& a, const RotorSystemMode& b) { return a.fixed_hz < b.fixed_hz; });
}

}  // namespace

RotorSystemResult multibladeEigenModes(const RotorSystem& sys, const std::vector<std::string>& labels) {
    const auto t0 = std::chrono::steady_clock::now();
    const int N = sys.blades(), m = sys.modes(), n = sys.states();
    if (N < 3) throw AnalysisError("multiblade eigen-analysis: constant coefficients need N >= 3 blades (use Floquet)");
    if (!sys.identicalBlades())
        throw AnalysisError("multiblade eigen-analysis: dissimilar blades have periodic multiblade coefficients (use Floquet)");
    const double Omega = 2.0 * M_PI / sys.period();
    Eigen::MatrixXd AR(n, n);
    sys.evaluate(0.0, AR);
    const Eigen::MatrixXd T = sys.multibladeTransform(0.0), Td = Omega * sys.multibladeTransformDerivative(0.0);
    const Eigen::MatrixXd AF = T.partialPivLu().solve(AR * T - Td);
    Eigen::EigenSolver<Eigen::MatrixXd> es(AF);
    RotorSystemResult result;
    result.method = "multiblade_eigen";
    result.states = n;
    const int nb = N * m;
    for (int k = 0; k < n; ++k) {
        const std::complex<double> s = es.eigenvalues()[k];
        if (s.imag() < -1e-9 * std::abs(s)) continue;  // one of each conjugate pair
        const Eigen::VectorXcd v = es.eigenvectors().col(k).normalized();
        Eigen::MatrixXcd Q(N, m);
        for (int c = 0; c < N; ++c) Q.row(c) = v.segment(c * m, m).transpose();
        Eigen::Vector2cd body = Eigen::Vector2cd::Zero();
        if (sys.hasBody()) body = v.segment(nb, 2);
        RotorSystemMode mode;
        mode.decay_rate = s.real();
        mode.fixed_hz = s.imag() / (2.0 * M_PI);
        mode.fixed_damping_ratio = dampingRatio(s.real(), s.imag());
        if (sys.hasInflow()) mode.inflow_fraction = v.tail(3).norm();
        const Shares sh = shares(Q, body, N);
        mode.body_fraction = sh.body / std::max(sh.body + sh.blade, 1e-300);
        const bool real_root = std::abs(s.imag()) < 1e-6 * std::abs(s);
        if (sys.hasInflow() && (mode.inflow_fraction > 0.5 || (real_root && mode.inflow_fraction > 0.1)) ) {
            mode.kind = "inflow";
            mode.label = "inflow";
            mode.rotating_hz = mode.fixed_hz;
            mode.rotating_damping_ratio = mode.fixed_damping_ratio;
        } else if (mode.body_fraction > 0.5) {
            mode.kind = "body";
            mode.label = sh.body_axis == 0 ? "body_roll" : "body_pitch";
            mode.rotating_hz = mode.fixed_hz;
            mode.rotating_damping_ratio = mode.fixed_damping_ratio;
        } else {
            mode.kind = "blade";
            mode.basis_mode = sh.basis;
            mode.label = sh.basis < static_cast<int>(labels.size()) ? labels[sh.basis] : "other";
            const int harmonic = multibladeHarmonics(N)[sh.coordinate];
            const double w = s.imag();
            double nu = w;
            bool regressing = false;
            if (harmonic > 0 && 2 * harmonic != N) {
                if (sh.forward >= sh.backward) {
                    nu = std::abs(w - harmonic * Omega);
                    regressing = w < harmonic * Omega;
                } else {
                    nu = w + harmonic * Omega;
                    regressing = true;
                }
            }
            mode.coordinate = coordinateName(sh.coordinate, N, sh, regressing);
            mode.rotating_hz = nu / (2.0 * M_PI);
            mode.rotating_damping_ratio = dampingRatio(s.real(), nu);
        }
        result.modes.push_back(mode);
    }
    sortModes(result.modes);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

RotorSystemResult floquetRotorModes(const RotorSystem& sys, const std::vector<std::string>& labels, const FloquetOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    const int N = sys.blades(), m = sys.modes(), n = sys.states(), nb = N * m;
    const double Omega = 2.0 * M_PI / sys.period();
    FloquetOptions o = options;
    // Blade 0's displacements and the (scaled) body angles: the dominant harmonic follows the energy.
    o.identification_rows.clear();
    for (int i = 0; i < m; ++i) o.identification_rows.push_back(i);
    if (sys.hasBody()) {
        o.identification_rows.push_back(nb);
        o.identification_rows.push_back(nb + 1);
    }
    const PeriodicSystemFn A = [&](double t, Eigen::MatrixXd& At) { sys.evaluate(t, At); };
    FloquetResult fl;
    if (sys.identicalBlades()) {
        fl = floquetAnalysisCyclic(A, n, sys.period(), N, sys.bladeShift(), o);
    } else {
        // A mode of dissimilar blades may live on any blade: every blade's rows (each in its own rotating frame), and the
        // body rows (one blade's energy: abar) weighted N to stand for the whole body against all N blades.
        for (int i = m; i < nb; ++i) o.identification_rows.push_back(i);
        o.identification_weights.assign(o.identification_rows.size(), 1.0);
        if (sys.hasBody()) o.identification_weights[m] = o.identification_weights[m + 1] = N;
        fl = floquetAnalysis(A, n, sys.period(), o);
    }
    RotorSystemResult result;
    result.method = "floquet";
    result.states = n;
    result.rk4_steps = fl.steps;
    result.step_change = fl.step_change;
    result.integrated_revolutions = sys.identicalBlades() ? 1.0 / N : 1.0;
    // Liouville: det Phi(T) = exp(int_0^T tr A dt).
    {
        double trace_integral = 0.0;
        const int samples = 64;
        Eigen::MatrixXd A(n, n);
        for (int j = 0; j < samples; ++j) {
            sys.evaluate(sys.period() * j / samples, A);
            trace_integral += A.trace() * sys.period() / samples;
        }
        const Eigen::PartialPivLU<Eigen::MatrixXd> lu(fl.monodromy);
        double log_det = 0.0;
        for (int i = 0; i < n; ++i) log_det += std::log(std::abs(lu.matrixLU()(i, i)));
        result.max_multiplier_product_error = std::abs(log_det - trace_integral);
    }
    const Eigen::MatrixXd L = multibladeMatrix(N, 0.0);
    for (const FloquetExponent& e : fl.exponents) {
        const Eigen::VectorXcd& v = e.eigenvector;
        Eigen::MatrixXcd q(N, m);  // blade rows
        for (int b = 0; b < N; ++b) q.row(b) = v.segment(b * m, m).transpose();
        const Eigen::MatrixXcd Q = L.cast<std::complex<double>>() * q;
        Eigen::Vector2cd body = Eigen::Vector2cd::Zero();
        if (sys.hasBody()) body = v.segment(nb, 2);
        const Shares sh = shares(Q, body, N);
        RotorSystemMode mode;
        mode.decay_rate = e.decay_rate;
        mode.harmonic = e.harmonic;
        mode.body_fraction = sh.body / std::max(sh.body + sh.blade, 1e-300);
        if (sys.hasInflow()) mode.inflow_fraction = v.tail(3).norm() / std::max(v.norm(), 1e-300);
        if (!sys.identicalBlades()) {
            const Eigen::VectorXd energy = q.rowwise().squaredNorm();
            Eigen::Index top = 0;
            energy.maxCoeff(&top);
            mode.blade = static_cast<int>(top);
            mode.blade_share = energy[top] / std::max(energy.sum(), 1e-300);
        }
        double w = e.frequency;  // rotating for blade-dominated modes, fixed for body-dominated ones
        const bool real_root = w < 1e-6 * std::hypot(e.decay_rate, w);
        if (sys.hasInflow() && (mode.inflow_fraction > 0.5 || (real_root && mode.inflow_fraction > 0.1))) {
            mode.kind = "inflow";
            mode.label = "inflow";
            w = std::abs(e.principal_frequency);  // fixed-frame states the identification rows do not see
        } else if (mode.body_fraction > 0.5) {
            mode.kind = "body";
            mode.label = sh.body_axis == 0 ? "body_roll" : "body_pitch";
        } else {
            mode.kind = "blade";
            mode.basis_mode = sh.basis;
            mode.label = sh.basis < static_cast<int>(labels.size()) ? labels[sh.basis] : "other";
        }
        if (mode.kind == "blade") {
            const int harmonic = multibladeHarmonics(N)[sh.coordinate];
            double fixed = w;
            bool regressing = false;
            if (harmonic > 0 && 2 * harmonic != N) {
                // The member with blade rows at +nu: forward whirl = progressing (nu + n Omega), backward = regressing.
                regressing = sh.backward > sh.forward;
                fixed = regressing ? std::abs(w - harmonic * Omega) : w + harmonic * Omega;
            }
            mode.coordinate = coordinateName(sh.coordinate, N, sh, regressing);
            if (mode.blade >= 0 && mode.blade_share > 0.9) {
                // Dissimilar blades: a mode on one blade is every multiblade coordinate at once and has no single fixed-frame
                // frequency (the hub sees nu +- n Omega); it is reported in the rotating frame, where it lives.
                mode.coordinate = "blade";
                fixed = w;
            }
            mode.rotating_hz = w / (2.0 * M_PI);
            mode.rotating_damping_ratio = dampingRatio(e.decay_rate, w);
            mode.fixed_hz = fixed / (2.0 * M_PI);
            mode.fixed_damping_ratio = dampingRatio(e.decay_rate, fixed);
        } else {
            mode.fixed_hz = w / (2.0 * M_PI);
            mode.fixed_damping_ratio = dampingRatio(e.decay_rate, w);
            mode.rotating_hz = mode.fixed_hz;
            mode.rotating_damping_ratio = mode.fixed_damping_ratio;
        }
        result.modes.push_back(mode);
    }
    sortModes(result.modes);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace rotor3d
