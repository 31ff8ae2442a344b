// Per-azimuth structural linearization in a transported (floating-frame) modal basis (periodic_structure.hpp).
#include "rotor3d/solver/periodic_structure.hpp"

#include <cmath>

#include "rotor3d/core/error.hpp"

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
    const int m = static_cast<int>(basis.shape.size());
    const DofMap& dofs = system.dofs();
    const Eigen::SparseMatrix<double> nodal_mass = system.nodalMassMatrix();
    SymmetricMatrix K(system.pattern()), M(system.pattern()), C_joint(system.pattern());
    system.assembleJointDamping(C_joint);
    Eigen::VectorXd residual;
    // Projections about one state: Phi^T M Phi, Phi^T K Phi, and (with the rates) the full moving-basis matrices.
    struct Projected {
        Eigen::MatrixXd mass, damping, stiffness;
    };
    auto project = [&](const Eigen::VectorXd& u, const std::vector<Eigen::VectorXd>& phi, const std::vector<Eigen::VectorXd>& phi_full,
                       const std::vector<Eigen::VectorXd>* rate, const std::vector<Eigen::VectorXd>* rate_full,
                       const std::vector<Eigen::VectorXd>* accel) {
        system.assemble(u, false, frame, Eigen::VectorXd(), &K, residual);
        system.assembleMass(u, M);
        Projected p{Eigen::MatrixXd::Zero(m, m), Eigen::MatrixXd::Zero(m, m), Eigen::MatrixXd::Zero(m, m)};
        for (int j = 0; j < m; ++j) {
            const Eigen::VectorXd Kx = K * phi[j], Mx = M * phi[j];
            const Eigen::VectorXd Cx = gyroscopic(system, nodal_mass, frame, phi_full[j], u) + C_joint * phi[j];
            Eigen::VectorXd Md, Cd, Mdd;
            if (rate) {
                Md = M * (*rate)[j];
                Cd = gyroscopic(system, nodal_mass, frame, (*rate_full)[j], u) + C_joint * (*rate)[j];
                Mdd = M * (*accel)[j];
            }
            for (int i = 0; i < m; ++i) {
                p.mass(i, j) = phi[i].dot(Mx);
                p.stiffness(i, j) = phi[i].dot(Kx);
                p.damping(i, j) = phi[i].dot(Cx);
                if (rate) {
                    p.damping(i, j) += 2.0 * phi[i].dot(Md);
                    p.stiffness(i, j) += phi[i].dot(Cd) + phi[i].dot(Mdd);
                }
            }
        }
        return p;
    };
    const Projected ref = project(reference, basis.reduced_shape, basis.shape, nullptr, nullptr, nullptr);
    Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) Lambda(i, i) = std::pow(2.0 * M_PI * basis.frequency_hz[i], 2);

    // Time step of the rate differences: 1e-3 rad of rotor azimuth.
    const double s = 1e-3 / std::max(frame.omega, 1e-12);
    std::vector<StructuralSample> samples(states.size());
    for (std::size_t k = 0; k < states.size(); ++k) {
        const AzimuthState& st = states[k];
        if (st.u.size() != dofs.fullSize()) throw AnalysisError("periodic structure: a state does not match the model");
        const Eigen::VectorXd v = st.v.size() ? st.v : Eigen::VectorXd::Zero(st.u.size());
        const Eigen::VectorXd a = st.a.size() ? st.a : Eigen::VectorXd::Zero(st.u.size());
        StructuralSample& out = samples[k];
        out.basis = transportBasis(system, basis, reference, st.u);
        const ModalResult plus = transportBasis(system, basis, reference, st.u + s * v + 0.5 * s * s * a);
        const ModalResult minus = transportBasis(system, basis, reference, st.u - s * v + 0.5 * s * s * a);
        std::vector<Eigen::VectorXd> rate(m), accel(m);
        out.shape_rate.resize(m);
        for (int j = 0; j < m; ++j) {
            rate[j] = (plus.reduced_shape[j] - minus.reduced_shape[j]) / (2.0 * s);
            accel[j] = (plus.reduced_shape[j] - 2.0 * out.basis.reduced_shape[j] + minus.reduced_shape[j]) / (s * s);
            out.shape_rate[j] = (plus.shape[j] - minus.shape[j]) / (2.0 * s);
        }
        const Projected p = project(st.u, out.basis.reduced_shape, out.basis.shape, &rate, &out.shape_rate, &accel);
        out.mass = Eigen::MatrixXd::Identity(m, m) + (p.mass - ref.mass);
        out.stiffness = Lambda + (p.stiffness - ref.stiffness);
        out.damping = p.damping;
    }
    return samples;
}

}  // namespace rotor3d
