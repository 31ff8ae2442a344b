#include "rotor3d/io/case_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <set>
#include <toml++/toml.h>

#include "rotor3d/core/error.hpp"
#include "rotor3d/meshing/cad_blade.hpp"
#include "rotor3d/meshing/gmsh_reader.hpp"
#include "rotor3d/post/failure_criteria.hpp"
#include "bearingless_keys.hpp"
#include "blade_keys.hpp"
#include "dynamics_keys.hpp"
#include "stability_keys.hpp"
#include "shake_keys.hpp"
#include "table_reader.hpp"

namespace rotor3d {

int CaseFile::materialIndex(const std::string& material_name) const {
    for (std::size_t i = 0; i < materials.size(); ++i)
        if (materials[i].name == material_name) return static_cast<int>(i);
    return -1;
}

namespace {

constexpr double kInf = INFINITY;

// One allowable: a number, or an array over `temperatures_c` interpolated at the case temperature.
std::optional<double> readAllowable(TableReader& r, const std::string& key, const std::vector<double>& temperatures,
                                    std::optional<double> temperature, const std::string& unit) {
    const toml::node* n = r.get(key);
    if (!n) return std::nullopt;
    const std::string accepted = "a number > 0 (" + unit + "), or an array of them over temperatures_c";
    std::vector<double> values;
    if (n->is_array()) {
        values = r.numbers(*n, key, temperatures.size(), accepted);
        if (temperatures.empty()) r.fail(n, key, "a table needs temperatures_c");
    } else {
        values = {r.number(*n, key, accepted)};
    }
    for (double v : values)
        if (!(v > 0)) r.fail(n, key, "must be > 0; accepted: " + accepted);
    if (values.size() == 1) return values[0];
    if (!temperature) r.fail(n, key, "a temperature table needs [stress] temperature_c");
    // Linear interpolation in temperature, constant beyond the ends (temperatures in any order).
    std::vector<std::pair<double, double>> table;
    for (std::size_t i = 0; i < values.size(); ++i) table.emplace_back(temperatures[i], values[i]);
    std::sort(table.begin(), table.end());
    const double T = *temperature;
    if (T <= table.front().first) return table.front().second;
    if (T >= table.back().first) return table.back().second;
    for (std::size_t i = 1; i < table.size(); ++i)
        if (T <= table[i].first) {
            const double w = (T - table[i - 1].first) / (table[i].first - table[i - 1].first);
            return (1 - w) * table[i - 1].second + w * table[i].second;
        }
    return table.back().second;
}

Allowables readAllowables(const toml::table& t, const std::string& prefix, const std::string& file, bool isotropic,
                          std::optional<double> temperature) {
    TableReader r(t, prefix, file);
    std::vector<double> temperatures;
    if (const toml::node* n = r.get("temperatures_c")) {
        const toml::array* a = n->as_array();
        if (!a || a->empty()) r.fail(n, "temperatures_c", "expected an array of temperatures (deg C)");
        temperatures = r.numbers(*n, "temperatures_c", a->size(), "temperatures in deg C");
    }
    auto get = [&](const char* key, const char* unit) { return readAllowable(r, key, temperatures, temperature, unit); };
    Allowables a;
    a.Xt = get("tension", "Pa");
    a.Xc = get("compression", "Pa, magnitude");
    a.Yt = get("tension_2", "Pa");
    a.Yc = get("compression_2", "Pa, magnitude");
    a.Zt = get("tension_3", "Pa");
    a.Zc = get("compression_3", "Pa, magnitude");
    a.S12 = get("shear_12", "Pa, in-plane shear");
    a.S13 = get("shear_13", "Pa, interlaminar shear");
    a.S23 = get("shear_23", "Pa, interlaminar shear");
    a.e1t = get("strain_tension", "-");
    a.e1c = get("strain_compression", "-, magnitude");
    a.e2t = get("strain_tension_2", "-");
    a.e2c = get("strain_compression_2", "-, magnitude");
    a.e3t = get("strain_tension_3", "-");
    a.e3c = get("strain_compression_3", "-, magnitude");
    a.g12 = get("strain_shear", "-, engineering shear strain");
    a.g13 = get("strain_shear_13", "-");
    a.g23 = get("strain_shear_23", "-");
    a.cyclic_strain = get("cyclic_strain", "-, strain amplitude");
    if (isotropic) {  // the same limits in every direction
        for (auto* d : {&a.Yt, &a.Zt}) if (!*d) *d = a.Xt;
        for (auto* d : {&a.Yc, &a.Zc}) if (!*d) *d = a.Xc;
        for (auto* d : {&a.S13, &a.S23}) if (!*d) *d = a.S12;
        for (auto* d : {&a.e2t, &a.e3t}) if (!*d) *d = a.e1t;
        for (auto* d : {&a.e2c, &a.e3c}) if (!*d) *d = a.e1c;
        for (auto* d : {&a.g13, &a.g23}) if (!*d) *d = a.g12;
    }
    r.finish();
    return a;
}

Material readMaterial(const toml::table& t, const std::string& file, int index, std::optional<double> temperature) {
    TableReader r(t, fmt::format("material[{}]", index), file);
    Material m;
    m.name = r.string("name", std::nullopt);
    if (m.name.empty()) r.fail(r.get("name"), "name", "must not be empty");
    const std::string kind = r.string("kind", std::nullopt, {"isotropic", "transversely_isotropic", "orthotropic", "matrix"});
    m.density = r.number("density", std::nullopt, 0.0, kInf, true, "kg/m^3");
    auto modulus = [&](const char* key) { return r.number(key, std::nullopt, 0.0, kInf, true, "Pa"); };
    auto poisson = [&](const char* key) { return r.number(key, std::nullopt, -kInf, kInf, false, "-"); };
    if (kind == "isotropic") {
        m.kind = MaterialKind::isotropic;
        const double E = modulus("E");
        const double nu = r.number("nu", std::nullopt, -1.0, 0.5, true, "-, below 0.5");
        if (nu >= 0.5) r.fail(r.get("nu"), "nu", "must be below 0.5 (incompressible is not supported)");
        m.constants = isotropicConstants(E, nu);
    } else if (kind == "transversely_isotropic") {
        m.kind = MaterialKind::transversely_isotropic;
        const double E1 = modulus("E1"), E2 = modulus("E2"), G12 = modulus("G12");
        const double nu12 = poisson("nu12"), nu23 = poisson("nu23");
        m.constants = transverselyIsotropicConstants(E1, E2, G12, nu12, nu23);
    } else if (kind == "orthotropic") {
        m.kind = MaterialKind::orthotropic;
        auto& c = m.constants;
        c.E1 = modulus("E1"); c.E2 = modulus("E2"); c.E3 = modulus("E3");
        c.G12 = modulus("G12"); c.G13 = modulus("G13"); c.G23 = modulus("G23");
        c.nu12 = poisson("nu12"); c.nu13 = poisson("nu13"); c.nu23 = poisson("nu23");
    } else {
        m.kind = MaterialKind::matrix;
        const toml::node& n = r.required("D", "6 rows of 6 numbers (Pa), Voigt order 11 22 33 23 13 12, engineering shear");
        const toml::array* rows = n.as_array();
        if (!rows || rows->size() != 6) r.fail(&n, "D", "expected 6 rows of 6 numbers");
        for (int i = 0; i < 6; ++i) {
            const auto row = r.numbers(*rows->get(i), "D", 6, "6 numbers per row (Pa)");
            for (int j = 0; j < 6; ++j) m.stiffness(i, j) = row[j];
        }
    }
    if (const toml::table* allow = r.subtable("allowables"))
        m.allowables = readAllowables(*allow, fmt::format("material[{}].allowables", index), file,
                                      m.kind == MaterialKind::isotropic, temperature);
    if (m.kind != MaterialKind::matrix) m.stiffness = orthotropicStiffness(m.constants);
    try {
        requirePositiveDefinite(m.stiffness, m.name);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}:{}: {}", file, t.source().begin.line, e.what()));
    }
    r.finish();
    return m;
}

std::vector<std::string> materialNames(const std::vector<Material>& materials) {
    std::vector<std::string> names;
    for (const auto& m : materials) names.push_back(m.name);
    return names;
}

// `file` of [mesh], relative to the case folder; its extension checked against `accepted` (lower case).
std::filesystem::path meshFile(TableReader& r, const std::vector<std::string>& accepted, const std::string& kind) {
    const std::string name = r.string("file", std::nullopt);
    const toml::node* n = r.get("file");
    const std::filesystem::path path = std::filesystem::path(r.file()).parent_path() / name;
    std::string ext = path.extension().string(), list;
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    for (const auto& a : accepted) list += (list.empty() ? "" : ", ") + a;
    if (std::find(accepted.begin(), accepted.end(), ext) == accepted.end())
        r.fail(n, "file", fmt::format("'{}' is not accepted for kind = \"{}\"; accepted: a {} file", name, kind, list));
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) r.fail(n, "file", fmt::format("file '{}' not found", path.string()));
    return path;
}

// kind = "step" | "surface": the CAD part sliced at span stations into the stations and airfoils of a
// blade, with the blade keys for everything else (structure, counts, level, ...). The blade keys are
// read by readBladeSpec from a copy of [mesh] in which the CAD keys are replaced by placeholder
// stations (the copy keeps the source lines, so that its messages point into the case file); the
// stations and airfoils are then those of the cuts.
void readCadBlade(const toml::table& table, TableReader& r, MeshSection& mesh, const std::vector<Material>& materials) {
    const bool step = mesh.kind == "step";
    mesh.file = step ? meshFile(r, {".step", ".stp"}, mesh.kind) : meshFile(r, {".stl", ".obj", ".ply"}, mesh.kind);
    const toml::node* file_node = r.get("file");
    double scale = 1.0;
    if (step) {
        if (r.has("unit")) r.fail(r.get("unit"), "unit", "not used with kind = \"step\": a STEP file carries its length unit");
    } else {
        const std::string unit = r.string("unit", std::string("m"), {"m", "mm", "cm", "in"});
        scale = unit == "m" ? 1.0 : unit == "mm" ? 1e-3 : unit == "cm" ? 1e-2 : 0.0254;
    }
    const int samples = r.integer("samples", 1024, 64, 100000);
    if (r.has("airfoil"))
        r.fail(r.get("airfoil"), "airfoil",
               fmt::format("not used with kind = \"{}\": the airfoils are the sections cut from the file", mesh.kind));
    std::pair<double, double> range;
    try {
        range = cadSpanRange(mesh.file, scale);
    } catch (const InputError& e) {
        r.fail(file_node, "file", e.what());
    }
    const double span_tolerance = 1e-6 * (range.second - range.first);  // the bounding box's own tolerance
    if (!(range.first >= -span_tolerance))
        r.fail(file_node, "file", fmt::format("the part starts at x = {} m: accepted: a blade in the blade frame, x >= 0 "
                                              "(X is the radius from the rotation axis, from root to tip)", range.first));
    const double radius = r.number("radius", range.second, 0.0, INFINITY, true, "m, rotor radius R (default: the tip x of the part)");
    if (radius < range.second - span_tolerance)
        r.fail(r.get("radius"), "radius", fmt::format("the part reaches x = {} m, beyond the radius {} m", range.second, radius));

    // Stations: a count (uniform from the root face to the tip face), an array of r/R, or [mesh.stations] r_R.
    std::vector<double> r_over_R;
    const toml::node* sn = r.get("stations");
    const std::string accepted = "an integer count >= 2 (stations uniform from the root face to the tip face of the part), an array "
                                 "of r/R, or a table [mesh.stations] with r_R only";
    const toml::node* values = sn;
    std::string key = "stations";
    std::optional<TableReader> station_table;
    if (!sn) r.fail(nullptr, "stations", "missing; accepted: " + accepted);
    if (sn->is_integer()) {
        const auto count = *sn->value<int64_t>();
        if (count < 2 || count > 10000) r.fail(sn, "stations", "out of range; accepted: " + accepted);
        // From the first to the last segment station when `segments` is given (their r/R exactly, as
        // readBladeSpec checks them), otherwise from the root face to the tip face.
        double first = range.first / radius, last = range.second / radius;
        if (const toml::array* seg = table["segments"].as_array(); seg && seg->size() >= 2) {
            const auto f = seg->front().value<double>(), b = seg->back().value<double>();
            if (f && b) {
                if (*f * radius < range.first - span_tolerance || *b * radius > range.second + span_tolerance || !(*b > *f))
                    r.fail(r.get("segments"), "segments",
                           fmt::format("the segments span r/R = {} to {}, but the part spans r/R = {} to {}", *f, *b,
                                       range.first / radius, range.second / radius));
                first = *f, last = *b;
            }
        }
        for (int64_t k = 0; k < count; ++k)
            r_over_R.push_back(k == count - 1 ? last : first + (last - first) * static_cast<double>(k) / (count - 1));
    } else {
        if (const toml::table* t = sn->as_table()) {
            station_table.emplace(*t, "mesh.stations", r.file());
            for (auto&& [k, v] : *t)
                if (k.str() != "r_R")
                    station_table->fail(&v, std::string(k.str()),
                                        fmt::format("not used with kind = \"{}\": the section geometry comes from the file; accepted here: r_R",
                                                    mesh.kind));
            values = &station_table->required("r_R", "an array of r/R");
            key = "r_R";
        }
        TableReader& reader = station_table ? *station_table : r;
        const toml::array* a = values->as_array();
        if (!a || a->size() < 2) reader.fail(values, key, "expected an array of at least 2 numbers; accepted: " + accepted);
        r_over_R = reader.numbers(*values, key, a->size(), "r/R, increasing");
        for (std::size_t i = 0; i < r_over_R.size(); ++i) {
            const double x = r_over_R[i] * radius;
            if (i > 0 && !(r_over_R[i] > r_over_R[i - 1])) reader.fail(a->get(i), key, "must increase strictly");
            if (x < range.first - span_tolerance || x > range.second + span_tolerance)
                reader.fail(a->get(i), key, fmt::format("r/R = {} (x = {} m) is outside the part, which spans r/R = {} to {}",
                                                        r_over_R[i], x, range.first / radius, range.second / radius));
        }
        if (station_table) station_table->finish();
    }

    for (double& v : r_over_R) v = std::clamp(v, 0.0, 1.0);  // ends beyond the part by round-off

    // The blade keys, from a copy of [mesh] with placeholder stations at the same r/R.
    toml::table blade_keys = table;
    for (const char* cad_key : {"file", "unit", "samples", "stations", "radius"}) blade_keys.erase(cad_key);
    blade_keys.insert("radius", radius);
    toml::array rr, chord, airfoil;
    for (double v : r_over_R) rr.push_back(v), chord.push_back(1.0), airfoil.push_back("cad");
    blade_keys.insert("stations", toml::table{{"r_R", rr}, {"chord", chord}, {"airfoil", airfoil}});
    blade_keys.insert("airfoil", toml::array{toml::table{{"name", "cad"}, {"kind", "ellipse"}}});
    TableReader br(blade_keys, "mesh", r.file());
    br.get("kind");
    mesh.blade = readBladeSpec(br, r.file(), materialNames(materials));
    br.finish();
    for (auto&& [k, v] : table) r.get(std::string(k.str()));  // every key of [mesh] is read now

    std::vector<double> stations_x;
    for (double v : r_over_R) stations_x.push_back(std::clamp(v * radius, range.first, range.second));
    try {
        setStationsFromCad(mesh.blade, mesh.file, stations_x, samples, scale);
    } catch (const InputError& e) {
        r.fail(file_node, "file", e.what());
    }
    // The stations keep the r/R asked for (the segment ends match them); the cuts moved into the part
    // by at most 1e-6 of its span.
    for (std::size_t k = 0; k < r_over_R.size(); ++k) mesh.blade.stations[k].r_over_R = r_over_R[k];
}

// kind = "file": a Gmsh mesh of 27-node hexahedra; one material for all, or one per region.
void readFileMesh(TableReader& r, MeshSection& mesh, const std::vector<Material>& materials) {
    mesh.file = meshFile(r, {".msh"}, mesh.kind);
    const toml::node* file_node = r.get("file");
    try {
        mesh.file_mesh = std::make_shared<const Mesh>(readGmshMesh(mesh.file));
    } catch (const InputError& e) {
        r.fail(file_node, "file", e.what());
    }
    const std::vector<std::string> names = materialNames(materials);
    std::string defined;
    for (const auto& m : names) defined += (defined.empty() ? "" : ", ") + m;
    auto known = [&](TableReader& reader, const toml::node* n, const std::string& key, const std::string& name) {
        if (std::find(names.begin(), names.end(), name) == names.end())
            reader.fail(n, key, fmt::format("no [[material]] named '{}'; defined: {}", name, defined.empty() ? "none" : defined));
    };
    const std::vector<std::string>& regions = mesh.file_mesh->region_names;
    std::string region_list;
    for (const auto& g : regions) region_list += (region_list.empty() ? "" : ", ") + g;
    mesh.material = r.string("material", std::string(""));
    if (!mesh.material.empty()) known(r, r.get("material"), "material", mesh.material);
    mesh.region_materials.assign(regions.size(), mesh.material);
    if (const toml::table* t = r.subtable("regions")) {
        TableReader g(*t, "mesh.regions", r.file());
        for (auto&& [k, v] : *t) {
            const std::string region(k.str());
            const auto it = std::find(regions.begin(), regions.end(), region);
            if (it == regions.end())
                g.fail(&v, region, fmt::format("the mesh has no region '{}'; its regions: {}", region, region_list));
            const std::string name = g.string(region, std::nullopt);
            known(g, &v, region, name);
            mesh.region_materials[it - regions.begin()] = name;
        }
        g.finish();
    }
    for (std::size_t i = 0; i < regions.size(); ++i)
        if (mesh.region_materials[i].empty())
            r.fail(r.get("regions"), "regions",
                   fmt::format("region '{}' of {} has no material; accepted: `material` for all regions, or [mesh.regions] "
                               "with region = \"material\" entries (regions: {})",
                               regions[i], mesh.file.string(), region_list));
    mesh.box.axis1 = r.vector3("axis1", mesh.box.axis1, "", true);
    mesh.box.axis2 = r.vector3("axis2", mesh.box.axis2, "", true);
    if (mesh.box.axis1.normalized().cross(mesh.box.axis2.normalized()).norm() < 1e-6)
        r.fail(r.get("axis2"), "axis2", "must not be parallel to axis1");
}

void readMesh(const toml::table& table, TableReader& r, MeshSection& mesh, const std::vector<Material>& materials) {
    mesh.kind = r.string("kind", std::string("box"), {"box", "blade", "step", "surface", "file", "none"});
    if (mesh.kind == "blade") {
        mesh.blade = readBladeSpec(r, r.file(), materialNames(materials));
        return;
    }
    if (mesh.kind == "step" || mesh.kind == "surface") return readCadBlade(table, r, mesh, materials);
    if (mesh.kind == "file") return readFileMesh(r, mesh, materials);
    if (mesh.kind == "none") return;  // rigid bodies on the root joint only
    BoxMeshSpec& b = mesh.box;
    b.size = r.vector3("size", b.size, "m");
    if ((b.size.array() <= 0.0).any()) r.fail(r.get("size"), "size", "every extent must be > 0 (m)");
    b.origin = r.vector3("origin", Eigen::Vector3d(0.0, -b.size.y() / 2, -b.size.z() / 2), "m");
    if (const toml::node* n = r.get("elements")) {
        const toml::array* a = n->as_array();
        if (!a || a->size() != 3) r.fail(n, "elements", "expected [nx, ny, nz], three integers >= 1");
        for (int i = 0; i < 3; ++i) {
            const toml::node* item = a->get(i);
            if (!item->is_integer() || *item->value<int64_t>() < 1 || *item->value<int64_t>() > 100000)
                r.fail(item, "elements", "expected [nx, ny, nz], three integers from 1 to 100000");
            b.elements[i] = static_cast<int>(*item->value<int64_t>());
        }
    }
    b.twist_deg = r.number("twist_deg", 0.0, -720.0, 720.0, false, "deg, total pretwist root to tip");
    if (const toml::node* n = r.get("segment")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables() || a->empty()) r.fail(n, "segment", "expected [[mesh.segment]] tables");
        int i = 0;
        for (const auto& item : *a) {
            TableReader g(*item.as_table(), fmt::format("mesh.segment[{}]", i++), r.file());
            BoxSegment seg;
            seg.length = g.number("length", std::nullopt, 0.0, INFINITY, true, "m");
            const auto section = g.numbers(g.required("size", "[chord, thickness] in m"), "size", 2, "[chord, thickness] in m");
            if (section[0] <= 0 || section[1] <= 0) g.fail(g.get("size"), "size", "chord and thickness must be > 0");
            seg.chord = section[0];
            seg.thickness = section[1];
            seg.elements = g.integer("elements", 1, 1, 10000);
            mesh.segment_materials.push_back(g.string("material", std::nullopt));
            mesh.segment_tube_materials.emplace_back();
            readSegmentTube(g, seg, mesh.segment_tube_materials.back());
            readSegmentGeometry(g, seg);
            g.finish();
            b.segments.push_back(seg);
        }
        if (r.has("size")) r.fail(r.get("size"), "size", "not used with [[mesh.segment]]: each segment has its own size");
        if (b.twist_deg != 0.0) r.fail(r.get("twist_deg"), "twist_deg", "not available with [[mesh.segment]]: give each segment its twist_deg");
    }
    readTubeLayout(r, b);
    mesh.material = r.string("material", b.segments.empty() ? std::nullopt : std::optional<std::string>(""));
    b.axis1 = r.vector3("axis1", b.axis1, "", true);
    b.axis2 = r.vector3("axis2", b.axis2, "", true);
    if (b.axis1.normalized().cross(b.axis2.normalized()).norm() < 1e-6)
        r.fail(r.get("axis2"), "axis2", "must not be parallel to axis1");
}

void readRoot(const toml::table& t, const std::string& file, RootSection& root) {
    TableReader r(t, "root", file);
    root.kind = r.string("kind", std::string("clamped"), {"clamped", "joint"});
    if (r.has("hinge")) root.hinge = r.vector3("hinge", Eigen::Vector3d::Zero(), "m, blade frame");
    const std::string sequence = r.string("sequence", std::string("flap_lag_pitch"));
    try {
        root.sequence = RootJoint::parseSequence(sequence);
    } catch (const InputError& e) {
        r.fail(r.get("sequence"), "sequence", e.what());
    }
    for (int k = 0; k < 6; ++k) {
        const std::string name = RootJoint::dofName(k);
        const toml::table* dof = r.subtable(name);
        if (!dof) continue;
        if (root.kind != "joint") r.fail(r.get(name), name, "joint degrees of freedom need [root] kind = \"joint\"");
        TableReader d(*dof, "root." + name, file);
        JointDof& j = root.dofs[k];
        const bool angle = k >= 3;
        const std::string unit = angle ? "N m/rad" : "N/m";
        j.stiffness = d.number("stiffness", 0.0, 0.0, kInf, false, unit);
        j.damping = d.number("damping", 0.0, 0.0, kInf, false, angle ? "N m s/rad" : "N s/m");
        j.mass = d.number("mass", 0.0, 0.0, kInf, false, angle ? "kg m^2" : "kg");
        j.commanded = !d.boolean("free", false);
        const double scale = angle ? M_PI / 180.0 : 1.0;
        const std::string suffix = angle ? "_deg" : "";
        const std::string vunit = angle ? "deg" : "m";
        j.value0 = scale * d.number("value" + suffix, 0.0, -kInf, kInf, false, vunit);
        j.value1c = scale * d.number("value1c" + suffix, 0.0, -kInf, kInf, false, vunit + ", times cos(psi)");
        j.value1s = scale * d.number("value1s" + suffix, 0.0, -kInf, kInf, false, vunit + ", times sin(psi)");
        if (!j.commanded && (j.value0 != 0.0 || j.value1c != 0.0 || j.value1s != 0.0))
            d.fail(d.get("value" + suffix), "value" + suffix, "a free coordinate takes no commanded value (free = true)");
        d.finish();
    }
    readPitchLink(r, file, root);
    r.finish();
}

void readFanplot(const toml::table& t, const std::string& file, FanplotSection& f) {
    TableReader r(t, "fanplot", file);
    if (const toml::node* n = r.get("rpm")) {
        const auto v = r.numbers(*n, "rpm", 3, "[start, stop, step] in rev/min");
        if (v[0] < 0 || v[1] < v[0] || v[2] <= 0) r.fail(n, "rpm", "expected 0 <= start <= stop and step > 0");
        f.rpm_start = v[0];
        f.rpm_stop = v[1];
        f.rpm_step = v[2];
    }
    f.per_rev_lines = r.integer("per_rev_lines", 8, 0, 50);
    if (const toml::node* n = r.get("measured")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) r.fail(n, "measured", "expected [[fanplot.measured]] tables");
        int i = 0;
        for (const auto& item : *a) {
            TableReader m(*item.as_table(), fmt::format("fanplot.measured[{}]", i++), file);
            MeasuredFrequency p;
            p.rpm = m.number("rpm", std::nullopt, 0.0, kInf, false, "rev/min");
            p.frequency_hz = m.number("frequency_hz", std::nullopt, 0.0, kInf, false, "Hz");
            p.label = m.string("label", std::string(""));
            m.finish();
            f.measured.push_back(p);
        }
    }
    r.finish();
}

// Planform table: CSV with columns r_R, c_R, twist_deg (others ignored), '#' comment lines.
void readPlanformCsv(const std::filesystem::path& path, AeroSection& a, const std::string& where) {
    std::ifstream in(path);
    if (!in) throw InputError(where + ": planform file '" + path.string() + "' not found");
    std::string line;
    std::vector<std::string> header;
    int line_number = 0, col_r = -1, col_c = -1, col_t = -1;
    while (std::getline(in, line)) {
        ++line_number;
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        if (header.empty()) {
            header = cells;
            for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
                if (cells[i] == "r_R") col_r = i;
                if (cells[i] == "c_R") col_c = i;
                if (cells[i] == "twist_deg") col_t = i;
            }
            if (col_r < 0 || col_c < 0 || col_t < 0)
                throw InputError(fmt::format("{}:{}: planform header needs columns r_R, c_R, twist_deg", path.string(), line_number));
            continue;
        }
        try {
            a.r_over_R.push_back(std::stod(cells.at(col_r)));
            a.chord_over_R.push_back(std::stod(cells.at(col_c)));
            a.twist_deg.push_back(std::stod(cells.at(col_t)));
        } catch (const std::exception&) {
            throw InputError(fmt::format("{}:{}: expected numbers in columns r_R, c_R, twist_deg", path.string(), line_number));
        }
    }
}

void readAero(const toml::table& t, const std::filesystem::path& case_path, AeroSection& a) {
    const std::string file = case_path.string();
    TableReader r(t, "aero", file);
    a.given = true;
    a.blades = r.integer("blades", 2, 1, 20);
    if (r.has("radius")) a.radius = r.number("radius", 0.0, 0.0, INFINITY, true, "m");
    a.density = r.number("density", 1.225, 0.0, INFINITY, true, "kg/m^3");
    a.speed_of_sound = r.number("speed_of_sound", 340.3, 0.0, INFINITY, true, "m/s");
    a.tip_loss = r.boolean("tip_loss", true);
    a.root_loss = r.boolean("root_loss", true);
    a.lift_slope = r.number("lift_slope", 2.0 * M_PI, 0.0, 20.0, true, "per rad (thin airfoil, when no airfoil decks)");
    a.cd0 = r.number("cd0", 0.01, 0.0, 1.0, false, "-");
    a.inflow = r.string("inflow", std::string("bemt"), {"bemt", "free_wake"});
    const std::filesystem::path folder = case_path.parent_path();
    if (r.has("planform")) {
        const std::string planform = r.string("planform", std::nullopt);
        readPlanformCsv(folder / planform, a, fmt::format("{}:{}: key 'aero.planform'", file, r.get("planform")->source().begin.line));
    } else {
        for (auto [key, target] : {std::pair{"r_over_R", &a.r_over_R}, {"chord_over_R", &a.chord_over_R}, {"twist_deg", &a.twist_deg}}) {
            const toml::node& n = r.required(key, "an array of numbers (or give planform = \"file.csv\")");
            const toml::array* arr = n.as_array();
            if (!arr || arr->size() < 2) r.fail(&n, key, "expected an array of at least 2 numbers");
            *target = r.numbers(n, key, arr->size(), "numbers");
        }
    }
    if (a.r_over_R.size() != a.chord_over_R.size() || a.r_over_R.size() != a.twist_deg.size() || a.r_over_R.size() < 2)
        r.fail(nullptr, "r_over_R", "r_over_R, chord_over_R and twist_deg need the same length, at least 2");
    for (std::size_t i = 0; i < a.r_over_R.size(); ++i)
        if (a.r_over_R[i] <= 0 || a.r_over_R[i] > 1 || a.chord_over_R[i] <= 0 || (i > 0 && a.r_over_R[i] <= a.r_over_R[i - 1]))
            r.fail(r.get("r_over_R"), "r_over_R", "stations must increase within (0, 1] with chords > 0");
    if (const toml::node* n = r.get("airfoil")) {
        const toml::array* arr = n->as_array();
        if (!arr || !arr->is_array_of_tables()) r.fail(n, "airfoil", "expected [[aero.airfoil]] tables");
        int i = 0;
        for (const auto& item : *arr) {
            TableReader d(*item.as_table(), fmt::format("aero.airfoil[{}]", i++), file);
            AirfoilDeckSpec spec;
            spec.r_over_R = d.number("r_over_R", std::nullopt, 0.0, 1.0, false, "-");
            spec.file = folder / d.string("file", std::nullopt);
            if (!std::filesystem::exists(spec.file)) d.fail(d.get("file"), "file", "C81 file '" + spec.file.string() + "' not found");
            d.finish();
            a.airfoils.push_back(spec);
        }
    }
    r.finish();
}

// [convergence]: levels, factors, and which quantities (convergence.cpp computes them).
void readConvergence(const toml::table& t, const std::string& file, ConvergenceSection& cv) {
    TableReader r(t, "convergence", file);
    cv.levels = r.integer("levels", 3, 2, 8);
    if (const toml::node* n = r.get("refine")) {
        const auto v = r.numbers(*n, "refine", 3, "[fx, fy, fz], integers >= 1, at least one >= 2");
        for (int i = 0; i < 3; ++i) {
            if (v[i] < 1 || v[i] != std::floor(v[i])) r.fail(n, "refine", "factors must be integers >= 1");
            cv.refine[i] = static_cast<int>(v[i]);
        }
        if (*std::max_element(cv.refine.begin(), cv.refine.end()) < 2) r.fail(n, "refine", "at least one factor must be >= 2");
    }
    auto names = [&](const std::string& key, const std::string& accepted, auto&& valid) {
        std::vector<std::pair<std::string, const toml::node*>> out;
        const toml::node* n = r.get(key);
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a || a->empty()) r.fail(n, key, "expected a non-empty array of strings; accepted: " + accepted);
        for (const auto& item : *a) {
            const auto name = item.value<std::string>();
            if (!name || !valid(*name)) r.fail(&item, key, (name ? "'" + *name + "' is not accepted" : std::string("expected a string")) + "; accepted: " + accepted);
            out.emplace_back(*name, &item);
        }
        return out;
    };
    const auto analyses = names("analyses", "\"static\", \"modal\"", [](const std::string& a) { return a == "static" || a == "modal"; });
    for (const auto& a : analyses) cv.analyses.push_back(a.first);
    static const std::set<std::string> kStatic = {"tip_displacement", "root_loads", "peak_stress", "tip_ux", "tip_uy", "tip_uz",
                                                  "root_fx", "root_fy", "root_fz", "root_mx", "root_my", "root_mz",
                                                  "von_mises_max", "s11_abs_max", "von_mises_max_span", "s11_abs_max_span"};
    auto isModeLabel = [](const std::string& q) {
        for (const char* family : {"flap", "lag", "torsion", "axial", "other"}) {
            const std::string f = family;
            if (q.size() > f.size() && q.compare(0, f.size(), f) == 0 &&
                std::all_of(q.begin() + f.size(), q.end(), [](unsigned char ch) { return std::isdigit(ch); }))
                return true;
        }
        return false;
    };
    const std::string accepted_quantities =
        "groups \"frequencies\", \"tip_displacement\", \"root_loads\", \"peak_stress\"; or names: a mode label (\"flap1\", \"lag1\", "
        "\"torsion1\", ...), \"tip_ux\", \"tip_uy\", \"tip_uz\", \"root_fx\", \"root_fy\", \"root_fz\", \"root_mx\", \"root_my\", "
        "\"root_mz\", \"von_mises_max\", \"s11_abs_max\", \"von_mises_max_span\", \"s11_abs_max_span\"";
    const auto quantities = names("quantities", accepted_quantities,
                                  [&](const std::string& q) { return q == "frequencies" || kStatic.count(q) || isModeLabel(q); });
    bool wants_stress = quantities.empty(), wants_span = quantities.empty();
    for (const auto& [q, node] : quantities) {
        cv.quantities.push_back(q);
        const std::string needs = kStatic.count(q) ? "static" : "modal";
        if (!analyses.empty() && std::find(cv.analyses.begin(), cv.analyses.end(), needs) == cv.analyses.end())
            r.fail(node, "quantities", fmt::format("'{}' needs the {} analysis, which `analyses` leaves out; accepted: add \"{}\" to "
                                                   "`analyses`, or drop `analyses` (the quantities choose the analyses)", q, needs, needs));
        wants_stress = wants_stress || q == "peak_stress" || q.rfind("von_mises_max", 0) == 0 || q.rfind("s11_abs_max", 0) == 0;
        wants_span = wants_span || q == "peak_stress" || q.find("_span") != std::string::npos;
    }
    if (const toml::node* n = r.get("stress_span")) {
        const auto v = r.numbers(*n, "stress_span", 2, "[x0, x1] in m (blade frame X), x0 <= x1");
        if (!(v[0] <= v[1])) r.fail(n, "stress_span", "accepted: [x0, x1] in m with x0 <= x1 (x0 = x1: one station)");
        if (!wants_span)
            r.fail(n, "stress_span", "used only by the quantities \"von_mises_max_span\", \"s11_abs_max_span\" (group \"peak_stress\"), "
                                     "which `quantities` leaves out; accepted: add one of them, or remove stress_span");
        if (!analyses.empty() && std::find(cv.analyses.begin(), cv.analyses.end(), "static") == cv.analyses.end())
            r.fail(n, "stress_span", "the peak stress needs the static analysis, which `analyses` leaves out; accepted: add \"static\"");
        cv.stress_span = std::array<double, 2>{v[0], v[1]};
        cv.stress_span_location = fmt::format("{}:{}", file, n->source().begin.line);
    } else {
        for (const auto& [q, node] : quantities)
            if (q.find("_span") != std::string::npos)
                r.fail(node, "quantities", fmt::format("'{}' needs `stress_span = [x0, x1]` (m); accepted: give stress_span", q));
    }
    cv.stress_points = r.string("stress_points", std::string("nodes"), {"nodes", "gauss"});
    cv.stress_by_part = r.boolean("stress_by_part", false);
    if ((r.has("stress_points") || r.has("stress_by_part")) && !wants_stress) {
        const std::string key = r.has("stress_points") ? "stress_points" : "stress_by_part";
        r.fail(r.get(key), key, "used only by the peak-stress quantities, which `quantities` leaves out; accepted: add \"peak_stress\"");
    }
    r.finish();
}

// [wake]: free wake of `hover` (aero/free_wake.hpp).
void readWake(const toml::table& t, const std::string& file, WakeSection& w) {
    TableReader r(t, "wake", file);
    w.solution = r.string("solution", w.solution, {"relaxation", "time_marching"});
    w.azimuth_step_deg = r.number("azimuth_step_deg", w.azimuth_step_deg, 0.5, 45.0, false, "deg (divides 360)");
    w.turns = r.number("turns", w.turns, 0.0, 100.0, true, "revolutions of free wake");
    w.far_wake_turns = r.number("far_wake_turns", w.far_wake_turns, 0.0, 100.0, false, "revolutions");
    w.tip_vortex_fraction = r.number("tip_vortex_fraction", w.tip_vortex_fraction, 0.0, 1.5, true, "of max bound circulation");
    w.release_radius_ratio = r.number("release_radius_ratio", w.release_radius_ratio, 0.0, 0.99, false, "r/R");
    w.root_vortex = r.boolean("root_vortex", w.root_vortex);
    w.core_radius_over_chord = r.number("core_radius_over_chord", w.core_radius_over_chord, 0.0, 10.0, true, "r_c0 / chord (core_chord)");
    w.core_chord = r.string("core_chord", w.core_chord, {"mean", "tip"});
    w.core_growth = r.boolean("core_growth", w.core_growth);
    w.lamb_oseen_constant = r.number("lamb_oseen_constant", w.lamb_oseen_constant, 0.0, 100.0, true, "a (seed 002 eq. 2)");
    w.turbulent_viscosity_ratio =
        r.number("turbulent_viscosity_ratio", w.turbulent_viscosity_ratio, 0.0, 1e4, true, "delta (seed 002 eq. 2)");
    w.dynamic_viscosity = r.number("dynamic_viscosity", w.dynamic_viscosity, 0.0, 1.0, true, "Pa s");
    w.relaxation = r.number("relaxation", w.relaxation, 0.0, 1.0, true, "wake under-relaxation factor");
    w.circulation_relaxation = r.number("circulation_relaxation", w.circulation_relaxation, 0.0, 1.0, true, "-");
    w.tolerance = r.number("tolerance", w.tolerance, 0.0, 1.0, true, "RMS marker change / R");
    w.predictor_corrector = r.boolean("predictor_corrector", w.predictor_corrector);
    w.max_iterations = r.integer("max_iterations", w.max_iterations, 1, 100000);
    w.panels = r.integer("panels", w.panels, 2, 200);
    const double per_rev = 360.0 / w.azimuth_step_deg;
    if (std::abs(per_rev - std::round(per_rev)) > 1e-6)
        r.fail(r.get("azimuth_step_deg"), "azimuth_step_deg", "must divide 360 deg into whole steps (e.g. 5, 7.5, 10)");
    r.finish();
}

}  // namespace

namespace {

toml::table parseTomlFile(const std::filesystem::path& path, const std::string& what) {
    const std::string file = path.string();
    if (!std::filesystem::exists(path)) throw InputError(file + ": " + what + " not found");
    try {
        return toml::parse_file(file);
    } catch (const toml::parse_error& e) {
        throw InputError(fmt::format("{}:{}: TOML syntax error: {}", file, e.source().begin.line, e.description()));
    }
}

// [[blade]]: per blade, an optional overlay file (relative to the case's folder).
void readBladeOverlays(TableReader& top, const std::filesystem::path& path, std::vector<std::filesystem::path>& overlays) {
    const toml::node* n = top.get("blade");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables() || a->empty()) top.fail(n, "blade", "expected [[blade]] tables, one per blade");
    int i = 0;
    for (const auto& item : *a) {
        TableReader r(*item.as_table(), fmt::format("blade[{}]", i++), path.string());
        // A TOML file with this blade's [[material]], [mesh], [root], [[point_mass]] or [[rigid_body]], relative to the
        // case's folder; absent or "": the case's own blade.
        const std::string overlay = r.string("overlay", std::string());
        std::filesystem::path p;
        if (!overlay.empty()) {
            p = std::filesystem::path(overlay).is_absolute() ? std::filesystem::path(overlay) : path.parent_path() / overlay;
            if (!std::filesystem::exists(p)) r.fail(r.get("overlay"), "overlay", "file not found: " + p.string());
        }
        r.finish();
        overlays.push_back(p);
    }
}

// Recursive merge of an overlay into a base table (readBladeCase's rules). The overlay's nodes are moved, not
// copied: a toml++ copy drops the source position that the error messages quote.
void mergeTable(toml::table& base, toml::table& over) {
    auto named = [](const toml::array& a) {
        return a.is_array_of_tables() && std::all_of(a.begin(), a.end(), [](const toml::node& e) { return e.as_table()->get_as<std::string>("name"); });
    };
    for (auto&& [key, value] : over) {
        toml::node* target = base.get(key);
        if (value.is_table() && target && target->is_table()) {
            mergeTable(*target->as_table(), *value.as_table());
        } else if (value.is_array() && target && target->is_array() && named(*value.as_array()) && named(*target->as_array())) {
            toml::array& into = *target->as_array();
            for (toml::node& e : *value.as_array()) {
                const std::string name = **e.as_table()->get_as<std::string>("name");
                auto same = std::find_if(into.begin(), into.end(), [&](toml::node& b) { return **b.as_table()->get_as<std::string>("name") == name; });
                if (same == into.end()) into.push_back(std::move(e));
                else mergeTable(*same->as_table(), *e.as_table());
            }
        } else {
            base.insert_or_assign(key, std::move(value));
        }
    }
}

CaseFile readCase(const toml::table& root, const std::filesystem::path& path);

}  // namespace

CaseFile readCaseFile(const std::filesystem::path& path) { return readCase(parseTomlFile(path, "case file"), path); }

CaseFile readBladeCase(const CaseFile& c, int blade) {
    if (blade < 0 || blade >= static_cast<int>(c.blade_overlays.size()) || c.blade_overlays[blade].empty()) return c;
    const std::filesystem::path& overlay_path = c.blade_overlays[blade];
    toml::table root = parseTomlFile(c.path, "case file");
    toml::table overlay = parseTomlFile(overlay_path, "blade overlay");
    static const std::set<std::string> structural = {"material", "mesh", "root", "point_mass", "rigid_body"};
    for (auto&& [key, value] : overlay)
        if (!structural.count(std::string(key.str())))
            throw InputError(fmt::format("{}:{}: key '{}': not a blade property; a [[blade]] overlay accepts [[material]], [mesh], [root], "
                                         "[[point_mass]], [[rigid_body]] (the rotor, aerodynamics and analysis come from {})",
                                         overlay_path.string(), value.source().begin.line, key.str(), c.path.string()));
    mergeTable(root, overlay);
    CaseFile b = readCase(root, c.path);
    b.blade_overlays = c.blade_overlays;
    return b;
}

namespace {

CaseFile readCase(const toml::table& root, const std::filesystem::path& path) {
    const std::string file = path.string();
    CaseFile c;
    c.path = path;
    c.name = path.stem().string();
    TableReader top(root, "", file);
    c.title = top.string("title", c.name);

    if (const toml::table* t = top.subtable("stress")) {
        TableReader r(*t, "stress", file);
        if (r.has("temperature_c")) c.stress.temperature_c = r.number("temperature_c", 0.0, -273.15, 1000.0, false, "deg C");
        if (const toml::node* n = r.get("criteria")) {
            const toml::array* a = n->as_array();
            const std::string accepted = "an array of \"max_stress\", \"max_strain\", \"tsai_wu\", \"hashin\", \"von_mises\"";
            if (!a) r.fail(n, "criteria", "expected " + accepted);
            for (const auto& item : *a) {
                const auto name = item.value<std::string>();
                if (!name || !parseCriterion(*name)) r.fail(&item, "criteria", "unknown criterion; accepted: " + accepted);
                c.stress.criteria.push_back(*name);
            }
        }
        c.stress.cauchy = r.boolean("cauchy", false);
        c.stress.source = r.string("source", std::string("auto"), {"auto", "static", "azimuth_states"});
        c.stress.vtu_every = r.integer("vtu_every", 1, 0, 1000000);
        r.finish();
    }
    if (const toml::node* n = top.get("material")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) top.fail(n, "material", "expected [[material]] tables");
        int i = 0;
        for (const auto& item : *a) {
            Material m = readMaterial(*item.as_table(), file, i++, c.stress.temperature_c);
            if (c.materialIndex(m.name) >= 0)
                top.fail(&item, "material", "duplicate material name '" + m.name + "'");
            c.materials.push_back(std::move(m));
        }
    }

    const toml::table* mesh = top.subtable("mesh");
    if (!mesh) top.fail(nullptr, "mesh", "missing table [mesh]; accepted: a [mesh] table with kind, size, elements, material");
    {
        TableReader r(*mesh, "mesh", file);
        readMesh(*mesh, r, c.mesh, c.materials);
        const int idx = c.materialIndex(c.mesh.material);
        if (idx < 0 && c.mesh.kind == "box" && c.mesh.box.segments.empty()) {
            std::string names;
            for (const auto& m : c.materials) names += (names.empty() ? "" : ", ") + m.name;
            r.fail(r.get("material"), "material",
                   "no [[material]] named '" + c.mesh.material + "'; defined: " + (names.empty() ? "none" : names));
        }
        c.mesh.box.material = idx;
        for (std::size_t k = 0; k < c.mesh.segment_materials.size(); ++k) {
            const int m = c.materialIndex(c.mesh.segment_materials[k]);
            if (m < 0)
                throw InputError(fmt::format("{}: key 'mesh.segment[{}].material': no [[material]] named '{}'", file, k,
                                             c.mesh.segment_materials[k]));
            c.mesh.box.segments[k].material = m;
            if (const std::string& tube = c.mesh.segment_tube_materials[k]; !tube.empty()) {
                const int t = c.materialIndex(tube);
                if (t < 0)
                    throw InputError(fmt::format("{}: key 'mesh.segment[{}].tube_material': no [[material]] named '{}'", file, k, tube));
                c.mesh.box.segments[k].tube_material = t;
            }
        }
        r.finish();
    }
    if (const toml::table* t = top.subtable("root")) readRoot(*t, file, c.root);
    if (c.root.pitch_link && (c.mesh.kind != "box" || c.mesh.box.segments.empty() || !c.mesh.box.segments.front().hasTube()))
        throw InputError(fmt::format("{}: key 'root.pitch_link': a pitch link needs a torque tube ([mesh] kind = \"box\" with "
                                     "[[mesh.segment]] tube_size, tube_wall, tube_material on the first segments)", file));
    if (const toml::table* t = top.subtable("rotor")) {
        TableReader r(*t, "rotor", file);
        c.rotor.rpm = r.number("rpm", 0.0, 0.0, 1e6, false, "rev/min");
        c.rotor.hub_radius = r.number("hub_radius", 0.0, 0.0, kInf, false, "m");
        c.rotor.direction = r.string("direction", std::string("ccw"), {"ccw", "cw"});
        c.rotor.precone_deg = r.number("precone_deg", 0.0, -30.0, 30.0, false, "deg");
        r.finish();
    }
    if (const toml::table* t = top.subtable("modal")) {
        TableReader r(*t, "modal", file);
        c.modal.modes = r.integer("modes", 8, 1, 500);
        c.modal.shift_hz = r.number("shift_hz", 0.0, 0.0, kInf, false, "Hz, below the lowest wanted frequency");
        c.modal.coriolis = r.boolean("coriolis", false);
        c.modal.about_steady_state = r.boolean("about_steady_state", true);
        r.finish();
    }
    if (const toml::table* t = top.subtable("static")) {
        TableReader r(*t, "static", file);
        c.statics.tip_force = r.vector3("tip_force", c.statics.tip_force, "N");
        c.statics.tip_moment = r.vector3("tip_moment", c.statics.tip_moment, "N m");
        c.statics.nonlinear = r.boolean("nonlinear", true);
        c.statics.load_steps = r.integer("load_steps", 1, 1, 100000);
        c.statics.max_iterations = r.integer("max_iterations", 25, 1, 1000);
        c.statics.tolerance = r.number("tolerance", 1e-8, 0.0, 1.0, true, "relative residual |R|/|F|");
        r.finish();
    }
    if (const toml::table* t = top.subtable("fanplot")) readFanplot(*t, file, c.fanplot);
    if (const toml::table* t = top.subtable("convergence")) readConvergence(*t, file, c.convergence);
    if (const toml::node* n = top.get("rigid_body")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) top.fail(n, "rigid_body", "expected [[rigid_body]] tables");
        int i = 0;
        for (const auto& item : *a) {
            TableReader r(*item.as_table(), fmt::format("rigid_body[{}]", i++), file);
            RigidBodySpec b;
            b.mass = r.number("mass", std::nullopt, 0.0, kInf, true, "kg");
            b.center_of_gravity = r.vector3("center_of_gravity", b.center_of_gravity, "m");
            b.inertia = r.vector3("inertia", b.inertia, "kg m^2, principal about the CG along X, Y, Z");
            const Eigen::Vector3d& I = b.inertia;
            if ((I.array() < 0).any() || I.x() > I.y() + I.z() + 1e-12 * I.sum() || I.y() > I.x() + I.z() + 1e-12 * I.sum() ||
                I.z() > I.x() + I.y() + 1e-12 * I.sum())
                r.fail(r.get("inertia"), "inertia", "not a physical inertia: each must be >= 0 and at most the sum of the other two");
            r.finish();
            c.rigid_bodies.push_back(b);
        }
        if (c.root.kind != "joint") top.fail(n, "rigid_body", "rigid bodies ride on the root joint: set [root] kind = \"joint\"");
    }
    if (const toml::node* n = top.get("point_mass")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) top.fail(n, "point_mass", "expected [[point_mass]] tables");
        int i = 0;
        for (const auto& item : *a) {
            TableReader r(*item.as_table(), fmt::format("point_mass[{}]", i++), file);
            PointMassSpec p;
            p.mass = r.number("mass", std::nullopt, 0.0, kInf, true, "kg");
            p.position = r.vector3("position", p.position, "m (lumped on the nearest mesh node)");
            r.finish();
            c.point_masses.push_back(p);
        }
    }
    if (const toml::table* t = top.subtable("aero")) readAero(*t, path, c.aero);
    if (const toml::table* t = top.subtable("hover")) {
        TableReader r(*t, "hover", file);
        if (const toml::node* n = r.get("collective_deg")) {
            const auto v = r.numbers(*n, "collective_deg", 3, "[start, stop, step] in deg");
            if (v[1] < v[0] || v[2] <= 0) r.fail(n, "collective_deg", "expected start <= stop and step > 0");
            c.hover.collective_start_deg = v[0];
            c.hover.collective_stop_deg = v[1];
            c.hover.collective_step_deg = v[2];
        }
        c.hover.climb_velocity = r.number("climb_velocity", 0.0, 0.0, INFINITY, false, "m/s");
        r.finish();
    }
    if (const toml::table* t = top.subtable("wake")) readWake(*t, file, c.wake);
    if (const toml::table* t = top.subtable("flight")) readFlight(*t, file, c.flight);
    if (const toml::table* t = top.subtable("transient")) readTransient(*t, file, c.transient);
    if (const toml::table* t = top.subtable("trim")) {
        readTrim(*t, file, c.trim);
        c.trim_given = true;
    }
    if (const toml::table* t = top.subtable("coaxial")) readCoaxial(*t, file, c.coaxial);
    if (const toml::table* t = top.subtable("body")) readBody(*t, file, c.body);
    if (const toml::table* t = top.subtable("stability")) readStability(*t, file, c.stability);
    if (const toml::table* t = top.subtable("shake")) readShake(*t, file, c.shake);
    if (c.mesh.kind == "none" && c.rigid_bodies.empty() && !c.aero.given)
        throw InputError(file + ": [mesh] kind = \"none\" needs at least one [[rigid_body]] on a [root] kind = \"joint\"");
    readBladeOverlays(top, path, c.blade_overlays);
    if (!c.blade_overlays.empty() && static_cast<int>(c.blade_overlays.size()) != c.aero.blades)
        top.fail(top.get("blade"), "blade", fmt::format("{} [[blade]] tables for {} blades; accepted: one per blade ([aero] blades)",
                                                      c.blade_overlays.size(), c.aero.blades));
    top.finish();
    return c;
}

}  // namespace

}  // namespace rotor3d
