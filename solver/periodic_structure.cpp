// Per-azimuth structural linearization in a transported (floating-frame) modal basis (periodic_structure.hpp).
#include "rotor3d/solver/periodic_structure.hpp"

#include <cmath>

#include "rotor3d/core/error.hpp"
#include "rotor3d/solver/cholmod_solver.hpp"

namespace rotor3d {
namespace {

// The joint frame of a state: translation, rotation of the root face and its angle derivatives.
struct JointFrame {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    JointRotation rotation;
};

JointFrame jointFrame(const StructuralSystem& system, const Eigen::VectorXd& state) {
    const DofMap& dofs = system.dofs();
    JointFrame f;
    f.t = state.segment<3>(dofs.jointDof(kJointTx));
    f.rotation = jointRotation(system.joint()->sequence, system.rootFaceAngles(state.segment<3>(dofs.jointDof(kJointFlap))));
    if (system.pitchDrivesLink()) f.rotation.dR[2].setZero();  // the pitch coordinate moves the link, not the root face
    return f;
}

// Rigid part of a nodal increment: dt + sum_k dR_k R^T y dtheta_k.
Eigen::Vector3d rigidIncrement(const JointFrame& f, const Eigen::Vector3d& y, const Eigen::Vector3d& dt, const Eigen::Vector3d& dtheta) {
    const Eigen::Vector3d xi = f.rotation.R.transpose() * y;
    Eigen::Vector3d d = dt;
    for (int k = 0; k < 3; ++k) d += dtheta[k] * (f.rotation.dR[k] * xi);
    return d;
}

// Reduced vector of one mode transported from `reference` to `state`.
Eigen::VectorXd transportMode(const StructuralSystem& system, const Eigen::VectorXd& shape_ref, const JointFrame& fr,
                              const Eigen::VectorXd& reference, const JointFrame& fs, const Eigen::VectorXd& state) {
    const DofMap& dofs = system.dofs();
    const Mesh& mesh = system.mesh();
    const Eigen::Vector3d h = system.joint()->hinge;
    const Eigen::Vector3d dt = shape_ref.segment<3>(dofs.jointDof(kJointTx)), dtheta = shape_ref.segment<3>(dofs.jointDof(kJointFlap));
    Eigen::VectorXd full = Eigen::VectorXd::Zero(dofs.fullSize());
    full.segment<6>(dofs.jointDof(0)) = shape_ref.segment<6>(dofs.jointDof(0));
    const Eigen::Matrix3d Q = fs.rotation.R * fr.rotation.R.transpose();  // R_s R_ref^T: the elastic part's rotation
    for (std::size_t n = 0; n < mesh.nodeCount(); ++n) {
        if (dofs.equation[3 * n] == DofMap::kSlave) continue;  // from the joint coordinates below
        const Eigen::Vector3d y_ref = mesh.nodes[n] + reference.segment<3>(3 * n) - h - fr.t;
        const Eigen::Vector3d y = mesh.nodes[n] + state.segment<3>(3 * n) - h - fs.t;
        const Eigen::Vector3d elastic = shape_ref.segment<3>(3 * n) - rigidIncrement(fr, y_ref, dt, dtheta);
        full.segment<3>(3 * n) = rigidIncrement(fs, y, dt, dtheta) + Q * elastic;
    }
    return dofs.gather(full);
}

// y = G x, the Coriolis matrix 2 Omega (M (x) [a]x) about `state` with the nodal mass (as applyGyroscopic,
// without its per-call element mass integration).
Eigen::VectorXd gyroscopic(const StructuralSystem& system, const Eigen::SparseMatrix<double>& nodal_mass, const RotatingFrame& frame,
                           const Eigen::VectorXd& x_full, const Eigen::VectorXd& state) {
    const DofMap& dofs = system.dofs();
    const auto nodes = static_cast<Eigen::Index>(system.mesh().nodeCount());
    const Eigen::Vector3d& a = frame.axis;
    Eigen::Matrix3d S;
    S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    using RowN3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    const Eigen::Map<const RowN3> X(x_full.data(), nodes, 3);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs.fullSize());
    Eigen::Map<RowN3>(f.data(), nodes, 3) = nodal_mass * (X * (2.0 * frame.omega * S).transpose());
    return dofs.gather(system.reduceNodalForces(state, f));
}

}  // namespace

ModalResult transportBasis(const StructuralSystem& system, const ModalResult& basis, const Eigen::VectorXd& reference,
                           const Eigen::VectorXd& state) {
    ModalResult out;
    out.frequency_hz = basis.frequency_hz;
    out.damping_ratio = basis.damping_ratio;
    if (!system.joint()) {
        out.shape = basis.shape;
        out.reduced_shape = basis.reduced_shape;
        return out;
    }
    const JointFrame fr = jointFrame(system, reference), fs = jointFrame(system, state);
    for (const Eigen::VectorXd& shape : basis.shape) {
        out.reduced_shape.push_back(transportMode(system, shape, fr, reference, fs, state));
        out.shape.push_back(system.expand(out.reduced_shape.back(), state));
    }
    return out;
}

std::vector<StructuralSample> periodicStructuralSamples(const StructuralSystem& system, const RotatingFrame& frame,
                                                        const ModalResult& basis, const Eigen::VectorXd& reference,
                                                        const std::vector<AzimuthState>& states) {
    const int m = static_cast<int>(basis.shape.size()), n_states = static_cast<int>(states.size());
    if (n_states < 5) throw AnalysisError("periodic structure: at least 5 azimuth states are needed (the basis rates)");
    if (!(frame.omega > 0.0)) throw AnalysisError("periodic structure: the rotor must turn");
    const DofMap& dofs = system.dofs();
    for (const AzimuthState& st : states)
        if (st.u.size() != dofs.fullSize()) throw AnalysisError("periodic structure: a state does not match the model");
    const Eigen::SparseMatrix<double> nodal_mass = system.nodalMassMatrix();
    SymmetricMatrix K(system.pattern()), M(system.pattern()), C_joint(system.pattern()), shifted(system.pattern());
    system.assembleJointDamping(C_joint);
    Eigen::VectorXd residual;
    std::vector<double> lambda(m);
    for (int i = 0; i < m; ++i) lambda[i] = std::copysign(std::pow(2.0 * M_PI * basis.frequency_hz[i], 2), basis.frequency_hz[i]);

    // The basis at a state: transported, then one inverse-iteration step with the state's tangent,
    // phi <- (lambda_i - sigma) (K_T - sigma M)^-1 M phi (sigma below the basis' eigenvalues). A mode
    // applied at a configuration that bent or twisted elastically since the reference strains the stiff
    // directions (a flap displacement normal to the reference blade axis stretches a blade whose sections
    // have rotated: E A times the slope change squared); the step takes those components out with the
    // factor (lambda_i - sigma) / (lambda_stiff - sigma). At the reference it returns the mode (to the
    // eigensolver's tolerance).
    const double sigma = lambda.empty() ? 0.0 : std::min(lambda.front(), 0.0) - std::max(std::abs(lambda.front()), std::pow(0.1 * frame.omega, 2));
    CholmodSolver solver;
    solver.analyze(system.pattern());
    // A basis about a state with what needs that state's tangent and mass: Phi^T K_T Phi, Phi^T M Phi, M Phi.
    struct StateBasis {
        ModalResult basis;
        Eigen::MatrixXd stiffness, mass;
        std::vector<Eigen::VectorXd> mass_times_shape;
    };
    auto projectOnState = [&](ModalResult b, const Eigen::VectorXd& u, bool adapt) {
        system.assemble(u, false, frame, Eigen::VectorXd(), &K, residual);
        system.assembleMass(u, M);
        if (adapt) {
            for (std::size_t k = 0; k < shifted.values.size(); ++k) shifted.values[k] = K.values[k] - sigma * M.values[k];
            if (!solver.factorize(shifted.values)) {
                solver.useIndefinite(true);
                solver.analyze(system.pattern());
                if (!solver.factorize(shifted.values)) throw AnalysisError("periodic structure: the shifted tangent is singular at a state");
            }
            for (int i = 0; i < m; ++i) {
                b.reduced_shape[i] = (lambda[i] - sigma) * solver.solve(M * b.reduced_shape[i]);
                b.shape[i] = system.expand(b.reduced_shape[i], u);
            }
        }
        StateBasis out{std::move(b), Eigen::MatrixXd::Zero(m, m), Eigen::MatrixXd::Zero(m, m), std::vector<Eigen::VectorXd>(m)};
        const std::vector<Eigen::VectorXd>& phi = out.basis.reduced_shape;
        for (int j = 0; j < m; ++j) {
            const Eigen::VectorXd Kx = K * phi[j];
            out.mass_times_shape[j] = M * phi[j];
            for (int i = 0; i < m; ++i) {
                out.stiffness(i, j) = phi[i].dot(Kx);
                out.mass(i, j) = phi[i].dot(out.mass_times_shape[j]);
            }
        }
        return out;
    };
    // Phi^T C Phi (Coriolis, joint damping) and, with the rates, C_q = Phi^T C Phi + 2 Phi^T M Phi' and the
    // rate part of K_q, Phi^T C Phi' + Phi^T M Phi''.
    auto rateTerms = [&](const StateBasis& sb, const Eigen::VectorXd& u, const std::vector<Eigen::VectorXd>* rate,
                         const std::vector<Eigen::VectorXd>* rate_full, const std::vector<Eigen::VectorXd>* accel, Eigen::MatrixXd& damping,
                         Eigen::MatrixXd& stiffness) {
        damping.setZero(m, m);
        stiffness.setZero(m, m);
        const std::vector<Eigen::VectorXd>& phi = sb.basis.reduced_shape;
        for (int j = 0; j < m; ++j) {
            const Eigen::VectorXd Cx = gyroscopic(system, nodal_mass, frame, sb.basis.shape[j], u) + C_joint * phi[j];
            Eigen::VectorXd Cd;
            if (rate) Cd = gyroscopic(system, nodal_mass, frame, (*rate_full)[j], u) + C_joint * (*rate)[j];
            for (int i = 0; i < m; ++i) {
                damping(i, j) = phi[i].dot(Cx);
                if (rate) {
                    damping(i, j) += 2.0 * sb.mass_times_shape[i].dot((*rate)[j]);
                    stiffness(i, j) = phi[i].dot(Cd) + sb.mass_times_shape[i].dot((*accel)[j]);
                }
            }
        }
    };
    const StateBasis ref = projectOnState(basis, reference, false);
    Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) Lambda(i, i) = lambda[i];

    // Rates of the basis along the response: fourth-order central differences over the (equally spaced,
    // periodic) azimuth samples, the bases of the 5 neighbouring samples kept in a ring.
    const double dt = 2.0 * M_PI / (frame.omega * n_states);
    auto wrap = [&](int j) { return ((j % n_states) + n_states) % n_states; };
    auto basisAt = [&](int k) { return projectOnState(transportBasis(system, basis, reference, states[wrap(k)].u), states[wrap(k)].u, true); };
    std::vector<StateBasis> ring(5);  // sample k (unwrapped, j - 2 .. j + 2) in slot k mod 5
    auto slot = [&](int k) -> StateBasis& { return ring[((k % 5) + 5) % 5]; };
    for (int k = -2; k <= 1; ++k) slot(k) = basisAt(k);
    std::vector<StructuralSample> samples(n_states);
    Eigen::MatrixXd damping, rate_stiffness;
    for (int j = 0; j < n_states; ++j) {
        slot(j + 2) = basisAt(j + 2);
        const StateBasis& sb = slot(j);
        const ModalResult& b0 = sb.basis;
        const ModalResult &bm2 = slot(j - 2).basis, &bm1 = slot(j - 1).basis, &bp1 = slot(j + 1).basis, &bp2 = slot(j + 2).basis;
        StructuralSample& out = samples[j];
        out.basis = b0;
        std::vector<Eigen::VectorXd> rate(m), accel(m);
        out.shape_rate.resize(m);
        for (int i = 0; i < m; ++i) {
            auto d1 = [&](const std::vector<Eigen::VectorXd> ModalResult::*v) {
                return Eigen::VectorXd(((bm2.*v)[i] - 8.0 * (bm1.*v)[i] + 8.0 * (bp1.*v)[i] - (bp2.*v)[i]) / (12.0 * dt));
            };
            rate[i] = d1(&ModalResult::reduced_shape);
            out.shape_rate[i] = d1(&ModalResult::shape);
            accel[i] = (-bm2.reduced_shape[i] + 16.0 * bm1.reduced_shape[i] - 30.0 * b0.reduced_shape[i] + 16.0 * bp1.reduced_shape[i] -
                        bp2.reduced_shape[i]) / (12.0 * dt * dt);
        }
        rateTerms(sb, states[j].u, &rate, &out.shape_rate, &accel, damping, rate_stiffness);
        out.mass = Eigen::MatrixXd::Identity(m, m) + (sb.mass - ref.mass);
        out.stiffness = Lambda + (sb.stiffness - ref.stiffness) + rate_stiffness;
        out.damping = damping;
    }
    return samples;
}

}  // namespace rotor3d
