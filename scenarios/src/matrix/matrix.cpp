#include "debrisflow/scenarios/matrix.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../case/toml_section.hpp"

namespace debrisflow {

namespace fs = std::filesystem;

std::vector<MatrixGroup> subset_groups(const std::vector<std::string>& candidates, const std::string& prefix) {
    std::vector<MatrixGroup> out;
    const std::size_t n = candidates.size();
    std::vector<std::size_t> pick;
    // subsets of size k in lexicographic order of positions
    for (std::size_t k = 0; k <= n; ++k) {
        pick.resize(k);
        for (std::size_t i = 0; i < k; ++i) pick[i] = i;
        while (true) {
            MatrixGroup g;
            g.name = prefix + std::to_string(out.size());
            for (std::size_t i : pick) g.structures.push_back(candidates[i]);
            for (std::size_t i = 0; i < k; ++i) g.label += (i ? "+" : "") + candidates[pick[i]];
            if (k == 0) g.label = "none";
            out.push_back(g);
            // next combination
            std::size_t i = k;
            while (i > 0 && pick[i - 1] == n - k + i - 1) --i;
            if (i == 0) break;
            ++pick[i - 1];
            for (std::size_t j = i; j < k; ++j) pick[j] = pick[j - 1] + 1;
        }
    }
    return out;
}

namespace {

std::string resolve(const std::string& file, const std::string& rel) {
    const fs::path p(rel);
    return p.is_absolute() ? rel : (fs::path(file).parent_path() / p).lexically_normal().string();
}

// A swept value as the case file writes it: a float as its shortest text that reads back to the
// same double (0.8, not 0.80000000000000004; 1.0 keeps its ".0"), so group names stay readable.
std::string value_text(const toml::node& n) {
    std::ostringstream s;
    if (n.is_string()) {
        s << '"' << *n.value<std::string>() << '"';
    } else if (const auto d = n.value_exact<double>(); d && std::isfinite(*d)) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, *d);
        std::string t(buf, r.ptr);
        if (t.find_first_of(".e") == std::string::npos) t += ".0";
        s << t;
    } else {
        n.visit([&](auto&& v) { s << v; });
    }
    return s.str();
}

bool valid_group_name(const std::string& s) {
    if (s.empty() || s.size() > 64) return false;
    for (char ch : s)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')) return false;
    return s != "." && s != "..";
}

}  // namespace

MatrixDefinition load_matrix(const std::string& path, const std::vector<std::string>& overrides, bool check_groups,
                             double max_memory_bytes) {
    std::ifstream in(path);
    if (!in) throw CaseError(path + ": cannot open the matrix file (missing or unreadable)");
    std::stringstream text;
    text << in.rdbuf();
    toml::table root = parse_toml(text.str(), path);
    if (!root.contains("matrix") && (root.contains("numerics") || root.contains("material") || root.contains("terrain")))
        throw CaseError(path + ": is a scenario (case) file, not a matrix file (it has no [matrix] table): run it with "
                               "`debrisflow run " + path + " --out DIR`, or give `matrix` a file whose [matrix] base names it");
    for (const auto& [k, v] : root) {
        const std::string key(k.str());
        if (key != "matrix" && key != "subsets" && key != "group" && key != "sweep")
            throw CaseError(path + ": unknown key '" + key + "' (known tables: matrix, subsets, group, sweep)");
    }
    MatrixDefinition m;
    m.source = path;
    m.overrides = overrides;
    m.max_memory_bytes = max_memory_bytes;
    Section mat = section(root, "matrix", path, true);
    m.name = mat.string_or("name", fs::path(path).stem().string(), {});
    m.base = resolve(path, mat.string_or("base", "", {}));
    if (!fs::exists(m.base)) mat.fail("base", "an existing scenario file (" + m.base + " is missing)");
    try {  // a matrix named as the base (or this file itself) is a matrix, not a scenario
        if (toml::parse_file(m.base).contains("matrix"))
            mat.fail("base", "a scenario (case) file; " + m.base + " is a matrix file (it has a [matrix] table)");
    } catch (const toml::parse_error&) {
        // a malformed base is named when it is loaded as a scenario below
    }
    const auto sets = mat.strings("set", {}, {});  // before the command line's, in their order
    m.overrides.insert(m.overrides.begin(), sets.begin(), sets.end());
    const std::string baseline = mat.has("baseline") ? mat.string_or("baseline", "", {}) : "";
    std::vector<std::string> rank;
    if (mat.has("rank_by")) {
        const toml::array* a = mat.node("rank_by")->as_array();
        if (!a || a->empty()) mat.fail("rank_by", "an array of comparison column names (\"-name\" ranks larger first)");
        for (const auto& e : *a) {
            auto s = e.value_exact<std::string>();
            if (!s || s->empty()) mat.fail("rank_by", "an array of comparison column names");
            rank.push_back(*s);
        }
    }
    mat.reject_unknown();

    const int kinds = root.contains("subsets") + root.contains("group") + root.contains("sweep");
    if (kinds != 1)
        throw CaseError(path + ": expected exactly one of [subsets], [[group]] or [sweep] (found " + std::to_string(kinds) + ")");
    if (root.contains("subsets")) {
        m.kind = "subsets";
        Section s = section(root, "subsets", path, true);
        const toml::node* n = s.node("candidates");
        const toml::array* a = n ? n->as_array() : nullptr;
        if (!a || a->empty() || a->size() > 10) s.fail("candidates", "an array of 1 to 10 structure names");
        for (const auto& e : *a) {
            auto v = e.value_exact<std::string>();
            if (!v) s.fail("candidates", "an array of structure names (strings)");
            if (std::find(m.optional.begin(), m.optional.end(), *v) != m.optional.end())
                s.fail("candidates", "distinct names, \"" + *v + "\" appears twice");
            m.optional.push_back(*v);
        }
        const std::string prefix = s.string_or("prefix", "G", {});
        s.reject_unknown();
        m.groups = subset_groups(m.optional, prefix);
    } else if (root.contains("group")) {
        m.kind = "groups";
        int k = 0;
        for (const toml::table* t : array_of_tables(root, "group", path)) {
            Section s(t, "group[" + std::to_string(k++) + "]", path);
            MatrixGroup g;
            g.name = s.string_or("name", "", {});
            for (const auto& st : s.strings("structures", {}, {})) {
                if (std::find(g.structures.begin(), g.structures.end(), st) != g.structures.end())
                    s.fail("structures", "distinct names, \"" + st + "\" appears twice");
                g.structures.push_back(st);
                if (std::find(m.optional.begin(), m.optional.end(), st) == m.optional.end()) m.optional.push_back(st);
            }
            g.overrides = s.strings("set", {}, {});
            std::set<std::string> keys;  // one value per key (a second would win silently)
            for (const auto& o : g.overrides)
                if (!keys.insert(override_key(o)).second) s.fail("set", "each key once; '" + override_key(o) + "' is set twice");
            g.label = s.has("label") ? s.string_or("label", "", {}) : "";
            if (g.label.empty()) {
                for (std::size_t i = 0; i < g.structures.size(); ++i) g.label += (i ? "+" : "") + g.structures[i];
                if (g.structures.empty()) g.label = "none";
            }
            s.reject_unknown();
            m.groups.push_back(g);
        }
        if (m.groups.empty()) throw CaseError(path + ": key 'group': expected at least one [[group]]");
    } else {
        m.kind = "sweep";
        Section s = section(root, "sweep", path, true);
        const std::string key = s.string_or("key", "", {});
        if (key.find('.') == std::string::npos) s.fail("key", "a scenario key as table.key, e.g. \"physics.slope_deg\"");
        const toml::node* n = s.node("values");
        const toml::array* a = n ? n->as_array() : nullptr;
        if (!a || a->empty()) s.fail("values", "a non-empty array of values for " + key);
        const std::string prefix = s.string_or("prefix", key.substr(key.rfind('.') + 1) + "_", {});
        for (const auto& o : m.overrides)  // the sweep's value comes last in every group: it would win
            if (override_key(o) == key)
                s.fail("key", "a key no --set or matrix set also gives: '" + o + "' would be overridden by the sweep in "
                              "every group; drop it, or sweep another key");
        std::set<std::string> seen;
        std::map<double, std::string> numbers;  // 2 and 2.0 are one value
        for (const auto& e : *a) {
            MatrixGroup g;
            const std::string v = value_text(e);
            if (!seen.insert(v).second) s.fail("values", "distinct values for " + key + "; " + v + " comes twice");
            if (e.is_number()) {
                const auto [it, fresh] = numbers.emplace(e.value<double>().value_or(0.0), v);
                if (!fresh) s.fail("values", "distinct values for " + key + "; " + it->second + " and " + v + " are the same number");
            }
            std::string clean = v;
            clean.erase(std::remove(clean.begin(), clean.end(), '"'), clean.end());
            g.name = prefix + clean;
            g.overrides = {key + "=" + v};
            g.label = key + " = " + clean;
            m.groups.push_back(g);
        }
        s.reject_unknown();
    }
    std::set<std::string> names;
    for (const auto& g : m.groups) {
        if (!valid_group_name(g.name))
            throw CaseError(path + ": group name '" + g.name + "': expected letters, digits, '_', '-' or '.' (it names a folder)");
        if (!names.insert(g.name).second) throw CaseError(path + ": group name '" + g.name + "' is used twice");
    }
    m.baseline = baseline.empty() ? m.groups.front().name : baseline;
    if (!names.count(m.baseline)) throw CaseError(path + ": key 'matrix.baseline': expected one of the group names, got \"" + m.baseline + "\"");
    for (const auto& r : rank) m.rank.push_back({r[0] == '-' ? r.substr(1) : r, r[0] == '-'});
    m.input_files.push_back(fs::absolute(path).lexically_normal().string());
    if (check_groups) {
        // every group's scenario loads, and the ranking names columns some group will have
        std::set<std::string> columns = {"inundated_area_m2", "protected_zone_inundated_area_m2", "intensity_high_m2",
                                         "intensity_medium_m2", "intensity_low_m2", "deposit_volume_m3",
                                         "max_deposit_depth_m", "runout_m", "max_front_velocity_ms", "outflow_mass_kg",
                                         "mass_error"};
        for (auto& g : m.groups) {
            try {
                const CaseDefinition c = group_case(m, g);
                g.inputs = c.inputs_fingerprint;
                for (const auto& f : c.input_files)
                    if (std::find(m.input_files.begin(), m.input_files.end(), f) == m.input_files.end()) m.input_files.push_back(f);
                for (const auto& sec : c.monitors.sections)
                    for (const char* k : {"_Qm_m3s", "_t0_s", "_volume_m3"}) columns.insert(sec.name + k);
                for (const auto& f : c.monitors.faces)
                    for (const char* k : {"_peak_force_N", "_peak_pressure_Pa"}) columns.insert(f.body + k);
                if (c.terrain)
                    for (const auto& b : c.terrain->built) {
                        if (b.body >= 0)
                            for (const char* k : {"_peak_force_N", "_peak_pressure_Pa"}) columns.insert(b.name + k);
                        if (b.type == "check_dam")
                            for (const char* k : {"_filtered_force_N", "_face_pressure_Pa"}) columns.insert(b.name + k);
                        columns.insert(b.name + "_retained_m3");
                        if (b.type != "check_dam") columns.insert(b.name + "_mean_deposit_m");
                    }
            } catch (const CaseError& e) {
                throw CaseError(std::string(e.what()) + " (in group " + g.name + " of " + path + ")");
            }
        }
        for (const auto& k : m.rank)
            if (!columns.count(k.column)) {
                std::string known;
                for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
                throw CaseError(path + ": key 'matrix.rank_by': no group has a column '" + k.column + "' (columns: " + known + ")");
            }
    }
    return m;
}

const MatrixGroup& find_group(const MatrixDefinition& m, const std::string& name) {
    const auto it = std::find_if(m.groups.begin(), m.groups.end(), [&](const MatrixGroup& g) { return g.name == name; });
    if (it != m.groups.end()) return *it;
    std::string names;
    for (std::size_t k = 0; k < m.groups.size() && k < 20; ++k) names += (k ? ", " : "") + m.groups[k].name;
    if (m.groups.size() > 20) names += ", ... (" + std::to_string(m.groups.size()) + " in all)";
    throw CaseError(m.source + ": no group named '" + name + "' (its groups: " + names + ")");
}

CaseDefinition group_case(const MatrixDefinition& m, const MatrixGroup& g) {
    std::vector<std::string> without;
    for (const auto& s : m.optional)
        if (std::find(g.structures.begin(), g.structures.end(), s) == g.structures.end()) without.push_back(s);
    std::vector<std::string> overrides = m.overrides;
    overrides.insert(overrides.end(), g.overrides.begin(), g.overrides.end());
    CaseDefinition c = load_case(m.base, overrides, &without, m.max_memory_bytes);
    c.name = m.name + "/" + g.name;
    // every structure the group keeps is one the base scenario defines (a structure every group
    // names is never dropped, so the drop does not check it)
    std::set<std::string> present;
    if (c.terrain)
        for (const auto& b : c.terrain->built) present.insert(b.name);
    for (const auto& n : c.body_names()) present.insert(n);
    for (const auto& st : g.structures)
        if (!present.count(st)) {
            std::string known;
            for (const auto& n : present) known += (known.empty() ? "" : ", ") + n;
            throw CaseError(m.source + ": group '" + g.name + "' names structure '" + st + "', which the base scenario " + m.base +
                            " does not define (it defines: " + (known.empty() ? "none" : known) + ")");
        }
    return c;
}

namespace {

// A completed group's figures into its row (every column the comparison has).
void fill_row(ComparisonRow& r, const RunSummary& s) {
    for (const auto& e : s.sections) {
        r.values[column::peak_discharge(e.name)] = e.peak_discharge_m3s;
        r.values[column::arrival_time(e.name)] = e.arrival_time_s;
        r.values[column::section_volume(e.name)] = e.volume_m3;
    }
    for (const auto& e : s.structures) {
        if (r.values.count(column::peak_force(e.name))) {
            r.values[column::peak_force(e.name)] = e.peak_force_N;
            r.values[column::peak_pressure(e.name)] = e.peak_pressure_Pa;
        }
        if (e.design && r.values.count(column::filtered_force(e.name))) {
            r.values[column::filtered_force(e.name)] = e.design->filtered_peak_force_N;
            r.values[column::face_pressure(e.name)] = e.design->face_pressure_Pa;
        }
        if (r.values.count(column::retained(e.name))) r.values[column::retained(e.name)] = e.retained_volume_m3;
        if (r.values.count(column::mean_deposit(e.name))) r.values[column::mean_deposit(e.name)] = e.mean_deposit_depth_m;
    }
    r.values[column::kInundatedArea] = s.inundated_area_m2;
    r.values[column::kDepositVolume] = s.deposit_volume_m3;
    r.values[column::kMaxDepositDepth] = s.max_deposit_depth_m;
    r.values[column::kRunout] = s.runout_m;
    r.values[column::kMaxFrontVelocity] = s.max_front_velocity_ms;
    // what left the area: removed, and beyond its edge at the end (falling off the terrain)
    r.values[column::kOutflowMass] =
        s.outflow_mass_kg ? std::optional<double>(*s.outflow_mass_kg + s.outside_area_kg.value_or(0.0)) : std::nullopt;
    r.values[column::kMassError] = s.mass_error;
    if (s.protected_zone) r.values[column::kProtectedZoneArea] = s.protected_zone->inundated_area_m2;
    if (s.intensity_area) {
        r.values[column::kIntensityHigh] = s.intensity_area->high_m2;
        r.values[column::kIntensityMedium] = s.intensity_area->medium_m2;
        r.values[column::kIntensityLow] = s.intensity_area->low_m2;
    }
}

}  // namespace

Comparison compare_groups(const MatrixDefinition& m, const std::vector<RunSummary>& summaries) {
    // columns in a stable order: sections (in the order of the first summary that has them),
    // then structures, then the areas
    Comparison cmp;
    cmp.matrix = m.name;
    cmp.kind = m.kind;
    cmp.baseline = m.baseline;
    std::vector<std::string> retained, deposit, designed;
    auto add = [](std::vector<std::string>& v, const std::string& s) {
        if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
    };
    for (const auto& s : summaries) {
        for (const auto& e : s.sections) add(cmp.sections, e.name);
        for (const auto& e : s.structures) {
            if (e.peak_force_N) add(cmp.structures, e.name);
            if (e.design) add(designed, e.name);
            if (e.retained_volume_m3) add(retained, e.name);
            if (e.mean_deposit_depth_m) add(deposit, e.name);
        }
    }
    auto& columns = cmp.columns;
    for (const auto& s : cmp.sections)
        for (const auto& c : {column::peak_discharge(s), column::arrival_time(s), column::section_volume(s)}) columns.push_back(c);
    for (const auto& s : cmp.structures)
        for (const auto& c : {column::peak_force(s), column::peak_pressure(s)}) columns.push_back(c);
    for (const auto& s : designed)
        for (const auto& c : {column::filtered_force(s), column::face_pressure(s)}) columns.push_back(c);
    for (const auto& s : retained) columns.push_back(column::retained(s));
    for (const auto& s : deposit) columns.push_back(column::mean_deposit(s));
    for (const char* k : {column::kInundatedArea, column::kProtectedZoneArea, column::kIntensityHigh,
                          column::kIntensityMedium, column::kIntensityLow, column::kDepositVolume,
                          column::kMaxDepositDepth, column::kRunout, column::kMaxFrontVelocity, column::kOutflowMass,
                          column::kMassError})
        columns.push_back(k);

    for (std::size_t gi = 0; gi < m.groups.size(); ++gi) {
        const RunSummary missing = [] {
            RunSummary r;
            r.status = "missing";
            return r;
        }();
        const RunSummary& s = gi < summaries.size() ? summaries[gi] : missing;
        ComparisonRow r;
        for (const auto& c : columns) r.values[c] = std::nullopt;
        r.group = m.groups[gi].name;
        r.label = m.groups[gi].label;
        r.status = s.status.empty() ? "missing" : s.status;
        // a group that did not complete (unstable, interrupted, missing) has no figures: its
        // summary's are those of where it stopped, not a result to compare or rank
        if (r.status == "completed") fill_row(r, s);
        cmp.rows.push_back(r);
    }
    // change against the baseline
    const auto base_it = std::find_if(cmp.rows.begin(), cmp.rows.end(), [&](const ComparisonRow& r) { return r.group == m.baseline; });
    for (auto& r : cmp.rows)
        for (const auto& c : columns) {
            const auto a = r.value(c), b = base_it->value(c);
            r.change[c] = std::nullopt;
            r.change_pct[c] = std::nullopt;
            if (!a || !b) continue;
            r.change[c] = *a - *b;
            if (*b != 0.0) r.change_pct[c] = 100.0 * (*a - *b) / *b;
        }
    // ranking
    std::vector<RankKey> keys = m.rank;
    if (keys.empty()) {
        const bool zone = std::any_of(cmp.rows.begin(), cmp.rows.end(),
                                      [](const ComparisonRow& r) { return r.value(column::kProtectedZoneArea).has_value(); });
        keys.push_back({zone ? column::kProtectedZoneArea : column::kInundatedArea, false});
        if (!cmp.sections.empty()) keys.push_back({column::peak_discharge(cmp.sections.back()), false});
    }
    for (const auto& k : keys)
        if (std::find(columns.begin(), columns.end(), k.column) == columns.end()) {
            std::string known;
            for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
            throw CaseError(m.source + ": key 'matrix.rank_by': unknown column '" + k.column + "' (columns: " + known + ")");
        }
    // ties: two groups whose ranked figures all differ by less than the figures' resolution
    // (the coarsest run's) share a rank
    double dp = 0, h = 0, interval = 0;
    for (const auto& s : summaries) {
        dp = std::max(dp, s.dp_m);
        h = std::max(h, s.smoothing_length_m);
        interval = std::max(interval, s.monitor_interval_s.value_or(0.0));
    }
    for (const auto& k : keys) cmp.tie_tolerance[k.column] = ranking_resolution(k.column, dp, h, interval);
    // a before b on the first ranked figure where they differ by more than the tolerance
    // (missing values last): exact order with tolerance 0, the ranks with the resolution
    auto better = [&](std::size_t a, std::size_t b, bool tolerant) {
        for (const auto& k : keys) {
            const auto x = cmp.rows[a].value(k.column), y = cmp.rows[b].value(k.column);
            if (!x || !y) {
                if (x.has_value() != y.has_value()) return x.has_value();
                continue;
            }
            if (std::abs(*x - *y) <= (tolerant ? cmp.tie_tolerance[k.column] : 0.0)) continue;
            return k.descending ? *x > *y : *x < *y;
        }
        return false;
    };
    std::vector<std::size_t> order;  // the completed groups only; the others keep rank 0 (none)
    for (std::size_t i = 0; i < cmp.rows.size(); ++i)
        if (cmp.rows[i].status == "completed") order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return better(a, b, false); });
    // a group's rank: one more than the number of groups better than it beyond the resolution
    for (std::size_t k = 0; k < order.size(); ++k) {
        std::size_t ahead = 0;
        for (std::size_t j = 0; j < order.size(); ++j) ahead += better(order[j], order[k], true);
        cmp.rows[order[k]].rank = ahead + 1;
        cmp.ranking.push_back(cmp.rows[order[k]].group);
    }
    for (const auto& k : keys) cmp.rank_by.push_back((k.descending ? "-" : "") + k.column);
    return cmp;
}

}  // namespace debrisflow
