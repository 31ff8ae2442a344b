#include "rotor3d/solver/mode_labels.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace rotor3d {

SectionMotion sectionMotion(const Mesh& mesh, const Eigen::VectorXd& u, const std::vector<int>& nodes) {
    SectionMotion m;
    if (nodes.empty()) return m;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int n : nodes) {
        centroid += mesh.nodes[n];
        m.translation += u.segment<3>(3 * n);
    }
    centroid /= nodes.size();
    m.translation /= nodes.size();
    double moment = 0.0, polar = 0.0;
    for (int n : nodes) {
        const Eigen::Vector3d r = mesh.nodes[n] - centroid;
        const Eigen::Vector3d du = u.segment<3>(3 * n) - m.translation;
        moment += r.y() * du.z() - r.z() * du.y();  // small rotation about X: du = theta e_x x r
        polar += r.y() * r.y() + r.z() * r.z();
    }
    m.twist = polar > 0.0 ? moment / polar : 0.0;
    m.gyration_radius = std::sqrt(polar / nodes.size());
    return m;
}

TipMotion tipMotion(const Mesh& mesh, const Eigen::VectorXd& u) { return sectionMotion(mesh, u, mesh.tip_nodes); }

namespace {
// Mean X of the element nodes among `nodes` (NAN if none).
double meanX(const Mesh& mesh, const std::vector<char>& used, const std::vector<int>& nodes) {
    double x = 0.0;
    int count = 0;
    for (int n : nodes)
        if (used[n]) x += mesh.nodes[n].x(), ++count;
    return count ? x / count : NAN;
}

// The nodes of the element mesh (rigid-body mass points have no elements and are skipped).
std::vector<char> elementNodes(const Mesh& mesh) {
    std::vector<char> used(mesh.nodeCount(), 0);
    for (const auto& e : mesh.elements)
        for (int n : e) used[n] = 1;
    return used;
}

std::vector<int> sectionNear(const Mesh& mesh, const std::vector<char>& used, double x, double span) {
    if (!mesh.node_station.empty()) {
        // Node planes given by the mesh (swept box segments): the station whose mean X is nearest x.
        std::vector<std::vector<int>> stations;
        for (std::size_t n = 0; n < mesh.node_station.size() && n < mesh.nodeCount(); ++n)
            if (used[n] && mesh.node_station[n] >= 0) {
                const std::size_t k = static_cast<std::size_t>(mesh.node_station[n]);
                if (stations.size() <= k) stations.resize(k + 1);
                stations[k].push_back(static_cast<int>(n));
            }
        std::size_t best = 0;
        double best_distance = INFINITY;
        for (std::size_t k = 0; k < stations.size(); ++k) {
            if (stations[k].empty()) continue;
            const double d = std::abs(meanX(mesh, used, stations[k]) - x);
            if (d < best_distance) best_distance = d, best = k;
        }
        if (best < stations.size() && stations[best].size() >= 4) return stations[best];
    }
    // The node plane nearest x: structured meshes (box, blade) have their nodes on planes X = const.
    double nearest = INFINITY;
    for (std::size_t n = 0; n < mesh.nodeCount(); ++n)
        if (used[n] && std::abs(mesh.nodes[n].x() - x) < std::abs(nearest - x)) nearest = mesh.nodes[n].x();
    std::vector<int> plane;
    for (std::size_t n = 0; n < mesh.nodeCount(); ++n)
        if (used[n] && std::abs(mesh.nodes[n].x() - nearest) <= 1e-9 * span) plane.push_back(static_cast<int>(n));
    if (plane.size() >= 4) return plane;
    // Unstructured: the thinnest slab about x (doubling from 1 % of the span) with at least 8 nodes.
    std::vector<int> slab;
    for (double half = 0.01 * span; half < 2.0 * span && slab.size() < 8; half *= 2.0) {
        slab.clear();
        for (std::size_t n = 0; n < mesh.nodeCount(); ++n)
            if (used[n] && std::abs(mesh.nodes[n].x() - x) <= half) slab.push_back(static_cast<int>(n));
    }
    return slab;
}
}  // namespace

std::vector<std::vector<int>> labelSections(const Mesh& mesh) {
    if (mesh.root_nodes.empty() || mesh.tip_nodes.empty()) return {};
    const std::vector<char> used = elementNodes(mesh);
    const double x_root = meanX(mesh, used, mesh.root_nodes), x_tip = meanX(mesh, used, mesh.tip_nodes);
    const double span = std::abs(x_tip - x_root);
    if (!(span > 0.0)) return {};  // also NAN: no element node at the root or the tip
    std::vector<std::vector<int>> sections;
    for (double f : kLabelStations) sections.push_back(sectionNear(mesh, used, x_root + f * (x_tip - x_root), span));
    return sections;
}

std::string modeFamily(const Mesh& mesh, const std::vector<std::vector<int>>& sections, const Eigen::VectorXd& u) {
    const Eigen::Index node_dofs = static_cast<Eigen::Index>(3 * mesh.nodeCount());
    if (mesh.tip_nodes.empty() && u.size() == node_dofs + 6) {
        // A rigid blade on the joint: the joint angles flap, lag, pitch tell the family.
        const Eigen::Vector3d angles = u.segment<3>(node_dofs + 3).cwiseAbs();
        Eigen::Index which;
        if (angles.maxCoeff(&which) <= 0.0) return "other";
        static const char* names[3] = {"flap", "lag", "torsion"};
        return names[which];
    }
    if (sections.empty()) return "other";
    // Each family's motion summed in square over the stations. Like is compared with like: the twist
    // enters as the RMS nodal motion it gives in the section (twist times the gyration radius), as
    // each translation is the motion of every node of the section.
    double parts[4] = {0.0, 0.0, 0.0, 0.0};
    for (const auto& nodes : sections) {
        const SectionMotion s = sectionMotion(mesh, u, nodes);
        const double motion[4] = {s.translation.z(), s.translation.y(), s.twist * s.gyration_radius, s.translation.x()};
        for (int i = 0; i < 4; ++i) parts[i] += motion[i] * motion[i];
    }
    static const char* names[4] = {"flap", "lag", "torsion", "axial"};
    double total = 0.0, best = 0.0;
    int which = 0;
    for (int i = 0; i < 4; ++i) {
        total += parts[i];
        if (parts[i] > best) best = parts[i], which = i;
    }
    double peak = 0.0;  // largest nodal motion of the whole mode
    for (Eigen::Index n = 0; n < node_dofs / 3; ++n) peak = std::max(peak, u.segment<3>(3 * n).norm());
    // A mode whose sections barely move (RMS over the stations under 5 % of the peak: a local or
    // rigid-body-mass mode), or move in no dominant way, is not a blade mode family.
    if (total <= 0.0 || std::sqrt(total / sections.size()) < 0.05 * peak || best < 0.5 * total) return "other";
    return names[which];
}

std::string modeFamily(const Mesh& mesh, const Eigen::VectorXd& u) { return modeFamily(mesh, labelSections(mesh), u); }

Eigen::VectorXd modeSignature(const Mesh& mesh, const Eigen::VectorXd& u) {
    const std::vector<std::vector<int>> sections = labelSections(mesh);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(4 * static_cast<Eigen::Index>(sections.size()));
    for (std::size_t k = 0; k < sections.size(); ++k) {
        const SectionMotion m = sectionMotion(mesh, u, sections[k]);
        s.segment<3>(4 * k) = m.translation;
        s[4 * k + 3] = m.twist * m.gyration_radius;
    }
    return s;
}

std::vector<std::string> labelModes(const Mesh& mesh, const std::vector<Eigen::VectorXd>& shapes) {
    const std::vector<std::vector<int>> sections = labelSections(mesh);
    std::map<std::string, int> count;
    std::vector<std::string> labels;
    for (const auto& s : shapes) {
        const std::string family = modeFamily(mesh, sections, s);
        labels.push_back(family + std::to_string(++count[family]));
    }
    return labels;
}

}  // namespace rotor3d
