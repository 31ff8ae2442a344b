// Aeroelastic stability in a modal basis with finite-difference aerodynamic matrices: constant
// coefficients in hover, Floquet analysis of the periodic system in forward flight.
#include "rotor3d/solver/aeroelastic_linearization.hpp"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>

#include "rotor3d/core/error.hpp"
#include "rotor3d/solver/multiblade.hpp"

namespace rotor3d {

ModalMatrices structuralModalMatrices(const StructuralSystem& system, const RotatingFrame& frame, const Eigen::VectorXd& u0,
                                      const ModalResult& basis) {
    const int m = static_cast<int>(basis.shape.size());
    ModalMatrices s{Eigen::MatrixXd::Zero(m, m), Eigen::MatrixXd::Zero(m, m)};
    for (int i = 0; i < m; ++i) {
        const double w = 2.0 * M_PI * basis.frequency_hz[i];
        s.stiffness(i, i) = w * w;
    }
    // Coriolis and joint damping projected on the basis.
    SymmetricMatrix joint_damping(system.pattern());
    system.assembleJointDamping(joint_damping);
    for (int j = 0; j < m; ++j) {
        const Eigen::VectorXd Gx = system.applyGyroscopic(basis.reduced_shape[j], u0, frame);
        const Eigen::VectorXd Cx = joint_damping * basis.reduced_shape[j];
        for (int i = 0; i < m; ++i) s.damping(i, j) += basis.reduced_shape[i].dot(Gx + Cx);
    }
    return s;
}

ModalMatrices aerodynamicModalMatrices(const StructuralSystem& system, const RotatingFrame& frame, const BladeAirloads& airloads,
                                       const InducedInflow& inflow, const Eigen::VectorXd& u0, const Eigen::VectorXd& v0,
                                       const ModalResult& basis, double psi, const std::vector<Eigen::VectorXd>* shape_rate) {
    const int m = static_cast<int>(basis.shape.size());
    const Index nd = system.dofs().node_dofs;
    ModalMatrices a{Eigen::MatrixXd::Zero(m, m), Eigen::MatrixXd::Zero(m, m)};
    // Q_i = phi_i . f(u0 + q phi_j, v0 + qd phi_j), central differences.
    Eigen::VectorXd f(u0.size());
    auto generalized = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
        f.setZero();
        airloads.nodalForces(psi, u, v, inflow, f);
        Eigen::VectorXd Q(m);
        for (int i = 0; i < m; ++i) Q[i] = basis.shape[i].head(nd).dot(f.head(nd));
        return Q;
    };
    for (int j = 0; j < m; ++j) {
        const Eigen::VectorXd& phi = basis.shape[j];
        // Steps of about 1e-4 of the blade length in peak displacement, and the matching velocity.
        const double peak = phi.head(nd).cwiseAbs().maxCoeff();
        const double eps = 1e-4 * airloads.flight().radius / std::max(peak, 1e-300);
        const double eps_v = eps * frame.omega;
        // A moving basis: the displacement q phi moves with the velocity q phi'.
        const Eigen::VectorXd dv = shape_rate ? Eigen::VectorXd(eps * (*shape_rate)[j]) : Eigen::VectorXd::Zero(v0.size());
        const Eigen::VectorXd dQdq = (generalized(u0 + eps * phi, v0 + dv) - generalized(u0 - eps * phi, v0 - dv)) / (2 * eps);
        const Eigen::VectorXd dQdv = (generalized(u0, v0 + eps_v * phi) - generalized(u0, v0 - eps_v * phi)) / (2 * eps_v);
        a.stiffness.col(j) = -dQdq;
        a.damping.col(j) = -dQdv;
    }
    return a;
}

std::vector<AeroelasticMode> hoverAeroelasticModes(const StructuralSystem& system, const RotatingFrame& frame,
                                                   const BladeAirloads& airloads, const InducedInflow& inflow,
                                                   const Eigen::VectorXd& u0, const ModalResult& basis,
                                                   const std::vector<std::string>& labels, double psi) {
    const int m = static_cast<int>(basis.shape.size());
    const ModalMatrices s = structuralModalMatrices(system, frame, u0, basis);
    const ModalMatrices a = aerodynamicModalMatrices(system, frame, airloads, inflow, u0, Eigen::VectorXd::Zero(u0.size()), basis, psi);
    const Eigen::MatrixXd K = s.stiffness + a.stiffness, C = s.damping + a.damping;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    A.topRightCorner(m, m).setIdentity();
    A.bottomLeftCorner(m, m) = -K;
    A.bottomRightCorner(m, m) = -C;
    Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    std::vector<AeroelasticMode> modes;
    for (int k = 0; k < 2 * m; ++k) {
        const std::complex<double> root = es.eigenvalues()[k];
        if (root.imag() < -1e-9 * std::abs(root)) continue;  // one of each conjugate pair
        AeroelasticMode mode;
        mode.frequency_hz = std::abs(root.imag()) / (2.0 * M_PI);
        mode.damping_ratio = std::abs(root) > 0 ? -root.real() / std::abs(root) : 0.0;
        int best = 0;
        es.eigenvectors().col(k).head(m).cwiseAbs().maxCoeff(&best);
        mode.basis_mode = best;
        mode.label = best < static_cast<int>(labels.size()) ? labels[best] : "other";
        modes.push_back(mode);
    }
    std::sort(modes.begin(), modes.end(), [](const auto& a, const auto& b) { return a.frequency_hz < b.frequency_hz; });
    return modes;
}

FloquetAeroelasticResult forwardFlightAeroelasticModes(const StructuralSystem& system, const RotatingFrame& frame,
                                                       const BladeAirloads& airloads, const InducedInflow& inflow,
                                                       const std::vector<AzimuthState>& states, const ModalResult& basis,
                                                       const std::vector<std::string>& labels, int rotor_blades,
                                                       const FloquetOptions& options, const Eigen::VectorXd* basis_state) {
    using clock = std::chrono::steady_clock;
    const int m = static_cast<int>(basis.shape.size()), M = static_cast<int>(states.size());
    if (M < 3) throw AnalysisError("forward-flight stability: at least 3 azimuth states of the periodic response are needed");
    if (m < 1) throw AnalysisError("forward-flight stability: the modal basis is empty");
    const double step = 2.0 * M_PI / M;
    for (int j = 0; j < M; ++j) {
        const double expected = states[0].azimuth + j * step;
        if (std::abs(std::remainder(states[j].azimuth - expected, 2.0 * M_PI)) > 1e-6 * step)
            throw AnalysisError("forward-flight stability: the azimuth states must cover one revolution in equal steps");
    }
    FloquetAeroelasticResult result;
    const auto t0 = clock::now();
    // The structure and the aerodynamics about each azimuth's periodic state, the basis transported to it from the
    // state it was computed about (the one nearest azimuth 0).
    int reference = 0;
    for (int j = 1; j < M; ++j)
        if (std::abs(std::remainder(states[j].azimuth, 2.0 * M_PI)) < std::abs(std::remainder(states[reference].azimuth, 2.0 * M_PI)))
            reference = j;
    const std::vector<StructuralSample> structure =
        periodicStructuralSamples(system, frame, basis, basis_state ? *basis_state : states[reference].u, states);
    std::vector<Eigen::MatrixXd> samples(M);
#pragma omp parallel for schedule(dynamic, 1)
    for (int j = 0; j < M; ++j) {
        const StructuralSample& s = structure[j];
        const ModalMatrices a = aerodynamicModalMatrices(system, frame, airloads, inflow, states[j].u, states[j].v, s.basis,
                                                         states[j].azimuth, &s.shape_rate);
        const Eigen::LDLT<Eigen::MatrixXd> mass(s.mass);
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
        A.topRightCorner(m, m).setIdentity();
        A.bottomLeftCorner(m, m) = -mass.solve(s.stiffness + a.stiffness);
        A.bottomRightCorner(m, m) = -mass.solve(s.damping + a.damping);
        samples[j] = std::move(A);
    }
    const auto t1 = clock::now();
    result.linearization_seconds = std::chrono::duration<double>(t1 - t0).count();
    const double Omega = frame.omega, period = 2.0 * M_PI / Omega;
    // Samples at t_j = j T / M measured from the first state's azimuth.
    const PeriodicMatrixInterpolant blade(samples, period);
    const double t_first = states[0].azimuth / Omega;
    FloquetOptions o = options;
    FloquetResult floquet;
    const int N = std::max(1, rotor_blades);
    if (N == 1) {
        o.identification_rows.resize(m);
        for (int i = 0; i < m; ++i) o.identification_rows[i] = i;
        // Time from azimuth 0: A(t) = blade(t - t_first).
        floquet = floquetAnalysis([&](double t, Eigen::MatrixXd& A) { blade.evaluate(t - t_first, A); }, 2 * m, period, o);
        result.integrated_revolutions = 1.0;
    } else {
        // Blades coupled only through the frozen inflow (none here): one blade's transition matrices over the N
        // 1/N-revolution segments give the rotor's map over 1/N rev (blade b at psi + 2 pi b / N).
        o.identification_rows.resize(m);
        for (int i = 0; i < m; ++i) o.identification_rows[i] = i;
        floquet = floquetAnalysisIdenticalBlades([&](double t, Eigen::MatrixXd& A) { blade.evaluate(t - t_first, A); }, 2 * m, period, N, o);
        result.integrated_revolutions = 1.0 / N;
    }
    result.floquet_seconds = std::chrono::duration<double>(clock::now() - t1).count();
    result.rk4_steps = floquet.steps;
    result.step_change = floquet.step_change;
    result.rotor_states = N * 2 * m;
    for (const FloquetExponent& e : floquet.exponents) {
        FloquetAeroelasticMode mode;
        mode.frequency_hz = e.frequency_hz;
        mode.damping_ratio = e.damping_ratio;
        mode.decay_rate = e.decay_rate;
        mode.harmonic = e.harmonic;
        mode.dominant_fraction = e.dominant_fraction;
        int best = 0;
        e.eigenvector.head(m).cwiseAbs().maxCoeff(&best);
        mode.basis_mode = best;
        mode.label = best < static_cast<int>(labels.size()) ? labels[best] : "other";
        // Same rotating-frame exponent as the previous mode (to 1e-6 of |eta| + 1e-9 rev): a multiblade copy.
        if (N > 1 && !result.modes.empty()) {
            FloquetAeroelasticMode& prev = result.modes.back();
            const double scale = std::hypot(e.decay_rate, e.frequency) * 1e-6 + 1e-9 * Omega;
            if (std::abs(prev.frequency_hz - e.frequency_hz) * 2.0 * M_PI < scale && std::abs(prev.decay_rate - e.decay_rate) < scale) {
                ++prev.multiblade_copies;
                continue;
            }
        }
        const FixedFrameFrequencies fixed = fixedFrameFrequencies(e.frequency, Omega);
        mode.regressing_hz = fixed.regressing / (2.0 * M_PI);
        mode.progressing_hz = fixed.progressing / (2.0 * M_PI);
        mode.regressing_damping_ratio = dampingRatio(e.decay_rate, fixed.regressing);
        mode.progressing_damping_ratio = dampingRatio(e.decay_rate, fixed.progressing);
        result.modes.push_back(std::move(mode));
    }
    return result;
}

}  // namespace rotor3d
