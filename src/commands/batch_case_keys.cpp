// The case-key reference (docs/case-keys.md), generated from the readers' own key table: TableReader
// reports every key a reader asks for (type, default, accepted values, unit) to a KeyRecorder while the
// bundled examples and the schema cases below (one per branch the examples leave out) are read. Keys a
// reader checks by hand (raw reads) are described by the reader's own message for a wrong value. The
// unit test tests/unit/test_case_keys_doc.cpp compares the committed file with this output.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "../case/table_reader.hpp"
#include "batch.hpp"
#include "commands.hpp"
#include "rotor3d/io/case_file.hpp"
#include "rotor3d/meshing/cad_blade.hpp"
#include "rotor3d/solver/root_joint.hpp"

namespace rotor3d {

namespace {

// One key use seen while reading one case.
struct Seen {
    KeyUse use;
    std::string raw_table;   // as the reader names it ("material[2]")
    std::string condition;   // the value of the table's `kind` in force ("" if none)
    int level = 0;           // 2 typed, 1 raw with an accepted text, 0 bare raw read
    bool present = false;
    int source = 0;          // index of the case read
};

// [N] -> [], and the six joint coordinates in two groups.
std::string normalTable(const std::string& table) {
    std::string t = std::regex_replace(table, std::regex("\\[[0-9]+\\]"), "[]");
    for (int k = 0; k < 6; ++k)
        if (t == std::string("root.") + RootJoint::dofName(k)) return k < 3 ? "root.tx / ty / tz" : "root.flap / lag / pitch";
    return t;
}

class Collector final : public KeyRecorder {
public:
    std::vector<Seen> seen;
    std::map<std::string, std::set<std::string>> kinds;  // normal table -> every `kind` value met
    int source = 0;
    void beginCase(int index) {
        kind_of_.clear();
        source = index;
    }
    void use(const KeyUse& u) noexcept override {
        Seen s;
        s.use = u;
        s.use.node = nullptr;
        s.raw_table = u.table;
        s.present = u.node != nullptr;
        s.level = u.typed ? 2 : u.accepted.empty() ? 0 : 1;
        if (!u.typed && u.node && u.node->is_array() && !u.node->as_array()->empty() && u.node->as_array()->is_array_of_tables())
            s.use.type = "array of tables";
        s.source = source;
        if (u.key != "kind") {
            if (const auto it = kind_of_.find(u.table); it != kind_of_.end()) s.condition = it->second;
        } else if (u.typed && u.type == "string" && !u.value.empty()) {
            kind_of_[u.table] = u.value;
            kinds[normalTable(u.table)].insert(u.value);
        }
        seen.push_back(std::move(s));
    }

private:
    std::map<std::string, std::string> kind_of_;
};

struct CaseSource {
    std::string label;                 // shown nowhere; for messages
    std::filesystem::path file;        // the case file read
};

// Schema cases: the branches the examples do not reach (kinds of material, mesh, airfoil, root; every
// optional table and key), each a valid case. @DIR@ is the scratch folder, @EXAMPLES@ the examples.
const char* kSchemaBox = R"TOML(title = "schema: box beam, every structural table"

[stress]
temperature_c = -20.0
criteria = ["max_stress", "max_strain", "tsai_wu", "hashin", "von_mises"]
cauchy = true

[[material]]
name = "iso"
kind = "isotropic"
E = 70e9
nu = 0.3
density = 2700.0

[material.allowables]
temperatures_c = [-50.0, 20.0]
tension = [300e6, 280e6]
compression = 250e6
tension_2 = 300e6
compression_2 = 250e6
tension_3 = 300e6
compression_3 = 250e6
shear_12 = 150e6
shear_13 = 150e6
shear_23 = 150e6
strain_tension = 0.01
strain_compression = 0.01
strain_tension_2 = 0.01
strain_compression_2 = 0.01
strain_tension_3 = 0.01
strain_compression_3 = 0.01
strain_shear = 0.02
strain_shear_13 = 0.02
strain_shear_23 = 0.02
cyclic_strain = 0.004

[[material]]
name = "ortho"
kind = "orthotropic"
E1 = 130e9
E2 = 9e9
E3 = 9e9
G12 = 5e9
G13 = 5e9
G23 = 3e9
nu12 = 0.3
nu13 = 0.3
nu23 = 0.45
density = 1550.0

[material.allowables]
tension = 1.5e9

[[material]]
name = "ti"
kind = "transversely_isotropic"
E1 = 130e9
E2 = 9e9
G12 = 5e9
nu12 = 0.3
nu23 = 0.45
density = 1550.0

[material.allowables]
tension = 1.5e9

[[material]]
name = "stiffness"
kind = "matrix"
D = [[94.23e9, 40.38e9, 40.38e9, 0.0, 0.0, 0.0],
     [40.38e9, 94.23e9, 40.38e9, 0.0, 0.0, 0.0],
     [40.38e9, 40.38e9, 94.23e9, 0.0, 0.0, 0.0],
     [0.0, 0.0, 0.0, 26.92e9, 0.0, 0.0],
     [0.0, 0.0, 0.0, 0.0, 26.92e9, 0.0],
     [0.0, 0.0, 0.0, 0.0, 0.0, 26.92e9]]
density = 2700.0

[material.allowables]
compression = 300e6

[mesh]
kind = "box"
size = [0.5, 0.04, 0.01]
origin = [0.0, -0.02, -0.005]
elements = [4, 1, 1]
twist_deg = 5.0
material = "iso"
axis1 = [1.0, 0.0, 0.0]
axis2 = [0.0, 1.0, 0.0]

[root]
kind = "joint"
hinge = [0.0, 0.0, 0.0]
sequence = "flap_lag_pitch"

[root.tx]
stiffness = 1e7
damping = 1.0
mass = 0.01
value = 0.0
value1c = 0.0
value1s = 0.0

[root.flap]
stiffness = 100.0
damping = 0.1
mass = 1e-4
free = true

[root.pitch]
value_deg = 2.0
value1c_deg = 0.5
value1s_deg = -0.5

[rotor]
rpm = 600.0
hub_radius = 0.05
direction = "cw"
precone_deg = 2.0

[modal]
modes = 4
shift_hz = 1.0
coriolis = true
about_steady_state = true

[static]
tip_force = [0.0, 0.0, 1.0]
tip_moment = [0.0, 0.0, 0.0]
nonlinear = true
load_steps = 2
max_iterations = 20
tolerance = 1e-8

[fanplot]
rpm = [0.0, 600.0, 300.0]
per_rev_lines = 4

[[fanplot.measured]]
rpm = 0.0
frequency_hz = 30.0
label = "flap1"

[convergence]
levels = 3
refine = [2, 1, 1]
analyses = ["static", "modal"]
quantities = ["frequencies", "tip_displacement", "root_loads", "peak_stress"]
stress_span = [0.2, 0.4]
stress_points = "nodes"
stress_by_part = false

[[rigid_body]]
mass = 0.1
center_of_gravity = [0.0, 0.0, 0.0]
inertia = [1e-4, 1e-4, 1e-4]

[[point_mass]]
mass = 0.01
position = [0.5, 0.0, 0.0]
)TOML";

const char* kSchemaSegments = R"TOML(title = "schema: box of segments, clamped root"

[[material]]
name = "iso"
kind = "isotropic"
E = 70e9
nu = 0.3
density = 2700.0

[mesh]
kind = "box"
origin = [0.0, -0.02, -0.005]

[[mesh.segment]]
length = 0.2
size = [0.04, 0.01]
elements = 2
material = "iso"

[[mesh.segment]]
length = 0.3
size = [0.03, 0.008]
elements = 2
material = "iso"

[root]
kind = "clamped"
hinge = [0.0, 0.0, 0.0]
sequence = "flap_lag_pitch"

[stress]
cauchy = false
)TOML";

const char* kSchemaAero = R"TOML(title = "schema: airloads from arrays, advance ratio, every transient and trim key"

[[material]]
name = "iso"
kind = "isotropic"
E = 70e9
nu = 0.3
density = 2700.0

[mesh]
kind = "box"
size = [0.5, 0.04, 0.01]
elements = [4, 1, 1]
material = "iso"

[root]
kind = "joint"

[root.pitch]
value_deg = 0.0

[rotor]
rpm = 1000.0

[aero]
blades = 2
radius = 0.5
density = 1.225
speed_of_sound = 340.0
tip_loss = true
root_loss = false
lift_slope = 6.0
cd0 = 0.01
r_over_R = [0.2, 1.0]
chord_over_R = [0.08, 0.08]
twist_deg = [0.0, 0.0]

[[aero.airfoil]]
r_over_R = 0.5
file = "@EXAMPLES@/mars_blade/clf5605_re20k.c81"

[hover]
collective_deg = [0.0, 10.0, 2.0]
climb_velocity = 0.0

[flight]
advance_ratio = 0.1
shaft_tilt_deg = 0.0
climb_velocity = 0.0
inflow = "uniform"

[transient]
revolutions = 2
azimuth_step_deg = 10.0
rho_inf = 0.8
max_iterations = 20
tolerance = 1e-6
modified_newton = true
rayleigh_mass = 0.0
rayleigh_stiffness = 0.0
aero = true
collective_deg = 5.0
cyclic_cos_deg = 0.0
cyclic_sin_deg = 0.0
periodic_tolerance = 1e-3
pulse_dof = "pitch"
pulse_amplitude = 1.0
pulse_start_rev = 0.5
pulse_duration_rev = 0.1
identify = ["flap"]
identify_revolutions = 1.0

[trim]
target = "thrust"
thrust_n = 10.0
mode = "wind_tunnel"
collective_deg = 5.0
cyclic_cos_deg = 0.0
cyclic_sin_deg = 0.0
max_iterations = 10
tolerance = 0.01
min_revolutions = 2
max_revolutions = 8
perturbation_deg = 0.5
)TOML";

const char* kSchemaTrimLoading = R"TOML(title = "schema: trim to a blade loading"

[mesh]
kind = "none"

[root]
kind = "joint"

[[rigid_body]]
mass = 0.1

[aero]
planform = "@EXAMPLES@/mars_blade/ingenuity_planform.csv"

[trim]
ct_over_sigma = 0.1
)TOML";

const char* kSchemaBladeAirfoils = R"TOML(title = "schema: blade of every airfoil kind, solid"

[[material]]
name = "foam"
kind = "isotropic"
E = 36e6
nu = 0.3
density = 32.0

[mesh]
kind = "blade"
radius = 0.6
blades = 2
pitch_axis = 0.25
trailing_edge_thickness_ratio = 0.002
thin_sections = "error"
refinement = [1, 1, 1]
material = "foam"

[[mesh.airfoil]]
name = "naca"
kind = "naca4"
digits = "0012"

[[mesh.airfoil]]
name = "round"
kind = "ellipse"
thickness = 0.5

[[mesh.airfoil]]
name = "plank"
kind = "rectangle"
thickness = 0.1

[[mesh.airfoil]]
name = "points"
kind = "file"
file = "@DIR@/naca0012.dat"

[mesh.stations]
r_R = [0.2, 0.5, 0.8, 1.0]
chord = [0.05, 0.05, 0.05, 0.05]
twist_deg = [0.0, 0.0, 0.0, 0.0]
thickness_ratio = [0.0, 0.0, 0.0, 0.0]
sweep = [0.0, 0.0, 0.0, 0.0]
droop = [0.0, 0.0, 0.0, 0.0]
airfoil = ["round", "plank", "naca", "points"]
)TOML";

const char* kSchemaFile = R"TOML(title = "schema: Gmsh mesh with materials per region"

[[material]]
name = "iso"
kind = "isotropic"
E = 70e9
nu = 0.3
density = 2700.0

[mesh]
kind = "file"
file = "@DIR@/cube.msh"
material = "iso"
axis1 = [1.0, 0.0, 0.0]
axis2 = [0.0, 1.0, 0.0]

[mesh.regions]
core = "iso"
)TOML";

const char* kSchemaSurface = R"TOML(title = "schema: surface (STL) blade cut at r/R stations"

[[material]]
name = "foam"
kind = "isotropic"
E = 36e6
nu = 0.3
density = 32.0

[mesh]
kind = "surface"
file = "@DIR@/blade.stl"
unit = "m"
samples = 128
radius = 0.605
material = "foam"

[mesh.stations]
r_R = [0.2, 0.6, 0.9]
)TOML";

// A unit cube, one hex27 in MSH 2.2 (Gmsh node order), physical volume "core".
std::string cubeMsh() {
    std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"core\"\n$EndPhysicalNames\n$Nodes\n27\n";
    const double xyz[27][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                               {.5, 0, 0}, {1, .5, 0}, {.5, 1, 0}, {0, .5, 0}, {.5, 0, 1}, {1, .5, 1}, {.5, 1, 1}, {0, .5, 1},
                               {0, 0, .5}, {1, 0, .5}, {1, 1, .5}, {0, 1, .5}, {.5, .5, 0}, {.5, 0, .5}, {1, .5, .5}, {.5, 1, .5},
                               {0, .5, .5}, {.5, .5, 1}, {.5, .5, .5}};
    for (int n = 0; n < 27; ++n) s += fmt::format("{} {} {} {}\n", n + 1, xyz[n][0], xyz[n][1], xyz[n][2]);
    s += "$EndNodes\n$Elements\n1\n1 12 2 1 1 1 2 3 4 5 6 7 8 9 12 17 10 18 11 19 20 13 16 14 15 21 22 25 23 24 26 27\n$EndElements\n";
    return s;
}

// NACA 0012 coordinates (Selig order: TE, upper, LE, lower, TE) from its thickness formula.
std::string naca0012() {
    std::string s = "NACA 0012\n";
    std::vector<std::pair<double, double>> upper;
    for (int k = 0; k <= 20; ++k) {
        const double x = 0.5 * (1 - std::cos(M_PI * k / 20));
        const double t = 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1015 * x * x * x * x);  // open trailing edge
        upper.emplace_back(x, t);
    }
    for (int k = 20; k >= 0; --k) s += fmt::format("{:.6f} {:.6f}\n", upper[k].first, upper[k].second);
    for (int k = 1; k <= 20; ++k) s += fmt::format("{:.6f} {:.6f}\n", upper[k].first, -upper[k].second);
    return s;
}

// ASCII STL of the ruled surface through station outlines, closed by fans at both ends.
void writeRuledStl(const std::filesystem::path& file, const std::vector<SectionOutline>& sections) {
    std::ofstream out(file);
    out << "solid blade\n";
    auto facet = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
        out << "facet normal 0 0 0\nouter loop\n";
        for (const auto* p : {&a, &b, &c}) out << fmt::format("vertex {:.9g} {:.9g} {:.9g}\n", p->x(), p->y(), p->z());
        out << "endloop\nendfacet\n";
    };
    auto point = [&](std::size_t s, std::size_t i) {
        const auto& q = sections[s].points[i % sections[s].points.size()];
        return Eigen::Vector3d(sections[s].x, q.x(), q.y());
    };
    const std::size_t n = sections.front().points.size();
    for (std::size_t s = 0; s + 1 < sections.size(); ++s)
        for (std::size_t i = 0; i < n; ++i) {
            facet(point(s, i), point(s, i + 1), point(s + 1, i + 1));
            facet(point(s, i), point(s + 1, i + 1), point(s + 1, i));
        }
    for (std::size_t s : {std::size_t{0}, sections.size() - 1}) {
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < n; ++i) centre += point(s, i) / static_cast<double>(n);
        for (std::size_t i = 0; i < n; ++i)
            s == 0 ? facet(centre, point(s, i + 1), point(s, i)) : facet(centre, point(s, i), point(s, i + 1));
    }
    out << "endsolid blade\n";
}

std::string replaced(std::string text, const std::string& token, const std::string& value) {
    for (std::size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + value.size()))
        text.replace(at, token.size(), value);
    return text;
}

// The accepted values of a key the reader checks by hand: its message for a value of the wrong type.
std::string probe(const std::filesystem::path& case_file, const std::string& raw_table, const std::string& key,
                  const std::filesystem::path& scratch) {
    toml::table root = toml::parse_file(case_file.string());
    batch::absolutizeFiles(root, case_file.parent_path());
    const std::string path = raw_table.empty() ? key : raw_table + "." + key;
    const toml::node* old = root.at_path(path).node();
    try {
        if (old && old->is_boolean()) batch::setCaseKey(root, path, toml::value<std::string>("?"));
        else batch::setCaseKey(root, path, toml::value<bool>(true));
    } catch (const InputError&) {
        return "";
    }
    const std::filesystem::path file = scratch / "probe.toml";
    { std::ofstream(file) << batch::tomlText(root); }
    try {
        readCaseFile(file);
    } catch (const InputError& e) {
        const std::string message = e.what();
        const std::string marker = "key '" + path + "': ";
        const auto at = message.find(marker);
        if (at == std::string::npos) return "";
        std::string what = message.substr(at + marker.size());
        if (const auto accepted = what.rfind("accepted: "); accepted != std::string::npos) what = what.substr(accepted + 10);
        else if (what.rfind("expected ", 0) == 0) what = what.substr(9);
        return what;
    }
    return "";
}

std::string cell(std::string text) {
    text = replaced(text, "|", "\\|");
    return replaced(text, "\n", " ");
}

std::string code(const std::string& text) {
    if (text.empty() || text == "required" || text == "derived" || text == "(optional)") return text;
    return "`" + text + "`";
}

}  // namespace

std::string caseKeysMarkdown(const std::filesystem::path& repo) {
    namespace fs = std::filesystem;
    const fs::path examples = fs::absolute(repo / "examples");
    if (!fs::is_directory(examples)) throw InputError(repo.string() + ": no examples/ folder: give the rotor3d repository");
    const fs::path scratch = fs::temp_directory_path() / fmt::format("rotor3d-keys-{}", static_cast<long long>(::getpid()));
    fs::create_directories(scratch);
    struct Cleanup {
        fs::path path;
        ~Cleanup() {
            std::error_code ec;
            fs::remove_all(path, ec);
        }
    } cleanup{scratch};

    // The cases read: every example case (not the sweep files), then the schema cases.
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(examples)) {
        if (entry.path().extension() != ".toml") continue;
        const toml::table t = toml::parse_file(entry.path().string());
        if (t.contains("sweep") || t.contains("command") || !t.contains("mesh")) continue;  // sweeps; [[blade]] overlays
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::ofstream(scratch / "cube.msh") << cubeMsh();
    std::ofstream(scratch / "naca0012.dat") << naca0012();
    {
        const CaseFile blade = readCaseFile(examples / "mars_blade" / "blade.toml");
        writeRuledStl(scratch / "blade.stl", bladeStationOutlines(blade.mesh.blade, 24));
    }
    int k = 0;
    for (const char* text : {kSchemaBox, kSchemaSegments, kSchemaAero, kSchemaTrimLoading, kSchemaBladeAirfoils, kSchemaFile, kSchemaSurface}) {
        const fs::path file = scratch / fmt::format("schema{}.toml", k++);
        std::ofstream(file) << replaced(replaced(text, "@DIR@", scratch.string()), "@EXAMPLES@", examples.string());
        files.push_back(file);
    }

    Collector collector;
    activeKeyRecorder() = &collector;
    struct Uninstall {
        ~Uninstall() { activeKeyRecorder() = nullptr; }
    } uninstall;
    for (std::size_t i = 0; i < files.size(); ++i) {
        collector.beginCase(static_cast<int>(i));
        try {
            readCaseFile(files[i]);
        } catch (const InputError& e) {
            throw InputError(std::string("key reference: a case of the walk does not read: ") + e.what());
        }
    }
    activeKeyRecorder() = nullptr;

    // Per documented key: the best-described uses per condition, grouped into rows.
    struct Row {
        std::string type, fallback, accepted, unit;
        std::set<std::string> conditions;
        std::set<std::string> fallbacks;
    };
    struct Key {
        std::string table, name;
        std::vector<const Seen*> uses;
    };
    std::vector<Key> keys;
    std::map<std::pair<std::string, std::string>, std::size_t> index;
    for (const Seen& s : collector.seen) {
        const auto id = std::make_pair(normalTable(s.raw_table), s.use.key);
        if (!index.count(id)) {
            index[id] = keys.size();
            keys.push_back({id.first, id.second, {}});
        }
        keys[index[id]].uses.push_back(&s);
    }
    const std::regex indexes("\\[[0-9]+\\]");
    auto baseText = [&](std::string text) {  // without the array-shape prefix of numbers() and number(item)
        static const std::regex shape("^(rows of [0-9]+ numbers: |[0-9]+ numbers: |numbers: )");
        return std::regex_replace(std::regex_replace(text, shape, ""), indexes, "[]");
    };
    auto typeUnion = [](std::string a, const std::string& b) {
        if (b.empty() || a == b || a.find(b) != std::string::npos) return a;
        return a.empty() ? b : a + " or " + b;
    };
    std::map<std::string, std::vector<std::pair<std::string, std::vector<Row>>>> sections;
    std::vector<std::string> section_order;
    for (const Key& key : keys) {
        int best_any = 0;
        std::map<std::string, int> best;  // per condition
        // A key looked at but absent, and then not read, in some case: optional, the default is not applied.
        std::map<std::pair<int, std::string>, std::pair<bool, bool>> instance;  // (case, table) -> (absent look, read)
        for (const Seen* s : key.uses) {
            best_any = std::max(best_any, s->level);
            best[s->condition] = std::max(best[s->condition], s->level);
            auto& i = instance[{s->source, s->raw_table}];
            if (s->level == 0 && !s->present) i.first = true;
            if (s->level > 0) i.second = true;
        }
        std::set<std::string> optional;
        for (const Seen* s : key.uses) {
            const auto& i = instance[{s->source, s->raw_table}];
            if (i.first && !i.second) optional.insert(s->condition);
        }
        std::map<std::string, std::vector<Row>> by_condition;
        std::string probed;
        bool probe_done = false;
        for (const auto& [condition, level] : best) {
            std::vector<const Seen*> uses;
            for (const Seen* s : key.uses)
                if (s->condition == condition && s->level == level && !(s->level == 0 && !s->present && best_any > 0)) uses.push_back(s);
            if (uses.empty()) continue;
            std::vector<Row>& rows = by_condition[condition];
            if (level == 2) {
                for (const Seen* s : uses) {
                    Row r{s->use.type, s->use.fallback, std::regex_replace(s->use.accepted, indexes, "[]"), s->use.unit, {}, {}};
                    const bool known = std::any_of(rows.begin(), rows.end(), [&](const Row& o) {
                        return o.type == r.type && o.fallback == r.fallback && o.accepted == r.accepted && o.unit == r.unit;
                    });
                    if (!known) rows.push_back(r);
                }
            } else if (level == 1) {  // one row: the required() text first, then the other shapes' texts
                Row r;
                std::vector<std::string> texts;
                auto addText = [&](const std::string& t) {  // a text already contained in another adds nothing
                    for (auto& other : texts) {
                        if (other.find(t) != std::string::npos) return;
                        if (t.find(other) != std::string::npos) {
                            other = t;
                            return;
                        }
                    }
                    texts.push_back(t);
                };
                for (const Seen* s : uses)
                    if (s->use.fallback == "required") {
                        r.fallback = "required";
                        addText(baseText(s->use.accepted));
                    }
                for (const Seen* s : uses) {
                    r.type = typeUnion(r.type, s->use.type);
                    addText(baseText(s->use.accepted));
                }
                for (const auto& t : texts) r.accepted += (r.accepted.empty() ? "" : "; ") + t;
                rows.push_back(r);
            } else {  // bare reads: the reader's own message for a value of the wrong type
                Row r;
                const Seen* example = uses.front();
                for (const Seen* s : uses) {
                    r.type = typeUnion(r.type, s->use.type);
                    if (s->present && !example->present) example = s;
                }
                if (!probe_done) {
                    probed = probe(files[example->source], example->raw_table, example->use.key, scratch);
                    probed = std::regex_replace(probed, std::regex(", got an? [a-z/]+$"), "");
                    probe_done = true;
                }
                r.accepted = probed.empty() ? "(checked by the reader; see the user guide)" : probed;
                rows.push_back(r);
            }
            if (optional.count(condition))  // read only when present: a default written in the reader is never used
                for (Row& r : rows)
                    if (level >= 1) r.fallback = "(optional)";
        }
        // Across conditions: the same description under several kinds is one row; a default that differs
        // from case to case is derived from other keys.
        std::vector<Row> merged;
        for (const auto& [condition, rows] : by_condition)
            for (const Row& r : rows) {
                bool joined = false;
                auto category = [](const std::string& f) { return f == "required" ? 1 : f == "(optional)" ? 2 : 0; };
                for (Row& m : merged)
                    if ((m.type == r.type || m.type.empty() || r.type.empty()) && m.accepted == r.accepted && m.unit == r.unit &&
                        category(m.fallback) == category(r.fallback)) {
                        m.conditions.insert(condition);
                        m.fallbacks.insert(r.fallback);
                        if (m.type.empty()) m.type = r.type;
                        joined = true;
                        break;
                    }
                if (!joined) {
                    Row n = r;
                    n.conditions = {condition};
                    n.fallbacks = {r.fallback};
                    merged.push_back(n);
                }
            }
        const std::set<std::string>& all = collector.kinds[key.table];
        for (Row& r : merged) {
            if (r.conditions.count("") || r.conditions == all) r.conditions.clear();
            r.fallback = r.fallbacks.size() > 1 ? "derived" : *r.fallbacks.begin();
        }
        if (!sections.count(key.table)) section_order.push_back(key.table);
        sections[key.table].emplace_back(key.name, merged);
    }
    std::sort(section_order.begin(), section_order.end());

    std::string md =
        "# rotor3d case keys\n\n"
        "<!-- Generated by `rotor3d keys .` from the readers' own key table; do not edit by hand.\n"
        "     Regenerate: build/rotor3d keys . > docs/case-keys.md (tests/unit/test_case_keys_doc.cpp checks it). -->\n\n"
        "Every key the case reader accepts, by table, as the reader itself declares it: type, default,\n"
        "accepted values or range (with the unit) and, where a key belongs to one `kind` of its table, that\n"
        "kind. Default \"required\": the key must be given (where its table or kind is used); \"(optional)\":\n"
        "the key may be left out and is then not used (docs/user-guide.md says what happens instead);\n"
        "\"derived\": computed from other keys or files; blank: see accepted. Tables written `material[]` are\n"
        "arrays of tables (`[[material]]`). Any other key is an error (exit code 2), as is a wrong type or a\n"
        "value out of range; the message names the file, the line and the key. The user guide\n"
        "(docs/user-guide.md) explains what the keys mean; sweep files of `rotor3d batch` are described there.\n";
    for (const std::string& table : section_order) {
        md += "\n## " + (table.empty() ? std::string("top level") : "`[" + table + "]`") + "\n\n";
        md += "| key | type | default | accepted | unit | when |\n|---|---|---|---|---|---|\n";
        for (const auto& [name, rows] : sections[table])
            for (const Row& r : rows) {
                std::string when;
                for (const auto& c : r.conditions) when += (when.empty() ? "kind = " : ", ") + ("\"" + c + "\"");
                md += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", name, cell(r.type), cell(code(r.fallback)), cell(r.accepted),
                                  cell(r.unit), cell(when));
            }
    }
    return md;
}

}  // namespace rotor3d
