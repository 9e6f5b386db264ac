#include "debrisflow/reporting/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <sstream>

#include <nlohmann/json.hpp>

namespace debrisflow {

using nlohmann::json;

namespace column {
std::string peak_discharge(const std::string& s) { return s + "_Qm_m3s"; }
std::string arrival_time(const std::string& s) { return s + "_t0_s"; }
std::string section_volume(const std::string& s) { return s + "_volume_m3"; }
std::string peak_force(const std::string& s) { return s + "_peak_force_N"; }
std::string peak_pressure(const std::string& s) { return s + "_peak_pressure_Pa"; }
std::string filtered_force(const std::string& s) { return s + "_filtered_force_N"; }
std::string face_pressure(const std::string& s) { return s + "_face_pressure_Pa"; }
std::string retained(const std::string& s) { return s + "_retained_m3"; }
std::string mean_deposit(const std::string& s) { return s + "_mean_deposit_m"; }
}  // namespace column

double ranking_resolution(const std::string& c, double dp, double h, double interval) {
    auto ends = [&](const char* tail) {
        const std::string t(tail);
        return c.size() >= t.size() && c.compare(c.size() - t.size(), t.size(), t) == 0;
    };
    if (ends("_m2")) return M_PI * 4 * h * h;
    if (ends("_m3")) return dp * dp * dp;
    if (ends("_m3s")) return interval > 0 ? dp * dp * dp / interval : 0.0;
    if (ends("_s")) return interval;
    if (ends("_m")) return dp;
    return 0.0;
}

std::optional<double> ComparisonRow::value(const std::string& c) const {
    const auto it = values.find(c);
    return it == values.end() ? std::nullopt : it->second;
}

namespace {

constexpr const char* kFixed[] = {"group", "label", "status"};

json values_json(const ColumnValues& v, const std::vector<std::string>& columns) {
    json o = json::object();
    for (const auto& c : columns) {
        const auto it = v.find(c);
        o[c] = it != v.end() && it->second ? json(*it->second) : json(nullptr);
    }
    return o;
}
ColumnValues values_of(const json& o, const std::vector<std::string>& columns) {
    ColumnValues v;
    for (const auto& c : columns)
        v[c] = o.contains(c) && o[c].is_number() ? std::optional<double>(o[c].get<double>()) : std::nullopt;
    return v;
}

}  // namespace

void to_json(json& j, const Comparison& c) {
    std::vector<std::string> all(std::begin(kFixed), std::end(kFixed));
    all.insert(all.end(), c.columns.begin(), c.columns.end());
    json rows = json::array();
    for (const auto& r : c.rows) {
        json o = values_json(r.values, c.columns);
        o["group"] = r.group;
        o["label"] = r.label;
        o["status"] = r.status;
        o["rank"] = r.rank;
        o["change"] = values_json(r.change, c.columns);
        o["change_pct"] = values_json(r.change_pct, c.columns);
        rows.push_back(o);
    }
    j = {{"matrix", c.matrix},     {"kind", c.kind},         {"baseline", c.baseline},
         {"rank_by", c.rank_by},   {"columns", all},         {"sections", c.sections},
         {"structures", c.structures}, {"rows", rows},       {"ranking", c.ranking},
         {"tie_tolerance", c.tie_tolerance}};
}

void from_json(const json& j, Comparison& c) {
    c = Comparison{};
    c.matrix = j.at("matrix").get<std::string>();
    c.kind = j.at("kind").get<std::string>();
    c.baseline = j.at("baseline").get<std::string>();
    c.rank_by = j.at("rank_by").get<std::vector<std::string>>();
    for (const auto& col : j.at("columns").get<std::vector<std::string>>())
        if (std::find(std::begin(kFixed), std::end(kFixed), col) == std::end(kFixed)) c.columns.push_back(col);
    c.sections = j.at("sections").get<std::vector<std::string>>();
    c.structures = j.at("structures").get<std::vector<std::string>>();
    for (const auto& o : j.at("rows")) {
        ComparisonRow r;
        r.group = o.at("group").get<std::string>();
        r.label = o.at("label").get<std::string>();
        r.status = o.at("status").get<std::string>();
        r.rank = o.value("rank", std::size_t{0});
        r.values = values_of(o, c.columns);
        if (o.contains("change")) r.change = values_of(o["change"], c.columns);
        if (o.contains("change_pct")) r.change_pct = values_of(o["change_pct"], c.columns);
        c.rows.push_back(r);
    }
    c.ranking = j.at("ranking").get<std::vector<std::string>>();
    if (j.contains("tie_tolerance")) c.tie_tolerance = j["tie_tolerance"].get<std::map<std::string, double>>();
}

std::string comparison_csv(const Comparison& c) {
    std::ostringstream o;
    o.precision(8);
    o << "rank";
    for (const char* f : kFixed) o << "," << f;
    for (const auto& k : c.columns) o << "," << k;
    for (const auto& k : c.columns) o << ",delta_" << k;
    for (const auto& k : c.columns) o << ",pct_" << k;
    o << "\n";
    auto text = [](const std::string& t) {  // RFC 4180: quoted when it holds a comma, a quote or a line break
        if (t.find_first_of(",\"\n") == std::string::npos) return t;
        std::string q = "\"";
        for (char ch : t) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return q + "\"";
    };
    auto number = [](const ColumnValues& v, const std::string& k) {
        const auto it = v.find(k);
        if (it == v.end() || !it->second) return std::string();
        std::ostringstream s;
        s.precision(8);
        s << *it->second;
        return s.str();
    };
    for (const auto& r : c.rows) {
        o << (r.rank > 0 ? std::to_string(r.rank) : std::string()) << "," << text(r.group) << "," << text(r.label) << "," << text(r.status);
        for (const auto& k : c.columns) o << "," << number(r.values, k);
        for (const auto& k : c.columns) o << "," << number(r.change, k);
        for (const auto& k : c.columns) o << "," << number(r.change_pct, k);
        o << "\n";
    }
    return o.str();
}

std::optional<Convergence> convergence_study(const Comparison& c, const std::vector<double>& dp,
                                             const std::vector<double>& h, const std::vector<double>& interval,
                                             double tolerance) {
    const std::size_t n = c.rows.size();
    if (dp.size() != n || h.size() != n || interval.size() != n)
        throw std::invalid_argument("convergence study: each run needs its dp, h and interval");
    if (n < 2) return std::nullopt;
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dp[a] > dp[b]; });
    for (std::size_t k = 1; k < n; ++k)
        if (!(dp[order[k]] < dp[order[k - 1]])) return std::nullopt;  // two runs at one dp
    Convergence s;
    s.tolerance = tolerance;
    for (std::size_t k : order) {
        s.groups.push_back(c.rows[k].group);
        s.dp.push_back(dp[k]);
    }
    const std::size_t fine = order[n - 1], next = order[n - 2];
    for (const auto& col : c.columns) {
        if (col == column::kMassError) continue;
        ConvergenceRow r;
        r.column = col;
        for (std::size_t k : order) r.values.push_back(c.rows[k].value(col));
        const std::optional<double> f = c.rows[fine].value(col), p = c.rows[next].value(col);
        r.measured = f || p;
        if (f && p) {
            const double apart = std::abs(*f - *p);
            if (*p != 0.0) r.change_pct = 100.0 * (*f - *p) / std::abs(*p);
            r.converged = apart <= tolerance * std::abs(*p) || apart <= ranking_resolution(col, dp[next], h[next], interval[next]);
        }
        s.rows.push_back(r);
    }
    return s;
}

std::vector<std::string> Convergence::not_converged() const {
    std::vector<std::string> out;
    for (const auto& r : rows)
        if (r.measured && !r.converged) out.push_back(r.column);
    return out;
}

std::size_t Convergence::measured() const {
    return static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const ConvergenceRow& r) { return r.measured; }));
}

std::string Convergence::headline() const {
    std::ostringstream o;
    o << measured() - not_converged().size() << " of " << measured() << " figures within " << 100 * tolerance
      << "% (or the figure's resolution) between dp = " << dp[dp.size() - 2] << " and " << dp.back() << " m";
    return o.str();
}

std::string convergence_csv(const Convergence& s) {
    std::ostringstream o;
    o.precision(8);
    o << "figure";
    for (const auto& g : s.groups) o << "," << g;
    o << ",change_pct_finest,converged\n";
    o << "dp_m";
    for (double d : s.dp) o << "," << d;
    o << ",,\n";
    for (const auto& r : s.rows) {
        o << r.column;
        for (const auto& v : r.values) {
            o << ",";
            if (v) o << *v;
        }
        o << ",";
        if (r.change_pct) o << *r.change_pct;
        o << "," << (!r.measured ? "n/a" : r.converged ? "yes" : "no") << "\n";
    }
    return o.str();
}

}  // namespace debrisflow
