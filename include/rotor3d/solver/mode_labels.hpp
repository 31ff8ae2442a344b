#pragma once
// Mode labels (CONTRACT.md): flap (Z), lag (Y), torsion (rotation about X), axial (X) or other,
// numbered in frequency order per family. The family comes from the rigid motion of the cross
// sections at 0.5, 0.75 and 0.9 of the span (root face to tip face), not from the tip alone: a
// tapered blade's tip (7 mm of chord on the Mars-class blade) twists little in its torsion mode.
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "rotor3d/meshing/mesh.hpp"

namespace rotor3d {

// Rigid motion of a set of nodes (a cross section): mean translation and least-squares small
// rotation about X about their centroid.
struct SectionMotion {
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // mean over the nodes
    double twist = 0.0;                                      // least-squares rotation about X, rad per unit shape
    double gyration_radius = 0.0;                            // of the nodes about their centroid (Y-Z)
};
SectionMotion sectionMotion(const Mesh& mesh, const Eigen::VectorXd& shape_full, const std::vector<int>& nodes);

// The tip face's motion (the nodes of Mesh::tip_nodes).
using TipMotion = SectionMotion;
TipMotion tipMotion(const Mesh& mesh, const Eigen::VectorXd& shape_full);

// Spanwise stations of the labeller, as fractions of the span from the root face to the tip face.
constexpr std::array<double, 3> kLabelStations{0.5, 0.75, 0.9};

// Nodes of the cross section nearest each station: the node plane (nodes at one X to 1e-9 of the
// span) nearest the station; where a mesh has no such plane (fewer than 4 nodes at that X, as in an
// unstructured mesh), the nodes of the thinnest slab about the station that holds at least 8.
// Empty without root or tip nodes.
std::vector<std::vector<int>> labelSections(const Mesh& mesh);

// Family of one mode: "flap", "lag", "torsion", "axial" or "other".
std::string modeFamily(const Mesh& mesh, const Eigen::VectorXd& shape_full);
std::string modeFamily(const Mesh& mesh, const std::vector<std::vector<int>>& sections, const Eigen::VectorXd& shape_full);

// The rigid motions of the label sections (translation, twist x gyration radius; 4 per station): a mesh-independent
// fingerprint of a mode. Two blades' modes of one family point the same way when their signatures' dot product is
// positive (dissimilar blades' bases are sign-aligned with it).
Eigen::VectorXd modeSignature(const Mesh& mesh, const Eigen::VectorXd& shape_full);

// Labels with order numbers (flap1, lag1, flap2, ...) for modes given in frequency order.
std::vector<std::string> labelModes(const Mesh& mesh, const std::vector<Eigen::VectorXd>& shapes);

}  // namespace rotor3d
